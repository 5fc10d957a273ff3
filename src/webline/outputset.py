"""Output sets: the files of one run (audit, experiment) put in place whole, or not at all.

A command writes its files into a hidden staging folder inside the target folder
(``OUT/.set.XXXXXXXX.tmp/``, from :func:`temporary_name`, the helper the sweep store
uses too, so it is on the same file system), then :func:`output_set` moves them into
place (``os.replace``, atomic per file) and writes ``manifest.json`` last, naming the
set's files. During those renames SIGINT and SIGTERM are held
(:func:`webline.signals.deferred`), so an interrupt leaves either the previous set or
the new one, never a mix; an interrupt before them leaves the previous set untouched
and removes the staging folder. A folder that already holds a set (or the files of a
run written before manifests existed) is refused unless ``overwrite`` is given, and
then the old set's files are removed with it: the folder never mixes two sets. Files
the set does not name (a user's notes) are never touched.

Layout of ``manifest.json``::

    {"format": "webline-outputs/1", "kind": "run", "name": "...", "created": "...",
     "webline version": "...", "files": ["result.parquet", "speeds.png", ...]}
"""

from __future__ import annotations

import json
import os
import shutil
import time
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from . import signals
from .errors import WeblineError

MANIFEST = "manifest.json"
FORMAT = "webline-outputs/1"
#: The files a run wrote before sets had a manifest: what ``overwrite`` removes in such a folder.
LEGACY_RUN_FILES = ("result.parquet", "result.csv", "summary.json", "speeds.png", "tensions.png", "dancer.png",
                    "currents.png", "slip_velocity.png", "slip_modes.png", "tension_ratio.png")
_STAGING_GLOB = ".set.*.tmp"


def temporary_name(path: Path) -> Path:
    """A fresh hidden name beside ``path`` (``.NAME.XXXXXXXX.tmp``), on the same file system, so a
    rename puts it in place atomically. The one temporary-name helper of webline: the sweep
    store (:mod:`webline.sweep.store`) uses it too, and removes such names a killed run left."""
    return path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` whole or not at all (temporary name, fsync, rename)."""
    tmp = temporary_name(path)
    with open(tmp, "wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


class OutputFolderError(WeblineError, ValueError):
    """The output folder cannot be used as asked (a file, not writable, holds another set)."""


def prepare_folder(folder: str | Path) -> Path:
    """``folder``, created if needed; a clear error if it is a file or cannot be created or written."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(f"{folder}: is a file, not a folder; give a folder for the results (it is "
                                "created if needed)")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        blocker = next((p for p in [folder, *folder.parents] if p.exists() and not p.is_dir()), None)
        where = f"{blocker} is a file, not a folder" if blocker is not None else "a part of the path is a file"
        raise OutputFolderError(f"{folder}: cannot be created: {where}") from None
    except PermissionError:
        parent = next((p for p in folder.parents if p.exists()), Path("."))
        raise OutputFolderError(f"{folder}: cannot be created: no permission to write in {parent}") from None
    except OSError as error:
        raise OutputFolderError(f"{folder}: cannot be created: {error.strerror or error}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputFolderError(f"{folder}: is not writable (no permission); give another folder")
    return folder


def read_manifest(folder: str | Path) -> dict | None:
    """The manifest of the set in ``folder``, or None."""
    path = Path(folder) / MANIFEST
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {"format": "unreadable"}


def _existing_set(folder: Path) -> tuple[str | None, list[str]]:
    """What the folder holds (a description, or None) and the files of that set."""
    manifest = read_manifest(folder)
    if manifest is not None and str(manifest.get("format", "")).startswith("webline-sweep/"):
        return "sweep", []
    if manifest is not None and manifest.get("format") == FORMAT:
        name = f" '{manifest.get('name')}'" if manifest.get("name") else ""
        return (f"the {manifest.get('kind', 'output')} set{name} written {manifest.get('created', '')}".rstrip(),
                list(manifest.get("files", [])))
    legacy = [name for name in LEGACY_RUN_FILES if (folder / name).is_file()]
    if legacy:
        return "the results of an earlier run (result.parquet, summary.json, ...)", legacy
    return None, []


def clean_staging(folder: Path) -> None:
    """Remove staging folders a killed command left (they never hold a finished set)."""
    for staging in folder.glob(_STAGING_GLOB):
        if staging.is_dir():
            shutil.rmtree(staging, ignore_errors=True)


def check_target(folder: str | Path, *, overwrite: bool = False, option: str = "--overwrite") -> Path:
    """The output folder, ready; refuses a sweep folder, and a folder holding a set unless ``overwrite``."""
    folder = prepare_folder(folder)
    what, _ = _existing_set(folder)
    if what == "sweep":
        raise OutputFolderError(f"{folder}: is a sweep folder (manifest.json of 'webline sweep'); give another "
                                "folder for these results")
    if what is not None and not overwrite:
        raise OutputFolderError(f"{folder}: already holds {what}; give {option} to replace that set, or another "
                                "folder")
    return folder


def _fsync_folder(folder: Path) -> None:
    try:
        handle = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows, where folders cannot be opened
        return
    try:
        os.fsync(handle)
    finally:
        os.close(handle)


def commit(folder: Path, staging: Path, kind: str, name: str = "") -> dict[str, Path]:
    """Move the staged files into ``folder`` as one set (old set's files removed, manifest last)."""
    from . import __version__

    files = sorted(p.name for p in staging.iterdir() if p.is_file())
    for file in files:
        with open(staging / file, "rb") as handle:
            os.fsync(handle.fileno())
    manifest = {"format": FORMAT, "kind": kind, "name": name, "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                "webline version": __version__, "files": files}
    with signals.deferred():
        _, old = _existing_set(folder)
        (folder / MANIFEST).unlink(missing_ok=True)  # from here until the end no complete set is claimed
        for stale in old:
            if stale not in files and stale != MANIFEST:
                (folder / stale).unlink(missing_ok=True)
        for file in files:
            os.replace(staging / file, folder / file)
        atomic_write_bytes(folder / MANIFEST, (json.dumps(manifest, indent=2) + "\n").encode())
        shutil.rmtree(staging, ignore_errors=True)
        _fsync_folder(folder)
        signals.note(f"the {kind} set is complete in {folder}")
    return {file: folder / file for file in files}


class StagedSet:
    """An output set being written: files go into ``staging``; after the block, ``files`` says where they are."""

    def __init__(self, folder: Path, staging: Path):
        self.folder = folder
        self.staging = staging
        self.files: dict[str, Path] = {}

    def final(self, staged: Path) -> Path:
        """Where a staged file will be once the set is in place."""
        return self.folder / Path(staged).name


@contextmanager
def output_set(folder: str | Path, kind: str, *, name: str = "", overwrite: bool = False,
               option: str = "--overwrite") -> Iterator[StagedSet]:
    """Write one output set: write into ``staged.staging``; when the block ends normally the set is put in place.

    Parameters
    ----------
    folder : path
        The target folder (created if needed).
    kind : str
        ``"run"``, ``"audit"``, ``"experiment"``: recorded in the manifest.
    name : str
        What the set is of (the scenario's name), for the manifest.
    overwrite : bool
        Replace a set the folder holds already (else refused).
    option : str
        The command-line option that sets ``overwrite``, for the message.
    """
    folder = check_target(folder, overwrite=overwrite, option=option)
    clean_staging(folder)
    staged = StagedSet(folder, temporary_name(folder / "set"))
    staged.staging.mkdir()
    try:
        yield staged
    except BaseException:
        shutil.rmtree(staged.staging, ignore_errors=True)
        raise
    staged.files = commit(folder, staged.staging, kind, name)


@contextmanager
def atomic_file(path: str | Path) -> Iterator[Path]:
    """Write one file: yields a temporary path with the same name (and suffix) to write; renamed into place."""
    path = Path(path)
    prepare_folder(path.parent)
    if path.is_dir():
        raise OutputFolderError(f"{path}: is a folder; give a file name, e.g. {path / 'out.png'}")
    staging = temporary_name(path)
    staging.mkdir()
    try:
        yield staging / path.name
        with signals.deferred():
            os.replace(staging / path.name, path)
            signals.note(f"{path} written")
    finally:
        shutil.rmtree(staging, ignore_errors=True)


__all__ = ["FORMAT", "MANIFEST", "OutputFolderError", "StagedSet", "atomic_file", "atomic_write_bytes", "check_target",
           "commit", "output_set", "prepare_folder", "read_manifest", "temporary_name"]
