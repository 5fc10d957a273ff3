"""The sweep folder: a manifest, one Parquet file per finished chunk, chosen traces.

Layout::

    DIR/manifest.json            what the sweep is (file, fingerprint, size, chunks, columns)
    DIR/scenarios.parquet        the parameter values of every scenario (SI, units in names)
    DIR/chunks/chunk-000003.parquet   key figures of the scenarios of chunk 3, one row each
    DIR/traces/scenario-000012.parquet  full time series of a scenario named in keep.traces
    DIR/runs.jsonl               one line per session (start, executor, chunks to do)

Every file is written under a temporary name in the same folder and renamed into
place (``os.replace`` is atomic on one file system): a chunk file exists whole or
not at all, so a killed run loses no finished chunk and leaves no half file that a
resume would trust. A chunk's traces are written before the chunk itself.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pandas as pd

from ..errors import WeblineError
from ..outputset import atomic_write_bytes as _atomic_write_bytes
from ..outputset import prepare_folder
from ..outputset import temporary_name as _temporary

FORMAT = "webline-sweep/1"


class SweepStoreError(WeblineError, ValueError):
    """A sweep folder cannot be used as asked (exists already, belongs to another sweep, ...)."""


def atomic_parquet(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` to ``path`` as Parquet, atomically (temporary name, then rename)."""
    tmp = _temporary(path)
    try:
        frame.to_parquet(tmp, index=False)
        with open(tmp, "rb") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:  # interrupted or failed: leave no temporary behind
        tmp.unlink(missing_ok=True)
        raise


class SweepStore:
    """A sweep folder (see the module docstring)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    @property
    def manifest_path(self) -> Path:
        return self.folder / "manifest.json"

    def chunk_path(self, index: int) -> Path:
        return self.folder / "chunks" / f"chunk-{index:06d}.parquet"

    def trace_path(self, scenario: int) -> Path:
        return self.folder / "traces" / f"scenario-{scenario:06d}.parquet"

    # -- creating and opening -----------------------------------------------------
    def create(self, plan, *, overwrite: bool = False) -> dict:
        """Start a new sweep in the folder (refuses one that holds another sweep)."""
        if self.folder.exists() and not self.folder.is_dir():
            raise SweepStoreError(f"{self.folder}: is a file, not a folder; give a folder for the sweep")
        if self.manifest_path.is_file() and json.loads(self.manifest_path.read_text() or "{}").get("format") != FORMAT:
            raise SweepStoreError(f"{self.folder}: holds the results of 'webline run' (or another command), not a "
                                  "sweep; give another folder")
        if self.manifest_path.exists() and not overwrite:
            raise SweepStoreError(f"{self.folder}: already holds a sweep; use --resume to finish it, or another "
                                  "folder")
        prepare_folder(self.folder)  # a clear error for a folder that cannot be created or written
        (self.folder / "chunks").mkdir(parents=True, exist_ok=True)
        (self.folder / "traces").mkdir(parents=True, exist_ok=True)
        if overwrite:
            for old in list((self.folder / "chunks").glob("*.parquet")) + list((self.folder / "traces").glob("*.parquet")):
                old.unlink()
        manifest = {
            "format": FORMAT,
            "name": plan.name,
            "sweep_file": str(Path(plan.file).resolve()),
            "fingerprint": plan.fingerprint,
            "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "scenarios": plan.size,
            "chunk_size": plan.chunk_size,
            "chunks": len(plan.chunks()),
            "parameters": [{"name": a.target.address, "column": a.target.column, "form": a.form} for a in plan.axes],
            "figures": list(plan.keep.figures),
            "rollers": list(plan.keep.rollers),
            "spans": list(plan.keep.spans),
            "traces": list(plan.keep.traces),
        }
        atomic_parquet(pd.DataFrame(plan.table), self.folder / "scenarios.parquet")
        _atomic_write_bytes(self.manifest_path, json.dumps(manifest, indent=2).encode())
        return manifest

    def manifest(self) -> dict:
        if not self.manifest_path.is_file():
            raise SweepStoreError(f"{self.folder}: is not a sweep folder (no manifest.json)")
        return json.loads(self.manifest_path.read_text())

    def check_resumable(self, plan) -> dict:
        """The manifest, if it belongs to this very sweep (same fingerprint)."""
        manifest = self.manifest()
        if manifest.get("fingerprint") != plan.fingerprint:
            raise SweepStoreError(
                f"{self.folder}: holds a different sweep (fingerprint {manifest.get('fingerprint')}, this file "
                f"gives {plan.fingerprint}): the sweep file, its scenario or its line changed since; start a new "
                "folder")
        return manifest

    # -- chunks -------------------------------------------------------------------
    def finished_chunks(self) -> set[int]:
        """Chunks whose Parquet file is in place (each was renamed in whole)."""
        done = set()
        for path in (self.folder / "chunks").glob("chunk-*.parquet"):
            try:
                done.add(int(path.stem.split("-")[1]))
            except ValueError:
                continue
        return done

    def clean_temporaries(self) -> None:
        """Remove the temporary files a killed run left (never a finished file)."""
        for sub in ("chunks", "traces", "."):
            for tmp in (self.folder / sub).glob(".*.tmp"):
                tmp.unlink(missing_ok=True)

    def write_chunk(self, index: int, frame: pd.DataFrame, traces: dict[int, pd.DataFrame]) -> None:
        """The chunk's traces, then the chunk's key figures (the file that marks it done)."""
        for scenario, trace in traces.items():
            atomic_parquet(trace, self.trace_path(scenario))
        atomic_parquet(frame, self.chunk_path(index))

    def log_run(self, record: dict) -> None:
        with open(self.folder / "runs.jsonl", "a") as handle:
            handle.write(json.dumps(record) + "\n")

    def runs(self) -> list[dict]:
        path = self.folder / "runs.jsonl"
        if not path.exists():
            return []
        return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def load_results(folder: str | Path) -> pd.DataFrame:
    """Every finished scenario of a sweep folder: parameters, status and key figures, by scenario."""
    store = SweepStore(folder)
    store.manifest()
    paths = sorted((store.folder / "chunks").glob("chunk-*.parquet"))
    if not paths:
        return pd.DataFrame()
    frame = pd.concat([pd.read_parquet(p) for p in paths], ignore_index=True)
    return frame.sort_values("scenario", kind="stable").reset_index(drop=True)


def load_trace(folder: str | Path, scenario: int) -> pd.DataFrame:
    """The full time series kept for ``scenario`` (keep.traces)."""
    path = SweepStore(folder).trace_path(scenario)
    if not path.is_file():
        raise SweepStoreError(f"{folder}: no trace of scenario {scenario} (only the scenarios in keep.traces have one)")
    return pd.read_parquet(path)


__all__ = ["FORMAT", "SweepStore", "SweepStoreError", "atomic_parquet", "load_results", "load_trace"]
