#!/usr/bin/env python3
"""Benchmark (not a test): campaign throughput against the cost of one run's simulation, in one run.

- t_run: one 60 s paper run through the Rust master with the FMUs already loaded (the median `wall`
  of single runs in this process, after a warm-up): the simulation alone, no loading;
- `batch campaign` of N runs of 60 s on 2 threads (process start, loading and CSV included), against
  the ideal N * t_run / 2 (target: at most 1.1 x);
- the per-run overhead: `batch` of M runs of 0.01 s against M runs of 60 s (target: at most 5 %);
- `quadrotor_fmu.campaign` on a Dask LocalCluster of 2 worker processes on the same N runs, one run
  per task first on fresh workers (imports, FMU scatter and unpacking included), then on the same warm
  workers, then with the default chunking, against batch's runs/s (target: at least 0.8 x). Cluster
  start-up is not counted;
- with --fmpy K: K runs of fmpy driving the same two FMUs inside Dask tasks on the same cluster (the
  Python loop of examples/closed_loop_fmpy.py), for comparison.

    .venv/bin/python scripts/bench_campaign.py [-n 1000] [-m 200] [--fmpy 0]

Every verdict printed is computed from the figures above it.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

CAMPAIGN = """name = "bench"
scenario = "paper-simulation"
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


def t_run(spec: Path, fmu_dir: Path, runs: int = 30) -> float:
    """Median wall time of one run alone, FMUs loaded once before (this process, one thread)."""
    from quadrotor_fmu import _native

    text = spec.read_text()
    scenarios = _native.campaign_info(text, str(spec), str(fmu_dir))["scenario_texts"]
    walls = [_native.run_campaign(text, str(spec), scenarios, str(fmu_dir), [i])[0][4] for i in range(runs + 3)]
    return statistics.median(walls[3:])


def batch_wall(spec: Path, out: Path, fmu_dir: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(ROOT / "target/release/batch"), "--quiet", "--threads", "2", "--fmu-dir", str(fmu_dir),
                    "--out", str(out), "campaign", str(spec)], check=True, capture_output=True)
    return time.perf_counter() - t0


def dask_wall(spec: Path, out: Path, client, fmu_dir: Path, chunk: int | None) -> float:
    from quadrotor_fmu import campaign

    t0 = time.perf_counter()
    campaign.run(spec, out, client=client, fmu_dir=fmu_dir, chunk=chunk, progress=False, print_summary=False)
    return time.perf_counter() - t0


def verdict(ok: bool) -> str:
    return "holds" if ok else "MISSED"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-n", type=int, default=1000, help="runs of 60 s for batch and Dask (default 1000)")
    p.add_argument("-m", type=int, default=200, help="runs of 60 s and of 0.01 s for the overhead (default 200)")
    p.add_argument("--fmpy", type=int, default=0, metavar="K", help="also K fmpy runs of 60 s in Dask tasks")
    a = p.parse_args()
    from distributed import Client, LocalCluster

    from quadrotor_fmu import default_fmu_dir, results
    from quadrotor_fmu.campaign import auto_chunk

    fmu_dir = default_fmu_dir()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec, long_m, tiny_m = tmp / "bench.toml", tmp / "long.toml", tmp / "tiny.toml"
        spec.write_text(CAMPAIGN.format(duration=60.0, n=a.n))
        long_m.write_text(CAMPAIGN.format(duration=60.0, n=a.m))
        tiny_m.write_text(CAMPAIGN.format(duration=0.01, n=a.m))
        run_s = t_run(spec, fmu_dir)
        t_batch = batch_wall(spec, tmp / "batch.csv", fmu_dir)
        t_long, t_tiny = (batch_wall(f, tmp / f"{f.stem}.csv", fmu_dir) for f in (long_m, tiny_m))

        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
        t_fresh = dask_wall(spec, tmp / "dask0.parquet", client, fmu_dir, 1)
        t_warm = dask_wall(spec, tmp / "dask1.parquet", client, fmu_dir, 1)
        t_auto = dask_wall(spec, tmp / "dask2.parquet", client, fmu_dir, None)
        t_fmpy = None
        if a.fmpy:
            client.run(sys.path.insert, 0, str(ROOT / "examples"))
            draws = results.read(tmp / "dask1.parquet").column("plant.I_xx").to_pylist()[:a.fmpy]
            t0 = time.perf_counter()
            client.gather([client.submit(fmpy_run, str(fmu_dir), x, 60.0, pure=False) for x in draws])
            t_fmpy = time.perf_counter() - t0
        client.close()
        cluster.close()

    ideal = a.n * run_s / 2
    print(f"60 s paper scenario at 1 ms, I_xx ~ U(0.22, 0.30); FMUs from {fmu_dir}\n")
    print(f"t_run (one run's simulation alone, FMUs loaded, median of 30): {run_s * 1e3:.1f} ms\n")
    print("| runner | runs | wall [s] | runs/s |")
    print("|---|---|---|---|")
    rows = [("`batch campaign`, 2 threads (process start and loading included)", a.n, t_batch),
            ("Dask LocalCluster, 2 workers, 1 run per task, fresh workers", a.n, t_fresh),
            ("Dask LocalCluster, 2 workers, 1 run per task, the same warm workers", a.n, t_warm),
            (f"Dask LocalCluster, 2 workers, default chunking ({auto_chunk(a.n, 2)} runs per task), warm", a.n,
             t_auto),
            (f"`batch campaign` of {a.m} runs of 60 s", a.m, t_long),
            (f"`batch campaign` of {a.m} runs of 0.01 s", a.m, t_tiny)]
    if t_fmpy is not None:
        rows.append(("Dask LocalCluster, 2 workers, fmpy loop in each task", a.fmpy, t_fmpy))
    for name, n, t in rows:
        print(f"| {name} | {n} | {t:.2f} | {n / t:.1f} |")
    batch_rate = a.n / t_batch
    print(f"\n- batch: {t_batch:.2f} s = {t_batch / ideal:.3f} x the ideal {a.n} x t_run / 2 = {ideal:.2f} s "
          f"(target <= 1.1 x: {verdict(t_batch <= 1.1 * ideal)})")
    print(f"- per-run overhead: {a.m} runs of 0.01 s cost {100 * t_tiny / t_long:.1f} % of {a.m} runs of 60 s "
          f"(target <= 5 %: {verdict(t_tiny <= 0.05 * t_long)})")
    for label, t in (("1 run per task, fresh workers", t_fresh), ("1 run per task, warm workers", t_warm),
                     ("default chunking, warm workers", t_auto)):
        ratio = (a.n / t) / batch_rate
        print(f"- Dask, {label}: {ratio:.2f} x batch's runs/s (target >= 0.8 x: {verdict(ratio >= 0.8)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
