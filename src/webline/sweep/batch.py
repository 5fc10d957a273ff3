"""The batched engine: many scenarios of one topology in one compiled call.

:func:`run_batch` spreads the scenarios of a stack over cores with numba's ``prange``.
Every scenario is integrated by the engine's own compiled loop
(:func:`webline.kernel.batch.batch_loop` over the general or the generated kernel), on the arrays
:func:`webline.compile.compile_line` built for it: the same compiled step code, the
same floating-point operations as its single :func:`webline.simulate` run, so the
numbers are the same bit for bit (``tests/test_sweep_batch.py``), and whatever the
kernel learns (new slip models, band brake, air film) the batch has at once.

Traces are written into per-thread buffers, reused from one scenario to the next,
and reduced to key figures (:func:`reduce_traces`) right after each run: memory
grows with the number of threads, not with the number of scenarios.
"""

from __future__ import annotations

import math

import numpy as np

from ..kernel.batch import (  # noqa: F401  (the key-figure columns are this layer's vocabulary too)
    N_OC, N_RF, N_SF, OC_ELEMENT, OC_EVENTS, OC_ROWS, OC_STATUS, OC_STEP,
    RF_EVENTS, RF_FRICTION_ENERGY, RF_MAX_SLIP_VELOCITY, RF_MIN_MARGIN, RF_MIN_SPEED,
    RF_ONSET_MODE, RF_ONSET_TIME, RF_SLIDING_DISTANCE, SF_FINAL_TENSION, SF_MAX_TENSION,
    SF_MIN_TENSION, batch_loop, reduce_traces,
)
from ..kernel.integrate import integrate_rk4_general
from ..kernel.layout import RI_ENERGY, RI_SLIDE, RO_MARGIN, RO_SLIP_VELOCITY, RO_SPEED, SI_TENSION, STATUS_OK
from ..kernel.generated import specialised_batch_kernel

#: The batch loop over the general kernel (:func:`webline.kernel.batch.batch_loop`).
run_batch_general = batch_loop(integrate_rk4_general, "run_batch_general")


def run_batch(
    y0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    max_rows, n_ro, n_so, max_events, lanes, roller_figures, span_figures, outcome,
):
    """:func:`run_batch_general`, or the same loop over the kernel generated for the
    stack's topology when every scenario shares one (adhesion runs; the same numbers,
    see :mod:`webline.kernel.specialise`). Same arguments.

    Returns ``(seconds, compiled)``: the time spent making the kernel ready before the
    run (compiling it, ``compiled`` True, or loading it from numba's cache), so that a
    sweep reports it apart from engine time (:func:`webline.kernel.loading.make_ready`).
    """
    from ..kernel.loading import make_ready

    kernel = specialised_batch_kernel(ri, si, gp, di, y0.shape[1], n_steps) or run_batch_general
    arguments = (y0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                 max_rows, n_ro, n_so, max_events, lanes, roller_figures, span_figures, outcome)
    seconds, compiled = make_ready(kernel, arguments)
    kernel(*arguments)
    return seconds, compiled


def figures_from_result(result) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The same key figures computed from a single run's :class:`~webline.result.Result`.

    Used to check the batched engine against :func:`webline.simulate`, and for the
    scenarios whose full traces a sweep keeps. Returns (roller figures, span
    figures, outcome-like array with rows and events).
    """
    compiled = result.compiled
    ro = result.roller_outputs
    n_r, n_s = compiled.ri.shape[0], compiled.si.shape[0]
    rf = np.zeros((n_r, N_RF))
    sf = np.zeros((n_s, N_SF))
    for i in range(n_r):
        rf[i, RF_MIN_SPEED] = ro[:, i, RO_SPEED].min()
        rf[i, RF_MAX_SLIP_VELOCITY] = max(0.0, np.abs(ro[:, i, RO_SLIP_VELOCITY]).max())
        rf[i, RF_MIN_MARGIN] = ro[:, i, RO_MARGIN].min()
        slide, energy = compiled.ri[i, RI_SLIDE], compiled.ri[i, RI_ENERGY]
        rf[i, RF_SLIDING_DISTANCE] = result.states[-1, slide] if slide >= 0 else math.nan
        rf[i, RF_FRICTION_ENERGY] = result.states[-1, energy] if energy >= 0 else math.nan
        rf[i, RF_ONSET_TIME] = math.nan
    for t, i, old, new in result.events:
        i = int(i)
        rf[i, RF_EVENTS] += 1.0
        if new != 0 and rf[i, RF_ONSET_MODE] == 0.0:
            rf[i, RF_ONSET_TIME] = t
            rf[i, RF_ONSET_MODE] = new
    for k in range(n_s):
        tension = np.maximum(result.states[:, compiled.si[k, SI_TENSION]], 0.0)  # as reduce_traces: 0 while slack
        sf[k] = (tension.min(), tension.max(), tension[-1])
    outcome = np.array([STATUS_OK, result.statistics.steps, -1, len(result.time), result.statistics.slip_events],
                       dtype=np.float64)
    return rf, sf, outcome


__all__ = [
    "N_OC", "N_RF", "N_SF", "OC_ELEMENT", "OC_EVENTS", "OC_ROWS", "OC_STATUS", "OC_STEP",
    "RF_EVENTS", "RF_FRICTION_ENERGY", "RF_MAX_SLIP_VELOCITY", "RF_MIN_MARGIN", "RF_MIN_SPEED",
    "RF_ONSET_MODE", "RF_ONSET_TIME", "RF_SLIDING_DISTANCE", "SF_FINAL_TENSION", "SF_MAX_TENSION",
    "SF_MIN_TENSION", "figures_from_result", "reduce_traces", "run_batch",
]
