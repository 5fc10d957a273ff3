"""Getting a compiled kernel ready before a run is timed: in memory, from numba's disk
cache, or compiled now.

numba compiles a dispatcher for the argument types of its first call (or loads that
version from its cache, ``cache=True``); a timed first call would count the compile as
engine time. :func:`make_ready` does it beforehand for the exact types of the run's
call (``Dispatcher.typeof_pyval``, as numba's own dispatch types them) and says how long
it took and whether it compiled; :func:`readiness` says, without compiling, which of
the three it will be.
"""

from __future__ import annotations

import time


def signature(dispatcher, args) -> tuple | None:
    """The numba types of a call of ``dispatcher`` with ``args``: what it compiles for
    (None without numba's JIT)."""
    typeof = getattr(dispatcher, "typeof_pyval", None)
    if typeof is None:  # NUMBA_DISABLE_JIT=1: a plain function, nothing to compile
        return None
    types_of = tuple(typeof(a) for a in args)
    # parameters left out take their defaults, typed as numba's own call does (Omitted)
    defaults = dispatcher.py_func.__defaults__ or ()
    n_params = dispatcher.py_func.__code__.co_argcount
    if len(types_of) < n_params:
        from numba.core import types

        first_default = n_params - len(defaults)
        types_of += tuple(types.Omitted(defaults[k - first_default]) for k in range(len(types_of), n_params))
    return types_of


def readiness(dispatcher, args) -> str:
    """``"in memory"``, ``"cached"`` (on disk: it will be loaded), ``"to compile"``, or
    ``"unknown"`` (numba's cache index could not be read)."""
    wanted = signature(dispatcher, args)
    if wanted is None or wanted in dispatcher.overloads:
        return "in memory"
    try:  # numba's own lookup (Cache.load_overload), without loading the code: its index
        cache = dispatcher._cache
        key = cache._index_key(wanted, dispatcher.targetctx.codegen())
        return "cached" if key in cache._cache_file._load_index() else "to compile"
    except AttributeError:  # no disk cache (NullCache), or another numba's internals
        return "to compile" if type(dispatcher._cache).__name__ == "NullCache" else "unknown"
    except Exception:  # an unreadable index: numba will compile
        return "unknown"


def make_ready(dispatcher, args) -> tuple[float, bool]:
    """Compile ``dispatcher`` for ``args``' types, or load it from the cache.

    Returns ``(seconds, compiled)``: the time it took (0 when it was in memory already)
    and whether numba compiled (a cache miss) rather than loaded it.
    """
    wanted = signature(dispatcher, args)
    if wanted is None or wanted in dispatcher.overloads:
        return 0.0, False
    misses = sum(dispatcher.stats.cache_misses.values())
    start = time.perf_counter()
    dispatcher.compile(wanted)
    seconds = time.perf_counter() - start
    return seconds, sum(dispatcher.stats.cache_misses.values()) > misses
