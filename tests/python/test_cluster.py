"""A real Dask cluster (issue 25): `dask scheduler` and two `dask worker` processes on 127.0.0.1, started
from a working directory outside the checkout with the installed wheel (not the source tree) on their
path. A campaign runs through the scheduler's address (the `--scheduler` path of
`python -m quadrotor_fmu.campaign`); one worker process is killed mid-run; every run id is there once and
every row equals batch's. Everything started is stopped by PID."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from quadrotor_fmu import campaign, results

from bindings import ROOT, assert_same_rows, batch_rows, parquet_rows, write_campaign

DASK = Path(sys.executable).parent / "dask"

# 60 runs of 6 s, one per task: the kill lands while most are still to run.
CAMPAIGN = """duration = 6.0
seed = 5
samples = 60
gain_units = "rad"
metrics = ["std_ss_deg_2", "iau_1", "iadu_2", "tv_3"]
[vary]
"plant.I_xx" = { uniform = [0.22, 0.30] }
"controller.k" = { normal = [0.05, 0.004] }
"""
N_RUNS = 60


def wait_for(what: str, ready, procs, timeout: float = 60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = ready()
        if value:
            return value
        dead = [p for p in procs if p.poll() is not None]
        if dead:
            raise AssertionError(f"{what}: {dead[0].args} exited with {dead[0].returncode}")
        time.sleep(0.1)
    raise AssertionError(f"{what}: not within {timeout} s")


def stop(procs):
    """Stops `procs` by PID, the last started first (workers before their scheduler)."""
    for p in reversed(procs):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


@pytest.fixture
def cluster(tmp_path):
    """(scheduler address, worker processes): a scheduler and two single-threaded workers without
    nannies (so a killed worker stays dead), in a folder outside the checkout."""
    if not DASK.is_file():
        pytest.fail(f"{DASK} not found: run the README test command `bash scripts/test.sh`", pytrace=False)
    work = tmp_path / "cluster"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "QUADROTOR_FMU_DIR")}
    logs = work / "logs"
    logs.mkdir()
    sched_file = work / "scheduler.json"
    procs = []

    def start(name, *args):
        log = open(logs / f"{name}.log", "w")
        procs.append(subprocess.Popen([str(DASK), *args], cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT))
        log.close()
        return procs[-1]

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
              "--scheduler-file", str(sched_file))
        address = wait_for("scheduler", lambda: sched_file.is_file() and json.loads(sched_file.read_text() or "{}")
                           .get("address"), procs)
        workers = [start(f"worker-{i}", "worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                         "--host", "127.0.0.1", "--local-directory", str(work / f"w{i}")) for i in range(2)]
        yield address, workers, logs
    finally:
        stop(procs)
        for log in sorted(logs.glob("*.log")):  # shown by pytest if the test failed
            print(f"--- {log.name}\n{log.read_text()[-3000:]}")


def test_a_campaign_on_a_real_cluster_survives_a_killed_worker(cluster, tmp_path):
    address, workers, logs = cluster
    path = write_campaign(tmp_path, CAMPAIGN)
    expected = batch_rows(path, tmp_path / "batch.csv")
    assert len(expected) == N_RUNS
    killed = {}

    def kill_one(done, client):
        if done == 1:
            # Both workers joined and hold the FMUs; the package they run is the installed wheel.
            info = client.run(lambda: (os.getpid(), __import__("quadrotor_fmu").__file__, os.getcwd()))
            assert len(info) == 2, info
            for pid, package, cwd in info.values():
                assert pid in {w.pid for w in workers}
                assert "site-packages" in package and not Path(package).is_relative_to(ROOT / "python"), package
                assert not Path(cwd).is_relative_to(ROOT), cwd
        if done == 10 and not killed:
            os.kill(workers[0].pid, signal.SIGKILL)
            killed["pid"] = workers[0].pid

    s = campaign.run(path, tmp_path / "out.parquet", scheduler=address, on_result=kill_one, progress=False,
                     print_summary=False)
    assert killed, "no worker was killed"
    assert workers[0].wait(timeout=10) == -signal.SIGKILL and workers[1].poll() is None
    assert s["new_runs"] == N_RUNS and s["runs"] == N_RUNS and s["failed"] == 0
    table = pq.read_table(tmp_path / "out.parquet")  # every file, duplicates included
    assert sorted(table.column("run").to_pylist()) == list(range(N_RUNS))
    assert_same_rows(parquet_rows(results.read(tmp_path / "out.parquet")), expected)
