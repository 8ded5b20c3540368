#!/usr/bin/env python3
"""Benchmark (not a test): runs per second of one campaign, N runs of the paper's loop, three ways.

1. `batch campaign` (Rust master, rayon, one thread per core);
2. `quadrotor_fmu.campaign` on a Dask LocalCluster of 2 worker processes (Rust master via the
   bindings, one run per task);
3. fmpy driving the same two FMUs inside Dask tasks on the same cluster (the Python loop of
   examples/closed_loop_fmpy.py, FMUs unpacked once per worker).

Also the per-run overhead of the Dask path: 2 workers x its wall time / N, minus the mean time a
run takes inside the Rust master (the `wall_s` column). Cluster start-up is not counted.

    .venv/bin/python scripts/bench_campaign.py [-n 40] [--duration 10]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

CAMPAIGN = """name = "bench"
scenario = "{scenario}"
gain_units = "rad"
duration = {duration}
seed = 1
samples = {n}
[vary]
"plant.I_xx" = {{ uniform = [0.22, 0.30] }}
"""

_FMPY_CACHE: dict = {}


def fmpy_run(fmu_dir: str, i_xx: float, duration: float, h: float = 1e-3) -> float:
    """One closed loop in fmpy (canonical step, the example's command and wind); returns IAU of M_x."""
    import closed_loop_fmpy as ex

    tmp = _FMPY_CACHE.setdefault("dir", tempfile.mkdtemp(prefix="bench-fmpy-"))
    d = Path(fmu_dir)
    plant, pv = ex.load(d / "QuadrotorAttitude.fmu", Path(tmp) / "plant", {"I_xx": i_xx})
    ctrl, cv = ex.load(d / "UsdeSmcController.fmu", Path(tmp) / "ctrl", {"gain_units": 0})
    state = ["phi", "theta", "psi", "p", "q", "r"]
    cmd = ["phi_ref", "theta_ref", "psi_ref", "phi_ref_dot", "theta_ref_dot", "psi_ref_dot",
           "phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"]
    plant_out, ctrl_in = [pv[n] for n in state], [cv[n] for n in state + cmd]
    ctrl_m = [cv[n] for n in ["M_x", "M_y", "M_z"]]
    plant_in = [pv[n] for n in ["M_x", "M_y", "M_z", "D_x", "D_y", "D_z"]]
    iau = 0.0
    for n in range(round(duration / h)):
        t = n * h
        x_d, x_d_dot, x_d_ddot = ex.command(t)
        ctrl.setReal(ctrl_in, plant.getReal(plant_out) + x_d + x_d_dot + x_d_ddot)
        m = ctrl.getReal(ctrl_m)
        iau += abs(m[0]) * h
        plant.setReal(plant_in, m + ex.wind(t))
        plant.doStep(t, h)
        ctrl.doStep(t, h)
    for f in (plant, ctrl):
        f.terminate()
        f.freeInstance()
    return iau


def batch_wall(spec: Path, out: Path, fmu_dir: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(ROOT / "target/release/batch"), "--quiet", "--fmu-dir", str(fmu_dir), "--out", str(out),
                    "campaign", str(spec)], check=True, capture_output=True)
    return time.perf_counter() - t0


def dask_wall(spec: Path, out: Path, client, fmu_dir: Path) -> float:
    from quadrotor_fmu import campaign

    t0 = time.perf_counter()
    campaign.run(spec, out, client=client, fmu_dir=fmu_dir, progress=False, print_summary=False)
    return time.perf_counter() - t0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-n", type=int, default=40, help="runs (default 40)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated seconds per run (default 10)")
    a = p.parse_args()
    from distributed import Client, LocalCluster

    from quadrotor_fmu import results

    fmu_dir = ROOT / "dist"
    scenario = (ROOT / "scenarios/paper-simulation.toml").as_posix()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec, tiny, tiny5 = tmp / "bench.toml", tmp / "tiny.toml", tmp / "tiny5.toml"
        spec.write_text(CAMPAIGN.format(scenario=scenario, duration=a.duration, n=a.n))
        tiny.write_text(CAMPAIGN.format(scenario=scenario, duration=0.01, n=a.n))
        tiny5.write_text(CAMPAIGN.format(scenario=scenario, duration=0.01, n=5 * a.n))
        t_batch = batch_wall(spec, tmp / "batch.csv", fmu_dir)
        t_batch_tiny = [batch_wall(f, tmp / f"{f.stem}.csv", fmu_dir) for f in (tiny, tiny5)]

        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
        client.run(sys.path.insert, 0, str(ROOT / "examples"))
        # First on fresh workers (imports, FMU scatter and unpacking), then on the same, warm workers.
        t_fresh = dask_wall(spec, tmp / "dask0.parquet", client, fmu_dir)
        t_warm = dask_wall(spec, tmp / "dask1.parquet", client, fmu_dir)
        t_dask_tiny = [dask_wall(f, tmp / f"{f.stem}.parquet", client, fmu_dir) for f in (tiny, tiny5)]
        draws = results.read(tmp / "dask1.parquet").column("plant.I_xx").to_pylist()
        t0 = time.perf_counter()
        client.gather([client.submit(fmpy_run, str(fmu_dir), x, a.duration, pure=False) for x in draws])
        t_fmpy = time.perf_counter() - t0
        client.close()
        cluster.close()

    rows = [("`batch campaign` (rayon, 2 threads, process start included)", t_batch),
            ("Dask LocalCluster, 2 workers, Rust master via the bindings, fresh workers", t_fresh),
            ("the same, a second campaign on the same (warm) workers", t_warm),
            ("Dask LocalCluster, 2 workers, fmpy loop in each task", t_fmpy)]
    print(f"N = {a.n} runs of {a.duration:g} s at 1 ms (paper scenario, I_xx ~ U(0.22, 0.30))\n")
    print("| runner | wall [s] | runs/s |")
    print("|---|---|---|")
    for name, t in rows:
        print(f"| {name} | {t:.2f} | {a.n / t:.1f} |")
    # The slope between N and 5N runs of 0.01 s: fixed costs (cluster calls, scatter, summary) drop out.
    d_dask, d_batch = t_dask_tiny[1] - t_dask_tiny[0], t_batch_tiny[1] - t_batch_tiny[0]
    overhead = 2 * (d_dask - d_batch) / (4 * a.n)
    fixed = t_dask_tiny[0] - a.n * d_dask / (4 * a.n)
    print(f"\nDask overhead per run, 2 workers (slope from {a.n} to {5 * a.n} runs of 0.01 s, warm workers): "
          f"{overhead * 1e3:.2f} ms of worker time beyond batch's per-run cost; fixed cost per campaign call "
          f"{fixed:.2f} s (tiny runs: Dask {t_dask_tiny[0]:.2f} / {t_dask_tiny[1]:.2f} s, "
          f"batch {t_batch_tiny[0]:.2f} / {t_batch_tiny[1]:.2f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
