"""Helpers of the binding and campaign tests: the release binaries of the main command and of
`batch`, and campaign files written for a test."""

from __future__ import annotations

import csv
import math
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release"
HOW_TO_BUILD = ("run the README test command `bash scripts/test.sh` (or `cargo build --release --bin "
                "quadrotor-fmu --bin batch`, and `bash scripts/wheel.sh` with the wheel it prints installed into .venv)")


def binary(name: str) -> Path:
    path = BIN / name
    if not path.is_file():
        pytest.fail(f"{path} not found; {HOW_TO_BUILD}", pytrace=False)
    return path


def write_campaign(directory: Path, body: str, name: str = "test") -> Path:
    """A campaign file in `directory` whose base scenario is the paper's Section IV-A."""
    scenario = (ROOT / "scenarios" / "paper-simulation.toml").as_posix()
    path = directory / f"{name}.toml"
    path.write_text(f'name = "{name}"\nscenario = "{scenario}"\n{body}')
    return path


def batch_rows(campaign: Path, out: Path) -> dict[int, dict]:
    """`batch campaign` of `campaign`: run id -> row (floats, None for empty cells, error text)."""
    subprocess.run([str(binary("batch")), "--quiet", "--fmu-dir", str(ROOT / "dist"), "--out", str(out),
                    "campaign", str(campaign)], check=True, capture_output=True, text=True)
    rows = {}
    with open(out, newline="") as f:
        for r in csv.DictReader(f):
            row = {k: (None if v == "" else float(v)) for k, v in r.items() if k not in ("run", "error")}
            row["error"] = r["error"] or None
            rows[int(r["run"])] = row
    return rows


def parquet_rows(table) -> dict[int, dict]:
    """A results table as run id -> row, like `batch_rows` (wall times left out)."""
    data = table.to_pydict()
    out = {}
    for i, rid in enumerate(data["run"]):
        out[rid] = {k: v[i] for k, v in data.items() if k not in ("run", "wall_s")}
    return out


def assert_same_rows(actual: dict[int, dict], expected: dict[int, dict]):
    """Same run ids, and every input and metric bit for bit equal (errors equal text)."""
    assert sorted(actual) == sorted(expected), f"run ids differ: {sorted(set(actual) ^ set(expected))}"
    for rid, exp in expected.items():
        got = actual[rid]
        assert set(got) == set(exp), f"run {rid}: columns {sorted(got)} vs {sorted(exp)}"
        for k, v in exp.items():
            g = got[k]
            same = g == v or (isinstance(g, float) and isinstance(v, float) and math.isnan(g) and math.isnan(v))
            assert same, f"run {rid}, {k}: {g!r} vs batch {v!r}"
