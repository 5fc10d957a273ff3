"""Sweeps at scale: thousands of scenarios in one compiled batch (docs/sweeps.md).

>>> from webline.sweep import read_sweep, run_sweep, load_results   # doctest: +SKIP
>>> plan = read_sweep("examples/ewl/slip-map.toml")                  # doctest: +SKIP
>>> run_sweep(plan, "out/slip-map")                                  # doctest: +SKIP
>>> load_results("out/slip-map")                                     # doctest: +SKIP
"""

from .runner import DaskExecutor, InlineExecutor, ProcessExecutor, SweepReport, run_chunk, run_sweep
from .spec import SweepPlan, read_sweep
from .store import SweepStore, SweepStoreError, load_results, load_trace

__all__ = [
    "DaskExecutor", "InlineExecutor", "ProcessExecutor", "SweepPlan", "SweepReport", "SweepStore",
    "SweepStoreError", "load_results", "load_trace", "read_sweep", "run_chunk", "run_sweep",
]
