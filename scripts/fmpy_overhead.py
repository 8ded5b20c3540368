#!/usr/bin/env python3
"""Where the time of an fmpy-driven closed loop goes: fmpy/ctypes overhead vs. time inside our FMUs.

Runs the paper's closed loop (Section IV-A, the loop of examples/closed_loop_fmpy.py) four ways, each on
fresh instances, and splits the per-step time:

  1. fmpy       the ordinary fmpy loop: FMU2Slave.getReal/setReal/doStep with Python lists;
  2. raw        the same six C calls per step through the bare ctypes function pointers, with the
                value-reference and value arrays preallocated once (the cheapest Python can do);
  3. python     the same Python work per step (command, wind, list building) with no FMU call at all;
  4. null       the raw loop's six ctypes calls per step, same prototypes and arguments, of a C
                function that does nothing (libc `labs`), i.e. the bare ctypes call cost.

  inside our FMUs   = raw - python - null     (C entry points, the runtime, the math)
  ctypes call cost  = null
  fmpy wrapper cost = fmpy - raw              (list <-> ctypes array conversion, status checks, logging)
  Python model      = python                  (your command/wind code; here the paper's signals)

Usage (after `cargo build-fmu`):

    .venv/bin/python scripts/fmpy_overhead.py --fmu-dir dist --duration 20 --repeat 5

Each figure is the median over --repeat interleaved rounds. The machine is shared: quote the medians.
"""

import argparse
import ctypes
import ctypes.util
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DEG = math.pi / 180.0
STATE = ["phi", "theta", "psi", "p", "q", "r"]
CMD = ["phi_ref", "theta_ref", "psi_ref", "phi_ref_dot", "theta_ref_dot", "psi_ref_dot",
       "phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"]
CALLS_PER_STEP = 6  # plant getReal, ctrl setReal, ctrl getReal, plant setReal, plant doStep, ctrl doStep


def wind(t):
    return [1.0 + 0.5 * math.cos(2.0 * t), 1.0 + 0.4 * math.sin(t), 1.0 + math.cos(1.6 * t)]


def command(t):
    a, w = 10.0 * DEG, 0.3
    s, c = math.sin(w * t), math.cos(w * t)
    return [a * s, a * c, 40.0 * DEG], [a * w * c, -a * w * s, 0.0], [-a * w * w * s, -a * w * w * c, 0.0]


class Pair:
    """Both FMUs extracted once; `fresh()` gives newly instantiated and initialised instances."""

    def __init__(self, fmu_dir, tmp):
        self.md, self.dirs = {}, {}
        for key, name in (("plant", "QuadrotorAttitude"), ("ctrl", "UsdeSmcController")):
            path = str(fmu_dir / f"{name}.fmu")
            self.md[key] = read_model_description(path)
            self.dirs[key] = extract(path, str(tmp / key))
        self.vr = {k: {v.name: v.valueReference for v in md.modelVariables} for k, md in self.md.items()}

    def fresh(self):
        out = {}
        for key, md in self.md.items():
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dirs[key],
                            modelIdentifier=md.coSimulation.modelIdentifier, instanceName=key)
            fmu.instantiate()
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            out[key] = fmu
        return out["plant"], out["ctrl"]


def close(*fmus):
    for f in fmus:
        f.terminate()
        f.freeInstance()


def loop_fmpy(pair, n, h):
    plant, ctrl = pair.fresh()
    pv, cv = pair.vr["plant"], pair.vr["ctrl"]
    plant_out = [pv[x] for x in STATE]
    ctrl_in = [cv[x] for x in STATE + CMD]
    ctrl_m = [cv[x] for x in ["M_x", "M_y", "M_z"]]
    plant_in = [pv[x] for x in ["M_x", "M_y", "M_z", "D_x", "D_y", "D_z"]]
    t0 = time.perf_counter()
    for k in range(n):
        t = k * h
        x_d, x_d_dot, x_d_ddot = command(t)
        ctrl.setReal(ctrl_in, plant.getReal(plant_out) + x_d + x_d_dot + x_d_ddot)
        m = ctrl.getReal(ctrl_m)
        plant.setReal(plant_in, m + wind(t))
        plant.doStep(t, h)
        ctrl.doStep(t, h)
    dt = time.perf_counter() - t0
    final = plant.getReal(plant_out)
    close(plant, ctrl)
    return dt, final


class RawIO:
    """Fresh instances and the ctypes value-reference and value buffers of the raw loop's six calls."""

    def __init__(self, pair):
        self.plant, self.ctrl = pair.fresh()
        pv, cv = pair.vr["plant"], pair.vr["ctrl"]
        u6, u15, u3 = ctypes.c_uint * 6, ctypes.c_uint * 15, ctypes.c_uint * 3
        self.plant_out = u6(*[pv[x] for x in STATE])
        self.ctrl_in = u15(*[cv[x] for x in STATE + CMD])
        self.ctrl_m = u3(*[cv[x] for x in ["M_x", "M_y", "M_z"]])
        self.plant_in = u6(*[pv[x] for x in ["M_x", "M_y", "M_z", "D_x", "D_y", "D_z"]])
        self.y, self.u = (ctypes.c_double * 6)(), (ctypes.c_double * 15)()
        self.m, self.md = (ctypes.c_double * 3)(), (ctypes.c_double * 6)()
        self.pc, self.cc = self.plant.component, self.ctrl.component


def loop_raw(pair, n, h):
    io = RawIO(pair)
    plant, ctrl = io.plant, io.ctrl
    plant_out, ctrl_in, ctrl_m, plant_in = io.plant_out, io.ctrl_in, io.ctrl_m, io.plant_in
    y, u, m, md, pc, cc = io.y, io.u, io.m, io.md, io.pc, io.cc
    p_get, p_set, p_step = plant.dll.fmi2GetReal, plant.dll.fmi2SetReal, plant.dll.fmi2DoStep
    c_get, c_set, c_step = ctrl.dll.fmi2GetReal, ctrl.dll.fmi2SetReal, ctrl.dll.fmi2DoStep
    ok = 0
    t0 = time.perf_counter()
    for k in range(n):
        t = k * h
        x_d, x_d_dot, x_d_ddot = command(t)
        p_get(pc, plant_out, 6, y)
        u[0:6] = y
        u[6:15] = x_d + x_d_dot + x_d_ddot
        c_set(cc, ctrl_in, 15, u)
        c_get(cc, ctrl_m, 3, m)
        md[0:3] = m
        md[3:6] = wind(t)
        p_set(pc, plant_in, 6, md)
        ok |= p_step(pc, t, h, 1)
        ok |= c_step(cc, t, h, 1)
    dt = time.perf_counter() - t0
    if ok != 0:
        sys.exit(f"an FMI call in the raw loop did not return fmi2OK (status bits {ok})")
    final = plant.getReal(list(plant_out))
    close(plant, ctrl)
    return dt, final


def loop_python(n, h):
    """The Python work of the raw loop, no FMU: command, wind, array filling."""
    y = (ctypes.c_double * 6)()
    u = (ctypes.c_double * 15)()
    m = (ctypes.c_double * 3)()
    md = (ctypes.c_double * 6)()
    t0 = time.perf_counter()
    for k in range(n):
        t = k * h
        x_d, x_d_dot, x_d_ddot = command(t)
        u[0:6] = y
        u[6:15] = x_d + x_d_dot + x_d_ddot
        md[0:3] = m
        md[3:6] = wind(t)
    return time.perf_counter() - t0


def null_like(f):
    """A no-op C function with the prototype (argtypes, restype) of the ctypes function `f`: libc's
    `labs`, which reads its first integer argument and ignores the others (x86-64 and arm64 calling
    conventions let a callee ignore trailing arguments)."""
    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    address = ctypes.cast(libc.labs, ctypes.c_void_p).value
    return ctypes.CFUNCTYPE(f.restype, *f.argtypes)(address)


def loop_null(pair, n, h):
    """The raw loop's six ctypes calls per step, with the same prototypes and the same arguments,
    of a C function that does nothing: the ctypes call cost, argument conversion included (until
    issue 16 this was `memset(p, 0, 0)` with three arguments, a different conversion cost).

    "inside our FMUs" stays a wall-time residual of separately timed loops, and our code runs cold
    there (between two FMI calls the interpreter runs some 30,000 instructions of its own). Its
    instruction count is exact under callgrind: the raw loop's `ffi_call` minus this loop's, per step
    (issue 16: 6.4 k Ir/step for the six calls, the same per value as under the Rust master)."""
    io = RawIO(pair)
    plant, ctrl = io.plant, io.ctrl
    plant_out, ctrl_in, ctrl_m, plant_in = io.plant_out, io.ctrl_in, io.ctrl_m, io.plant_in
    y, u, m, md, pc, cc = io.y, io.u, io.m, io.md, io.pc, io.cc
    p_get, p_set, p_step = (null_like(f) for f in (plant.dll.fmi2GetReal, plant.dll.fmi2SetReal, plant.dll.fmi2DoStep))
    c_get, c_set, c_step = (null_like(f) for f in (ctrl.dll.fmi2GetReal, ctrl.dll.fmi2SetReal, ctrl.dll.fmi2DoStep))
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        p_get(pc, plant_out, 6, y)
        c_set(cc, ctrl_in, 15, u)
        c_get(cc, ctrl_m, 3, m)
        p_set(pc, plant_in, 6, md)
        p_step(pc, t, h, 1)
        c_step(cc, t, h, 1)
    dt = time.perf_counter() - t0
    close(plant, ctrl)
    return dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu-dir", default="dist", type=Path)
    ap.add_argument("--duration", type=float, default=20.0, help="simulated time per round [s]")
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--repeat", type=int, default=5, help="interleaved rounds; medians are reported")
    args = ap.parse_args()
    n = round(args.duration / args.step)
    with tempfile.TemporaryDirectory() as tmp:
        pair = Pair(args.fmu_dir, Path(tmp))
        loop_fmpy(pair, 1000, args.step)  # warm-up
        res = {"fmpy": [], "raw": [], "python": [], "null": []}
        for _ in range(args.repeat):
            dt, final_fmpy = loop_fmpy(pair, n, args.step)
            res["fmpy"].append(dt)
            dt, final_raw = loop_raw(pair, n, args.step)
            res["raw"].append(dt)
            res["python"].append(loop_python(n, args.step))
            res["null"].append(loop_null(pair, n, args.step))
            if final_fmpy != final_raw:
                sys.exit(f"fmpy and raw loops disagree: {final_fmpy} vs {final_raw}")
    us = {k: statistics.median(v) / n * 1e6 for k, v in res.items()}
    inside = us["raw"] - us["python"] - us["null"]
    wrapper = us["fmpy"] - us["raw"]
    total = us["fmpy"]
    rows = [
        ("inside our FMUs (C entry points + runtime + math)", inside),
        ("ctypes call cost (6 calls/step)", us["null"]),
        ("fmpy wrapper (list<->array, status checks)", wrapper),
        ("Python model code (command, wind, lists)", us["python"]),
    ]
    print(f"fmpy {__import__('fmpy').__version__}, Python {sys.version.split()[0]}, "
          f"{n} steps of {args.step:g} s, median of {args.repeat} rounds")
    print(f"{'fmpy closed loop, total':52s} {total:8.2f} us/step  100.0 %  "
          f"({n * total / 1e6 * 1e3 / (args.duration * 1e3):.3f} s per simulated s)")
    for name, v in rows:
        print(f"  {name:50s} {v:8.2f} us/step  {100 * v / total:5.1f} %")
    print(f"{'raw ctypes closed loop (lower bound in Python)':52s} {us['raw']:8.2f} us/step")
    print(f"fmpy overhead over the FMUs' own time: {total / inside:.1f}x")


if __name__ == "__main__":
    main()
