"""An adaptive integrator that locates every mode switch (docs/integrators.md).

The fixed-step engine (:func:`webline.simulate`) decides friction and slip modes once
per RK4 step, the paper's method: a switch is placed to within one step. Here the
modes are held fixed while an embedded Runge-Kutta method with error control
(scipy's ``DOP853`` by default) integrates the compiled right-hand side, and every
switch the fixed-step kernel would make is a switching function
(:mod:`webline.kernel.events`) whose zero is found on the step's dense output to
``event_tolerance`` in time. The integration stops there, applies the switch with the
kernel's own rule, and restarts. Known discontinuities in time (profile corners and
disturbance windows) are stepped to exactly and restarted from as well.

Rules mirrored from ``kernel/integrate.py``:

- stick -> slip+/- (``stick_slip``): the tension ratio reaches ``e^{+-mu_s theta}``;
  the tensions of the run of slipping rollers are then put on the kinetic limit
  keeping the spans' combined elongation (``project_slipping_run``; a no-op when
  ``mu_k = mu_s``), and from then on the algebraic web flux holds that limit;
- slip -> stick: the slip velocity reaches zero; the roller takes the web's speed
  (the jump is the location residual) if the static cone holds there, which it
  always does because ``mu_k <= mu_s``; otherwise the roller slips the other way;
- Coulomb bearing: a turning roller whose speed reaches zero is stopped exactly and
  then held while ``|torque| <= M_s``; a held roller breaks away, in the torque's
  direction, when ``|torque|`` exceeds ``M_s``;
- after every switch (and at every restart) the kernel's per-step decisions are
  repeated at the new state until nothing changes, so simultaneous and cascading
  switches (a projection pushing a neighbour out of its cone) are taken at once.

- a nip (physics-notes 10): the static cone widened by the grip G_s = g mu_s N,
  ``(t_in - G_s) / e^{mu_s theta} <= t_out <= e^{mu_s theta} t_in + G_s``, in the switching
  functions and the re-stick check (``cone_exit_with_grip``); in slip the flux holds
  ``t_out = k t_in + G_k`` (slip+) or ``t_in = k t_out + G_k`` (slip-), the kernel's own
  flux solve, and the projection on entry is the kernel's; a force profile's corners are
  restart points (its load rows), and its dN/dt is in the flux solve;
- ``dwivedula_pagilla``: the same stick/slip switches, without the projection and
  without the roller taking the web's speed (the kernel keeps its tensions);
- band brake and Stribeck bearing: the breakaway torque includes the cloth's hold, and
  the brake's window edges are restart points; outside its window a brake on a bearing
  without Coulomb friction leaves the roller free (no stiction, no stop function).

Every located event is watched: events that accumulate (Zeno) or that keep changing no
mode (a switching function re-triggering on a surface the state sits on) stop the run
with a message naming the roller and the function; so do accepted steps that stay far
too short for the run to finish (``STALL_*``, ``STEP_FLOOR``; docs/integrators.md,
"Guards").

Supported slip models: ``none``, ``stick_slip``, ``dwivedula_pagilla`` and
``regularized`` (smooth, no modes; it is stiff for a light web arc, so consider
``method="Radau"``). ``whitworth`` and ``sfdr`` are defined by a projection applied
after each fixed step (the paper's method), not by a continuous-time mode with a
switching surface, and capstan limits that move with the state (air entrainment,
slip-speed dependent COF) are re-projected once per step; both are rejected with a
message. docs/integrators.md explains the choices.
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.integrate import DOP853, LSODA, RK23, RK45, BDF, Radau

from .adaptive_switching import (  # noqa: F401  (the guards' constants are documented here too)
    MAX_CASCADE, STALL_EVENTS, STALL_IDLE_EVENTS, STALL_STEPS, STALL_WINDOW, STEP_FLOOR, EVENT_SLOTS,
    _AdaptiveRun, _Stall,
)
from .compile import CompiledLine, compile_line
from .errors import LineDefinitionError, SimulationError
from .kernel import layout as K
from .line import Line
from .result import Result, RunStatistics
from .scenario import Scenario
from .run_failures import failure_element as _failure_element, failure_reason

_METHODS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF, "LSODA": LSODA}

#: Slip models the adaptive integrator runs.
ADAPTIVE_SLIP_MODELS = ("none", "stick_slip", "dwivedula_pagilla", "regularized")
_SUPPORTED_CODES = (K.SLIP_NONE, K.SLIP_STICK_SLIP, K.SLIP_DWIVEDULA_PAGILLA, K.SLIP_REGULARIZED)

@dataclass
class AdaptiveStatistics(RunStatistics):
    """:class:`RunStatistics` of an adaptive run.

    ``steps`` counts accepted steps and ``dt`` is the mean accepted step [s].

    Attributes
    ----------
    method : str
        scipy solver used.
    rtol, atol : float
        Error tolerances of the solver.
    event_tolerance : float
        Width [s] of the final bracket of every located switch; the switch is applied
        at the bracket's right end, so no switch is taken before its time.
    rhs_calls : int
        Right-hand side evaluations by the solver (excluding event location and output).
    event_calls : int
        Switching-function evaluations (each one right-hand side evaluation).
    mode_switches : int
        All mode changes: slip (also in ``slip_events``) and bearing stiction.
    restarts : int
        Integrations restarted (switches and known discontinuities).
    min_step, max_step : float
        Smallest and largest accepted step [s].
    bearing_events : list of (time [s], roller index, stuck before, stuck after)
        Located stiction changes of Coulomb bearings (stop and hold, breakaway).
    """

    method: str = "DOP853"
    rtol: float = 0.0
    atol: float = 0.0
    event_tolerance: float = 0.0
    rhs_calls: int = 0
    event_calls: int = 0
    mode_switches: int = 0
    restarts: int = 0
    min_step: float = math.inf
    max_step: float = 0.0
    bearing_events: list = field(default_factory=list)


def _slip_model_name(code: int) -> str:
    for name in dir(K):
        if name.startswith("SLIP_") and getattr(K, name) == code:
            return name[len("SLIP_"):].lower()
    return str(code)


def check_adaptive_support(compiled: CompiledLine) -> None:
    """Raise :class:`LineDefinitionError` for features the adaptive integrator does not run."""
    names = compiled.roller_names
    for i, code in enumerate(compiled.ri[:, K.RI_SLIP_MODEL]):
        if code in _SUPPORTED_CODES:
            continue
        model = _slip_model_name(int(code))
        why = ("its slip is a tension projection applied after each fixed step (the paper's method), "
               "not a continuous-time mode with a switching surface to locate"
               if code in (K.SLIP_WHITWORTH, K.SLIP_SFDR) else
               "its switching rules are not mirrored by the adaptive integrator yet")
        raise LineDefinitionError(
            names[i], "slip model",
            f"'{model}' is not supported by simulate_adaptive ({why}); the adaptive integrator supports "
            f"{list(ADAPTIVE_SLIP_MODELS)}; use simulate() for '{model}', or 'stick_slip' (docs/integrators.md)",
            model,
        )
    variable = np.nonzero(compiled.ri[:, K.RI_VARIABLE_COF] == 1)[0]
    if len(variable):
        raise LineDefinitionError(
            names[int(variable[0])], "adaptive",
            "a capstan limit that moves with the state (air entrainment, slip-speed dependent COF) is not "
            "supported by simulate_adaptive: the kernel updates it once per step and re-projects the tensions "
            "onto it, a per-step method; its flux solve holds the limit constant, so there is no continuous-time "
            "model to locate switches in; use simulate() (docs/integrators.md)",
        )


def discontinuity_times(compiled: CompiledLine, duration: float) -> list[float]:
    """Times in (0, duration) where the right-hand side jumps or kinks in time: the
    profile's corners (their parabola ends when rounded) and disturbance window edges."""
    times = set()
    rounding = float(compiled.gp[K.GP_ROUNDING])
    for knot in compiled.knot_t:
        if rounding > 0.0:
            times.update((knot - 0.5 * rounding, knot + 0.5 * rounding))
        else:
            times.add(float(knot))
    for d in range(compiled.df.shape[0]):
        times.update((float(compiled.df[d, K.DF_START]), float(compiled.df[d, K.DF_END])))
    for i in np.nonzero(compiled.ri[:, K.RI_BAND_BRAKE] == 1)[0]:
        times.update((float(compiled.rp[i, K.RP_BRAKE_START]), float(compiled.rp[i, K.RP_BRAKE_END])))
    return sorted(t for t in times if 0.0 < t < duration)


def simulate_adaptive(line: Line, scenario: Scenario, *, rtol: float = 1e-8, atol: float | np.ndarray = 1e-9,
                      event_tolerance: float = 1e-9, method: str = "DOP853",
                      max_step: float = math.inf,
                      progress: Callable[[float, float], None] | None = None) -> Result:
    """Simulate ``scenario`` on ``line`` with an adaptive integrator that locates every
    mode switch (stick/slip, bearing stiction) to ``event_tolerance`` and restarts there.

    Parameters
    ----------
    line : Line
    scenario : Scenario
        ``dt`` is ignored; samples are taken every ``output_interval`` (default
        ``duration / 2000``) from the solver's dense output.
    rtol, atol : float
        scipy's error tolerances per step (``atol`` may be an array over the states).
    event_tolerance : float
        Width [s] to which each switch time is bracketed; the switch is applied at the
        bracket's right end. The located time also carries the dense output's error
        divided by the switching function's rate (docs/integrators.md).
    method : str
        A scipy ``solve_ivp`` method: ``"DOP853"`` (default), ``"RK45"``, ``"RK23"``,
        ``"Radau"``, ``"BDF"`` or ``"LSODA"``.
    max_step : float
        Largest step [s]. A switching function that crosses zero and back within one
        step is missed; a finite ``max_step`` bounds that risk.
    progress : callable, optional
        ``progress(simulated_time, duration)`` [s, s] along the run, after accepted steps,
        at most every :data:`webline.progress.REPORT_INTERVAL` of wall time (as the
        fixed-step engine's display is polled).

    Returns
    -------
    Result
        As :func:`webline.simulate`; ``statistics`` is an :class:`AdaptiveStatistics`
        and the slip events carry their located times.

    Raises
    ------
    LineDefinitionError
        For a slip model or feature it does not run (``whitworth``, ``sfdr``: see
        docs/integrators.md) or bad tolerances.
    SimulationError
        When the integration fails (the fixed-step checks: NaN, runaway,
        empty roll, dancer stop; or the solver's own failure; or a run whose time no
        longer advances: switches that accumulate, or a switching function that keeps
        re-triggering without a switch, the message naming the roller and the
        function, or accepted steps that stay below ``STEP_FLOOR`` of the run);
        ``error.partial`` holds the result so far.
    """
    if method not in _METHODS:
        raise LineDefinitionError("simulate_adaptive", "method", f"must be one of {sorted(_METHODS)}", method)
    for name, value in (("rtol", rtol), ("event_tolerance", event_tolerance)):
        if not (math.isfinite(value) and value > 0):
            raise LineDefinitionError("simulate_adaptive", name, "must be a positive number", value)
    compiled = compile_line(line, scenario)
    check_adaptive_support(compiled)
    run = _AdaptiveRun(compiled, rtol, atol, event_tolerance, _METHODS[method], max_step)
    start = wallclock.perf_counter()
    duration = scenario.duration
    interval = scenario.output_interval or duration / 2000.0
    n_grid = int(math.floor(duration / interval + 1e-9))
    sample_times = np.arange(n_grid + 1) * interval
    if sample_times[-1] < duration * (1 - 1e-12):
        sample_times = np.append(sample_times, duration)
    n_rows = len(sample_times)
    n_r, n_s = compiled.ri.shape[0], compiled.si.shape[0]
    out_y = np.zeros((n_rows + 1, run.n_y))  # one spare row for the state at a failure
    out_roller = np.zeros((n_rows + 1, n_r, K.N_RO))
    out_span = np.zeros((n_rows + 1, n_s, K.N_SO))
    row = 0
    stats = AdaptiveStatistics(steps=0, dt=0.0, wall_time=0.0, method=method, rtol=rtol,
                               atol=float(np.max(atol)), event_tolerance=event_tolerance)

    def save(s, y):
        nonlocal row
        run.outputs(s, y)
        out_y[row] = y
        out_roller[row] = run.ro
        out_span[row] = run.so
        row += 1

    def result(times_written):
        events = np.array(run.events, dtype=float).reshape(-1, 4)
        stats.slip_events = run.event_count
        stats.rhs_calls, stats.event_calls, stats.mode_switches = run.rhs_calls, run.event_calls, run.mode_switches
        stats.bearing_events = list(run.bearing_events)
        stats.wall_time = wallclock.perf_counter() - start
        stats.dt = duration / stats.steps if stats.steps else 0.0
        return Result(compiled=compiled, time=times_written, states=out_y[:len(times_written)],
                      roller_outputs=out_roller[:len(times_written)], span_outputs=out_span[:len(times_written)],
                      statistics=stats, events=events)

    def fail(t, y, message, element):
        nonlocal row
        times = list(sample_times[:row])
        save(t, y)
        times.append(t)
        partial = result(np.array(times))
        stats.status = "failed"
        stats.message = f"simulation stopped at t = {t:.6g} s at '{element}': {message}"
        raise SimulationError(stats.message, time=t, element=element, partial=partial)

    # -- progress along the run (webline.progress.throttled) --
    if progress is not None:
        from .progress import throttled

        progress = throttled(progress)
    # --
    breaks = discontinuity_times(compiled, duration) + [duration]
    step_floor = STEP_FLOOR * duration
    short_steps = 0  # accepted steps in a row below step_floor
    t = 0.0
    y = compiled.y0.copy()
    try:
        run.resolve(t, y, strict=False)
        h_last = None
        while t < duration:
            seg_end = next(b for b in breaks if b > t)
            run.t_left = np.nextafter(seg_end, -math.inf) if seg_end < duration else math.inf
            first = None if h_last is None else min(h_last, seg_end - t)
            solver = run.solver_class(run.fun, t, y, seg_end, rtol=rtol, atol=atol, max_step=max_step,
                                      first_step=first)
            stats.restarts += 1
            run.evaluate(t, y)  # the switching functions at the segment's start
            g_old = run.g.copy()
            # a function on its surface (within the slack resolve() allows) switches as soon
            # as it turns positive
            g_old[g_old > 0.0] = 0.0
            while True:
                message = solver.step()
                if solver.status == "failed":
                    fail(solver.t, solver.y, f"the {method} solver failed ({message}); try a looser rtol, "
                         "or method='Radau' if the line is stiff", "line")
                t_old, t_new = solver.t_old, solver.t
                h = t_new - t_old
                stats.steps += 1
                stats.min_step, stats.max_step = min(stats.min_step, h), max(stats.max_step, h)
                h_last = h
                if progress is not None:  # t_old: reached for good (an event in this step may end it sooner)
                    progress(t_old, duration)
                short_steps = short_steps + 1 if h < step_floor else 0
                if short_steps >= STALL_STEPS:
                    fail(t_new, solver.y, f"time no longer advances: {STALL_STEPS} accepted {method} steps in a row "
                         f"shorter than {step_floor:.3g} s ({STEP_FLOOR:g} of the run; the last {h:.3g} s) with no "
                         "switch located: the right-hand side changes abruptly here without a switching function "
                         "(try method='Radau', looser tolerances, or simulate())"
                         + (f"; max_step = {max_step:g} s alone forces this" if max_step < step_floor else ""), "line")
                status, element = run.evaluate(t_new, solver.y)
                # a function that starts a segment at exactly zero (a state left on a
                # switching surface) switches as soon as it turns positive
                triggered = np.nonzero(((g_old < 0.0) & (run.g >= 0.0)) | ((g_old == 0.0) & (run.g > 0.0)))[0]
                dense = None
                if len(triggered) or (row < n_rows and sample_times[row] < t_new):
                    dense = solver.dense_output()
                if len(triggered):
                    t_event, first = min((run.locate(dense, t_old, t_new, g_old[slot], slot), int(slot))
                                         for slot in triggered)
                    y_event = dense(t_event)
                    run.evaluate(t_event, y_event)
                    slots = [slot for slot in triggered if run.g[slot] >= 0.0]
                    while row < n_rows and sample_times[row] < t_event:
                        save(sample_times[row], dense(sample_times[row]))
                    t, y = t_event, y_event.copy()
                    run.take_event(t, y, slots, first)
                    break
                if status != K.STATUS_OK:
                    element_name = _failure_element(compiled, int(status), int(element))
                    while row < n_rows and sample_times[row] < t_new:
                        save(sample_times[row], dense(sample_times[row]))
                    fail(t_new, solver.y, f"{failure_reason(compiled, int(status), int(element))}; tighten rtol or check this element's "
                         "parameters", element_name)
                last = solver.status == "finished" and seg_end >= duration
                while row < n_rows and (sample_times[row] < t_new or (last and sample_times[row] <= t_new)):
                    save(sample_times[row], dense(sample_times[row]) if dense is not None else solver.y)
                g_old = run.g.copy()
                if solver.status == "finished":
                    t, y = seg_end, solver.y.copy()
                    run.t_left = math.inf
                    if t < duration:
                        # the decisions at a break see the right-hand side after it (the
                        # segment just ended on its left limit)
                        run.resolve(t, y, strict=True)
                    break
            run.rhs_calls += solver.nfev
    except _Stall as stall:
        fail(stall.t, y, f"{stall.message}; the model cannot continue through this; use simulate() (one "
             "switch decision per step)", stall.roller)
    while row < n_rows:  # a sample exactly at the end of the run
        save(sample_times[row], y)
    return result(sample_times)
