"""webline's kernels cached by layout: a compiled kernel keeps the column numbers of
:mod:`webline.kernel.layout` it was compiled with (numba reads them as constants), and
numba's own cache key is each function's file, not the files it imports. So webline's
kernels are cached in folders named by :func:`kernel_layout_hash` (the layout derived
from the element declarations, :mod:`webline.kinds`, the text of every module of the
kernel package and the generator's version): a change to any of them compiles afresh, and
no cache is ever stale. Every kernel file is in the hash, not only layout.py: numba checks
a cached function against its own file only, so an edited equation module
(kernel/equations/*.py) would otherwise leave its callers' cached machine code, which
inlines the old equation, loaded as if current.

The kernel registers the locator (:func:`use_layout_cache`) in :mod:`webline.kernel.jit`,
before any of its functions is decorated; ``NUMBA_CACHE_DIR`` is set before that by
:func:`webline.cache.use_numba_cache`.
"""

from __future__ import annotations

import hashlib
import re
from functools import lru_cache
from pathlib import Path

#: The package's folder (``webline/``): kernels defined under it are cached by layout.
_PACKAGE = Path(__file__).resolve().parents[1]
#: The folder name of the generated (specialised) kernel modules (kernel/specialise.py).
_GENERATED = "webline-kernels"


@lru_cache(maxsize=1)
def kernel_layout_hash() -> str:
    """Hash of everything a compiled kernel bakes in besides its own source: the layout
    derived from :mod:`webline.kinds`, the text of every kernel module (layout.py's span
    and global columns, and the equations the kernels inline) and the generator's
    ``GENERATOR_VERSION``, read from the files (a bumped version changes the hash without
    importing the generator)."""
    from .. import kinds

    kernel_text = hashlib.sha256()
    for path in sorted((_PACKAGE / "kernel").rglob("*.py")):
        kernel_text.update(path.relative_to(_PACKAGE).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    generator = (_PACKAGE / "kernel" / "specialise.py").read_text(encoding="utf-8")
    version = re.search(r"^GENERATOR_VERSION\s*=\s*(\S+)", generator, re.M)
    extra = f"{version.group(1) if version else '?'}:{kernel_text.hexdigest()}"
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
