"""FMU state round trips on the closed loop: fmi2Get/SetFMUstate and (de)serialisation into fresh instances."""

import numpy as np
import pytest

from conftest import CONTROLLER, PLANT

N_SAVE = 10_000  # t = 10 s
N_END = 12_000  # t = 12 s
GAIN_UNITS = 1  # deg: differs from the default, so a restored state must carry its parameters


def bits(trace):
    return trace.data.view(np.uint64)


@pytest.fixture(scope="module")
def at_10s(closed_loop_factory, reference):
    """The closed loop run to t = 10 s, its FMU states there (live and serialised), and the
    uninterrupted continuation 10 s -> 12 s recorded right after taking the states."""
    loop = closed_loop_factory(gain_units=GAIN_UNITS, suffix="-state")
    head = loop.run(0, N_SAVE, no_set_prior=False)
    ref = reference[GAIN_UNITS]
    assert np.max(np.abs(head["phi"] - ref["phi"][:N_SAVE])) < 1e-9  # it is the reference run
    states = {PLANT: loop.plant.getFMUstate(), CONTROLLER: loop.ctrl.getFMUstate()}
    blobs = {PLANT: loop.plant.serializeFMUstate(states[PLANT]),
             CONTROLLER: loop.ctrl.serializeFMUstate(states[CONTROLLER])}
    continuous = loop.run(N_SAVE, N_END, no_set_prior=False)
    assert continuous["time"][0] == 10.0 and continuous["time"][-1] == pytest.approx(11.999, abs=1e-12)
    assert np.max(np.abs(continuous["M_x"] - ref["M_x"][N_SAVE:N_END])) < 1e-9
    yield loop, states, blobs, continuous
    loop.plant.freeFMUstate(states[PLANT])
    loop.ctrl.freeFMUstate(states[CONTROLLER])


def test_get_set_fmu_state_round_trip_is_bit_identical(at_10s):
    loop, states, _, continuous = at_10s
    for attempt in range(2):  # the same state restored twice
        loop.plant.setFMUstate(states[PLANT])
        loop.ctrl.setFMUstate(states[CONTROLLER])
        again = loop.run(N_SAVE, N_END, no_set_prior=False)
        assert np.array_equal(bits(continuous), bits(again)), f"attempt {attempt}: " + _first_difference(continuous, again)


def test_serialized_state_restores_into_fresh_instances(at_10s, fmus, closed_loop_factory):
    _, _, blobs, continuous = at_10s
    assert len(blobs[PLANT]) > 0 and len(blobs[CONTROLLER]) > 0
    fresh = closed_loop_factory(gain_units=0, suffix="-fresh")  # default parameters, state at t = 0
    assert fresh.plant_out.get() != continuous.data[0, 1:7].tolist()
    restored = {PLANT: fresh.plant.deSerializeFMUstate(blobs[PLANT]),
                CONTROLLER: fresh.ctrl.deSerializeFMUstate(blobs[CONTROLLER])}
    fresh.plant.setFMUstate(restored[PLANT])
    fresh.ctrl.setFMUstate(restored[CONTROLLER])
    fresh.plant.freeFMUstate(restored[PLANT])
    fresh.ctrl.freeFMUstate(restored[CONTROLLER])
    gain_units = fresh.ctrl.getInteger([fmus[CONTROLLER].vr["gain_units"]])[0]
    assert gain_units == GAIN_UNITS, "the restored controller state lost the parameter gain_units"
    again = fresh.run(N_SAVE, N_END, no_set_prior=False)
    assert np.array_equal(bits(continuous), bits(again)), _first_difference(continuous, again)


def _first_difference(a, b):
    rows, cols = np.nonzero(a.data != b.data)
    if rows.size == 0:
        return "identical"
    r, c = rows[0], cols[0]
    return (f"first difference at t = {a.data[r, 0]!r}, column {a.columns[c]}: "
            f"{a.data[r, c]!r} vs {b.data[r, c]!r} ({rows.size} values differ)")
