"""Where numba keeps webline's compiled kernels: one per-user folder for every way in.

The Python API (``import webline``), the ``webline`` command, ``make`` and a sweep's
worker processes (which inherit the environment) all use :func:`numba_cache_dir`, unless
``NUMBA_CACHE_DIR`` is set, which wins; so the kernels one of them compiled are loaded by
the next (docs/development.md, "The numba cache"). This module imports nothing heavy:
``webline/__init__.py`` calls :func:`use_numba_cache` before anything imports numba,
which reads the variable once, at its own import.

A compiled kernel keeps the column numbers of :mod:`webline.kernel.layout` it was
compiled with (numba reads them as constants), and numba's own cache key is each
function's file, not the files it imports. So webline's kernels are cached in folders
named by :func:`webline.kernel.cache_key.kernel_layout_hash`, a hash of the layout derived from the element
declarations (:mod:`webline.kinds`), of layout.py and of the kernel generator's version:
a change to any of them compiles afresh, and no cache is ever stale. The folder sits in
``NUMBA_CACHE_DIR`` (the user's, the tests', make's or :func:`numba_cache_dir`) as
``<numba's folder for the file>-layout-<hash>``; other packages' kernels are untouched.

Beside that folder: pint's parsed definitions (:func:`pint_cache_dir`) and the stable-step
estimates of :mod:`webline.stability` (:func:`stability_cache_dir`), one small JSON entry
per key (:func:`read_entry`, :func:`write_entry`: atomic, the key inside the entry, the
oldest beyond :data:`KEPT_ENTRIES` removed), so that ``webline check`` answers a line it
has seen without loading numba.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

def __getattr__(name: str):
    """The layout-keyed cache names, from :mod:`webline.kernel.cache_key` on first use
    (importing it imports numba, which ``import webline`` must not)."""
    if name in ("kernel_layout_hash", "layout_cache_path", "use_layout_cache"):
        from .kernel import cache_key

        return getattr(cache_key, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def numba_cache_dir() -> Path:
    """The per-user folder for numba's compiled kernels (platformdirs' user cache layout).

    ``$XDG_CACHE_HOME/webline/numba`` or ``~/.cache/webline/numba`` (Linux),
    ``~/Library/Caches/webline/numba`` (macOS), ``%LOCALAPPDATA%/webline/Cache/numba``
    (Windows); a folder in the temporary directory when that one cannot be written.
    """
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        base = Path(os.environ["LOCALAPPDATA"]) / "webline" / "Cache"
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches" / "webline"
    else:
        xdg = os.environ.get("XDG_CACHE_HOME", "")
        base = (Path(xdg) if os.path.isabs(xdg) else Path.home() / ".cache") / "webline"
    folder = base / "numba"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if os.access(folder, os.W_OK | os.X_OK):
            return folder
    except OSError:
        pass
    user = getattr(os, "getuid", lambda: os.environ.get("USERNAME", "user"))()
    folder = Path(tempfile.gettempdir()) / f"webline-{user}" / "numba"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def pint_cache_dir() -> Path:
    """Where pint keeps its parsed unit definitions (:func:`webline.units.registry`): beside
    the numba cache in effect, ``NUMBA_CACHE_DIR``'s parent when it is set (so a run given
    a cache folder writes nothing under the user's home), else the per-user one's."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    return (Path(given).parent if given else numba_cache_dir().parent) / "pint"


def stability_cache_dir() -> Path:
    """Where the stable-step estimates of :mod:`webline.stability` are kept: beside the numba
    cache in effect, as :func:`pint_cache_dir` (``NUMBA_CACHE_DIR``'s parent when it is set)."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    return (Path(given).parent if given else numba_cache_dir().parent) / "stability"


#: Entries a keyed folder (:func:`write_entry`) keeps; beyond, the oldest are removed (a
#: sweep writes one per run).
KEPT_ENTRIES = 1000


def read_entry(folder: Path, key: str) -> dict | None:
    """The JSON entry stored under ``key`` by :func:`write_entry`, or None: missing,
    unreadable, or written for another key (the file names the key it was written for)."""
    try:
        entry = json.loads((folder / f"{key}.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return entry if isinstance(entry, dict) and entry.get("key") == key else None


def write_entry(folder: Path, key: str, entry: dict) -> None:
    """Store ``entry`` (JSON-ready) under ``key``, atomically: written to a temporary file
    in the folder and renamed over the entry, so a reader sees the old entry, the new one
    or none, never half of one. A folder that cannot be written is skipped (the entry is
    computed again next time); beyond :data:`KEPT_ENTRIES` the oldest entries go."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=folder, prefix=f".{key[:16]}-", suffix=".tmp")
        try:
            with os.fdopen(handle, "w", encoding="utf-8") as out:
                json.dump({**entry, "key": key}, out)
            os.replace(temporary, folder / f"{key}.json")
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
        entries = list(folder.glob("*.json"))
        if len(entries) > KEPT_ENTRIES:
            def age(path: Path) -> float:
                try:
                    return path.stat().st_mtime
                except OSError:
                    return 0.0
            for old in sorted(entries, key=age)[: len(entries) - KEPT_ENTRIES]:
                old.unlink(missing_ok=True)
    except OSError:
        pass


def use_numba_cache() -> str:
    """Set ``NUMBA_CACHE_DIR`` to :func:`numba_cache_dir` when it is unset; a value the user
    set is kept. Returns the folder used. Either way webline's kernels are cached in it
    by layout (:func:`webline.kernel.cache_key.use_layout_cache`, which the kernel package
    calls as it is imported, so that starting up imports no numba).

    When numba was imported before webline (a notebook that imported it first), its
    configuration is reloaded, and each webline kernel already decorated but not yet
    compiled is pointed at the folder.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    folder = str(numba_cache_dir())
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:
        from numba.core import config
        from numba.core.caching import FunctionCache
        from numba.core.dispatcher import Dispatcher

        config.reload_config()
        for name, module in list(sys.modules.items()):
            if module is None or not (name == "webline" or name.startswith("webline.")):
                continue
            for value in list(vars(module).values()):
                if isinstance(value, Dispatcher) and isinstance(value._cache, FunctionCache) and not value.overloads:
                    value.enable_caching()
    return folder
