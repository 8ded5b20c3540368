"""The external-model FMUs (AttitudeReference, WindDisturbance) and the loop as one SSP system (issue #14):
the four-FMU loop in fmpy against the library reference trace, the same with a Python wind, the
wind's CSV playback and turbulence statistics through the FMU, and the shipped dist/paper-simulation.ssp
run by libcosim, fmpy (after its SSP 1.0 schema check) and OMSimulator."""

from __future__ import annotations

import importlib.util
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import DIST, HOW_TO_BUILD, ROOT, STATE

EXAMPLE = ROOT / "examples" / "external_models_fmpy.py"
EXTERNAL = ("AttitudeReference", "WindDisturbance")


def _example():
    spec = importlib.util.spec_from_file_location("external_models_fmpy", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def example():
    missing = [n for n in EXTERNAL if not (DIST / f"{n}.fmu").is_file()]
    if missing:
        pytest.fail(f"{missing[0]}.fmu not found; {HOW_TO_BUILD}", pytrace=False)
    return _example()


def _worst_state_difference(run: dict, ref) -> float:
    n = len(run["time"])
    assert np.array_equal(np.asarray(run["time"]), ref["time"][:n])
    return max(float(np.max(np.abs(np.asarray(run[x]) - ref[x][:n]))) for x in STATE)


def test_four_fmus_equal_the_library_reference(example, reference):
    """No Python signal code: command and wind from their FMUs; 10 s at 1 ms, rad gains."""
    worst = _worst_state_difference(example.run(duration=10.0), reference[0])
    assert worst < 1e-9, f"four-FMU loop differs from the reference by {worst:.3e}"


def test_a_python_wind_replaces_the_wind_fmu(example, reference):
    worst = _worst_state_difference(example.run(duration=10.0, wind=example.paper_wind), reference[0])
    assert worst < 1e-9, f"three FMUs + Python wind differ from the reference by {worst:.3e}"


def test_a_gust_moves_the_loop_and_is_rejected(example):
    """A 2 N.m (1 - cos) gust on D_y at 5 s for 0.5 s: the pitch deviates by about 1.5 deg (measured
    1.54), then recovers to within 0.02 deg by 8 s (measured 0.0072 deg, under 1.5 % of the peak)."""
    calm = example.run(duration=10.0)
    gust = example.run(duration=10.0, wind_parameters={"D_y_gust": 2.0, "gust_start": 5.0, "gust_duration": 0.5})
    t = np.asarray(gust["time"])
    d = np.asarray(gust["D_y"]) - np.asarray(calm["D_y"])
    assert abs(d.max() - 2.0) < 1e-3 and np.all(d[(t < 5.0) | (t > 5.5)] == 0.0)
    dev = np.degrees(np.abs(np.asarray(gust["theta"]) - np.asarray(calm["theta"])))
    assert 1.3 < dev.max() < 1.8, f"the gust moved the pitch by {dev.max():.3f} deg"
    assert np.all(dev[t < 5.0] == 0.0), "the runs differ before the gust"
    assert dev[t > 8.0].max() < 0.02, f"not recovered: {dev[t > 8.0].max():.4f} deg after 8 s"


def test_wind_csv_playback_interpolates_and_bad_files_are_named(tmp_path):
    table = tmp_path / "gusts.csv"
    table.write_text("time,D_x,D_y,D_z\n0,0,0,0\n1,0.5,-1,2\n2,0.5,0,0\n")
    zero = {f"D_{a}_{k}": 0.0 for a in "xyz" for k in ("offset", "amplitude")}
    r = simulate_fmu(str(DIST / "WindDisturbance.fmu"), stop_time=3.0, output_interval=0.25,
                     start_values={**zero, "csv_file": str(table)})
    t = r["time"]
    expected_y = np.interp(t, [0, 1, 2], [0, -1, 0])
    assert np.max(np.abs(r["D_y"] - expected_y)) < 1e-12
    assert np.max(np.abs(r["D_z"] - np.interp(t, [0, 1, 2], [0, 2, 0]))) < 1e-12
    # A malformed and a missing file fail initialisation with a message naming the file and the line.
    for text, needle in [("time,D_x,D_y,D_z\n0,0,0,0\n1,0.5,oops,2\n", "line 3: `D_y` = \"oops\" is not a finite number"),
                         (None, "cannot open it")]:
        path = tmp_path / "bad.csv"
        if text is None:
            path.unlink(missing_ok=True)
        else:
            path.write_text(text)
        messages = []

        def logger(component, instance, status, category, message):
            messages.append(message.decode())

        with pytest.raises(Exception):
            simulate_fmu(str(DIST / "WindDisturbance.fmu"), stop_time=1.0, start_values={"csv_file": str(path)},
                         logger=logger)
        errors = [m for m in messages if "csv_file" in m]
        assert errors and str(path) in errors[-1] and needle in errors[-1], messages


def test_a_table_shipped_inside_the_fmu_is_found_by_its_relative_path(tmp_path):
    """What the WindDisturbance page says: add the table to the archive as resources/<file>.csv and
    set csv_file = "<file>.csv"; fmpy passes the unpacked resources folder and the FMU reads it there."""
    import shutil
    import zipfile

    fmu = tmp_path / "WindWithTable.fmu"
    shutil.copy(DIST / "WindDisturbance.fmu", fmu)
    with zipfile.ZipFile(fmu, "a") as z:
        z.writestr("resources/gust.csv", "D_z,time,D_y,D_x,note\n0,0,0,0,a\n2,1,-1,0.5,b\n")
    page = zipfile.ZipFile(fmu).read("documentation/index.html").decode()
    assert "add it to the archive as <code>resources/gust.csv</code>" in page
    zero = {f"D_{a}_{k}": 0.0 for a in "xyz" for k in ("offset", "amplitude")}
    r = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.25, start_values={**zero, "csv_file": "gust.csv"})
    assert np.max(np.abs(r["D_y"] - np.interp(r["time"], [0, 1], [0, -1]))) < 1e-12
    assert np.max(np.abs(r["D_z"] - np.interp(r["time"], [0, 1], [0, 2]))) < 1e-12


def _turbulence(h: float, duration: float, tau: float, sigma: float, seed: int) -> np.ndarray:
    zero = {f"D_x_{k}": 0.0 for k in ("offset", "amplitude")}
    r = simulate_fmu(str(DIST / "WindDisturbance.fmu"), stop_time=duration, step_size=h, output_interval=h,
                     start_values={**zero, "D_x_turbulence_std": sigma, "turbulence_tau": tau, "seed": seed},
                     output=["D_x"])
    return r["D_x"]


@pytest.mark.parametrize("h,duration", [(1e-3, 100.0), (1e-2, 400.0)])
def test_turbulence_statistics_do_not_depend_on_the_step(h, duration):
    """Std and lag-tau autocorrelation of the Gauss-Markov torque, within 5 standard errors of the
    estimates for N_eff = duration / (2 tau) independent samples."""
    tau, sigma = 0.02, 0.3
    x = _turbulence(h, duration, tau, sigma, seed=11)
    n_eff = duration / (2 * tau)
    x = x - x.mean()
    std = x.std()
    assert abs(std / sigma - 1) < 5 / math.sqrt(2 * n_eff), f"h = {h}: std {std} vs {sigma}"
    lag = round(tau / h)
    rho = float(np.dot(x[:-lag], x[lag:]) / (len(x) - lag) / std**2)
    assert abs(rho - math.exp(-1)) < 5 / math.sqrt(n_eff), f"h = {h}: rho(tau) = {rho}"


def test_same_seed_same_turbulence():
    a = _turbulence(1e-3, 1.0, 0.5, 0.2, seed=3)
    b = _turbulence(1e-3, 1.0, 0.5, 0.2, seed=3)
    c = _turbulence(1e-3, 1.0, 0.5, 0.2, seed=4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_the_ssp_runs_in_libcosim_and_regulates():
    """dist/paper-simulation.ssp in libcosim (one-step-delayed connections): 10 s at 1 ms, the attitude
    within 2 deg of the command from 5 s on."""
    ssp = DIST / "paper-simulation.ssp"
    if not ssp.is_file():
        pytest.fail(f"{ssp} not found; {HOW_TO_BUILD}", pytrace=False)
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(ssp), step_size=1_000_000)  # libcosim counts nanoseconds
    names = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(names) == {"reference", "wind", "plant", "controller"}

    def vrs(slave, wanted):
        by_name = {v.name.decode(): v.reference for v in ex.slave_variables(names[slave])}
        return [by_name[w] for w in wanted]

    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    attitude = vrs("plant", ["phi", "theta", "psi"])
    command = vrs("reference", ["phi_ref", "theta_ref", "psi_ref"])
    worst = 0.0
    for n in range(10_000):
        assert ex.step(), f"libcosim step {n} failed"
        if (n + 1) * 1e-3 >= 5.0:
            x = observer.last_real_values(names["plant"], attitude)
            x_d = observer.last_real_values(names["reference"], command)
            worst = max(worst, max(abs(a - b) for a, b in zip(x, x_d)))
    assert math.degrees(worst) < 0.5, f"attitude error up to {math.degrees(worst):.3f} deg after 5 s"


def fmpy_ssp_run():
    """fmpy's own SSP runner on the shipped SSP, 10 s at 1 ms; its reader checks the SSD against the
    SSP 1.0 schema first."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    ssp = DIST / "paper-simulation.ssp"
    read_ssd(str(ssp), validate=True)
    return simulate_ssp(str(ssp), stop_time=10.0, step_size=1e-3)


def worst_error_after_5s(time, attitude, command) -> float:
    """The largest |attitude - command| over the three axes from t = 5 s on [deg]."""
    late = time >= 5.0
    return math.degrees(max(float(np.max(np.abs(attitude[x][late] - command[x][late]))) for x in range(3)))


def test_the_ssp_runs_in_fmpy_and_regulates():
    """fmpy's SSP runner (its connections also lag one step): the attitude within 0.5 deg of the
    command from 5 s on."""
    r = fmpy_ssp_run()
    worst = worst_error_after_5s(r["time"], [r[f"plant.{x}"] for x in ("phi", "theta", "psi")],
                                 [r[f"reference.{x}_ref"] for x in ("phi", "theta", "psi")])
    assert worst < 0.5, f"attitude error up to {worst:.3f} deg after 5 s"
    assert np.abs(r["controller.M_x"]).max() > 0.1, "the controller never acted"


OMSIMULATOR = Path(os.environ.get("FMI_TOOLS", Path.home() / ".cache" / "fmi-tools")) / "omsimulator/bin/OMSimulator"


def test_the_ssp_opens_and_runs_in_omsimulator_as_in_fmpy(tmp_path):
    """OMSimulator's command line on the shipped SSP, as a user runs it: it needs identifier names and
    its fixed-step master in the vendor annotation. 10 s at the annotation's 1 ms: no warning about
    the file, the attitude within 0.5 deg of the command from 5 s on, and the same trajectory as fmpy's
    runner to 1e-3 rad (the two masters order the exchange differently)."""
    if not OMSIMULATOR.is_file():
        pytest.fail(f"{OMSIMULATOR} not found: the README test command builds it "
                    "(`bash ../shared/tools/conformance/build.sh omsimulator`)", pytrace=False)
    done = subprocess.run([str(OMSIMULATOR), str(DIST / "paper-simulation.ssp"), "--stopTime=10",
                           "--resultFile=result.csv"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    log = done.stdout + done.stderr
    assert done.returncode == 0 and "0 errors" in log, log
    # Its only warning is about its own installation (no SSD schema file next to the binary).
    warnings = [line for line in log.splitlines() if line.startswith("warning:")]
    assert all("could not load the ssd schema file" in w for w in warnings), warnings
    data = np.genfromtxt(tmp_path / "result.csv", delimiter=",", names=True, deletechars="")
    prefix = "paper_simulation.QuadrotorAttitudeLoop."
    time = data["time"]
    attitude = [data[f"{prefix}plant.{x}"] for x in ("phi", "theta", "psi")]
    worst = worst_error_after_5s(time, attitude, [data[f"{prefix}reference.{x}_ref"] for x in ("phi", "theta", "psi")])
    assert worst < 0.5, f"attitude error up to {worst:.3f} deg after 5 s"
    assert time[-1] == pytest.approx(10.0)
    # OMSimulator writes each time before and after its step: compare the last row of each time.
    last = {round(t, 9): i for i, t in enumerate(time)}
    r = fmpy_ssp_run()
    rows = [(k, last[round(t, 9)]) for k, t in enumerate(r["time"]) if round(t, 9) in last]
    assert len(rows) == len(r["time"]) == 10_001
    for j, x in enumerate(("phi", "theta", "psi")):
        ours = np.array([attitude[j][i] for _, i in rows])
        theirs = np.array([r[f"plant.{x}"][k] for k, _ in rows])
        assert np.max(np.abs(ours - theirs)) < 1e-3, f"{x}: OMSimulator and fmpy differ by {np.max(np.abs(ours - theirs))}"
