"""The wheel (issue 25): `target/wheels/quadrotor_fmu-*.whl`, built by scripts/wheel.sh in the README's
test command, installs into a fresh venv outside the checkout and works from any directory with what it
carries alone: `simulate("paper-simulation")` (a bundled scenario by name) gives the metrics the
checkout's scenario and FMUs give, `fmu_path` is a bundled `.fmu` fmpy reads, and
`python -m quadrotor_fmu.campaign FILE` runs a campaign whose scenario is a bundled name, with the rows
`batch` gives from the checkout."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description

import quadrotor_fmu
from quadrotor_fmu import results

from bindings import ROOT, assert_same_rows, batch_rows, parquet_rows

WHEELS = ROOT / "target" / "wheels"
REQUIREMENTS = ROOT / "tests" / "python" / "requirements.txt"

# What the fresh venv runs, from a directory outside the checkout.
SCRIPT = """
import json, sys
import quadrotor_fmu
sim = quadrotor_fmu.simulate("paper-simulation", gain_units="rad")
print(json.dumps({
    "metrics": sim.metrics,
    "rows": len(sim["time"]),
    "fmu": str(quadrotor_fmu.fmu_path("QuadrotorAttitude")),
    "ssp": str(quadrotor_fmu.ssp_path()),
    "names": quadrotor_fmu.scenario_names(),
    "package": quadrotor_fmu.__file__,
}))
"""

CAMPAIGN = """name = "bundled"
scenario = "paper-simulation"
duration = 6.0
samples = 6
gain_units = "rad"
metrics = ["std_ss_deg_2", "iau_1", "tv_3"]
[vary]
"plant.I_xx" = { uniform = [0.22, 0.30] }
"""


def the_wheel() -> Path:
    found = sorted(WHEELS.glob("quadrotor_fmu-*.whl"))
    if len(found) != 1:
        pytest.fail(f"expected one wheel in {WHEELS}, found {[p.name for p in found]}; run the README test "
                    "command `bash scripts/test.sh` (or `bash scripts/wheel.sh` after `cargo build-fmu`)",
                    pytrace=False)
    return found[0]


def test_the_wheel_is_one_abi3_manylinux_wheel_carrying_the_fmus_the_ssp_and_the_scenarios():
    wheel = the_wheel()
    assert wheel.name.endswith("-cp310-abi3-manylinux2014_x86_64.manylinux_2_17_x86_64.whl"), wheel.name
    names = set(zipfile.ZipFile(wheel).namelist())
    for fmu in quadrotor_fmu.FMUS:
        packed = zipfile.ZipFile(wheel).read(f"quadrotor_fmu/data/{fmu}.fmu")
        assert packed == (ROOT / "dist" / f"{fmu}.fmu").read_bytes(), f"{fmu}.fmu differs from dist/"
    assert "quadrotor_fmu/data/paper-simulation.ssp" in names
    shipped = {n.rsplit("/", 1)[1] for n in names if n.startswith("quadrotor_fmu/data/scenarios/")}
    assert shipped == {p.name for p in (ROOT / "scenarios").glob("*.toml")}
    assert "quadrotor_fmu/data/COMMIT" in names
    # Nothing of the source tree beyond the package: no Rust sources, no caches.
    assert not [n for n in names if n.endswith((".rs", ".pyc")) or "__pycache__" in n]


def test_the_extension_needs_glibc_2_17_at_most_as_auditwheel_and_its_symbol_versions_say(tmp_path):
    wheel = the_wheel()
    shown = subprocess.run([sys.executable, "-m", "auditwheel", "show", str(wheel)], capture_output=True,
                           text=True, check=True).stdout
    assert 'consistent with the following platform tag: "manylinux_2_17_x86_64"' in " ".join(shown.split()), shown
    [so] = [n for n in zipfile.ZipFile(wheel).namelist() if n.startswith("quadrotor_fmu/_native") and n.endswith(".so")]
    assert so == "quadrotor_fmu/_native.abi3.so", so
    path = Path(zipfile.ZipFile(wheel).extract(so, tmp_path))
    versions = {tuple(map(int, v.split("."))) for v in
                re.findall(r"GLIBC_([0-9.]+)", subprocess.run(["objdump", "-T", str(path)], capture_output=True,
                                                               text=True, check=True).stdout)}
    assert versions and max(versions) <= (2, 17), f"needs GLIBC_{'.'.join(map(str, max(versions)))}"


@pytest.fixture(scope="module")
def fresh_venv(tmp_path_factory):
    """A new venv in a temporary folder with the wheel installed (its dependencies from the package
    registry at the versions the tests pin), and a working directory outside the checkout."""
    root = tmp_path_factory.mktemp("wheel")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    # The test requirements' pins as constraints (pip takes no extras there).
    pins = root / "constraints.txt"
    pins.write_text(re.sub(r"\[[^\]]*\]", "", REQUIREMENTS.read_text()))
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--disable-pip-version-check", "-c", str(pins),
                    str(the_wheel())], check=True, capture_output=True, text=True)
    work = root / "work"
    work.mkdir()
    return py, work


def clean_env() -> dict:
    """The environment without anything that points at the checkout."""
    env = {k: v for k, v in os.environ.items() if k not in ("QUADROTOR_FMU_DIR", "PYTHONPATH", "VIRTUAL_ENV")}
    return env


def test_a_fresh_venv_simulates_a_bundled_scenario_and_finds_the_bundled_fmus(fresh_venv):
    py, work = fresh_venv
    done = subprocess.run([str(py), "-c", SCRIPT], cwd=work, env=clean_env(), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    got = json.loads(done.stdout)
    venv = py.parent.parent
    assert Path(got["package"]).is_relative_to(venv), got["package"]
    assert Path(got["fmu"]).is_relative_to(venv) and Path(got["ssp"]).is_relative_to(venv)
    assert "paper-simulation" in got["names"] and "paper-experiment" in got["names"]
    # The bundled scenario and FMUs are the checkout's: the same run, bit for bit.
    ours = quadrotor_fmu.simulate(ROOT / "scenarios" / "paper-simulation.toml", gain_units="rad",
                                  fmu_dir=ROOT / "dist")
    assert got["rows"] == len(ours["time"]) == 60_000
    assert got["metrics"] == ours.metrics
    # And it regulates: after 5 s the attitude error's std is below 0.3 deg on every axis.
    assert all(got["metrics"][f"std_ss_deg_{i}"] < 0.3 for i in (1, 2, 3)), got["metrics"]
    # fmpy (or any importer) reads the bundled archive.
    md = read_model_description(got["fmu"])
    assert md.modelName == "QuadrotorAttitude" and md.fmiVersion == "2.0"


def test_a_fresh_venv_runs_a_campaign_on_a_bundled_scenario_with_batchs_rows(fresh_venv, tmp_path):
    py, work = fresh_venv
    path = work / "bundled.toml"
    path.write_text(CAMPAIGN)
    out = work / "bundled.parquet"
    done = subprocess.run([str(py), "-m", "quadrotor_fmu.campaign", path.name, "--out", out.name, "--no-progress"],
                          cwd=work, env=clean_env(), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "6 runs, 0 failed" in done.stdout, done.stdout
    # batch, from the checkout, resolves the same name to the checkout's scenario.
    expected = batch_rows(path, tmp_path / "batch.csv")
    assert_same_rows(parquet_rows(results.read(out)), expected)
    meta = results.file_metadata(next(out.glob("part-*.parquet")))
    assert meta["commit"] == zipfile.ZipFile(the_wheel()).read("quadrotor_fmu/data/COMMIT").decode().strip()
