"""Helpers of the platform-binary tests (test_binaries.py, test_win64.py): the function names every binary
must export (FMI 2.0's Co-Simulation set and every function fmi3Functions.h declares: one binary serves
both archives), and the command-line tools that inspect or run them (installed
by the README's commands: scripts/cross-tools.sh, and wine64 by scripts/test.sh)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

# The 25 common and the 9 Co-Simulation functions of FMI 2.0 (fmi2Functions.h).
FMI2_CS_FUNCTIONS = frozenset(
    "fmi2" + name
    for name in (
        "GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment "
        "EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean "
        "GetString SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate "
        "SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative "
        "SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus "
        "GetIntegerStatus GetBooleanStatus GetStringStatus"
    ).split()
)
assert len(FMI2_CS_FUNCTIONS) == 34

# Every function FMI 3.0's header declares (`FMI3_Export fmi3XxxTYPE fmi3Xxx;`), read from the standard's
# own header that fmi-sys vendors.
FMI3_HEADER = Path(__file__).resolve().parents[2] / "third_party/fmi-sys/fmi-standard3/headers/fmi3Functions.h"
FMI3_FUNCTIONS = frozenset(re.findall(r"FMI3_Export\s+fmi3\w+TYPE\s+(fmi3\w+)\s*;", FMI3_HEADER.read_text()))
assert len(FMI3_FUNCTIONS) == 75, len(FMI3_FUNCTIONS)

# What every binary exports: both sets, nothing else.
EXPORTED_FUNCTIONS = FMI2_CS_FUNCTIONS | FMI3_FUNCTIONS

# Where Debian keeps tools that are not on PATH (wine64) or only under a versioned name (llvm-lipo-14).
_ELSEWHERE = {"wine64": ["/usr/lib/wine/wine64"], "llvm-lipo": ["llvm-lipo-14"]}


def tool(name: str) -> str:
    """The path of a tool; fails (never skips) with the command that installs it."""
    for candidate in [name] + _ELSEWHERE.get(name, []):
        found = shutil.which(candidate) or (candidate if Path(candidate).is_file() else None)
        if found:
            return found
    pytest.fail(f"{name} not found: run the README's test command `bash scripts/test.sh`, which installs it",
                pytrace=False)


def run(*args, **kwargs) -> str:
    """Runs a command, returns its stdout; a failure shows the command and its stderr."""
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)
    assert r.returncode == 0, f"{' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr[-3000:]}"
    return r.stdout


def binary(fmu, platform: str, ext: str) -> Path:
    """The extracted binaries/<platform>/<modelIdentifier>.<ext> of an unpacked FMU (conftest.Unpacked)."""
    path = Path(fmu.dir) / "binaries" / platform / f"{fmu.md.coSimulation.modelIdentifier}.{ext}"
    assert path.is_file(), f"{fmu.path} has no binaries/{platform}/{path.name}: build with `cargo build-fmu`"
    return path
