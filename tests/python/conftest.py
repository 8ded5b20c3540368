"""Shared fixtures and helpers of the fmpy test suite.

Fixtures locate the built FMUs (dist/*.fmu) and the library closed-loop reference (target/reference);
if either is missing the tests FAIL (never skip) with the command that produces them.

Helpers:
- `instantiate(...)`: an initialised FMU2Slave with parameters set and its log messages captured;
- `RealIO`: get/set a fixed value-reference list through pre-allocated ctypes buffers (fast);
- `ClosedLoop`: the canonical closed-loop step of design.md section 3 with a Python wind model;
- `table2_metrics(...)`: the indices of Table 2 computed in Python.

The scenario signals (wind D(t), command x_d(t)) are imported from examples/closed_loop_fmpy.py, so the
user example and the tests use one definition, checked here against the reference CSV.
"""

from __future__ import annotations

import ctypes
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2False,
    fmi2True,
)
from fmpy import calloc, free

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
REFERENCE = ROOT / "target" / "reference"
EXAMPLE = ROOT / "examples" / "closed_loop_fmpy.py"

PLANT = "QuadrotorAttitude"
CONTROLLER = "UsdeSmcController"
ATTITUDE_REFERENCE = "AttitudeReference"  # external model: the command x_d(t), feeds the controller
WIND = "WindDisturbance"  # external model: the wind torque D(t), feeds the plant
# Every FMU the build ships (dist/<name>.fmu); the per-FMU tests (test_binaries.py, test_validate.py) run on each.
FMU_NAMES = (PLANT, CONTROLLER, ATTITUDE_REFERENCE, WIND)

HOW_TO_BUILD = (
    "run the README test command `bash scripts/test.sh` (or at least `cargo build-fmu` and "
    "`cargo run --release --example reference_trace -- target/reference`) from the repository root"
)

DEG = math.pi / 180.0
H = 1e-3  # Section IV-A sample time
N_PAPER = 60_000  # 60 s at 1 ms

# Variable groups of the contract (design.md section 3).
STATE = ["phi", "theta", "psi", "p", "q", "r"]
COMMAND = [
    "phi_ref", "theta_ref", "psi_ref",
    "phi_ref_dot", "theta_ref_dot", "psi_ref_dot",
    "phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot",
]
TORQUE = ["M_x", "M_y", "M_z"]
DISTURBANCE = ["D_x", "D_y", "D_z"]
CTRL_OUT = TORQUE + [f"{g}_{i}" for g in ("G_hat", "s", "e", "tau") for i in (1, 2, 3)]
# Columns of a ClosedLoop record: time, plant outputs, controller outputs, wind.
RECORD = ["time"] + STATE + CTRL_OUT + DISTURBANCE


# --------------------------------------------------------------------------- the shared scenario

def _load_example():
    spec = importlib.util.spec_from_file_location("closed_loop_fmpy", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


example = _load_example()
paper_wind = example.wind  # D(t) [N.m]
paper_command = example.command  # (x_d, x_d_dot, x_d_ddot)(t) [rad, rad/s, rad/s2]


# --------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="session")
def fmu_paths() -> dict[str, Path]:
    missing = [str(DIST / f"{n}.fmu") for n in FMU_NAMES if not (DIST / f"{n}.fmu").is_file()]
    if missing:
        pytest.fail(f"FMU(s) not found: {', '.join(missing)}; {HOW_TO_BUILD}", pytrace=False)
    return {n: DIST / f"{n}.fmu" for n in FMU_NAMES}


class Unpacked:
    """One FMU extracted once per session: its directory and model description."""

    def __init__(self, path: Path, unzip_dir: Path):
        self.path = path
        self.dir = str(unzip_dir)
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.vars.items()}

    def vrs(self, names):
        return [self.vr[n] for n in names]


@pytest.fixture(scope="session")
def fmus(fmu_paths, tmp_path_factory) -> dict[str, Unpacked]:
    out = {}
    for name, path in fmu_paths.items():
        d = tmp_path_factory.mktemp(name)
        extract(str(path), str(d))
        out[name] = Unpacked(path, d)
    return out


@pytest.fixture(scope="session")
def fmu3_paths() -> dict[str, Path]:
    """The FMI 3.0 archives, dist/fmi3/<Name>.fmu (the same binaries as dist/<Name>.fmu)."""
    missing = [str(DIST / "fmi3" / f"{n}.fmu") for n in FMU_NAMES if not (DIST / "fmi3" / f"{n}.fmu").is_file()]
    if missing:
        pytest.fail(f"FMU(s) not found: {', '.join(missing)}; {HOW_TO_BUILD}", pytrace=False)
    return {n: DIST / "fmi3" / f"{n}.fmu" for n in FMU_NAMES}


@pytest.fixture(scope="session")
def fmus3(fmu3_paths, tmp_path_factory) -> dict[str, Unpacked]:
    out = {}
    for name, path in fmu3_paths.items():
        d = tmp_path_factory.mktemp(f"{name}-fmi3")
        extract(str(path), str(d))
        out[name] = Unpacked(path, d)
    return out


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    need = ["paper-simulation-rad.csv", "paper-simulation-deg.csv", "paper-simulation-metrics.json"]
    missing = [str(REFERENCE / f) for f in need if not (REFERENCE / f).is_file()]
    if missing:
        pytest.fail(f"reference trace(s) not found: {', '.join(missing)}; {HOW_TO_BUILD}", pytrace=False)
    return REFERENCE


class Trace:
    """A table with named columns (reference CSV or ClosedLoop record)."""

    def __init__(self, columns: list[str], data: np.ndarray):
        self.columns = list(columns)
        self.data = data
        self.index = {c: i for i, c in enumerate(self.columns)}

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self.index[name]]

    def __len__(self):
        return self.data.shape[0]


def load_reference(path: Path) -> Trace:
    with open(path) as f:
        header = f.readline().strip().split(",")
    return Trace(header, np.loadtxt(path, delimiter=",", skiprows=1))


@pytest.fixture(scope="session")
def reference(reference_dir) -> dict[int, Trace]:
    """The library closed loop per gain_units (0 = rad, 1 = deg)."""
    return {
        0: load_reference(reference_dir / "paper-simulation-rad.csv"),
        1: load_reference(reference_dir / "paper-simulation-deg.csv"),
    }


@pytest.fixture(scope="session")
def reference_metrics(reference_dir) -> dict[int, dict]:
    raw = json.loads((reference_dir / "paper-simulation-metrics.json").read_text())
    return {0: raw["rad"], 1: raw["deg"]}


# --------------------------------------------------------------------------- instances

class LogCapture:
    """fmi2 callbacks whose logger records (status, category, message) of one instance."""

    def __init__(self):
        self.records: list[tuple[int, str, str]] = []

        def logger(env, instance, status, category, message):
            # The runtime passes the message as the format string with every '%' doubled.
            text = (message or b"").decode("utf-8", "replace").replace("%%", "%")
            self.records.append((status, (category or b"").decode(), text))

        self._logger = fmi2CallbackLoggerTYPE(logger)  # keep references alive
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def messages(self, min_status=0):
        return [m for s, _, m in self.records if s >= min_status]

    def __str__(self):
        return "\n".join(f"[{s}] {c}: {m}" for s, c, m in self.records)


def new_instance(fmu: Unpacked, name: str | None = None, log: LogCapture | None = None,
                 logging_on: bool = False) -> FMU2Slave:
    """A freshly instantiated (not yet initialised) slave."""
    slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=fmu.dir,
                      modelIdentifier=fmu.md.coSimulation.modelIdentifier,
                      instanceName=name or fmu.md.coSimulation.modelIdentifier)
    slave.instantiate(callbacks=log.callbacks if log else None, loggingOn=logging_on)
    slave.log = log
    return slave


def set_values(slave: FMU2Slave, fmu: Unpacked, values: dict):
    for name, value in values.items():
        v = fmu.vars[name]
        if v.type == "Integer":
            slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            slave.setBoolean([v.valueReference], [bool(value)])
        else:
            slave.setReal([v.valueReference], [float(value)])


def instantiate(fmu: Unpacked, parameters: dict | None = None, inputs: dict | None = None,
                name: str | None = None, log: LogCapture | None = None) -> FMU2Slave:
    """Instantiate → setupExperiment(0) → enter init → set parameters/inputs → exit init."""
    slave = new_instance(fmu, name, log or LogCapture())
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    set_values(slave, fmu, parameters or {})
    set_values(slave, fmu, inputs or {})
    slave.exitInitializationMode()
    return slave


def dispose(*slaves: FMU2Slave):
    """Terminates (if the instance still allows it) and frees each instance."""
    for s in slaves:
        try:
            s.terminate()
        except Exception:  # e.g. an instance left in the error state by a test
            pass
        s.freeInstance()


class RealIO:
    """Get/set one fixed list of Real value references through pre-allocated ctypes buffers."""

    def __init__(self, slave: FMU2Slave, vrs: list[int]):
        self.n = len(vrs)
        self.vr = (ctypes.c_uint * self.n)(*vrs)
        self.buf = (ctypes.c_double * self.n)()
        self.slave = slave
        self._get = slave.fmi2GetReal  # fmpy's checked wrapper: raises on status > warning
        self._set = slave.fmi2SetReal

    def get(self) -> list[float]:
        self._get(self.slave.component, self.vr, self.n, self.buf)
        return self.buf[:]

    def set(self, values) -> None:
        self.buf[:] = values
        self._set(self.slave.component, self.vr, self.n, self.buf)


# --------------------------------------------------------------------------- the closed loop

class ClosedLoop:
    """Plant + controller FMUs with a Python wind model, stepped canonically (design.md section 3).

    At each t_n = n*h: get plant outputs -> set controller inputs (measurement + command at t_n) ->
    get controller outputs (M and diagnostics) -> set plant M and D(t_n) -> doStep both over [t_n, t_n + h).
    """

    def __init__(self, fmus: dict[str, Unpacked], gain_units: int = 0, h: float = H,
                 wind=None, command=None, plant_params=None, ctrl_params=None, suffix=""):
        self.h = h
        self.wind = wind or paper_wind
        self.command = command or paper_command
        self._p, self._c = fmus[PLANT], fmus[CONTROLLER]
        self.plant = instantiate(self._p, plant_params, name=f"plant{suffix}")
        self.ctrl = instantiate(self._c, {"gain_units": gain_units, **(ctrl_params or {})},
                                name=f"ctrl{suffix}")
        self.closed = False
        self.attach()

    def attach(self):
        """(Re)binds the fast I/O buffers to the current instances (call after replacing one)."""
        self.plant_out = RealIO(self.plant, self._p.vrs(STATE))
        self.plant_in = RealIO(self.plant, self._p.vrs(TORQUE + DISTURBANCE))
        self.ctrl_in = RealIO(self.ctrl, self._c.vrs(STATE + COMMAND))
        self.ctrl_out = RealIO(self.ctrl, self._c.vrs(CTRL_OUT))

    def step(self, n: int, no_set_prior: bool = True) -> list[float]:
        """One canonical step at t_n = n*h; returns the record row at t_n (see RECORD)."""
        h = self.h
        t = n * h
        y = self.plant_out.get()
        x_d, x_d_dot, x_d_ddot = self.command(t)
        self.ctrl_in.set(y + x_d + x_d_dot + x_d_ddot)
        u = self.ctrl_out.get()
        d = self.wind(t)
        self.plant_in.set(u[:3] + d)
        flag = fmi2True if no_set_prior else fmi2False
        self.plant.fmi2DoStep(self.plant.component, t, h, flag)
        self.ctrl.fmi2DoStep(self.ctrl.component, t, h, flag)
        return [t] + y + u + d

    def run(self, n0: int, n1: int, no_set_prior: bool = True) -> Trace:
        """Steps n0 .. n1-1; the record holds the samples at t_n0 .. t_(n1-1)."""
        rows = [self.step(n, no_set_prior) for n in range(n0, n1)]
        return Trace(RECORD, np.array(rows))

    def close(self):
        if not self.closed:
            self.closed = True
            dispose(self.plant, self.ctrl)


@pytest.fixture(scope="session")
def closed_loop_factory(fmus):
    """Builds ClosedLoop instances; every one is terminated and freed at the end of the session."""
    made: list[ClosedLoop] = []

    def make(**kwargs) -> ClosedLoop:
        loop = ClosedLoop(fmus, **kwargs)
        made.append(loop)
        return loop

    yield make
    for loop in made:
        loop.close()


# --------------------------------------------------------------------------- metrics

METRIC_KEYS = ["std_all", "std_ss", "conv_time", "IAU", "IADU", "TV"]

# Table 2, "Proposed Scheme" column, per axis (std [deg], convergence time [s], IAU, IADU).
PAPER_TABLE2 = {
    "std_all": [0.2739, 0.2857, 0.3093],
    "conv_time": [0.278, 0.303, 0.337],
    "IAU": [59.81, 60.41, 62.52],
    "IADU": [15.20, 13.59, 10.00],
}


def table2_metrics(t: np.ndarray, e: np.ndarray, m: np.ndarray, h: float) -> dict[str, list[float]]:
    """Table 2's indices per axis from samples t [s], errors e [rad] (n x 3) and torques M [N.m] (n x 3).

    std of e [deg] (population) over the whole run and over t >= 5 s; convergence time = first t with
    |e| < 2 deg; IAU = sum |M| h; IADU = sum |M - mean M| h; TV = sum |M[n+1] - M[n]|.
    """
    e_deg = np.degrees(e)
    steady = t >= 5.0 - 1e-12
    out = {k: [] for k in METRIC_KEYS}
    for i in range(3):
        ei, mi = e_deg[:, i], m[:, i]
        inside = np.nonzero(np.abs(ei) < 2.0)[0]
        out["std_all"].append(float(np.std(ei)))
        out["std_ss"].append(float(np.std(ei[steady])))
        out["conv_time"].append(float(t[inside[0]]) if inside.size else math.inf)
        out["IAU"].append(float(np.sum(np.abs(mi)) * h))
        out["IADU"].append(float(np.sum(np.abs(mi - np.mean(mi))) * h))
        out["TV"].append(float(np.sum(np.abs(np.diff(mi)))))
    return out


def format_metric_table(runs: dict[str, dict[str, list[float]]]) -> str:
    """Rows index (axis), columns: the paper's Table 2 then one per run."""
    labels = {
        "std_all": "steady std, whole run [deg]",
        "std_ss": "steady std, t>=5 s [deg]",
        "conv_time": "convergence time [s]",
        "IAU": "IAU [N.m.s]",
        "IADU": "IADU [N.m.s]",
        "TV": "TV [N.m]",
    }
    head = f"{'index (axis)':<34}{'paper':>10}" + "".join(f"{k:>16}" for k in runs)
    lines = [head, "-" * len(head)]
    for key in METRIC_KEYS:
        for i in range(3):
            paper = PAPER_TABLE2.get(key)
            p = f"{paper[i]:>10.4g}" if paper else f"{'-':>10}"
            vals = "".join(f"{r[key][i]:>16.6g}" for r in runs.values())
            lines.append(f"{labels[key] + f' ({i + 1})':<34}{p}{vals}")
    return "\n".join(lines)


def assert_close(actual, expected, tol, what=""):
    """|a - b| <= tol * max(1, |b|) elementwise (absolute for small values, relative for large)."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    err = np.abs(actual - expected) / np.maximum(1.0, np.abs(expected))
    worst = int(np.argmax(err)) if err.size else 0
    assert err.size and np.all(err <= tol), (
        f"{what}: worst scaled deviation {err.flat[worst]:.3e} > {tol:g} at flat index {worst} "
        f"(actual {actual.flat[worst]!r}, expected {expected.flat[worst]!r})"
    )
    return float(err.max())
