"""The win64 DLLs load and run the closed loop under wine64 (issue 12): one small C master
(tests/master/master.c) is built natively and for Windows; both run the paper's scenario (Section IV-A)
for 10 s at 1 ms in the canonical order, the native build with the linux64 .so files and the Windows
build with the win64 DLLs under wine64 in a throwaway WINEPREFIX, and their outputs must agree to 1e-9.

Wine 8.0 (Debian 12) lacks bcryptprimitives.dll, which Rust's std needs and every Windows 10+ has: a
stand-in (tests/master/bcryptprimitives.c) goes next to the master, where Windows looks first."""

import os
import shutil

import numpy as np
import pytest

from binaries import binary, run, tool
from conftest import CONTROLLER, DEG, PLANT, ROOT, STATE

MASTER = ROOT / "tests" / "master"
DURATION, STEP = 10.0, 1e-3
COMMAND = [f"{a}_ref{d}" for d in ("", "_dot", "_ddot") for a in ("phi", "theta", "psi")]
TORQUE = ["M_x", "M_y", "M_z"]


def vr_list(fmu, names):
    return ",".join(str(v) for v in fmu.vrs(names))


def master_args(fmus, plant_lib, ctrl_lib, out):
    """The command line of tests/master/master.c (see its header), value references from the FMUs' XML."""
    plant, ctrl = fmus[PLANT], fmus[CONTROLLER]
    return [out, DURATION, STEP, plant_lib, plant.md.guid, ctrl_lib, ctrl.md.guid, "file:///resources",
            vr_list(plant, STATE), vr_list(plant, TORQUE + ["D_x", "D_y", "D_z"]),
            vr_list(ctrl, STATE + COMMAND), vr_list(ctrl, TORQUE)]


@pytest.fixture(scope="module")
def runs(fmus, tmp_path_factory):
    """(linux64 trace, win64 trace): columns t, phi, theta, psi, p, q, r, M_x, M_y, M_z."""
    lin = tmp_path_factory.mktemp("master-linux64")
    win = tmp_path_factory.mktemp("master-win64")
    run(tool("gcc"), "-O2", "-o", lin / "master", MASTER / "master.c", "-ldl", "-lm")
    mingw = tool("x86_64-w64-mingw32-gcc")
    run(mingw, "-O2", "-o", win / "master.exe", MASTER / "master.c")
    run(mingw, "-O2", "-shared", "-o", win / "bcryptprimitives.dll", MASTER / "bcryptprimitives.c", "-lbcrypt")

    run(lin / "master", *master_args(fmus, binary(fmus[PLANT], "linux64", "so"),
                                     binary(fmus[CONTROLLER], "linux64", "so"), lin / "out.csv"))
    for name in (PLANT, CONTROLLER):
        shutil.copy(binary(fmus[name], "win64", "dll"), win)
    env = dict(os.environ, WINEPREFIX=str(win / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    run(tool("wine64"), "master.exe",
        *master_args(fmus, f"{PLANT}.dll", f"{CONTROLLER}.dll", "out.csv"), cwd=win, env=env, timeout=600)
    return tuple(np.loadtxt(d / "out.csv", delimiter=",", ndmin=2) for d in (lin, win))


def test_win64_closed_loop_equals_linux64(runs):
    lin, win = runs
    n = round(DURATION / STEP) + 1
    assert lin.shape == win.shape == (n, 10)
    assert np.array_equal(lin[:, 0], win[:, 0])
    angle_diff = np.max(np.abs(lin[:, 1:4] - win[:, 1:4]))
    print(f"win64 vs linux64: max |angle difference| = {angle_diff:.3g} rad, "
          f"max |rate difference| = {np.max(np.abs(lin[:, 4:7] - win[:, 4:7])):.3g} rad/s, "
          f"max |M difference| = {np.max(np.abs(lin[:, 7:] - win[:, 7:])):.3g} N.m")
    assert angle_diff <= 1e-9
    assert np.max(np.abs(lin[:, 4:7] - win[:, 4:7])) <= 1e-9  # rad/s
    assert np.max(np.abs(lin[:, 7:] - win[:, 7:])) <= 1e-9  # N.m


def test_win64_run_tracks_the_command(runs):
    _, win = runs
    t, attitude = win[:, 0], win[:, 1:4]
    x_d = np.column_stack([10 * DEG * np.sin(0.3 * t), 10 * DEG * np.cos(0.3 * t), np.full_like(t, 40 * DEG)])
    late = t >= 5.0
    # Converged well inside the paper's ±2° band and held it (measured: 0.48° at most over t ≥ 5 s).
    assert np.max(np.abs(attitude[late] - x_d[late])) < 1 * DEG
    assert np.abs(attitude[0] - np.array([5, 5, 35]) * DEG).max() < 1e-12  # Θ(0) of Section IV-A
    # The torque counters the wind in the mean, M ≈ −D (measured over t ≥ 5 s: −1.08, −1.09, −0.84 N.m).
    mean_torque = np.mean(win[late, 7:], axis=0)
    assert np.all((-1.5 < mean_torque) & (mean_torque < -0.5)), mean_torque
