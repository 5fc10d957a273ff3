"""Prepare scenarios for the batched kernel, run them grouped by topology, explain failures.

:func:`prepare` makes exactly the choices :func:`webline.simulate` makes (compiled
arrays, step, number of steps, save interval), so a batched scenario and its single
run integrate the same thing. :func:`run_prepared` stacks the arrays of scenarios
that share a shape (same rollers, spans, states, profile corners, disturbances) and
runs each stack in one :func:`~webline.sweep.batch.run_batch` call.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..compile import CompiledLine, compile_line
from ..guards import check_run_size, run_memory
from ..kernel import layout as K
from ..line import Line
from ..scenario import Scenario
from ..simulate import MAX_SLIP_EVENTS, choose_step, step_plan
from ..simulate import failure_message as simulate_failure_message
from .batch import N_OC, N_RF, N_SF, run_batch


@dataclass
class Prepared:
    """A scenario ready for the kernel: its arrays and the numerics simulate() would use."""

    compiled: CompiledLine
    dt: float
    n_steps: int
    save_every: int
    max_dt: float | None

    @property
    def shape_key(self) -> tuple:
        c = self.compiled
        return (c.ri.shape, c.si.shape, c.y0.shape, c.knot_t.shape, c.di.shape)


def prepare(line: Line, scenario: Scenario) -> Prepared:
    """Compile and choose the step as :func:`webline.simulate` does (same dt, steps, saves)."""
    compiled = compile_line(line, scenario)
    dt, max_dt = choose_step(compiled)
    n_steps, save_every = step_plan(scenario, dt)
    # each worker thread holds one scenario's samples at a time (run_batch): the same guard as a run
    check_run_size(scenario, n_steps, save_every, dt, run_memory(1, compiled.y0.shape[0], compiled.ri.shape[0],
                                                                 compiled.si.shape[0], K.N_RO, K.N_SO))
    return Prepared(compiled, dt, n_steps, save_every, max_dt)


def failure_message(prepared: Prepared, status: int, step: int, index: int) -> str:
    """The message :func:`webline.simulate` raises for this failure, word for word."""
    return simulate_failure_message(prepared.compiled, int(status), int(step), int(index), prepared.dt,
                                    prepared.max_dt)


def run_prepared(items: list[Prepared], threads: int | None = None,
                 timing: dict[str, float] | None = None) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Run prepared scenarios in batches of one shape; (roller figures, span figures, outcome) each.

    Parameters
    ----------
    items : list of Prepared
    threads : int, optional
        numba threads for the ``prange`` over scenarios (default: numba's setting).
    timing : dict, optional
        Its ``"compile"`` and ``"load"`` entries [s] are increased by the time spent
        compiling the batch kernels, or loading them from numba's cache, before they ran.
    """
    import numba

    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    results: list = [None] * len(items)
    groups: dict[tuple, list[int]] = {}
    for index, item in enumerate(items):
        groups.setdefault(item.shape_key, []).append(index)
    for indices in groups.values():
        members = [items[i].compiled for i in indices]

        def stack(name: str, dtype=None):
            return np.ascontiguousarray(np.stack([getattr(c, name) for c in members]), dtype=dtype)

        count = len(indices)
        n_r, n_s = members[0].ri.shape[0], members[0].si.shape[0]
        roller_figures = np.zeros((count, n_r, N_RF))
        span_figures = np.zeros((count, n_s, N_SF))
        outcome = np.zeros((count, N_OC), dtype=np.int64)
        max_rows = max(items[i].n_steps // items[i].save_every + 2 for i in indices)
        seconds, compiled = run_batch(
            stack("y0", np.float64),
            np.array([items[i].dt for i in indices], dtype=np.float64),
            np.array([items[i].n_steps for i in indices], dtype=np.int64),
            np.array([items[i].save_every for i in indices], dtype=np.int64),
            stack("ri", np.int64), stack("rp", np.float64), stack("si", np.int64), stack("sp", np.float64),
            stack("gp", np.float64), stack("knot_t", np.float64), stack("knot_v", np.float64),
            stack("di", np.int64), stack("df", np.float64),
            max_rows, K.N_RO, K.N_SO, MAX_SLIP_EVENTS, numba.get_num_threads(), roller_figures, span_figures, outcome,
        )
        if timing is not None:
            key = "compile" if compiled else "load"
            timing[key] = timing.get(key, 0.0) + seconds
        for position, i in enumerate(indices):
            results[i] = (roller_figures[position], span_figures[position], outcome[position])
    return results


__all__ = ["Prepared", "failure_message", "prepare", "run_prepared"]
