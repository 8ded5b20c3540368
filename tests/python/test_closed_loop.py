"""Section IV-A through fmpy: plant + controller FMUs with the Python wind model, 60 s at 1 ms, against
the library closed-loop reference (target/reference) sample by sample, and Table 2's indices."""

import math
import time

import numpy as np
import pytest

from conftest import (
    CTRL_OUT, DISTURBANCE, H, METRIC_KEYS, N_PAPER, STATE,
    assert_close, format_metric_table, paper_command, paper_wind, table2_metrics,
)

GAIN_UNITS = {0: "rad", 1: "deg"}
COMPARED = STATE + CTRL_OUT  # phi..r, M, G_hat, s, e, tau
TIMINGS = {}


@pytest.fixture(scope="module")
def runs(closed_loop_factory):
    """Both 60 s closed loops, run once for the module; wall-clock time per run in TIMINGS."""
    out = {}
    for units in GAIN_UNITS:
        loop = closed_loop_factory(gain_units=units, suffix=f"-{GAIN_UNITS[units]}")
        t0 = time.perf_counter()
        out[units] = loop.run(0, N_PAPER)
        TIMINGS[units] = time.perf_counter() - t0
        loop.close()
    return out


def library_form_command(t):
    """x_d as the Rust library evaluates it: each sinusoid as A sin(w t + phase), phase = pi/2 for cos."""
    a, w = math.radians(10.0), 0.3
    s1, c1 = math.sin(w * t), math.cos(w * t)
    s2, c2 = math.sin(w * t + math.pi / 2), math.cos(w * t + math.pi / 2)
    return ([a * s1, a * s2, math.radians(40.0)], [a * w * c1, a * w * c2, 0.0],
            [-a * w * w * s1, -a * w * w * s2, 0.0])


def library_form_wind(t):
    return [1.0 + 0.5 * math.sin(2.0 * t + math.pi / 2), 1.0 + 0.4 * math.sin(1.0 * t),
            1.0 + 1.0 * math.sin(1.6 * t + math.pi / 2)]


def test_python_scenario_matches_the_reference_signals(reference):
    """The wind model D(t_n) and the command x_d(t_n) used here are the reference's (Section IV-A)."""
    ref = reference[0]
    t = ref["time"]
    assert len(ref) == N_PAPER
    assert np.array_equal(t, np.arange(N_PAPER) * H)  # t_n = n*h, not accumulated
    d = np.array([paper_wind(x) for x in t])
    x_d = np.array([paper_command(x)[0] for x in t])
    assert_close(d, np.column_stack([ref[c] for c in DISTURBANCE]), 1e-14, "D(t)")
    assert_close(x_d, np.column_stack([ref[c] for c in ("phi_ref", "theta_ref", "psi_ref")]), 1e-14, "x_d(t)")


@pytest.mark.parametrize("units", list(GAIN_UNITS), ids=list(GAIN_UNITS.values()))
def test_every_sample_matches_the_library_reference(runs, reference, units):
    got, ref = runs[units], reference[units]
    assert len(got) == len(ref) == N_PAPER
    assert np.array_equal(got["time"], ref["time"])
    worst = {}
    for c in COMPARED:
        worst[c] = assert_close(got[c], ref[c], 1e-9, f"{GAIN_UNITS[units]} {c}")
    identical = sum(int(np.array_equal(got[c], ref[c])) for c in COMPARED)
    print(f"\n  {GAIN_UNITS[units]}: worst scaled deviation {max(worst.values()):.2e} "
          f"({max(worst, key=worst.get)}); {identical}/{len(COMPARED)} columns bit-identical")
    # The run did something: the tracking error converged from 5 deg to within the 2 deg band.
    assert np.max(np.abs(got["e_3"][:10])) > np.radians(4)
    assert np.max(np.abs(got["e_1"][-10_000:])) < np.radians(2)


@pytest.mark.parametrize("units", list(GAIN_UNITS), ids=list(GAIN_UNITS.values()))
def test_fmu_path_is_bit_identical_to_the_library_loop(closed_loop_factory, reference, units):
    """With the signals evaluated exactly as the library does (sin(wt + pi/2) for the cosines), the
    two FMUs driven through fmpy reproduce the library closed loop bit for bit, all 60 s."""
    loop = closed_loop_factory(gain_units=units, wind=library_form_wind, command=library_form_command,
                               suffix=f"-bits-{GAIN_UNITS[units]}")
    got = loop.run(0, N_PAPER)
    loop.close()
    ref = reference[units]
    for c in COMPARED + DISTURBANCE:
        diff = np.nonzero(got[c] != ref[c])[0]
        assert diff.size == 0, (f"{GAIN_UNITS[units]} {c}: {diff.size} samples differ, first at "
                                f"t = {ref['time'][diff[0]]}: {got[c][diff[0]]!r} vs {ref[c][diff[0]]!r}")


def _metrics(trace):
    t = trace["time"]
    e = np.column_stack([trace[f"e_{i}"] for i in (1, 2, 3)])
    m = np.column_stack([trace[c] for c in ("M_x", "M_y", "M_z")])
    return table2_metrics(t, e, m, H)


def test_table2_metrics_match_the_reference(runs, reference, reference_metrics):
    table = {}
    for units, label in GAIN_UNITS.items():
        ours = _metrics(runs[units])
        table[f"fmpy {label}"] = ours
        for key in METRIC_KEYS:
            np.testing.assert_allclose(ours[key], reference_metrics[units][key], rtol=1e-6,
                                       err_msg=f"{label} {key}")
        # The same indices from the reference CSV itself (guards the Python metric code).
        from_csv = _metrics(reference[units])
        for key in METRIC_KEYS:
            np.testing.assert_allclose(from_csv[key], reference_metrics[units][key], rtol=1e-9,
                                       err_msg=f"{label} {key} from the CSV")
    print("\n\nTable 2 through fmpy (Section IV-A, 60 s at 1 ms):\n" + format_metric_table(table))
    # IAU ~ 60 N.m.s on every axis (M ~ -D, mean |D| ~ 1 N.m), as in Table 2.
    for label in table:
        assert all(55.0 < x < 66.0 for x in table[label]["IAU"]), table[label]["IAU"]


def test_closed_loop_runs_fast_enough(runs):
    total = sum(TIMINGS.values())
    print(f"\n  wall clock: rad {TIMINGS[0]:.2f} s, deg {TIMINGS[1]:.2f} s, total {total:.2f} s "
          f"for 2 x {N_PAPER} canonical steps ({1e6 * total / (2 * N_PAPER):.1f} us/step)")
    assert total < 60.0
