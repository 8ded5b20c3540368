#!/usr/bin/env python3
"""Closed loop of the two FMUs in fmpy, with the wind model written in Python.

    QuadrotorAttitude.fmu  (plant, eq. 1)      inputs M, D    -> outputs phi, theta, psi, p, q, r
    UsdeSmcController.fmu  (USDE-SMC, eq. 20)  inputs Theta, Omega, command -> output M (direct feedthrough)

The scenario is Section IV-A of the paper: attitude command x_d = [10 sin 0.3t, 10 cos 0.3t, 40] deg,
wind torque D(t) = [1 + 0.5 cos 2t, 1 + 0.4 sin t, 1 + cos 1.6t] N.m. Replace `wind` and `command`
with your own models; everything on the FMU interface is SI (rad, rad/s, N.m).

Usage (after `cargo build-fmu` has written dist/*.fmu):

    python examples/closed_loop_fmpy.py --fmu-dir dist --duration 60 --step 0.001
"""

import argparse
import math
import sys
import tempfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DEG = math.pi / 180.0


def wind(t):
    """Disturbance torque D(t) [N.m] in the body frame: your wind model goes here."""
    return [1.0 + 0.5 * math.cos(2.0 * t), 1.0 + 0.4 * math.sin(t), 1.0 + math.cos(1.6 * t)]


def command(t):
    """Attitude command x_d(t) [rad] with its analytic first [rad/s] and second [rad/s2] derivatives."""
    a, w = 10.0 * DEG, 0.3
    s, c = math.sin(w * t), math.cos(w * t)
    x_d = [a * s, a * c, 40.0 * DEG]
    x_d_dot = [a * w * c, -a * w * s, 0.0]
    x_d_ddot = [-a * w * w * s, -a * w * w * c, 0.0]
    return x_d, x_d_dot, x_d_ddot


def load(fmu_path, unzip_dir, parameters=None):
    """Extracts, instantiates and initialises an FMU; returns the instance and {name: valueReference}."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path, unzip_dir),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=Path(fmu_path).stem)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (parameters or {}).items():  # parameters are set in initialization mode
        if isinstance(value, int):
            fmu.setInteger([vr[name]], [value])
        else:
            fmu.setReal([vr[name]], [value])
    fmu.exitInitializationMode()
    return fmu, vr


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fmu-dir", default="dist", help="directory holding the two .fmu files")
    parser.add_argument("--duration", type=float, default=60.0, help="simulated time [s]")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step h [s]")
    parser.add_argument("--gain-units", type=int, default=0, choices=[0, 1],
                        help="controller gains act on errors in rad (0) or deg (1)")
    args = parser.parse_args()
    fmu_dir = Path(args.fmu_dir)
    for name in ("QuadrotorAttitude", "UsdeSmcController"):
        if not (fmu_dir / f"{name}.fmu").is_file():
            print(f"error: {fmu_dir / name}.fmu not found: build the FMUs with `cargo build-fmu` (or "
                  "`bash scripts/run.sh`) in the repository root, or pass --fmu-dir", file=sys.stderr)
            return 1

    with tempfile.TemporaryDirectory() as tmp:
        run(fmu_dir, Path(tmp), args)
    return 0


def run(fmu_dir, tmp, args):
    plant, pv = load(fmu_dir / "QuadrotorAttitude.fmu", tmp / "plant")  # defaults: Section IV-A I, Theta(0)
    ctrl, cv = load(fmu_dir / "UsdeSmcController.fmu", tmp / "ctrl", {"gain_units": args.gain_units})

    # Value-reference lists, resolved once: get/set whole vectors per call, not one name at a time.
    state = ["phi", "theta", "psi", "p", "q", "r"]
    cmd = ["phi_ref", "theta_ref", "psi_ref", "phi_ref_dot", "theta_ref_dot", "psi_ref_dot",
           "phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"]
    plant_out = [pv[n] for n in state]
    ctrl_in = [cv[n] for n in state + cmd]
    ctrl_m = [cv[n] for n in ["M_x", "M_y", "M_z"]]
    plant_in = [pv[n] for n in ["M_x", "M_y", "M_z", "D_x", "D_y", "D_z"]]

    h = args.step
    n_steps = round(args.duration / h)

    def feed_controller(t):
        """Measurement + command at t into the controller; returns its torque M (direct feedthrough)."""
        x_d, x_d_dot, x_d_ddot = command(t)
        ctrl.setReal(ctrl_in, plant.getReal(plant_out) + x_d + x_d_dot + x_d_ddot)
        return ctrl.getReal(ctrl_m)

    # The canonical step at each communication point t_n = n*h (computed, never accumulated):
    # plant outputs -> controller inputs -> controller M -> plant M and D(t_n) -> doStep both over [t_n, t_n + h).
    for n in range(n_steps):
        t = n * h
        m = feed_controller(t)
        plant.setReal(plant_in, m + wind(t))
        plant.doStep(t, h)
        ctrl.doStep(t, h)

    # Final tracking error e = Theta - x_d at t_end, read from the controller after feeding it t_end.
    t_end = n_steps * h
    feed_controller(t_end)
    e = ctrl.getReal([cv["e_1"], cv["e_2"], cv["e_3"]])
    print(f"t = {t_end:g} s, h = {h:g} s, gain_units = {args.gain_units}")
    print("final attitude errors [deg]: " + ", ".join(f"e_{i + 1} = {x / DEG:+.9f}" for i, x in enumerate(e)))

    for fmu in (plant, ctrl):
        fmu.terminate()
        fmu.freeInstance()


if __name__ == "__main__":
    sys.exit(main())
