"""The Python bindings (issue 17): `quadrotor_fmu.simulate` runs a scenario through the FMUs with the
Rust master and returns what the main command writes; FMU failures are Python exceptions carrying the
FMU's message; the GIL is released while the FMUs run."""

from __future__ import annotations

import subprocess
import threading
import time
import tomllib

import numpy as np
import pytest

import quadrotor_fmu
from quadrotor_fmu import FmuError, ScenarioError, simulate

from bindings import ROOT, binary
from conftest import DIST, load_reference

SCENARIO = ROOT / "scenarios" / "paper-simulation.toml"


@pytest.fixture(scope="module")
def main_command_csv(tmp_path_factory):
    """The main command's CSV of Section IV-A, gains on rad."""
    out = tmp_path_factory.mktemp("main")
    subprocess.run([str(binary("quadrotor-fmu")), str(SCENARIO), "--fmu-dir", str(DIST), "--out", str(out),
                    "--units", "rad", "--no-plots", "--no-build"], check=True, capture_output=True)
    return load_reference(out / "paper-simulation" / "paper-simulation-rad.csv")


def test_simulate_equals_the_main_command_csv(main_command_csv):
    sim = simulate(SCENARIO, gain_units="rad", fmu_dir=DIST)
    ref = main_command_csv
    assert sim.columns == ref.columns
    assert len(sim["time"]) == len(ref) == 60_000
    worst = 0.0
    for c in ref.columns:
        assert sim[c].dtype == np.float64
        err = np.abs(sim[c] - ref[c]) / np.maximum(1.0, np.abs(ref[c]))
        worst = max(worst, float(err.max()))
    assert worst <= 1e-12, f"simulate differs from the main command's CSV by {worst:e}"
    # The metrics are Table 2's as the main command computes them (ours in README: std_ss 0.291 deg).
    assert sim.metrics["std_ss_deg_1"] == pytest.approx(0.291, abs=5e-4)
    assert sim.metrics["iau_1"] == pytest.approx(60.14, abs=5e-3)
    assert set(sim.metrics) == set(quadrotor_fmu.METRICS)


def test_text_and_dict_scenarios_run_the_same_as_the_file():
    text = SCENARIO.read_text().replace("duration = 60.0", "duration = 6.0")
    spec = tomllib.loads(text)
    a = simulate(text, gain_units="deg", fmu_dir=DIST)
    b = simulate(spec, gain_units="deg", fmu_dir=DIST)
    assert a.gain_units == b.gain_units == "deg"
    assert len(a["time"]) == 6000
    np.testing.assert_array_equal(a.to_array(), b.to_array())
    assert a.metrics == b.metrics


def test_a_dict_scenario_builds_on_a_bundled_base_and_a_bare_one_names_every_missing_field():
    """The users' example: a few fields over a bundled scenario, by name."""
    over = {"base": "paper-simulation", "duration": 6.0, "step": 0.002, "plant": {"I_xx": 0.28}}
    a = simulate(over, gain_units="rad", fmu_dir=DIST)
    text = (SCENARIO.read_text().replace("duration = 60.0", "duration = 6.0")
            .replace("step = 0.001", "step = 0.002").replace("I_xx = 0.262", "I_xx = 0.28"))
    assert "I_xx = 0.28\n" in text and "step = 0.002" in text
    b = simulate(text, gain_units="rad", fmu_dir=DIST)
    assert len(a["time"]) == 3000 and a.name == "paper-simulation"
    np.testing.assert_array_equal(a.to_array(), b.to_array())
    with pytest.raises(ScenarioError, match="missing fields `name`, `step`, `initial`, `command`, `disturbance` "
                                            r"\(give them, or name a `base` scenario"):
        simulate({"duration": 10, "plant": {"I_xx": 0.28}}, fmu_dir=DIST)


def test_every_fmu_parameter_can_be_set_from_a_scenario_with_its_type(tmp_path):
    """[plant], [controller], [reference] and [wind] take any parameter of their FMU by name, with a
    value of its declared type: a Real gust on the wind FMU, a String table, a Boolean switch."""
    base = {"base": "paper-simulation", "duration": 2.0, "gain_units": ["rad"], "record": "wired",
            "sources": {"disturbance": "fmu"}}
    calm = simulate(base, fmu_dir=DIST)
    gust = simulate({**base, "wind": {"D_y_gust": 2.0, "gust_start": 0.5, "gust_duration": 0.5}}, fmu_dir=DIST)
    t, extra = calm["time"], gust["D_y"] - calm["D_y"]
    assert abs(extra.max() - 2.0) < 1e-3 and np.all(extra[(t < 0.5) | (t > 1.0)] == 0.0)
    table = tmp_path / "table.csv"
    table.write_text("time,D_x,D_y,D_z\n0,0,0,0\n2,0,0,4\n")
    played = simulate({**base, "wind": {"csv_file": str(table)}}, fmu_dir=DIST)
    np.testing.assert_allclose(played["D_z"] - calm["D_z"], 2.0 * t, atol=1e-12)
    wrapped = simulate({**base, "controller": {"wrap_angle_errors": True}}, fmu_dir=DIST)
    assert len(wrapped["time"]) == 2000
    # A value of the wrong type names the field and the variable's type.
    with pytest.raises(ScenarioError, match=r"\[controller\] `wrap_angle_errors`: variable controller.wrap_angle_errors "
                                            r"is Boolean, given 0.5, not true or false"):
        simulate({**base, "controller": {"wrap_angle_errors": 0.5}}, fmu_dir=DIST)
    with pytest.raises(ScenarioError, match=r"\[plant\] `I_xx` = true: must be a number"):
        simulate({**base, "plant": {"I_xx": True}}, fmu_dir=DIST)
    with pytest.raises(ScenarioError, match=r"\[plant\] `I_qq`: FMU plant has no variable named \"I_qq\""):
        simulate({**base, "plant": {"I_qq": 1.0}}, fmu_dir=DIST)


def test_fmu_failure_is_an_exception_with_the_fmu_message():
    spec = tomllib.loads(SCENARIO.read_text())
    spec["duration"] = 1.0
    spec["initial"]["rates"] = [0.0, 1500.0, 0.0]  # deg/s: pitches past 89 deg within 0.1 s
    with pytest.raises(FmuError) as e:
        simulate(spec, fmu_dir=DIST)
    err = e.value
    msg = str(err)
    assert "FMU says:" in msg and "89" in msg, msg
    # The failure as fields, and what was computed up to it.
    assert (err.fmu, err.call, err.status) == ("plant", "fmi2DoStep", "Discard")
    assert 0.05 < err.time < 0.2 and any("gimbal lock" in m for m in err.fmu_messages), err.fmu_messages
    partial = err.partial
    assert list(partial)[:4] == ["time", "phi", "theta", "psi"]
    assert partial["time"][-1] == pytest.approx(err.time)  # the last complete sample is at the failed step's start
    assert len(partial["time"]) == round(err.time / 1e-3) + 1
    assert np.degrees(np.abs(partial["theta"])).max() < 89.0 < np.degrees(np.abs(partial["theta"][-1])) + 1.0


def test_the_main_command_at_gimbal_lock_gives_the_fmus_message_and_keeps_the_partial_csv(tmp_path):
    """The same failure through the main command: its error says what the FMU said, and what was
    computed up to it is written, marked partial, equal to the bindings' partial results."""
    scenario = tmp_path / "lock.toml"
    scenario.write_text('base = "paper-simulation"\nname = "lock"\nduration = 1.0\ngain_units = ["rad"]\n'
                        '[initial]\nunit = "deg"\nattitude = [0.0, 0.0, 0.0]\nrates = [0.0, 1500.0, 0.0]\n')
    done = subprocess.run([str(binary("quadrotor-fmu")), str(scenario), "--fmu-dir", str(DIST), "--out",
                           str(tmp_path / "out"), "--no-plots", "--no-build"], capture_output=True, text=True)
    assert done.returncode == 1
    assert "plant: fmi2DoStep failed at t = " in done.stderr and "Discard (FMU says: plant: " in done.stderr
    assert "gimbal lock" in done.stderr, done.stderr
    csv = tmp_path / "out" / "lock" / "lock-rad-partial.csv"
    assert f"wrote {csv} (" in done.stderr and "where the run stopped" in done.stderr, done.stderr
    table = load_reference(csv)
    with pytest.raises(FmuError) as e:
        simulate(scenario, fmu_dir=DIST)
    partial = e.value.partial
    assert table.columns == list(partial)
    for c in table.columns:
        np.testing.assert_allclose(table[c], partial[c], rtol=1e-15, atol=0)


def test_bad_scenario_names_the_field():
    text = SCENARIO.read_text().replace("I_xx = 0.262", "I_qq = 0.262")
    with pytest.raises(ScenarioError, match=r"line \d+: \[plant\] `I_qq`: FMU plant has no variable named"):
        simulate(text, fmu_dir=DIST)
    with pytest.raises(ScenarioError, match="no-such.toml"):
        simulate(ROOT / "no-such.toml", fmu_dir=DIST)
    with pytest.raises(TypeError, match="scenario.plant.I_xx: object has no TOML form"):
        simulate({"plant": {"I_xx": object()}}, fmu_dir=DIST)


def test_the_gil_is_released_while_the_fmus_run():
    """While a 60 s run goes on in a thread, this thread keeps running Python code: the longest pause
    between two of its iterations is a fraction of the run (holding the GIL would make it all of it)."""
    done = threading.Event()
    result = {}

    def work():
        t0 = time.perf_counter()
        result["sim"] = simulate(SCENARIO, gain_units="rad", fmu_dir=DIST)
        result["run_s"] = time.perf_counter() - t0
        done.set()

    t = threading.Thread(target=work)
    last, max_gap = time.perf_counter(), 0.0
    t.start()
    while not done.is_set():
        now = time.perf_counter()
        max_gap, last = max(max_gap, now - last), now
    t.join()
    assert len(result["sim"]["time"]) == 60_000
    assert max_gap < 0.5 * result["run_s"], f"longest pause {max_gap:.3f} s of a {result['run_s']:.3f} s run"


def test_the_fmi3_archives_run_the_fmi2_results_bit_for_bit(tmp_path):
    """`fmi_version="3.0"` (or the scenario's `fmi_version`) runs dist/fmi3/<Name>.fmu: the same columns
    and the same bits as the FMI 2.0 run, the same metrics."""
    text = SCENARIO.read_text().replace("duration = 60.0", "duration = 6.0")
    two = simulate(text, gain_units="rad", fmu_dir=DIST)
    three = simulate(text, gain_units="rad", fmu_dir=DIST, fmi_version="3.0")
    field = simulate(text.replace('record = "all"', 'record = "all"\nfmi_version = "3.0"'), gain_units="rad",
                     fmu_dir=DIST)
    assert two.columns == three.columns == field.columns
    assert len(three["time"]) == 6000 and "G_hat_1" in three.columns
    assert three.to_array().tobytes() == two.to_array().tobytes()
    assert field.to_array().tobytes() == two.to_array().tobytes()
    assert three.metrics == two.metrics
    assert three.metrics["iau_1"] > 5.0
    # The one FMU-directory rule: FMI 3.0 archives are in its fmi3/ folder.
    assert quadrotor_fmu.fmu_path("QuadrotorAttitude", "3.0").relative_to(quadrotor_fmu.default_fmu_dir()).as_posix() \
        == "fmi3/QuadrotorAttitude.fmu"
    with pytest.raises(ValueError, match="expected 2 or 3"):
        quadrotor_fmu.fmu_path("QuadrotorAttitude", "4.0")
    with pytest.raises(ScenarioError, match=r"fmi_version: FMI version \"4.0\""):
        simulate(text, fmu_dir=DIST, fmi_version="4.0")
    with pytest.raises(ScenarioError, match=r"fmi3/QuadrotorAttitude\.fmu"):
        simulate(text, fmu_dir=tmp_path, fmi_version="3.0")
