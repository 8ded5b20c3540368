"""Tunable gains of the controller FMU through fmpy (issue #15, item 2).

The gains (a, b, k1_*, k2_*, k3_*, mu_*, k) are `variability="tunable"`: a master may set them between
two steps. The reference `target/reference/paper-simulation-tuned.csv` is the library closed loop whose
gains switch at `paper-simulation-tuned.json`'s time to its values (examples/reference_trace.rs)."""

import json

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import CONTROLLER, CTRL_OUT, DISTURBANCE, H, STATE, LogCapture, instantiate, load_reference
from test_closed_loop import library_form_command, library_form_wind

COMPARED = STATE + CTRL_OUT + DISTURBANCE


@pytest.fixture(scope="module")
def switch(reference_dir):
    spec = json.loads((reference_dir / "paper-simulation-tuned.json").read_text())
    return spec, load_reference(reference_dir / "paper-simulation-tuned.csv")


def test_model_description_marks_exactly_the_gains_tunable(fmus):
    tunable = {v.name for v in fmus[CONTROLLER].md.modelVariables if v.variability == "tunable"}
    gains = {"a", "b", "k"} | {f"{g}_{i}" for g in ("k1", "k2", "k3", "mu") for i in (1, 2, 3)}
    assert tunable == gains


def test_a_gain_switch_between_steps_equals_the_library_switch(closed_loop_factory, reference, switch):
    """Set between two steps through fmi2SetReal, the gains act from that step on exactly as the
    library loop's gain switch (bit for bit); before it the run is the untuned one, after it differs."""
    spec, ref = switch
    n_at, n_end = round(spec["at"] / H), round(spec["duration"] / H)
    loop = closed_loop_factory(wind=library_form_wind, command=library_form_command, suffix="-tuned")
    before = loop.run(0, n_at)
    names = list(spec["gains"])
    loop.ctrl.setReal(loop._c.vrs(names), [spec["gains"][n] for n in names])
    assert loop.ctrl.getReal(loop._c.vrs(names)) == [spec["gains"][n] for n in names]
    after = loop.run(n_at, n_end)
    loop.close()
    untuned = reference[0]
    for c in COMPARED:
        got = np.concatenate([before[c], after[c]])
        diff = np.nonzero(got != ref[c])[0]
        assert diff.size == 0, f"{c}: {diff.size} samples differ from the library switch, first at n = {diff[0]}"
        assert np.array_equal(got[:n_at], untuned[c][:n_at]), c
    # The switch changes the torque at once (k1_1 acts in the law at the very sample).
    assert after["M_x"][0] != untuned["M_x"][n_at]
    assert np.max(np.abs(after["M_x"] - untuned["M_x"][n_at:n_end])) > 1e-3


def test_tuning_is_validated_kept_in_fmu_state_and_limited_to_the_gains(fmus):
    log = LogCapture()
    fmu = fmus[CONTROLLER]
    ctrl = instantiate(fmu, log=log)
    vr = lambda name: fmu.vrs([name])  # noqa: E731
    try:
        ctrl.doStep(0.0, H)
        # An invalid gain is refused with a message and the old value kept.
        with pytest.raises(FMICallException):
            ctrl.setReal(vr("a"), [0.0])
        assert ctrl.getReal(vr("a")) == [3.0]
        assert any("'a' = 0 rejected: must be > 0" in m for m in log.messages(min_status=3)), str(log)
        # A valid one is taken; the FMU state carries it.
        ctrl.setReal(vr("k"), [0.02])
        state = ctrl.getFMUstate()
        ctrl.setReal(vr("k"), [0.03])
        ctrl.setFMUstate(state)
        assert ctrl.getReal(vr("k")) == [0.02]
        ctrl.freeFMUstate(state)
        ctrl.doStep(H, H)
        # A gain that breaks Theorem 3's condition is a warning, not an error.
        ctrl.setReal(vr("k3_2"), [0.4])
        assert any("k3_2" in m for m in log.messages(min_status=1)), str(log)
        # Fixed parameters (the nominal inertia, the controller mode) cannot change mid-run.
        with pytest.raises(FMICallException):
            ctrl.setReal(vr("I_xx_nom"), [0.3])
        with pytest.raises(FMICallException):
            ctrl.setInteger(vr("controller"), [4])
        assert ctrl.getReal(vr("I_xx_nom")) == [0.23]
        ctrl.doStep(2 * H, H)
    finally:
        ctrl.terminate()
        ctrl.freeInstance()
