"""A campaign's results on disk: a directory of Parquet files, one row per run.

Layout: `<out>/part-<n>-<token>.parquet`, each a complete Parquet file written as a batch of runs
completes (first to a temporary name, then renamed, so an interrupted campaign leaves only whole
files). Columns: `run` (int64), the campaign's inputs and kept metrics (float64, null where a
metric is undefined or the run failed), `error` (null, or the failure with the FMU's message),
`wall_s` (that run's wall time). Every file's schema metadata holds, under `quadrotor_fmu`, the
campaign's name, spec digest, run count, the FMUs' GUIDs and SHA-256, and the project's commit.

The writer keeps each run id once (Dask may run a task twice); a writer opened on an existing
directory resumes: it refuses FMUs whose GUID changed or a changed campaign spec, and reports the
finished runs so they are skipped. `read(out)` returns every run once, sorted by id.
"""

from __future__ import annotations

import json
import os
import time
import uuid
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

META_KEY = b"quadrotor_fmu"


class ResumeError(RuntimeError):
    """The results on disk belong to other FMUs or another campaign spec."""


def _parts(out: Path) -> list[Path]:
    return sorted(out.glob("part-*.parquet")) if out.is_dir() else []


def file_metadata(path: Path) -> dict:
    """The `quadrotor_fmu` metadata of one results file."""
    meta = pq.read_schema(path).metadata or {}
    return json.loads(meta.get(META_KEY, b"{}"))


def read(out: str | os.PathLike) -> pa.Table:
    """Every run in `out` once (first copy kept), sorted by run id."""
    parts = _parts(Path(out))
    if not parts:
        raise FileNotFoundError(f"{out}: no results (part-*.parquet)")
    table = pa.concat_tables([pq.read_table(p) for p in parts])
    table = table.sort_by("run")
    runs = table.column("run").to_pylist()
    keep = [i for i, r in enumerate(runs) if i == 0 or runs[i - 1] != r]
    return table.take(pa.array(keep, pa.int64())) if len(keep) < len(runs) else table


class ResultWriter:
    """Writes result rows (run, inputs, metrics, error, wall) to `out` in batches, each run once."""

    def __init__(self, out: str | os.PathLike, meta: dict, inputs: list[str], metrics: list[str],
                 batch_rows: int = 64, batch_seconds: float = 2.0):
        self.out = Path(out)
        self.meta = meta
        self.inputs, self.metrics = list(inputs), list(metrics)
        fields = [pa.field("run", pa.int64(), nullable=False)]
        fields += [pa.field(n, pa.float64()) for n in self.inputs + self.metrics]
        fields += [pa.field("error", pa.string()), pa.field("wall_s", pa.float64())]
        self.schema = pa.schema(fields, metadata={META_KEY: json.dumps(meta, sort_keys=True).encode()})
        self.batch_rows, self.batch_seconds = batch_rows, batch_seconds
        self.done: set[int] = set()
        self.duplicates = 0
        self._buffer: list[tuple] = []
        self._last_flush = time.monotonic()
        self._resume()
        self.out.mkdir(parents=True, exist_ok=True)
        self._seq = len(_parts(self.out))

    def _resume(self):
        """Checks the files already in `out` against this campaign and collects their run ids."""
        for part in _parts(self.out):
            old = file_metadata(part)
            for name, guid in self.meta["fmu_guids"].items():
                was = old.get("fmu_guids", {}).get(name)
                if was != guid:
                    raise ResumeError(
                        f"{self.out}: the results were made with {name} GUID {was}, the FMU now has {guid}; "
                        "resume refuses changed FMUs (use another output directory)")
            if old.get("spec_sha256") != self.meta["spec_sha256"]:
                raise ResumeError(
                    f"{self.out}: the results belong to another campaign spec (digest "
                    f"{old.get('spec_sha256')}, now {self.meta['spec_sha256']}); use another output directory")
            self.done.update(pq.read_table(part, columns=["run"]).column("run").to_pylist())

    def add(self, rows) -> int:
        """Buffers rows (id, inputs, metrics or None, error or None, wall); returns how many were new.
        Writes a file when the buffer is full or old enough."""
        new = 0
        for row in rows:
            rid = int(row[0])
            if rid in self.done:
                self.duplicates += 1
                continue
            self.done.add(rid)
            self._buffer.append(row)
            new += 1
        if len(self._buffer) >= self.batch_rows or time.monotonic() - self._last_flush > self.batch_seconds:
            self.flush()
        return new

    def flush(self):
        """Writes the buffered rows as one complete Parquet file (temporary name, then renamed)."""
        self._last_flush = time.monotonic()
        if not self._buffer:
            return
        rows, self._buffer = self._buffer, []
        n_in, n_m = len(self.inputs), len(self.metrics)
        cols = {"run": [r[0] for r in rows]}
        for j, name in enumerate(self.inputs):
            cols[name] = [r[1][j] for r in rows]
        for j, name in enumerate(self.metrics):
            cols[name] = [None if r[2] is None else r[2][j] for r in rows]
        cols["error"] = [r[3] for r in rows]
        cols["wall_s"] = [r[4] for r in rows]
        assert all(len(r[1]) == n_in and (r[2] is None or len(r[2]) == n_m) for r in rows)
        table = pa.Table.from_pydict(cols, schema=self.schema)
        final = self.out / f"part-{self._seq:05d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = final.with_suffix(".tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, final)
        self._seq += 1

    def close(self):
        self.flush()
