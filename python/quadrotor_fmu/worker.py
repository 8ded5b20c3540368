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
    """This worker process's directory with the bundle's FMUs, written once per process into the
    native module's per-process folder, so that `cleanup` (or, for a killed worker, the next process
    that loads an FMU) deletes it with the unpacked FMUs."""
    d = _UNPACKED.get(bundle.digest)
    if d is None or not Path(d).is_dir():
        d = tempfile.mkdtemp(prefix=f"bundle-{bundle.digest[:12]}-", dir=_native.process_folder())
        for name, data in bundle.files.items():
            Path(d, name).write_bytes(data)
        _UNPACKED[bundle.digest] = d
    return d


def cleanup() -> None:
    """Unloads this process's FMU libraries and deletes its per-process folder: the unpacked FMUs
    and the bundle folders of `fmu_dir`."""
    _UNPACKED.clear()
    _native.unload_fmus()


def cleanup_plugin():
    """A Dask `WorkerPlugin` whose teardown (the worker closing) runs `cleanup`; a killed worker's
    folders are swept by the next process that loads an FMU."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class Cleanup(WorkerPlugin):
        name = "quadrotor-fmu-cleanup"

        def teardown(self, worker):
            # Also called when the plugin is registered again (a second campaign on warm workers):
            # clean up only when the worker closes, not under another campaign's running tasks.
            if getattr(getattr(worker, "status", None), "name", "") in {"closing", "closing_gracefully", "closed", "failed"}:
                cleanup()

    return Cleanup()


def run_chunk(text: str, path: str, scenario_texts: list, bundle: FmuBundle, ids: list[int]) -> list[tuple]:
    """A Dask task: runs `ids` of the campaign (GIL released) and returns their rows; `scenario_texts`
    are the (path, text) pairs of its scenario files, which the worker need not have."""
    return list(_native.run_campaign(text, path, scenario_texts, fmu_dir(bundle), list(ids)))
