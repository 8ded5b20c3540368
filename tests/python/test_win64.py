"""The win64 DLLs load and run the closed loop under wine64 (issue 12), through both FMI versions (issue 23):
one small C master (tests/master/master.c) is built natively and for Windows; each build runs the paper's
scenario (Section IV-A) for 10 s at 1 ms in the canonical order, through the FMI 2.0 function set (dist/*.fmu,
binaries/linux64 and win64) and through the FMI 3.0 one (dist/fmi3/*.fmu, binaries/x86_64-linux and
x86_64-windows), the native build with the .so files and the Windows build with the DLLs under wine64 in a
throwaway WINEPREFIX. The master has one loop for both versions: only the FMI calls differ.

Expected: the FMI 3.0 run equals the FMI 2.0 run on each platform bit for bit (one binary, two function sets
over the same model code; measured: bit for bit), and win64 agrees with linux64 to 1e-9 (other compiler and
math library; measured, either version: attitudes bit for bit, rates 3.5e-17 rad/s, torques 8.9e-16 N.m).

Wine 8.0 (Debian 12) lacks bcryptprimitives.dll, which Rust's std needs and every Windows 10+ has: a
stand-in (tests/master/bcryptprimitives.c) goes next to the master, where Windows looks first."""

import os
import shutil
import subprocess

import numpy as np
import pytest

from binaries import binary, run, tool
from conftest import CONTROLLER, DEG, PLANT, ROOT, STATE

MASTER = ROOT / "tests" / "master"
FMI3_HEADERS = ROOT / "third_party" / "fmi-sys" / "fmi-standard3" / "headers"  # the standard's fmi3FunctionTypes.h
DURATION, STEP = 10.0, 1e-3
COMMAND = [f"{a}_ref{d}" for d in ("", "_dot", "_ddot") for a in ("phi", "theta", "psi")]
TORQUE = ["M_x", "M_y", "M_z"]
# The binaries' folder per FMI version and platform (FMI 3.0 names them by architecture and OS).
PLATFORM = {(2, "linux"): "linux64", (2, "win"): "win64", (3, "linux"): "x86_64-linux", (3, "win"): "x86_64-windows"}


def vr_list(fmu, names):
    return ",".join(str(v) for v in fmu.vrs(names))


def master_args(version, fmus, plant_lib, ctrl_lib, out):
    """The command line of tests/master/master.c (see its header), value references and the guid (FMI 2.0)
    or instantiationToken (FMI 3.0, which fmpy also calls guid) from the FMUs' XML."""
    plant, ctrl = fmus[PLANT], fmus[CONTROLLER]
    return [version, out, DURATION, STEP, plant_lib, plant.md.guid, ctrl_lib, ctrl.md.guid, "file:///resources",
            vr_list(plant, STATE), vr_list(plant, TORQUE + ["D_x", "D_y", "D_z"]),
            vr_list(ctrl, STATE + COMMAND), vr_list(ctrl, TORQUE)]


@pytest.fixture(scope="module")
def masters(tmp_path_factory):
    """The master built natively and for Windows (with the stand-in bcryptprimitives.dll beside it)."""
    d = tmp_path_factory.mktemp("master")
    run(tool("gcc"), "-O2", "-I", FMI3_HEADERS, "-o", d / "master", MASTER / "master.c", "-ldl", "-lm")
    mingw = tool("x86_64-w64-mingw32-gcc")
    run(mingw, "-O2", "-I", FMI3_HEADERS, "-o", d / "master.exe", MASTER / "master.c")
    run(mingw, "-O2", "-shared", "-o", d / "bcryptprimitives.dll", MASTER / "bcryptprimitives.c", "-lbcrypt")
    return d


class Run:
    """One master run: its trace (columns t, phi, theta, psi, p, q, r, M_x, M_y, M_z) and, per instance,
    (number of log messages, the first one) as the master reports them on stdout."""

    def __init__(self, csv, stdout):
        self.trace = np.loadtxt(csv, delimiter=",", ndmin=2)
        self.log = {}
        for line in stdout.splitlines():  # Wine's C runtime ends lines with \r\n
            name, count, first = line.rstrip("\r").split("\t")
            self.log[name] = (int(count), first)


def run_wine(cwd, env, *args) -> str:
    """wine64 with its output in files, not pipes: the wineserver a run starts inherits the run's stdout and
    stderr and lives on a few seconds after it, and a reader of pipes waits for that (measured: 2.5 s per run,
    against 0.2 s with files)."""
    out, err = cwd / "wine.stdout", cwd / "wine.stderr"
    with open(out, "w") as o, open(err, "w") as e:
        r = subprocess.run([tool("wine64"), *map(str, args)], cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                           stdout=o, stderr=e, timeout=600)
    assert r.returncode == 0, f"wine64 {' '.join(map(str, args))} failed ({r.returncode}):\n{err.read_text()[-3000:]}"
    return out.read_text()


def run_both(masters, version, fmus, tmp):
    """{"linux": Run, "win": Run} of one FMI version."""
    lin, win = tmp / "linux", tmp / "win"
    lin.mkdir()
    win.mkdir()
    out = {}
    out["linux"] = run(masters / "master", *master_args(
        version, fmus, binary(fmus[PLANT], PLATFORM[version, "linux"], "so"),
        binary(fmus[CONTROLLER], PLATFORM[version, "linux"], "so"), lin / "out.csv"))
    # Windows finds the DLLs and the stand-in next to master.exe, which runs in its own folder.
    for f in ("master.exe", "bcryptprimitives.dll"):
        shutil.copy(masters / f, win)
    for name in (PLANT, CONTROLLER):
        shutil.copy(binary(fmus[name], PLATFORM[version, "win"], "dll"), win)
    env = dict(os.environ, WINEPREFIX=str(masters / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    out["win"] = run_wine(win, env, "master.exe",
                          *master_args(version, fmus, f"{PLANT}.dll", f"{CONTROLLER}.dll", "out.csv"))
    return {p: Run(d / "out.csv", out[p]) for p, d in (("linux", lin), ("win", win))}


@pytest.fixture(scope="module")
def runs2(masters, fmus, tmp_path_factory):
    return run_both(masters, 2, fmus, tmp_path_factory.mktemp("fmi2"))


@pytest.fixture(scope="module")
def runs3(masters, fmus3, tmp_path_factory):
    return run_both(masters, 3, fmus3, tmp_path_factory.mktemp("fmi3"))


def max_differences(a, b):
    """max |a - b| of the angles [rad], the rates [rad/s] and the torques [N.m]."""
    return tuple(float(np.max(np.abs(a[:, cols] - b[:, cols]))) for cols in (slice(1, 4), slice(4, 7), slice(7, 10)))


def assert_same_grid(a, b):
    n = round(DURATION / STEP) + 1
    assert a.shape == b.shape == (n, 10)
    assert np.array_equal(a[:, 0], b[:, 0])


@pytest.mark.parametrize("version", [2, 3])
def test_win64_closed_loop_equals_linux64(version, request):
    r = request.getfixturevalue(f"runs{version}")
    lin, win = r["linux"].trace, r["win"].trace
    assert_same_grid(lin, win)
    angle, rate, torque = max_differences(lin, win)
    print(f"FMI {version}.0, win64 vs linux64: max |angle difference| = {angle:.3g} rad, "
          f"max |rate difference| = {rate:.3g} rad/s, max |M difference| = {torque:.3g} N.m, "
          f"bit for bit: {np.array_equal(lin, win)}")
    assert angle <= 1e-9
    assert rate <= 1e-9  # rad/s
    assert torque <= 1e-9  # N.m


@pytest.mark.parametrize("platform", ["linux", "win"])
def test_fmi3_closed_loop_equals_fmi2(platform, runs2, runs3):
    """One binary, two function sets: the FMI 3.0 calls must give the FMI 2.0 trace to the last bit."""
    a, b = runs2[platform].trace, runs3[platform].trace
    assert_same_grid(a, b)
    angle, rate, torque = max_differences(a, b)
    print(f"{platform}: FMI 3.0 vs FMI 2.0: max |angle difference| = {angle:.3g} rad, "
          f"max |rate difference| = {rate:.3g} rad/s, max |M difference| = {torque:.3g} N.m")
    assert np.array_equal(a, b), (angle, rate, torque)


@pytest.mark.parametrize("version", [2, 3])
def test_win64_run_tracks_the_command(version, request):
    win = request.getfixturevalue(f"runs{version}")["win"].trace
    t, attitude = win[:, 0], win[:, 1:4]
    x_d = np.column_stack([10 * DEG * np.sin(0.3 * t), 10 * DEG * np.cos(0.3 * t), np.full_like(t, 40 * DEG)])
    late = t >= 5.0
    # Converged well inside the paper's ±2° band and held it (measured: 0.48° at most over t ≥ 5 s).
    assert np.max(np.abs(attitude[late] - x_d[late])) < 1 * DEG
    assert np.abs(attitude[0] - np.array([5, 5, 35]) * DEG).max() < 1e-12  # Θ(0) of Section IV-A
    # The torque counters the wind in the mean, M ≈ −D (measured over t ≥ 5 s: −1.08, −1.09, −0.84 N.m).
    mean_torque = np.mean(win[late, 7:], axis=0)
    assert np.all((-1.5 < mean_torque) & (mean_torque < -0.5)), mean_torque


def test_log_callbacks(runs2, runs3):
    """FMI 2.0 instantiates without logging: no message. FMI 3.0 with loggingOn: the FMUs trace every call
    through the FMI 3.0 callback (ready-made text, no format), the same messages on both platforms, the first
    one the instantiation with the instance name unchanged."""
    for platform in ("linux", "win"):
        assert {n: c for n, (c, _) in runs2[platform].log.items()} == {PLANT: 0, CONTROLLER: 0}
    lin, win = runs3["linux"].log, runs3["win"].log
    print("FMI 3.0 log messages per instance (linux64, win64): "
          + ", ".join(f"{n} {lin[n][0]}, {win[n][0]}" for n in (PLANT, CONTROLLER)))
    assert lin == win
    for name in (PLANT, CONTROLLER):
        count, first = lin[name]
        assert count > round(DURATION / STEP)  # at least one per step
        assert first.startswith(f'fmi3InstantiateCoSimulation(instanceName="{name}"'), first
