"""An independent C importer reads the FMI 3.0 FMUs as we declared them (issue 23): FMI Library 3.0.4 (FMIL,
Modelon's import library, built by ../shared/tools/conformance/build.sh fmil3 into ~/.cache/fmi-tools) unpacks
each dist/fmi3/<Name>.fmu and parses its modelDescription.xml in tests/fmil3/check.c, which prints what FMIL
understood; here that must equal the committed modelDescription/fmi3/<Name>.xml read with Python's own XML
parser, variable by variable (name, value reference, type, causality, variability, unit, start, min, max) and
entry by entry of the model structure (outputs and initial unknowns with their dependencies), with no warning
from FMIL. Then FMIL loads the plant's binary and steps it; fmpy stepping the same binary the same way must
give the same numbers to the last bit."""

from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi3 import FMU3Slave

from binaries import run, tool
from conftest import FMU_NAMES, PLANT, ROOT, STATE

FMIL = Path(os.environ.get("FMI_TOOLS", Path.home() / ".cache" / "fmi-tools")) / "fmil3"
CHECK = ROOT / "tests" / "fmil3" / "check.c"
COMMITTED = ROOT / "modelDescription" / "fmi3"
FLOATS = {"Float64": sys.float_info.max, "Float32": float(np.finfo(np.float32).max)}
INTEGERS = {f"{s}Int{n}": (-(2 ** (n - 1)), 2 ** (n - 1) - 1) if s == "" else (0, 2 ** n - 1)
            for s in ("", "U") for n in (8, 16, 32, 64)}
NUMBERS = {*FLOATS, *INTEGERS, "Enumeration"}  # the types with a range (min, max)
# The plant's run through FMIL and fmpy: constant torques and wind [N.m], 200 steps of 1 ms.
PLANT_INPUTS = {"M_x": 0.3, "M_y": -0.2, "M_z": 0.1, "D_x": 1.0, "D_y": 0.5, "D_z": -0.4}
STEPS, H = 200, 1e-3


@pytest.fixture(scope="module")
def checker(tmp_path_factory) -> Path:
    """tests/fmil3/check.c linked with FMIL's static library."""
    if not (FMIL / "lib" / "libfmilib.a").is_file():
        pytest.fail(f"FMI Library 3.0.4 not found in {FMIL}: run `bash ../shared/tools/conformance/build.sh fmil3` "
                    "(the README's test command `bash scripts/test.sh` does)", pytrace=False)
    exe = tmp_path_factory.mktemp("fmil3") / "check"
    # -isystem: FMIL's headers are not ours to warn about.
    run(tool("gcc"), "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-isystem", FMIL / "include", "-o", exe, CHECK,
        FMIL / "lib" / "libfmilib.a", "-ldl", "-lm")
    return exe


def fmil_read(checker, fmu_path, tmp, *sim_args):
    """The checker's lines, split into fields, grouped by their first field."""
    unpack = tmp / "unpacked"
    unpack.mkdir()
    out = run(checker, fmu_path, unpack, *sim_args)
    lines: dict[str, list[list[str]]] = {}
    for line in out.splitlines():
        tag, *fields = line.split("\t")
        lines.setdefault(tag, []).append(fields)
    return lines


# --------------------------------------------------------------------------- the XML as Python reads it

def declared(xml_path: Path):
    """(model line, variable rows, output rows, initial-unknown rows) from the committed XML, in the checker's
    terms: the standard's defaults filled in where an attribute is absent, numbers as numbers."""
    root = ET.parse(xml_path).getroot()
    typedefs = root.find("TypeDefinitions")
    types = {t.get("name"): t for t in ([] if typedefs is None else typedefs)}
    model = [root.get("fmiVersion"), root.get("modelName"), root.get("instantiationToken"),
             root.find("CoSimulation").get("modelIdentifier")]
    rows = []
    for v in root.find("ModelVariables"):
        kind = v.tag
        declared_type = types.get(v.get("declaredType"), {})

        def attr(name, default=None):  # the variable's attribute, else its declared type's (FMI 3.0 inherits)
            value = v.get(name)
            return value if value is not None else declared_type.get(name, default)

        start, lo, hi = attr("start"), attr("min"), attr("max")
        if kind in FLOATS:
            start = float(start) if start is not None else None
            lo, hi = float(lo) if lo is not None else -FLOATS[kind], float(hi) if hi is not None else FLOATS[kind]
        elif kind in INTEGERS:
            start = int(start) if start is not None else None
            lo, hi = int(lo) if lo is not None else INTEGERS[kind][0], int(hi) if hi is not None else INTEGERS[kind][1]
        elif kind == "Enumeration":  # range: the declared one, else that of the type's items
            items = [int(i.get("value")) for i in declared_type.findall("Item")]
            start = int(start) if start is not None else None
            lo, hi = int(lo) if lo is not None else min(items), int(hi) if hi is not None else max(items)
        elif kind == "Boolean":
            start = {"true": True, "1": True, "false": False, "0": False}[start] if start is not None else None
        elif kind == "String":
            s = v.find("Start")  # FMI 3.0 gives a string's start as a child element
            start = s.get("value") if s is not None else None
        rows.append([v.get("name"), int(v.get("valueReference")), kind, v.get("causality", "local"),
                     v.get("variability", "continuous" if kind in FLOATS else "discrete"), attr("unit"), start,
                     lo if kind in NUMBERS else None, hi if kind in NUMBERS else None])

    def structure(tag):
        out = []
        for u in root.find("ModelStructure").findall(tag):
            deps = u.get("dependencies")
            if deps is None:
                out.append([int(u.get("valueReference")), "all", "all"])
            elif deps.split():
                kinds = u.get("dependenciesKind") or " ".join("dependent" for _ in deps.split())
                out.append([int(u.get("valueReference")), [int(d) for d in deps.split()], kinds.split()])
            else:
                out.append([int(u.get("valueReference")), [], []])
        return out

    return model, rows, structure("Output"), structure("InitialUnknown")


def fmil_rows(lines):
    """The checker's `var`, `output` and `initial` lines in the same terms as declared()."""
    rows = []
    for name, vr, kind, causality, variability, unit, start, lo, hi in lines.get("var", []):
        def number(text):
            if text == "-":
                return None
            return float(text) if kind in FLOATS else int(text)
        if kind == "Boolean":
            start = None if start == "-" else {"true": True, "false": False}[start]
        elif kind != "String":
            start = number(start)
        elif start == "-":
            start = None
        rows.append([name, int(vr), kind, causality, variability, None if unit == "-" else unit, start,
                     number(lo), number(hi)])

    def structure(tag):
        out = []
        for vr, deps, kinds in lines.get(tag, []):
            if deps == "all":
                out.append([int(vr), "all", "all"])
            else:
                out.append([int(vr), [] if deps == "-" else [int(d) for d in deps.split()],
                            [] if kinds == "-" else kinds.split()])
        return out

    return rows, structure("output"), structure("initial")


def first_difference(a, b):
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return f"item {i}: FMIL read {x!r}, the XML declares {y!r}"
    return f"FMIL read {len(a)} items, the XML declares {len(b)}"


@pytest.mark.parametrize("name", FMU_NAMES)
def test_fmil_reads_what_we_declared(name, checker, fmus, fmus3, tmp_path):
    lines = fmil_read(checker, fmus3[name].path, tmp_path)
    model, rows, outputs, initials = declared(COMMITTED / f"{name}.xml")
    assert lines.get("fmil", []) == [], f"FMIL warned while reading {name}: {lines['fmil']}"
    got_rows, got_outputs, got_initials = fmil_rows(lines)
    print(f"{name}: FMIL read {len(got_rows)} variables, {len(got_outputs)} outputs, "
          f"{len(got_initials)} initial unknowns; the XML declares {len(rows)}, {len(outputs)}, {len(initials)}")
    assert lines["model"] == [model]
    # The FMI 3.0 instantiationToken is the FMI 2.0 guid: one model, two descriptions.
    assert model[2] == fmus[name].md.guid
    assert got_rows == rows, first_difference(got_rows, rows)
    assert got_outputs == outputs, first_difference(got_outputs, outputs)
    assert got_initials == initials, first_difference(got_initials, initials)
    # FMI 3.0's independent variable, which FMI 2.0 does not declare.
    assert [r[:5] for r in got_rows if r[3] == "independent"] == [["time", 1000000, "Float64", "independent",
                                                                  "continuous"]]


def fmpy_run(fmu, inputs: dict[str, float], outputs: list[str]) -> np.ndarray:
    """The plant stepped by fmpy exactly as check.c steps it through FMIL: instantiate, set the inputs in
    Initialization Mode, STEPS steps of H at t = n*H, the outputs after each."""
    slave = FMU3Slave(guid=fmu.md.guid, unzipDirectory=fmu.dir, modelIdentifier=fmu.md.coSimulation.modelIdentifier,
                      instanceName="fmpy")
    slave.instantiate(loggingOn=True, logMessage=lambda *args: None)
    slave.enterInitializationMode()
    slave.setFloat64(fmu.vrs(inputs), list(inputs.values()))
    slave.exitInitializationMode()
    rows = []
    for n in range(STEPS):
        t = n * H
        event, terminate, early, reached = slave.doStep(t, H)
        assert not (event or terminate or early) and reached == t + H
        rows.append([t + H] + slave.getFloat64(fmu.vrs(outputs)))
    slave.terminate()
    slave.freeInstance()
    return np.array(rows)


def test_fmil_steps_the_plant_as_fmpy_does(checker, fmus3, tmp_path):
    fmu = fmus3[PLANT]
    csv = lambda xs: ",".join(str(x) for x in xs)  # noqa: E731
    lines = fmil_read(checker, fmu.path, tmp_path, STEPS, H, csv(fmu.vrs(PLANT_INPUTS)),
                      csv(repr(v) for v in PLANT_INPUTS.values()), csv(fmu.vrs(STATE)))
    fmil = np.array([[float(x) for x in row] for row in lines["step"]])
    ref = fmpy_run(fmu, PLANT_INPUTS, STATE)
    assert fmil.shape == ref.shape == (STEPS, 1 + len(STATE))
    moved = np.abs(ref[-1, 1:] - ref[0, 1:])
    print(f"FMIL vs fmpy, {STEPS} plant steps: max |difference| = {np.max(np.abs(fmil - ref)):.3g}; "
          f"the state moved by up to {moved.max():.3g} (rad, rad/s)")
    assert moved.max() > 1e-2  # the torques acted: a real trajectory, not a constant
    assert np.array_equal(fmil, ref)
