"""Run a scenario on a line: the one call most users make."""

from __future__ import annotations

import math
import time as wallclock

import numpy as np

from .compile import CompiledLine, compile_line
from .errors import LineDefinitionError, SimulationError
from .guards import check_run_size, run_memory
from .kernel import layout as K
from .kernel.integrate import integrate_rk4
from .line import Line
from .result import Result, RunStatistics
from .run_warnings import reversal_warnings
from .scenario import Scenario
from .stability import estimate_stable_step

#: Longest fixed-step run accepted (about an hour of compute at the engine's speed).
MAX_STEPS = 5_000_000_000

#: Slip events kept in a result; later ones are counted in ``statistics.slip_events``.
MAX_SLIP_EVENTS = 100_000

_FAILURES = {
    K.STATUS_NOT_FINITE: "a state became NaN or infinite",
    K.STATUS_RUNAWAY_TENSION: "the tension ran away (strain above 5 %)",
    K.STATUS_RUNAWAY_SPEED: "the speed ran away (ten times the top line speed)",
    K.STATUS_SLACK: "the tension went negative: the web would go slack, which this model does not represent",
    K.STATUS_CORE_REACHED: "the unwind roll ran down to its core",
    K.STATUS_DANCER_STOP: "the dancer arm reached its mechanical stop (angle_limit)",
}


def choose_step(compiled: CompiledLine) -> tuple[float, float]:
    """The run's step and the estimated stability limit; rejects a step above it."""
    estimate = estimate_stable_step(compiled)
    dt = compiled.scenario.dt
    if dt is None:
        return estimate.default_dt, estimate.max_dt
    if dt > estimate.max_dt:
        raise LineDefinitionError(
            "scenario", "dt",
            f"is above the estimated RK4 stability limit of {estimate.max_dt:.3g} s for this line "
            f"(fastest mode {estimate.fastest_mode:.3g} rad/s); use dt <= {estimate.default_dt:.3g} s",
            dt,
        )
    return dt, estimate.max_dt


def _failure_element(compiled: CompiledLine, status: int, index: int) -> str:
    if status == K.STATUS_NOT_FINITE:
        return compiled.state_names[index][0]
    if status in (K.STATUS_RUNAWAY_TENSION, K.STATUS_SLACK):
        return compiled.span_names[index]
    return compiled.roller_names[index]


def step_plan(scenario: Scenario, dt: float) -> tuple[int, int]:
    """Steps of ``dt`` to cover the scenario, and steps between saved samples (default
    interval ``max(dt, duration / 2000)``); rejects a run needing more than MAX_STEPS."""
    n_steps = max(1, int(math.ceil(scenario.duration / dt - 1e-9)))
    if n_steps > MAX_STEPS:
        raise LineDefinitionError(
            "scenario", "dt",
            f"would need {n_steps:.3g} steps of {dt:.3g} s for {scenario.duration:g} s (at most "
            f"{MAX_STEPS:.0e}): the line is too stiff for a fixed step; a 'regularized' slip model is "
            "the usual cause (raise regularized_speed, or use simulate_adaptive with an implicit method)",
            dt,
        )
    interval = scenario.output_interval or max(dt, scenario.duration / 2000.0)
    return n_steps, max(1, int(round(interval / dt)))


def failure_message(compiled: CompiledLine, status: int, step: int, element_index: int, dt: float,
                    max_dt: float | None) -> str:
    """What went wrong, when, where, and what to try: the message of a failed run."""
    element = _failure_element(compiled, status, element_index)
    t_fail = step * dt
    step_hint = f"try a smaller step, e.g. dt = {dt / 4:.3g} s"
    if max_dt is not None:
        step_hint += f" (estimated stability limit {max_dt:.3g} s)"
    if status in (K.STATUS_NOT_FINITE, K.STATUS_RUNAWAY_TENSION, K.STATUS_RUNAWAY_SPEED):
        hint = f"{step_hint}, or check this element's parameters"
    else:
        hint = (f"check the controller set points, the profile and this element's parameters; "
                f"if the run oscillated before failing, {step_hint}")
    return f"simulation stopped at t = {t_fail:.6g} s at '{element}': {_FAILURES[status]}; {hint}"


def simulate(line: Line, scenario: Scenario, *, check_stability: bool = True,
             max_memory: float | None = None) -> Result:
    """Simulate ``scenario`` on ``line`` with the compiled fixed-step RK4 engine.

    Parameters
    ----------
    line : Line
    scenario : Scenario
    check_stability : bool
        Estimate the stable step (used as the default dt, and to reject a given dt
        above the limit). Turn off only to study instability on purpose.
    max_memory : float, optional
        Largest memory the saved samples may take [bytes] (default
        :data:`webline.guards.MAX_RUN_MEMORY`); a larger run is refused before it allocates.

    Returns
    -------
    Result

    Raises
    ------
    LineDefinitionError
        For inconsistent inputs, including a dt above the stability limit.
    SimulationError
        When the integration fails; the message names the time, the element and a
        step to try, and ``error.partial`` holds the result up to the failure.
    """
    compiled = compile_line(line, scenario)
    per_row = run_memory(1, compiled.y0.shape[0], compiled.ri.shape[0], compiled.si.shape[0], K.N_RO, K.N_SO)
    if scenario.dt is not None:  # the size is known already: refuse before the stability estimate loads the engine
        check_run_size(scenario, *step_plan(scenario, scenario.dt), scenario.dt, per_row, max_memory=max_memory)
    if check_stability:
        dt, max_dt = choose_step(compiled)
    else:
        dt, max_dt = scenario.dt, None
        if dt is None:
            raise LineDefinitionError("scenario", "dt", "must be given when check_stability=False")
    n_steps, save_every = step_plan(scenario, dt)
    n_rows = n_steps // save_every + 2
    n_r, n_s, n_y = compiled.ri.shape[0], compiled.si.shape[0], compiled.y0.shape[0]
    check_run_size(scenario, n_steps, save_every, dt, per_row, max_memory=max_memory)
    out_t = np.zeros(n_rows)
    out_y = np.zeros((n_rows, n_y))
    out_roller = np.zeros((n_rows, n_r, K.N_RO))
    out_span = np.zeros((n_rows, n_s, K.N_SO))

    events = np.zeros((MAX_SLIP_EVENTS, 4))
    event_count = np.zeros(1, dtype=np.int64)
    start = wallclock.perf_counter()
    status, failed_step, element_index, rows = integrate_rk4(
        compiled.y0, 0.0, dt, n_steps, save_every, *compiled.kernel_args(),
        out_t, out_y, out_roller, out_span, events, event_count,
    )
    wall = wallclock.perf_counter() - start
    stats = RunStatistics(steps=int(failed_step), dt=dt, wall_time=wall, max_stable_dt=max_dt)
    stats.slip_events = int(event_count[0])
    result = Result(
        compiled=compiled, time=out_t[:rows], states=out_y[:rows],
        roller_outputs=out_roller[:rows], span_outputs=out_span[:rows], statistics=stats,
        events=events[: min(int(event_count[0]), MAX_SLIP_EVENTS)],
    )
    stats.warnings = reversal_warnings(result)
    if status != K.STATUS_OK:
        element = _failure_element(compiled, int(status), int(element_index))
        t_fail = failed_step * dt
        stats.status = "failed"
        stats.message = failure_message(compiled, int(status), int(failed_step), int(element_index), dt, max_dt)
        raise SimulationError(stats.message, time=t_fail, element=element, partial=result)
    return result
