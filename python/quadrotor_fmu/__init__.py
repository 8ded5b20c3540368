"""quadrotor_fmu: the quadrotor-fmu FMUs run from Python by the project's Rust co-simulation master.

    import quadrotor_fmu
    sim = quadrotor_fmu.simulate("scenarios/paper-simulation.toml", gain_units="rad")
    sim["theta"], sim.metrics["std_ss_deg_2"]

`simulate` takes a scenario as a path, as TOML text or as a dict (the main command's schema) and
returns a `Simulation`: one numpy array per column of the main command's CSV (FMU variable names,
`time` first, `G_1..3` last) and Table 2's metrics. It releases the GIL while the FMUs run, so
threads can run scenarios side by side. An FMU failure raises `FmuError` with the FMU's message; a bad
scenario raises `ScenarioError` naming the file, line and field.

Campaigns (many runs, on Dask): `python -m quadrotor_fmu.campaign campaign.toml`, see
`quadrotor_fmu.campaign`.
"""

from __future__ import annotations

import atexit
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Union

import numpy as np

from . import _native
from ._native import FmuError, ScenarioError

# Each FMU archive is unpacked and loaded once per process; at exit, unload them and delete their
# unpacked files (the native module's statics are never dropped).
atexit.register(_native.unload_fmus)

__all__ = ["simulate", "Simulation", "FmuError", "ScenarioError", "METRICS", "default_fmu_dir", "scenario_source"]

METRICS: list[str] = list(_native.METRICS)

Scenario = Union[str, os.PathLike, Mapping]


def default_fmu_dir() -> Path:
    """Where the FMUs are: $QUADROTOR_FMU_DIR, else ./dist, else the dist/ of the checkout this
    package was built from."""
    env = os.environ.get("QUADROTOR_FMU_DIR")
    if env:
        return Path(env)
    here = Path("dist")
    if (here / "QuadrotorAttitude.fmu").is_file():
        return here
    return Path(__file__).resolve().parents[2] / "dist"


def scenario_source(scenario: Scenario) -> tuple[str, Path]:
    """(TOML text, path naming it) of a scenario given as a path, TOML text or dict. Text and dicts
    are named `<cwd>/<scenario>.toml`, so their relative paths resolve against the working directory."""
    if isinstance(scenario, Mapping):
        return _native.dict_to_toml(dict(scenario)), Path.cwd() / "<scenario>.toml"
    if isinstance(scenario, str) and ("\n" in scenario or "=" in scenario):
        return scenario, Path.cwd() / "<scenario>.toml"
    path = Path(scenario)
    try:
        return path.read_text(), path
    except OSError as e:
        raise ScenarioError(f"{path}: {e.strerror or e}") from None


@dataclass
class Simulation:
    """One run: `series` (column name -> float64 array, the main command's CSV columns in order) and
    `metrics` (Table 2's indices per axis, e.g. `std_ss_deg_1`; None if undefined)."""

    name: str
    gain_units: str
    series: dict[str, np.ndarray]
    metrics: dict[str, float | None]

    @property
    def columns(self) -> list[str]:
        return list(self.series)

    def __getitem__(self, column: str) -> np.ndarray:
        return self.series[column]

    def to_array(self) -> np.ndarray:
        """All columns as one (rows x columns) array, in `columns` order."""
        return np.column_stack(list(self.series.values()))


def simulate(scenario: Scenario, *, gain_units: str | None = None, noise: bool = False,
             fmu_dir: str | os.PathLike | None = None) -> Simulation:
    """Runs `scenario` through the FMUs with the Rust master (GIL released while it runs).

    gain_units: "rad" or "deg" (default: the scenario's first); noise: turn on the scenario's
    [noise] section, like the main command's --noise; fmu_dir: where the .fmu files are
    (default: `default_fmu_dir()`).
    """
    text, path = scenario_source(scenario)
    fmu_dir = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    raw = _native.simulate(text, str(path), str(fmu_dir), gain_units, noise)
    series = dict(zip(raw["columns"], raw["series"]))
    return Simulation(raw["name"], raw["gain_units"], series, dict(raw["metrics"]))
