"""What a Dask worker runs for a campaign: kept apart from the driver (no pyarrow, tqdm or Dask
imports), so a worker's first task imports only the native module."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from . import _native


@dataclass(frozen=True)
class FmuBundle:
    """The campaign's FMU files (standard name -> bytes) and their digest, scattered to workers."""

    digest: str
    files: dict


_UNPACKED: dict[str, str] = {}


def fmu_dir(bundle: FmuBundle) -> str:
    """This worker process's directory with the bundle's FMUs (written once per process)."""
    d = _UNPACKED.get(bundle.digest)
    if d is None:
        d = tempfile.mkdtemp(prefix=f"quadrotor-fmu-{bundle.digest[:12]}-")
        for name, data in bundle.files.items():
            Path(d, name).write_bytes(data)
        _UNPACKED[bundle.digest] = d
    return d


def run_chunk(text: str, path: str, scenario_text: str, bundle: FmuBundle, ids: list[int]) -> list[tuple]:
    """A Dask task: runs `ids` of the campaign (GIL released) and returns their rows."""
    return list(_native.run_campaign(text, path, scenario_text, fmu_dir(bundle), list(ids)))
