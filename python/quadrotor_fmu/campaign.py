"""Campaigns on Dask: `python -m quadrotor_fmu.campaign campaign.toml [--scheduler tcp://host:8786]`.

The campaign file (base scenario, distributions, grids, metrics; documented in
src/cosim/campaign/spec.rs and the README) is parsed and sampled in Rust, exactly as
`batch campaign` does, so every run's inputs follow from (seed, run id) alone and the per-run
metrics equal batch's. This module only schedules:

- a Dask `LocalCluster` (2 worker processes, one thread each, by default) or the cluster at
  `--scheduler`; the FMU files are scattered once to every worker (workers need only this package)
  and unpacked once per worker process;
- one task per chunk of run ids (`--chunk`; by default about 50 tasks per worker, at most
  `MAX_AUTO_CHUNK` runs each, so that Dask's per-task cost is spread over several runs of a large
  campaign and a small one still spreads over every worker), each running its runs with the GIL released;
  a killed worker's tasks are rescheduled by Dask;
- results go to Parquet as batches complete (`quadrotor_fmu.results`), each run id once; an
  interrupted campaign resumes from the same `--out` and skips the runs already there, and refuses
  changed FMUs;
- a progress bar (runs done, rate, ETA) and, at the end, the summary (quantiles, failures).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import subprocess
import sys
import time
import uuid
import zipfile
from pathlib import Path
from typing import Callable

from . import BUNDLED, _native
from .results import ResultWriter, ResumeError, read
from .summary import format_summary, summarize
from .worker import FmuBundle, cleanup_plugin, run_chunk

__all__ = ["run", "main", "ResumeError", "FmuBundle"]


def fmu_guid(data: bytes) -> str:
    """The `guid` (FMI 2.0) or `instantiationToken` (FMI 3.0) attribute of an FMU's modelDescription.xml."""
    import io

    with zipfile.ZipFile(io.BytesIO(data)) as z:
        xml = z.read("modelDescription.xml").decode("utf-8", "replace")
    m = re.search(r'\b(?:guid|instantiationToken)\s*=\s*"([^"]*)"', xml)
    return m.group(1) if m else ""


def project_commit(where: Path) -> str:
    """The commit the installed wheel was built from (`-dirty` if its checkout had changes), else the
    git commit of the checkout at `where`, else $QUADROTOR_FMU_COMMIT or "unknown"."""
    stamped = BUNDLED / "COMMIT"
    if stamped.is_file():
        return stamped.read_text().strip()
    try:
        def git(*args):
            return subprocess.run(["git", *args], cwd=where, capture_output=True, text=True, check=True).stdout

        commit = git("rev-parse", "HEAD").strip()
        return commit + ("-dirty" if git("status", "--porcelain", "--untracked-files=no").strip() else "")
    except (OSError, subprocess.CalledProcessError):
        return os.environ.get("QUADROTOR_FMU_COMMIT", "unknown")


# ------------------------------------------------------------------------------------------ driver side

def _progress(total: int, initial: int, desc: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit="run", disable=not enabled,
                smoothing=0.1, dynamic_ncols=True, file=sys.stderr)


#: The most runs `auto_chunk` puts in one task (a killed worker's task reruns at most this many).
MAX_AUTO_CHUNK = 10
#: Tasks per worker thread `auto_chunk` aims at: enough to balance the load and update the progress bar.
TASKS_PER_WORKER = 50


def auto_chunk(runs: int, threads: int) -> int:
    """Runs per task when `--chunk` is not given: `runs` spread as about `TASKS_PER_WORKER` tasks
    per worker thread (`threads` in the cluster), 1 to `MAX_AUTO_CHUNK` runs each."""
    return max(1, min(MAX_AUTO_CHUNK, runs // (TASKS_PER_WORKER * max(1, threads))))


def run(campaign: str | os.PathLike, out: str | os.PathLike | None = None, *, scheduler: str | None = None,
        client=None, n_workers: int = 2, fmu_dir: str | os.PathLike | None = None, chunk: int | None = None,
        progress: bool = True, on_result: Callable | None = None, print_summary: bool = True,
        fmi_version: str | None = None) -> dict:
    """Runs every run of `campaign` not yet in `out` and returns the summary (see `summary.summarize`,
    plus "out", "new_runs", "duplicates", "wall_s").

    client: an existing `distributed.Client` (else one on `scheduler`, else a new LocalCluster of
    `n_workers` processes); on_result(done, client): called after each completed task (tests use it
    to kill a worker or interrupt); fmi_version: "2.0" or "3.0", which of the FMU directory's archives
    the runs take (default: the base scenario's `fmi_version`, else 2.0).
    """
    from distributed import Client, LocalCluster, as_completed


    path = Path(campaign)
    text = path.read_text()
    given = None if fmu_dir is None else str(fmu_dir)
    version = None if fmi_version is None else str(fmi_version)
    info = _native.campaign_info(text, str(path), str(_native.fmu_dir(given)), None, version)
    missing = _native.missing_fmus(list(info["fmus"].values()), given)
    if missing:
        raise FileNotFoundError(missing)
    files = {name: Path(p).read_bytes() for name, p in info["fmus"].items()}
    digest = hashlib.sha256(b"".join(hashlib.sha256(files[n]).digest() for n in sorted(files))).hexdigest()
    bundle = FmuBundle(digest, files)
    # The spec: the campaign's text and its scenario's, with the texts of the scenarios it stands on.
    scenario_texts = [(str(p), t) for p, t in info["scenario_texts"]]
    spec = hashlib.sha256(b"\0".join([text.encode(), *(t.encode() for _, t in scenario_texts)])).hexdigest()
    meta = {
        "campaign": info["name"],
        "runs": info["runs"],
        "seed": info["seed"],
        "spec_sha256": spec,
        "fmu_guids": {n: fmu_guid(b) for n, b in files.items()},
        "fmu_sha256": {n: hashlib.sha256(b).hexdigest() for n, b in files.items()},
        "commit": project_commit(Path(__file__).resolve().parent),
        "campaign_text": text,
    }
    if info["undefined_note"] and print_summary:
        print(info["undefined_note"], file=sys.stderr)
    out = Path(out) if out is not None else Path("out") / f"{info['name']}.parquet"
    writer = ResultWriter(out, meta, info["inputs"], info["metrics"])
    todo = [i for i in range(info["runs"]) if i not in writer.done]
    started, new = time.perf_counter(), 0
    bar = _progress(info["runs"], len(writer.done), info["name"], progress)
    own_cluster = None
    try:
        if todo:
            if client is None:
                if scheduler:
                    client = Client(scheduler)
                else:
                    own_cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                               dashboard_address=":0")
                    client = Client(own_cluster)
                own_client = client
            else:
                own_client = None
            if chunk is None:
                chunk = auto_chunk(len(todo), sum(client.nthreads().values()))
            chunks = [todo[k:k + chunk] for k in range(0, len(todo), max(1, chunk))]
            client.register_plugin(cleanup_plugin())
            # A fresh key per call (hash=False): the same bundle scattered again while the scheduler
            # still forgets the previous call's copy (an interrupted campaign resumed on the same client)
            # would otherwise race with it, and the new tasks were cancelled with it.
            [bundle_future] = client.scatter([bundle], broadcast=True, hash=False)
            # Keys unique per call: a resumed campaign on the same client never meets its cancelled tasks.
            tag = f"{info['name']}-{digest[:8]}-{uuid.uuid4().hex[:8]}"
            futures = [client.submit(run_chunk, text, str(path), scenario_texts, bundle_future, ids,
                                     key=f"quadrotor-fmu-{tag}-{ids[0]}", pure=False, retries=2)
                       for ids in chunks]
            try:
                for done, (_, rows) in enumerate(as_completed(futures, with_results=True), 1):
                    added = writer.add(rows)
                    new += added
                    bar.update(added)
                    if on_result is not None:
                        on_result(done, client)
            except BaseException:
                client.cancel(futures)  # interrupted: what finished is on disk, a resume does the rest
                raise
            if own_client is not None:
                own_client.close()
    finally:
        writer.close()
        bar.close()
        if own_cluster is not None:
            own_cluster.close()
    summary = summarize(read(out), info["metrics"], undefined=info["undefined_metrics"])
    summary.update(out=str(out), new_runs=new, duplicates=writer.duplicates,
                   wall_s=time.perf_counter() - started)
    if print_summary:
        print(f"{info['name']}: {new} runs now, {summary['runs']} of {info['runs']} in {out} "
              f"({summary['wall_s']:.1f} s)")
        print(format_summary(summary))
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m quadrotor_fmu.campaign", description=__doc__.split("\n")[0])
    p.add_argument("campaign", help="campaign file (TOML)")
    p.add_argument("--out", help="results directory of Parquet files (default out/<name>.parquet)")
    p.add_argument("--scheduler", help="address of a Dask scheduler, e.g. tcp://host:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    p.add_argument("--fmu-dir", help="directory of the .fmu files (default: $QUADROTOR_FMU_DIR, else the "
                   "package's own, else the checkout's dist/)")
    p.add_argument("--fmi", dest="fmi_version", choices=["2", "3", "2.0", "3.0"],
                   help="FMI version of the FMUs taken from the FMU directory (default: the scenario's, else 2)")
    p.add_argument("--chunk", type=int, help=f"runs per Dask task (default: about {TASKS_PER_WORKER} tasks per "
                   f"worker, 1 to {MAX_AUTO_CHUNK} runs each)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    try:
        s = run(a.campaign, a.out, scheduler=a.scheduler, n_workers=a.workers, fmu_dir=a.fmu_dir,
                chunk=a.chunk, progress=not a.no_progress, fmi_version=a.fmi_version)
    except (ResumeError, _native.ScenarioError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
