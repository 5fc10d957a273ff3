"""Sweeps at scale: thousands of scenarios in one compiled batch (docs/sweeps.md).

>>> from webline.sweep import read_sweep, run_sweep, load_results   # doctest: +SKIP
>>> plan = read_sweep("examples/ewl/slip-map.toml")                  # doctest: +SKIP
>>> run_sweep(plan, "out/slip-map")                                  # doctest: +SKIP
>>> load_results("out/slip-map")                                     # doctest: +SKIP

The names below are imported on first use, so that ``webline --help`` (which
registers the sweep commands) does not pay for numba.
"""

from importlib import import_module

_HOMES = {
    "DaskExecutor": "runner", "InlineExecutor": "runner", "ProcessExecutor": "runner", "SweepReport": "runner",
    "run_chunk": "runner", "run_sweep": "runner", "SweepPlan": "spec", "read_sweep": "spec",
    "SweepStore": "store", "SweepStoreError": "store", "load_results": "store", "load_trace": "store",
    "sweep_plot": "plots",
}


def __getattr__(name: str):
    if name in _HOMES:
        return getattr(import_module(f".{_HOMES[name]}", __name__), name)
    raise AttributeError(f"module 'webline.sweep' has no attribute {name!r}")


__all__ = sorted(_HOMES)
