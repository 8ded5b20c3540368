"""The paper's closed loop (Section IV-A) from FMUs alone, in fmpy: AttitudeReference -> controller,
WindDisturbance -> plant, controller <-> plant, in the canonical order of design.md section 3. No
Python signal code at all; or, with `wind=`, your own Python wind model in place of the wind FMU.

    python examples/external_models_fmpy.py                 # four FMUs, 10 s at 1 ms
    python examples/external_models_fmpy.py --python-wind   # three FMUs + the wind below in Python

Needs the FMUs in dist/ (`cargo build-fmu`, or the README's first command).

Every FMU's defaults are the paper's parameters, so nothing needs setting; try e.g.
`run(wind_parameters={"D_y_gust": 2.0, "gust_start": 5.0, "gust_duration": 0.5})` or
`run(reference_parameters={"psi_ref_step_height": 0.3, "psi_ref_step_time": 4.0})`.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

DIST = Path(__file__).resolve().parents[1] / "dist"

STATE = ["phi", "theta", "psi", "p", "q", "r"]
COMMAND = [f"{x}_ref{d}" for d in ("", "_dot", "_ddot") for x in ("phi", "theta", "psi")]
TORQUE = ["M_x", "M_y", "M_z"]
DISTURBANCE = ["D_x", "D_y", "D_z"]


def paper_wind(t: float) -> list[float]:
    """A user's own wind model: here the paper's D(t) = [1 + 0.5 cos 2t, 1 + 0.4 sin t, 1 + cos 1.6t] N.m."""
    return [1.0 + 0.5 * math.sin(2.0 * t + math.pi / 2), 1.0 + 0.4 * math.sin(t),
            1.0 + 1.0 * math.sin(1.6 * t + math.pi / 2)]


class Slave:
    """One FMU instance, initialised with `parameters`, with get/set by variable name."""

    def __init__(self, name: str, workdir: Path, parameters: dict | None = None, start_time: float = 0.0):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        path = DIST / f"{name}.fmu"
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        unzipped = extract(str(path), str(workdir / name))
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        for key, value in (parameters or {}).items():
            if self.types[key] == "String":
                self.fmu.setString([self.vr[key]], [str(value)])
            elif self.types[key] == "Integer":
                self.fmu.setInteger([self.vr[key]], [int(value)])
            else:
                self.fmu.setReal([self.vr[key]], [float(value)])
        self.fmu.exitInitializationMode()

    def get(self, names: list[str]) -> list[float]:
        return self.fmu.getReal([self.vr[n] for n in names])

    def set(self, names: list[str], values: list[float]) -> None:
        self.fmu.setReal([self.vr[n] for n in names], values)

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def run(duration: float = 10.0, h: float = 1e-3, wind=None, gain_units: int = 0,
        reference_parameters: dict | None = None, wind_parameters: dict | None = None) -> dict[str, list[float]]:
    """Runs the loop; returns the samples at t_n = n*h: time, the plant's states, M and D.

    wind: None -> the WindDisturbance FMU; a function t -> [D_x, D_y, D_z] [N.m] -> your model instead.
    """
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        reference = Slave("AttitudeReference", work, reference_parameters)
        wind_fmu = Slave("WindDisturbance", work, wind_parameters) if wind is None else None
        plant = Slave("QuadrotorAttitude", work)
        controller = Slave("UsdeSmcController", work, {"gain_units": gain_units})
        out: dict[str, list[float]] = {k: [] for k in ["time"] + STATE + TORQUE + DISTURBANCE}
        try:
            for n in range(round(duration / h)):
                t = n * h
                # The signal FMUs have no inputs: their outputs at t come first.
                x_d = reference.get(COMMAND)
                d = wind_fmu.get(DISTURBANCE) if wind_fmu else list(wind(t))
                y = plant.get(STATE)
                controller.set(STATE + COMMAND, y + x_d)
                m = controller.get(TORQUE)
                plant.set(TORQUE + DISTURBANCE, m + d)
                for s in (reference, wind_fmu, plant, controller):
                    if s is not None:
                        s.step(t, h)
                for k, v in zip(["time"] + STATE + TORQUE + DISTURBANCE, [t] + y + m + d):
                    out[k].append(v)
        finally:
            for s in (reference, wind_fmu, plant, controller):
                if s is not None:
                    s.close()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--python-wind", action="store_true", help="the wind from Python instead of the FMU")
    parser.add_argument("--duration", type=float, default=10.0, help="run length [s] (default 10)")
    args = parser.parse_args()
    missing = [n for n in ("AttitudeReference", "WindDisturbance", "QuadrotorAttitude", "UsdeSmcController")
               if not (DIST / f"{n}.fmu").is_file()]
    if missing:
        print(f"error: {DIST}/{missing[0]}.fmu not found: build the FMUs with `cargo build-fmu` "
              "(or `bash scripts/run.sh`) from the repository root", file=sys.stderr)
        return 1
    r = run(duration=args.duration, wind=paper_wind if args.python_wind else None)
    k0 = next(i for i, t in enumerate(r["time"]) if t >= min(5.0, args.duration / 2))
    for i, x in enumerate(["phi", "theta", "psi"]):
        print(f"{x}: {math.degrees(r[x][-1]):8.3f} deg at t = {r['time'][-1]:.3f} s, "
              f"|M_{'xyz'[i]}| <= {max(abs(v) for v in r[TORQUE[i]][k0:]):.3f} N.m after t = {r['time'][k0]:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
