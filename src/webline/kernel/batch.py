"""The batch loop: many scenarios of one topology in one compiled call, for any step kernel.

:func:`batch_loop` takes an RK4 integrator with the signature of
:func:`webline.kernel.integrate.integrate_rk4_general` (the general kernel, or one
generated for a topology by :mod:`webline.kernel.specialise`) and returns the compiled
loop that runs a stack of scenarios through it, spread over cores with ``prange``.
There is one loop (:func:`_batch_loop_template`, below): every kernel gets it with its
own integrator bound to the name ``integrate_rk4``, so the loops cannot drift apart.

Traces are written into per-thread buffers, reused from one scenario to the next,
and reduced to key figures (:func:`reduce_traces`) right after each run: memory
grows with the number of threads, not with the number of scenarios.
"""

from __future__ import annotations

import types

from .jit import numba
import numpy as np

from .layout import RI_ENERGY, RI_SLIDE, RO_MARGIN, RO_SLIP_VELOCITY, RO_SPEED, SI_TENSION

# --- per-roller key figures (columns of ``roller_figures``) ------------------------
RF_MIN_SPEED = 0  # smallest surface speed over the saved samples [m/s]
RF_MAX_SLIP_VELOCITY = 1  # largest |web speed - surface speed| over the saved samples [m/s]
RF_SLIDING_DISTANCE = 2  # at the end of the run [m] (NaN: the roller has no slip model)
RF_FRICTION_ENERGY = 3  # at the end of the run [J]
RF_ONSET_TIME = 4  # time of the first slip event into slip [s] (NaN: never slipped)
RF_ONSET_MODE = 5  # mode entered then: +1 web faster, -1 web slower (0: never)
RF_EVENTS = 6  # number of slip-mode changes
RF_MIN_MARGIN = 7  # smallest traction margin over the saved samples [N m]
N_RF = 8

# --- per-span key figures (columns of ``span_figures``) ----------------------------
SF_MIN_TENSION = 0  # [N]
SF_MAX_TENSION = 1  # [N]
SF_FINAL_TENSION = 2  # tension at the last saved sample [N]
N_SF = 3

# --- run outcome (columns of ``outcome``) -------------------------------------------
OC_STATUS = 0  # STATUS_* code
OC_STEP = 1  # steps taken (the failed step on failure), as integrate_rk4 returns it
OC_ELEMENT = 2  # index of the failing element, else -1
OC_ROWS = 3  # saved samples the single run would have written
OC_EVENTS = 4  # slip events in all
N_OC = 5


@numba.njit(cache=True, error_model="numpy")
def reduce_traces(rows, out_y, out_roller, ri, si, events, n_events, roller_figures, span_figures):
    """Key figures from the first ``rows`` saved samples and the slip-event table."""
    for i in range(ri.shape[0]):
        min_speed = np.inf
        max_slip = 0.0
        min_margin = np.inf
        for r in range(rows):
            speed = out_roller[r, i, RO_SPEED]
            if speed < min_speed:
                min_speed = speed
            slip = abs(out_roller[r, i, RO_SLIP_VELOCITY])
            if slip > max_slip:
                max_slip = slip
            margin = out_roller[r, i, RO_MARGIN]
            if margin < min_margin:
                min_margin = margin
        roller_figures[i, RF_MIN_SPEED] = min_speed
        roller_figures[i, RF_MAX_SLIP_VELOCITY] = max_slip
        roller_figures[i, RF_MIN_MARGIN] = min_margin
        slide = ri[i, RI_SLIDE]
        energy = ri[i, RI_ENERGY]
        roller_figures[i, RF_SLIDING_DISTANCE] = out_y[rows - 1, slide] if slide >= 0 else np.nan
        roller_figures[i, RF_FRICTION_ENERGY] = out_y[rows - 1, energy] if energy >= 0 else np.nan
        roller_figures[i, RF_ONSET_TIME] = np.nan
        roller_figures[i, RF_ONSET_MODE] = 0.0
        roller_figures[i, RF_EVENTS] = 0.0
    for e in range(min(n_events, events.shape[0])):
        i = int(events[e, 1])
        roller_figures[i, RF_EVENTS] += 1.0
        if events[e, 3] != 0.0 and roller_figures[i, RF_ONSET_MODE] == 0.0:
            roller_figures[i, RF_ONSET_TIME] = events[e, 0]
            roller_figures[i, RF_ONSET_MODE] = events[e, 3]
    for k in range(si.shape[0]):
        column = si[k, SI_TENSION]
        low = np.inf
        high = -np.inf
        for r in range(rows):
            tension = max(out_y[r, column], 0.0)  # a slack span's virtual tension < 0 carries 0
            if tension < low:
                low = tension
            if tension > high:
                high = tension
        span_figures[k, SF_MIN_TENSION] = low
        span_figures[k, SF_MAX_TENSION] = high
        span_figures[k, SF_FINAL_TENSION] = max(out_y[rows - 1, column], 0.0)


def _batch_loop_template(
    y0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    max_rows, n_ro, n_so, max_events, lanes, roller_figures, span_figures, outcome,
):
    """Scenarios ``s = 0..S-1`` of one topology, spread over cores (``prange``).

    Every input has a leading scenario axis: ``y0[s]``, ``dt[s]``, ``ri[s]``, ... exactly
    the arrays :func:`webline.compile.compile_line` builds for scenario ``s``. Each
    scenario is integrated by the bound ``integrate_rk4`` (a global of this function's
    copy, see :func:`batch_loop`), so it computes what its single run computes,
    operation for operation. Each thread ("lane") owns one set of trace buffers
    (``max_rows`` samples, ``max_events`` events), reused for its scenarios ``lane,
    lane + lanes, ...`` (``lanes``: the threads to use), and reduces the traces to key
    figures right after each run: memory grows with the threads, not the scenarios.
    Outputs: ``roller_figures[s]``, ``span_figures[s]``, ``outcome[s]`` (``OC_*``).
    """
    count = y0.shape[0]
    lanes = max(1, min(lanes, count))
    n_y = y0.shape[1]
    n_r = ri.shape[1]
    n_s = si.shape[1]
    for lane in numba.prange(lanes):
        out_t = np.zeros(max_rows)
        out_y = np.zeros((max_rows, n_y))
        out_roller = np.zeros((max_rows, n_r, n_ro))
        out_span = np.zeros((max_rows, n_s, n_so))
        events = np.zeros((max_events, 4))
        event_count = np.zeros(1, dtype=np.int64)
        for s in range(lane, count, lanes):
            event_count[0] = 0
            status, step, element, rows = integrate_rk4(  # noqa: F821  (bound by batch_loop)
                y0[s], 0.0, dt[s], n_steps[s], save_every[s], ri[s], rp[s], si[s], sp[s], gp[s],
                knot_t[s], knot_v[s], di[s], df[s], out_t, out_y, out_roller, out_span, events, event_count,
            )
            reduce_traces(rows, out_y, out_roller, ri[s], si[s], events, event_count[0],
                          roller_figures[s], span_figures[s])
            outcome[s, OC_STATUS] = status
            outcome[s, OC_STEP] = step
            outcome[s, OC_ELEMENT] = element
            outcome[s, OC_ROWS] = rows
            outcome[s, OC_EVENTS] = event_count[0]


def batch_loop(integrate_rk4, name: str):
    """The compiled batch loop over ``integrate_rk4`` (cached on disk like every kernel).

    ``name`` must be unique per integrator and change whenever the integrator's code
    does (a generated kernel passes the hash of its source): numba names its cache files
    after the function's qualified name, and a loop's machine code includes its
    integrator's. The loop is the template's own code object with ``integrate_rk4``
    bound in a globals mapping of its own (numba resolves globals when it compiles);
    a closure would not do: numba hashes closure contents into the cache key, and a
    dispatcher pickles with a random id, so the cache would never hit.
    """
    template = _batch_loop_template
    namespace = dict(template.__globals__)
    namespace["integrate_rk4"] = integrate_rk4
    loop = types.FunctionType(template.__code__, namespace, name, template.__defaults__)
    loop.__qualname__ = name
    loop.__doc__ = template.__doc__
    loop.__module__ = template.__module__
    return numba.njit(cache=True, error_model="numpy", parallel=True)(loop)


__all__ = [
    "N_OC", "N_RF", "N_SF", "OC_ELEMENT", "OC_EVENTS", "OC_ROWS", "OC_STATUS", "OC_STEP",
    "RF_EVENTS", "RF_FRICTION_ENERGY", "RF_MAX_SLIP_VELOCITY", "RF_MIN_MARGIN", "RF_MIN_SPEED",
    "RF_ONSET_MODE", "RF_ONSET_TIME", "RF_SLIDING_DISTANCE", "SF_FINAL_TENSION", "SF_MAX_TENSION",
    "SF_MIN_TENSION", "batch_loop", "reduce_traces",
]
