"""The generated kernels' modules: where their source files are written, how a process
imports them (once each; a second process imports the same file, :mod:`webline.compile_ahead`),
and what compiled functions they call.

The source comes from :mod:`webline.kernel.specialise`; the file is named by a hash of
it, written atomically, and never rewritten while its text is the same: numba's cache
index stamps the file's modification time, so a rewrite would make every process
compile the kernel again.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from .specialise import SPECIALISE_FROM_STEPS, generate_source, specialisable, topology_key

_loaded: dict[tuple, object] = {}
_MODULE_PREFIX = "webline_generated_rk4_"


def _module_of(kernel):
    """The generated module a kernel (a compiled function, or a plain one) is defined in, or None."""
    name = getattr(getattr(kernel, "py_func", kernel), "__module__", None) or ""
    return sys.modules.get(name) if name.startswith(_MODULE_PREFIX) else None


def kernel_parts(kernel, arguments) -> list | None:
    """The compiled functions a generated kernel calls, each with arguments of the types
    it gives them (``compiled_parts`` of its module), the loop first; None for any other
    kernel, or a generated one that keeps its outputs in the loop (a line with slip)."""
    parts = getattr(_module_of(kernel), "compiled_parts", None)
    return None if parts is None else parts(*arguments)


def kernel_source_file(kernel) -> tuple[str, str]:
    """(path, module name) of a generated kernel's source file, for a second process to
    import it from (:func:`import_generated`)."""
    module = _module_of(kernel)
    return module.__file__, module.__name__


def import_generated(path: str, name: str):
    """The generated module ``name`` from its file ``path`` (imported once per process)."""
    module = sys.modules.get(name)
    if module is None:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return module


def _kernel_dir() -> Path:
    env = os.environ.get("WEBLINE_KERNEL_DIR")
    if env:
        return Path(env)
    numba_cache = os.environ.get("NUMBA_CACHE_DIR")
    if numba_cache:
        return Path(numba_cache) / "webline-kernels"
    # next to numba's own cache of the kernel files when no cache folder is set
    here = Path(__file__).resolve().parent / "__pycache__" / "webline-kernels"
    try:
        here.mkdir(parents=True, exist_ok=True)
        if os.access(here, os.W_OK):
            return here
    except OSError:
        pass
    return Path(tempfile.gettempdir()) / "webline-kernels"


def specialised_kernel(ri, si, gp, di, n_y):
    """The generated kernel for this line's topology, or None if it is not covered: its
    compiled ``integrate_rk4_specialised``, or for a line without slip models its plain
    ``run_rk4``, which calls the two compiled parts (:func:`kernel_parts`) and needs no
    compile of its own."""
    module = _module(ri, si, gp, di, n_y)
    return None if module is None else getattr(module, "run_rk4", module.integrate_rk4_specialised)


def specialised_batch_kernel(ri, si, gp, di, n_y, n_steps):
    """The generated batch loop for a stack of scenarios (leading axis: scenario), or
    None: when the scenarios do not all share one covered topology, when
    ``WEBLINE_KERNEL=general``, or (by default) when the stack has fewer than
    ``SPECIALISE_FROM_STEPS`` scenario-steps in all."""
    choice = os.environ.get("WEBLINE_KERNEL", "auto")
    if choice == "general" or (choice != "specialised" and int(np.sum(n_steps)) < SPECIALISE_FROM_STEPS):
        return None
    key = topology_key(ri[0], si[0], gp[0], di[0], n_y)
    if any(topology_key(ri[s], si[s], gp[s], di[s], n_y) != key for s in range(1, ri.shape[0])):
        return None
    module = _module(ri[0], si[0], gp[0], di[0], n_y)
    return None if module is None else module.run_batch_specialised


def _module(ri, si, gp, di, n_y):
    if not specialisable(ri, si, gp, di, n_y):
        return None
    key = topology_key(ri, si, gp, di, n_y)
    module = _loaded.get(key)
    if module is not None:
        return module
    source = generate_source(ri, si, gp, di, n_y)
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    folder = _kernel_dir()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"rk4_{digest}.py"
    if not path.exists() or path.read_text() != source:
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(source)
        os.replace(temporary, path)  # atomic: concurrent processes see a whole file
    module = import_generated(str(path), f"{_MODULE_PREFIX}{digest}")
    _loaded[key] = module
    return module
