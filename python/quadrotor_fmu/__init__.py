"""quadrotor_fmu: the quadrotor-fmu FMUs run from Python by the project's Rust co-simulation master.

    import quadrotor_fmu
    sim = quadrotor_fmu.simulate("paper-simulation", gain_units="rad")
    sim["theta"], sim.metrics["std_ss_deg_2"]

`simulate` takes a scenario as a bundled scenario's name (`scenario_names()`), a path, TOML text or a
dict (the main command's schema) and returns a `Simulation`: one numpy array per column of the main
command's CSV (FMU variable names, `time` first, `G_1..3` last) and Table 2's metrics. It releases the
GIL while the FMUs run, so threads can run scenarios side by side. An FMU failure raises `FmuError`
with the FMU's message and, as attributes, `fmu`, `call`, `time`, `status` ("Discard", "Error" or
"Fatal"; None where no FMU call failed), `fmu_messages` and `partial` (column -> array of what was
recorded up to the last complete step, or None); a bad scenario raises `ScenarioError` naming the
file, line and field.

The wheel carries the four FMUs, the SSP and the scenario files: `fmu_path("QuadrotorAttitude")` is
the bundled `.fmu` (for fmpy or any other importer), `ssp_path()` the SSP. `simulate(...,
fmi_version="3.0")` runs the FMI 3.0 archives (`fmi3/<Name>.fmu` of the FMU directory) instead of the
FMI 2.0 ones, as a scenario's `fmi_version` or the main command's `--fmi 3` do.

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

__all__ = ["simulate", "Simulation", "FmuError", "ScenarioError", "METRICS", "FMUS", "default_fmu_dir",
           "fmu_path", "ssp_path", "scenario_names", "scenario_source"]

METRICS: list[str] = list(_native.METRICS)

#: The FMUs the project ships, by model name.
FMUS: tuple[str, ...] = ("QuadrotorAttitude", "UsdeSmcController", "AttitudeReference", "WindDisturbance")

#: What the wheel carries (the FMUs, the SSP, `scenarios/`); absent in a source tree.
BUNDLED = Path(__file__).resolve().parent / "data"

if (BUNDLED / "scenarios").is_dir():
    _native.set_scenario_dir(str(BUNDLED / "scenarios"))
if (BUNDLED / "QuadrotorAttitude.fmu").is_file():
    _native.set_fmu_dir(str(BUNDLED))

Scenario = Union[str, os.PathLike, Mapping]


def default_fmu_dir() -> Path:
    """Where the FMUs are, by the rule of the main command and `batch`: $QUADROTOR_FMU_DIR, else the
    ones this package carries (an installed wheel), else the dist/ of the checkout it was built in."""
    return Path(_native.fmu_dir())


def fmu_path(name: str, fmi_version: str = "2.0") -> Path:
    """The `.fmu` file of FMU `name` (one of `FMUS`) in `default_fmu_dir()`, for fmpy or any other
    importer. fmi_version: "2.0" (`<name>.fmu`) or "3.0" (`fmi3/<name>.fmu`)."""
    if name not in FMUS:
        raise ValueError(f"unknown FMU {name!r}: the FMUs are {', '.join(FMUS)}")
    try:
        file = _native.fmu_file_name(name, str(fmi_version))
    except ScenarioError as e:
        raise ValueError(str(e)) from None
    return _shipped(file)


def ssp_path() -> Path:
    """The SSP of the paper's closed loop (four FMUs wired, for fmpy's `simulate_ssp` or libcosim)."""
    return _shipped("paper-simulation.ssp")


def _shipped(file: str) -> Path:
    """`file` in `default_fmu_dir()`; FileNotFoundError saying where that directory came from if absent."""
    path = default_fmu_dir() / file
    missing = _native.missing_fmus([str(path)])
    if missing:
        raise FileNotFoundError(missing)
    return path


def scenario_names() -> list[str]:
    """The bundled scenarios, by the name `simulate` and campaign files accept."""
    return list(_native.scenario_names())


def scenario_source(scenario: Scenario) -> tuple[str, Path]:
    """(TOML text, path naming it) of a scenario given as a bundled name, a path, TOML text or dict.
    Text and dicts are named `<cwd>/<scenario>.toml`, so their relative paths resolve against the
    working directory. A name without folder or extension is a bundled scenario (`scenario_names()`)."""
    if isinstance(scenario, Mapping):
        return _native.dict_to_toml(dict(scenario)), Path.cwd() / "<scenario>.toml"
    if isinstance(scenario, str) and ("\n" in scenario or "=" in scenario):
        return scenario, Path.cwd() / "<scenario>.toml"
    path = Path(_native.resolve_scenario(os.fspath(scenario)))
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
             fmu_dir: str | os.PathLike | None = None, fmi_version: str | None = None) -> Simulation:
    """Runs `scenario` through the FMUs with the Rust master (GIL released while it runs).

    gain_units: "rad" or "deg" (default: the scenario's first); noise: turn on the scenario's
    [noise] section, like the main command's --noise; fmu_dir: where the .fmu files are
    (default: `default_fmu_dir()`); fmi_version: "2.0" or "3.0", which of the FMU directory's
    archives to run (default: the scenario's `fmi_version`, else 2.0), like the main command's --fmi.
    """
    text, path = scenario_source(scenario)
    fmu_dir = Path(_native.fmu_dir(None if fmu_dir is None else str(fmu_dir)))
    version = None if fmi_version is None else str(fmi_version)
    try:
        raw = _native.simulate(text, str(path), str(fmu_dir), gain_units, noise, version)
    except FmuError as e:
        columns = getattr(e, "partial_columns", None)
        e.partial = None if columns is None else dict(zip(columns, e.partial_series))
        raise
    series = dict(zip(raw["columns"], raw["series"]))
    return Simulation(raw["name"], raw["gain_units"], series, dict(raw["metrics"]))
