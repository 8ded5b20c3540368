"""Every example in the README and docs/ runs as written (issue 24), so none can go stale:
- each Python block runs in a fresh directory with the installed package;
- the campaign TOML runs through `batch`;
- each shell command line is run here (its output redirected to a temporary folder), or is one the named
  test runs, or — docs/PERFORMANCE.md's benchmark recipes — names a bench and profiles that exist;
- every relative link resolves, and every in-page anchor names a heading."""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from bindings import ROOT, binary
from test_external_models import OMSIMULATOR

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def blocks(lang: str) -> list[tuple[str, int, str]]:
    """(document, index, text) of every fenced block of `lang`."""
    out = []
    for doc in DOCS:
        found = re.findall(r"(?ms)^```(\w*)\n(.*?)^```", doc.read_text())
        out += [(doc.relative_to(ROOT).as_posix(), k, text) for k, (l, text) in enumerate(found) if l == lang]
    return out


def commands(doc: str) -> list[str]:
    """The command lines of `doc`'s shell blocks: comments dropped, continuations joined."""
    lines = []
    for d, _, text in blocks("sh"):
        if d == doc:
            joined = re.sub(r"\\\n\s*", " ", text)
            lines += [re.sub(r"\s+#.*$", "", line).strip() for line in joined.splitlines()]
    return [line for line in lines if line and not line.startswith("#")]


def clean_env() -> dict:
    return {k: v for k, v in os.environ.items() if k not in ("QUADROTOR_FMU_DIR", "PYTHONPATH")}


@pytest.mark.parametrize("doc,index,code", blocks("python"), ids=lambda x: str(x)[:40])
def test_a_python_example_runs_as_written(doc, index, code, tmp_path):
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=clean_env(), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, f"{doc} block {index}:\n{code}\n{done.stderr}"


def test_the_campaign_example_runs_through_batch(tmp_path):
    [(doc, _, text)] = [b for b in blocks("toml") if "scenario =" in b[2]]
    path = tmp_path / "example.toml"
    path.write_text(text)
    out = tmp_path / "example.csv"
    subprocess.run([str(binary("batch")), "--quiet", "--out", str(out), "campaign", str(path)], check=True,
                   capture_output=True, text=True, cwd=tmp_path, env=clean_env())
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 20 * 2 * 2 and not any(r["error"] for r in rows), doc


def run(args: list[str], cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    done = subprocess.run(args, cwd=cwd, env=clean_env(), capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{args}:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
    return done


def test_every_readme_command_runs_or_is_run_by_a_named_test(tmp_path):
    # The two commands are what CI runs (`.ci/run` calls the second, which builds all the first does).
    covered = {
        "bash scripts/run.sh": "the README's first command; CI runs the second",
        "bash scripts/test.sh": "the README's test command, which CI runs",
        ".venv/bin/python -m quadrotor_fmu.campaign campaigns/robustness.toml --scheduler tcp://host:8786":
            "test_cluster.py: a campaign through a real scheduler's address",
    }
    wheels = sorted((ROOT / "target" / "wheels").glob("quadrotor_fmu-*.whl"))
    for line in commands("README.md"):
        if line in covered:
            continue
        if m := re.fullmatch(r"pip install (target/wheels/\S+\.whl)", line):
            # test_wheel.py installs this wheel into a fresh venv: it must be the one the build makes.
            assert [w.relative_to(ROOT).as_posix() for w in wheels] == [m.group(1)], line
        elif line == "OMSimulator dist/paper-simulation.ssp --stopTime=10 --resultFile=result.csv":
            shutil.copy(ROOT / "dist" / "paper-simulation.ssp", tmp_path / "dist.ssp")
            done = run([str(OMSIMULATOR), "dist.ssp", "--stopTime=10", "--resultFile=result.csv"], tmp_path)
            assert "0 errors" in done.stdout + done.stderr and (tmp_path / "result.csv").stat().st_size > 0
        elif line == "cargo run --release --bin batch -- campaign campaigns/robustness.toml --out out/robustness.csv":
            run([str(binary("batch")), "--quiet", "campaign", "campaigns/robustness.toml", "--out",
                 str(tmp_path / "robustness.csv")], ROOT)
            assert len((tmp_path / "robustness.csv").read_text().splitlines()) == 1 + 80
        elif line == ".venv/bin/python -m quadrotor_fmu.campaign campaigns/robustness.toml":
            done = run([sys.executable, "-m", "quadrotor_fmu.campaign", "campaigns/robustness.toml", "--no-progress",
                        "--out", str(tmp_path / "robustness.parquet")], ROOT)
            assert "80 runs, 0 failed" in done.stdout, done.stdout
        else:
            pytest.fail(f"README command not run by any test: {line!r} (run it here or name the test that does)")


def test_the_benchmark_recipes_name_benches_and_profiles_that_exist():
    """docs/PERFORMANCE.md's commands are benchmark recipes (speed lives in benchmarks, not in tests):
    every bench they name exists, and every profile they set is one that bench handles."""
    lines = commands("docs/PERFORMANCE.md")
    assert lines
    text = " ".join(lines)
    benches = set(re.findall(r"--bench (\w+)", text)) | set(re.findall(r"deps/(\w+)-<hash>", text))
    assert benches and all((ROOT / "benches" / f"{b}.rs").is_file() for b in benches), benches
    for var, values in re.findall(r"(\w+)_PROFILE=([\w|-]+)", text):
        bench = {"CLOSED_LOOP": "closed_loop", "C_REFERENCE": "c_reference", "STEPS": "steps"}[var]
        source = (ROOT / "benches" / f"{bench}.rs").read_text()
        for value in values.split("|"):
            assert f'"{value}" =>' in source, f"{var}_PROFILE={value}: not a profile of benches/{bench}.rs"


def slug(heading: str) -> str:
    """A heading's anchor as GitHub makes it."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_relative_link_and_anchor_resolves():
    broken = []
    for doc in DOCS:
        text = doc.read_text()
        anchors = {slug(h) for h in re.findall(r"(?m)^#+ (.*)$", text)}
        for target in re.findall(r"\[[^\]]*\]\(([^)\s]+)\)", text):
            if re.match(r"[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            if path and not (doc.parent / path).exists():
                broken.append(f"{doc.name}: {target}")
            elif not path and anchor not in anchors:
                broken.append(f"{doc.name}: #{anchor}")
    assert not broken, broken
