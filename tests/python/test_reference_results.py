"""The reference result each FMU ships (issue #15, item 4): documentation/<Name>_in.csv holds the inputs
the FMU saw in the paper's closed loop, documentation/<Name>_ref.csv the outputs it gives with them, and
fmpy's simulate_fmu with that input reproduces the result from the FMU alone (bit for bit), through the FMI 2.0
archive and through the FMI 3.0 one (dist/fmi3/, which ships the same files)."""

import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import read_csv

from conftest import CONTROLLER, DIST, PLANT

ALL = [PLANT, CONTROLLER, "AttitudeReference", "WindDisturbance"]
INTERVAL, DURATION = 0.01, 60.0
EVERY = 10  # closed-loop samples (1 ms) per reference row


def documentation(name, tmp_path, folder=""):
    fmu = DIST / folder / f"{name}.fmu"
    with zipfile.ZipFile(fmu) as z:
        listed = set(z.namelist())
        z.extractall(tmp_path)
    return fmu, listed, tmp_path / "documentation"


@pytest.mark.parametrize("folder", ["", "fmi3"], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("name", ALL)
def test_simulate_fmu_with_the_shipped_input_reproduces_the_shipped_result(name, folder, tmp_path):
    fmu, listed, doc = documentation(name, tmp_path, folder)
    for f in ("index.html", f"{name}_ref.csv", f"{name}_ref.png"):
        assert f"documentation/{f}" in listed, f"{name}.fmu lacks documentation/{f}"
    ref = read_csv(doc / f"{name}_ref.csv")
    has_input = f"documentation/{name}_in.csv" in listed
    assert has_input == (name in (PLANT, CONTROLLER)), f"{name}: an input file only for FMUs with inputs"
    inputs = read_csv(doc / f"{name}_in.csv") if has_input else None
    outputs = [c for c in ref.dtype.names if c != "time"]
    got = simulate_fmu(str(fmu), stop_time=DURATION, output_interval=INTERVAL, input=inputs, output=outputs)
    assert len(got) == len(ref) == round(DURATION / INTERVAL) + 1
    assert np.array_equal(got["time"], ref["time"])
    for c in outputs:
        diff = np.nonzero(got[c] != ref[c])[0]
        assert diff.size == 0, f"{name}.{c}: {diff.size} rows differ, first at t = {ref['time'][diff[0]]}"
    # Not a run with zero inputs: the outputs move (all of them for the loop's FMUs; the paper's yaw
    # command is a constant, so for the sources at least one).
    moving = [c for c in outputs if np.ptp(ref[c]) > 0]
    assert moving == outputs if has_input else moving, f"{name}: constant outputs {set(outputs) - set(moving)}"


@pytest.mark.parametrize("name", [PLANT, CONTROLLER])
def test_the_shipped_inputs_are_the_paper_closed_loop(name, tmp_path, reference):
    _, _, doc = documentation(name, tmp_path)
    inputs = read_csv(doc / f"{name}_in.csv")
    loop = reference[0]  # the library closed loop of Section IV-A, gains in rad, 1 ms samples
    n = len(loop) // EVERY
    assert np.array_equal(inputs["time"][:n], loop["time"][::EVERY][:n])
    compared = [c for c in inputs.dtype.names if c in loop.columns and c != "time"]
    assert len(compared) == (6 if name == PLANT else 9)  # M, D / measurement, command x_d
    for c in compared:
        assert np.array_equal(inputs[c][:n], loop[c][::EVERY][:n]), f"{name} input {c}"


@pytest.mark.parametrize("name", ALL)
def test_the_documentation_page_has_no_broken_links(name, tmp_path):
    import re

    _, listed, doc = documentation(name, tmp_path)
    page = (doc / "index.html").read_text()
    targets = re.findall(r'(?:href|src)="([^"]+)"', page)
    assert f"{name}_ref.png" in targets, "the page shows the reference plot"
    for target in targets:
        assert f"documentation/{target}" in listed, f"{name}: index.html links to {target}, not in the FMU"
    assert "{gains_" not in page
