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
named by :func:`kernel_layout_hash`, a hash of the layout derived from the element
declarations (:mod:`webline.kinds`), of layout.py and of the kernel generator's version:
a change to any of them compiles afresh, and no cache is ever stale. The folder sits in
``NUMBA_CACHE_DIR`` (the user's, the tests', make's or :func:`numba_cache_dir`) as
``<numba's folder for the file>-layout-<hash>``; other packages' kernels are untouched.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
import tempfile
from functools import lru_cache
from pathlib import Path

#: The package's folder: kernels defined under it are cached by layout.
_PACKAGE = Path(__file__).resolve().parent
#: The folder name of the generated (specialised) kernel modules (kernel/specialise.py).
_GENERATED = "webline-kernels"


@lru_cache(maxsize=1)
def kernel_layout_hash() -> str:
    """Hash of everything a compiled kernel bakes in besides its own source: the layout
    derived from :mod:`webline.kinds`, the text of kernel/layout.py (the span and global
    columns written there) and the generator's ``GENERATOR_VERSION``. Read without
    importing the kernel (that would import numba before its cache folder is set)."""
    from . import kinds

    layout_text = (_PACKAGE / "kernel" / "layout.py").read_bytes()
    generator = (_PACKAGE / "kernel" / "specialise.py").read_text(encoding="utf-8")
    version = re.search(r"^GENERATOR_VERSION\s*=\s*(\S+)", generator, re.M)
    extra = f"{version.group(1) if version else '?'}:{hashlib.sha256(layout_text).hexdigest()}"
    return kinds.layout_hash(generator_version=extra)


def layout_cache_path(numba_path: str, digest: str | None = None) -> str:
    """The folder of a webline kernel's cache: numba's folder for its file, named by the
    layout hash ``digest`` (:func:`kernel_layout_hash` by default)."""
    return f"{numba_path}-layout-{digest or kernel_layout_hash()}"


def _is_webline_kernel(py_file: str) -> bool:
    path = Path(py_file).resolve()
    return path.is_relative_to(_PACKAGE) or _GENERATED in path.parts


def use_layout_cache() -> None:
    """Put webline's kernels in the folders of :func:`layout_cache_path` (numba's cache
    locators: ours first, for webline's files only). Imports numba: call it once
    ``NUMBA_CACHE_DIR`` is set."""
    from numba.core.caching import CacheImpl, UserProvidedCacheLocator

    if any(getattr(c, "webline_layout", False) for c in CacheImpl._locator_classes):
        return

    class LayoutCacheLocator(UserProvidedCacheLocator):
        """numba's locator for a user-given cache folder, with the layout in the name."""

        webline_layout = True

        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            self._cache_path = layout_cache_path(self._cache_path)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not _is_webline_kernel(py_file):
                return None
            return super().from_function(py_func, py_file)

    CacheImpl._locator_classes.insert(0, LayoutCacheLocator)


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


def use_numba_cache() -> str:
    """Set ``NUMBA_CACHE_DIR`` to :func:`numba_cache_dir` when it is unset; a value the user
    set is kept. Returns the folder used. Either way webline's kernels are cached in it
    by layout (:func:`use_layout_cache`).

    When numba was imported before webline (a notebook that imported it first), its
    configuration is reloaded, and each webline kernel already decorated but not yet
    compiled is pointed at the folder.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        use_layout_cache()
        return os.environ["NUMBA_CACHE_DIR"]
    folder = str(numba_cache_dir())
    os.environ["NUMBA_CACHE_DIR"] = folder
    numba_was_imported = "numba" in sys.modules
    use_layout_cache()
    if numba_was_imported:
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
