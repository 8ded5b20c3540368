"""examples/closed_loop_fmpy.py runs as a user would run it and agrees with the test harness."""

import re
import subprocess
import sys

import numpy as np

from conftest import DIST, EXAMPLE, ROOT


def test_example_runs_and_matches_the_harness(fmu_paths, closed_loop_factory):
    duration, step = 2.0, 0.002
    proc = subprocess.run(
        [sys.executable, str(EXAMPLE), "--fmu-dir", str(DIST), "--duration", str(duration), "--step", str(step)],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    print("\n" + proc.stdout)
    found = re.findall(r"e_(\d) = ([-+0-9.eE]+)", proc.stdout)
    assert [i for i, _ in found] == ["1", "2", "3"], proc.stdout
    printed = np.array([float(x) for _, x in found])

    # The same run through the harness: the error e(t_end) after feeding the controller t_end.
    loop = closed_loop_factory(gain_units=0, h=step, suffix="-example")
    n = round(duration / step)
    loop.run(0, n)
    row = loop.step(n)  # feeds t_end (and steps once more, which is harmless here)
    e_deg = np.degrees(row[1 + 6 + 9: 1 + 6 + 12])
    np.testing.assert_allclose(printed, e_deg, atol=2e-9)  # printed with 9 decimals
    assert np.max(np.abs(printed)) > 1e-4  # a real, non-zero error is printed


def test_examples_without_fmus_say_how_to_get_them_in_one_line(tmp_path):
    """Issue #15, item 5: no FMUs where the example looks -> one line saying how to build them, no traceback."""
    proc = subprocess.run([sys.executable, str(EXAMPLE), "--fmu-dir", str(tmp_path)],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "cargo build-fmu" in lines[0] and "Traceback" not in proc.stderr, proc.stderr
