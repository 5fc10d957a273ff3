"""Run a scenario on a line: the one call most users make."""

from __future__ import annotations

import dataclasses
import math
import time as wallclock
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .compile import CompiledLine, compile_line
from .errors import LineDefinitionError, SimulationError
from .guards import check_run_size, run_memory
from .kernel import layout as K
from .line import Line
from .result import Result, RunStatistics
from .preparation import CompileTimer, Preparation, adaptive_kernels
from .run_warnings import reversal_warnings
from .scenario import Scenario
from .run_failures import FAILURES as _FAILURES, MAX_SLIP_EVENTS, failure_element as _failure_element, failure_message
from .solvers import RK4, Adaptive
from . import compile_ahead, stability
from .stability import StepAccuracyWarning, estimate_accuracy_step, estimate_stable_step

#: Longest fixed-step run accepted (about an hour of compute at the engine's speed).
MAX_STEPS = 5_000_000_000

@dataclass(frozen=True)
class StepPlan:
    """The run's step and the limits it was chosen against.

    Attributes
    ----------
    dt : float
        The step [s] (the sample grid; the whole run's step unless ``substeps > 1``).
    max_stable_dt : float
        Estimated RK4 stability limit [s] (:func:`webline.stability.estimate_stable_step`).
    accuracy_dt : float or None
        Accuracy limit of the Whitworth and SFDR models [s]
        (:func:`webline.stability.estimate_accuracy_step`); None without such rollers.
    substeps : int
        Steps of ``dt / substeps`` taken for each step that starts with a Whitworth or
        SFDR roller slipping and turning (physics-notes 8); 1: ``dt`` throughout.
    substeps_held : int
        The same while every such slipping roller is held at rest by stiction.
    limit : str
        What set the step: ``"stability"`` (the stability limit, for the whole run),
        ``"accuracy"`` (the stability limit, and the accuracy limit while a Whitworth
        or SFDR roller slips), or ``"given"`` (the scenario's dt).
    warning : str or None
        Why a given dt makes the result depend on the step (above the accuracy limit);
        the run's statistics list it with its other warnings.
    """

    dt: float
    max_stable_dt: float
    accuracy_dt: float | None = None
    substeps: int = 1
    substeps_held: int = 1
    limit: str = "stability"
    warning: str | None = None

    @property
    def slip_dt(self) -> float:
        """The step taken while a Whitworth or SFDR roller slips and turns [s]."""
        return self.dt / self.substeps

    @property
    def held_slip_dt(self) -> float:
        """The step taken while the slipping Whitworth or SFDR rollers are held at rest [s]."""
        return self.dt / self.substeps_held


def plan_step(compiled: CompiledLine, *, stacklevel: int = 3) -> StepPlan:
    """Choose the run's step: the scenario's dt, else the default below the RK4 stability
    limit, with the accuracy limit of the projected models while one of their rollers slips.

    A given dt above the stability limit is an error; above the accuracy limit a
    :class:`~webline.stability.StepAccuracyWarning` (the result then depends on dt, which
    a user may want to study).

    Parameters
    ----------
    compiled : CompiledLine
        The line and scenario compiled (:func:`webline.compile.compile_line`); its
        scenario's ``dt`` is the given step, None for the planned one.
    stacklevel : int
        Where the accuracy warning points (``warnings.warn``'s): 3, the caller of the
        function that called this one.

    Returns
    -------
    StepPlan
    """
    estimate = estimate_stable_step(compiled)
    accuracy = estimate_accuracy_step(compiled)
    accuracy_dt = accuracy.max_dt if accuracy is not None else None
    dt = compiled.scenario.dt
    if dt is None:
        dt = estimate.default_dt
        if accuracy_dt is not None and accuracy_dt < dt:
            substeps = int(math.ceil(dt / accuracy_dt * (1.0 - 1e-12)))
            held = int(math.ceil(dt / accuracy.held_dt * (1.0 - 1e-12)))
            return StepPlan(dt, estimate.max_dt, accuracy_dt, substeps, held, "accuracy")
        return StepPlan(dt, estimate.max_dt, accuracy_dt)
    if dt > estimate.max_dt:
        raise LineDefinitionError(
            "scenario", "dt",
            f"is above the estimated RK4 stability limit of {estimate.max_dt:.3g} s for this line "
            f"(fastest mode {estimate.fastest_mode:.3g} rad/s); use dt <= {estimate.default_dt:.3g} s",
            dt,
        )
    warning = None
    if accuracy_dt is not None and dt > accuracy_dt:
        roller = compiled.roller_names[accuracy.roller]
        warning = (
            f"scenario dt = {dt:.3g} s is above the accuracy limit {accuracy_dt:.3g} s of the "
            f"{_model_name(compiled, accuracy.roller)} model at '{roller}': while it slips, one step moves its "
            f"spans' tension by up to {100 * stability.ACCURACY_TENSION_FRACTION * dt / accuracy_dt:.3g} % (physics-notes 8), "
            "so the result depends on dt; leave dt out for a converged run")
        warnings.warn(warning, StepAccuracyWarning, stacklevel=stacklevel)
    return StepPlan(dt, estimate.max_dt, accuracy_dt, 1, 1, "given", warning)


def _model_name(compiled: CompiledLine, index: int) -> str:
    return "Whitworth" if compiled.ri[index, K.RI_SLIP_MODEL] == K.SLIP_WHITWORTH else "SFDR"


def choose_step(compiled: CompiledLine) -> tuple[float, float]:
    """The run's fixed step and the estimated stability limit, for engines that take one
    step throughout (the sweep): :func:`plan_step`'s step while a Whitworth or SFDR
    roller slips, so that their results are converged there too.

    Parameters
    ----------
    compiled : CompiledLine
        The line and scenario compiled (:func:`webline.compile.compile_line`).

    Returns
    -------
    (float, float)
        The step and the stability limit [s].
    """
    plan = plan_step(compiled)
    return plan.slip_dt, plan.max_stable_dt


def step_plan(scenario: Scenario, dt: float) -> tuple[int, int]:
    """Steps of ``dt`` to cover the scenario, and steps between saved samples (default
    interval ``max(dt, duration / 2000)``); rejects a run needing more than MAX_STEPS.

    Parameters
    ----------
    scenario : Scenario
        Its ``duration`` and ``output_interval``.
    dt : float
        The step [s].

    Returns
    -------
    (int, int)
        The number of steps and the steps between saved samples.
    """
    n_steps = max(1, int(math.ceil(scenario.duration / dt - 1e-9)))
    if n_steps > MAX_STEPS:
        raise LineDefinitionError(
            "scenario", "dt",
            f"would need {n_steps:.3g} steps of {dt:.3g} s for {scenario.duration:g} s (at most "
            f"{MAX_STEPS:.0e}): the line is too stiff for a fixed step; a 'regularized' slip model is "
            "the usual cause (raise regularized_speed, or use solver=Adaptive(method='Radau'))",
            dt,
        )
    interval = scenario.output_interval or max(dt, scenario.duration / 2000.0)
    return n_steps, max(1, int(round(interval / dt)))


def simulated_time(out_t: np.ndarray) -> float:
    """The latest sample time the running engine has written to ``out_t`` [s].

    The engine writes its samples in order into the zero-filled ``out_t`` (row 0 is the
    start), so the rows written are those before the first zero after row 0; a binary
    search finds it without the engine counting anything for a reader (a progress bar
    polling from another thread while the compiled call runs).

    Parameters
    ----------
    out_t : ndarray
        The engine's sample times, zero where not yet written.

    Returns
    -------
    float
    """
    low, high = 0, out_t.shape[0] - 1  # out_t[low] written (or the start); find the last written row
    if high <= 0:
        return float(out_t[0]) if out_t.shape[0] else 0.0
    t0 = out_t[0]
    while low < high:
        middle = (low + high + 1) // 2
        if out_t[middle] > t0:
            low = middle
        else:
            high = middle - 1
    return float(out_t[low])


def simulate(line: Line, scenario: Scenario, solver: RK4 | Adaptive | None = None, *, throw: bool = True,
             max_memory: float | None = None, on_stage: Callable[[str], None] | None = None,
             progress: Callable[[float, float], None] | None = None, check_stability: bool | None = None) -> Result:
    """Simulate ``scenario`` on ``line`` with ``solver``.

    Parameters
    ----------
    line : Line
        The machine.
    scenario : Scenario
        How it is run: profile, controllers, disturbances, duration, samples
        (:class:`webline.Scenario`).
    solver : RK4 or Adaptive, optional
        The numerics (:mod:`webline.solvers`). Default :class:`~webline.solvers.RK4`
        with the scenario's dt if it gives one, else the planned step: converged
        answers for the shipped slip models (:func:`plan_step`).
    throw : bool
        True (default): a failed integration raises :class:`SimulationError`. False:
        the result up to the failure is returned, with ``statistics.status`` =
        ``"failed"`` and the message in ``statistics.message`` (inputs that are wrong
        still raise :class:`LineDefinitionError`).
    max_memory : float, optional
        Largest memory the saved samples may take [bytes] (default
        :data:`webline.guards.MAX_RUN_MEMORY`); a larger run is refused before it
        allocates. (RK4 only.)
    on_stage : callable, optional
        Told what the run does next: ``"compiling"`` (numba compiles a kernel this line
        needs: once, then it is cached on disk), ``"loading"`` (from that cache),
        ``"compiling or loading"`` (the cache could not be inspected), ``"running"``
        (the timed engine call). The ``webline`` command's progress display says it.
    progress : callable, optional
        ``progress(simulated_time, duration)`` [s, s], called from the calling thread
        about every 0.1 s while the RK4 engine runs (the engine then runs in a helper
        thread; it writes nothing extra: the time is read from its saved samples,
        :func:`simulated_time`), and once at the end. The adaptive solver calls it at
        the start and at the end only.
    check_stability : bool, optional
        Deprecated spelling of ``RK4(check_stability=...)``.

    Returns
    -------
    Result
        The time series; ``result.statistics`` (:class:`webline.result.RunStatistics`)
        carries ``status``, ``message``, ``solver``, ``steps``, ``rhs_calls``,
        ``slip_events``, ``step_limit``, and the times apart: ``wall_time`` the engine's
        integration alone, ``compile_time`` what numba spent compiling kernels for this
        run, ``load_time`` what loading them from its disk cache took.

    Raises
    ------
    LineDefinitionError
        For inconsistent inputs, including a dt above the stability limit.
    StepAccuracyWarning
        (a warning) For a given dt above the accuracy limit of a Whitworth or SFDR roller.
    SimulationError
        When the integration fails and ``throw`` is True; the message names the time,
        the element and what to try, and ``error.partial`` holds the result up to the
        failure.
    """
    if solver is None:
        solver = RK4(check_stability=True if check_stability is None else check_stability)
    elif check_stability is not None:
        raise LineDefinitionError("simulate", "check_stability", "give it in the solver: RK4(check_stability=...)",
                                  check_stability)
    if isinstance(solver, Adaptive):
        run = _run_adaptive
    elif isinstance(solver, RK4):
        run = _run_rk4
    else:
        raise LineDefinitionError("simulate", "solver", "must be webline.solvers.RK4(...) or Adaptive(...)",
                                  type(solver).__name__)
    from . import progress as displays  # counting displays of calibrations and experiments (progress.counting_runs)

    def told(stage: str) -> None:
        displays.stage(stage)
        if on_stage is not None:
            on_stage(stage)

    try:
        return run(line, scenario, solver, max_memory=max_memory, on_stage=told, progress=progress)
    except SimulationError as error:
        if throw or error.partial is None:
            raise
        return error.partial
    finally:
        displays.run_finished()


def _run_rk4(line: Line, scenario: Scenario, solver: RK4, *, max_memory, on_stage, progress) -> Result:
    if solver.dt is not None and solver.dt != scenario.dt:
        scenario = dataclasses.replace(scenario, dt=solver.dt)
    check_stability = solver.check_stability
    compiled = compile_line(line, scenario)
    per_row = run_memory(1, compiled.y0.shape[0], compiled.ri.shape[0], compiled.si.shape[0], K.N_RO, K.N_SO)
    if scenario.dt is not None:  # the size is known already: refuse before the stability estimate loads the engine
        check_run_size(scenario, *step_plan(scenario, scenario.dt), scenario.dt, per_row, max_memory=max_memory)
    from .kernel.generated import kernel_parts
    from .kernel.integrate import rk4_engine  # numba: imported after the size guards' quick refusals

    preparation = Preparation(on_stage)
    ahead, generating = None, 0.0
    if check_stability and scenario.dt is not None:
        # the generated loop compiled in a second process while this one compiles the
        # stability estimate's right-hand side and the outputs (webline.compile_ahead)
        ahead, generating = compile_ahead.start_for_run(compiled, scenario.dt, *step_plan(scenario, scenario.dt))
    try:
        if check_stability:
            from .kernel.rhs import line_rhs

            preparation.make_ready(line_rhs, stability.rhs_arguments(compiled, compiled.y0))
            plan = plan_step(compiled, stacklevel=4)  # the warning points at simulate's caller
            dt, max_dt = plan.dt, plan.max_stable_dt
        else:
            dt, max_dt = scenario.dt, None
            if dt is None:
                raise LineDefinitionError("scenario", "dt", "must be given when check_stability=False")
            plan = StepPlan(dt, math.nan, None, 1, 1, "given")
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
        fine_steps = np.zeros(1, dtype=np.int64)
        started = wallclock.perf_counter()
        kernel, arguments = rk4_engine(  # the call integrate_rk4 makes, generating the topology's kernel if it has one
            compiled.y0, 0.0, dt, n_steps, save_every, *compiled.kernel_args(),
            out_t, out_y, out_roller, out_span, events, event_count, plan.substeps, plan.substeps_held, fine_steps,
        )
        generating += wallclock.perf_counter() - started
        if ahead is not None and ahead.kernel is kernel:
            ahead.finish(preparation)
        # a generated kernel in two compiled parts (a line without slip models) is a plain
        # function calling them: each made ready; any other kernel is one compiled function
        for dispatcher, part_arguments in kernel_parts(kernel, arguments) or [(kernel, arguments)]:
            preparation.make_ready(dispatcher, part_arguments, generating)
            generating = 0.0
    finally:
        if ahead is not None:
            ahead.stop()
    if on_stage is not None:
        on_stage("running")
    start = wallclock.perf_counter()
    if progress is None:
        status, failed_step, element_index, rows = kernel(*arguments)
    else:
        from .signals import polled

        status, failed_step, element_index, rows = polled(
            kernel, arguments, lambda: progress(simulated_time(out_t), scenario.duration))
    wall = wallclock.perf_counter() - start
    steps = int(failed_step)
    stats = RunStatistics(steps=steps, dt=dt, wall_time=wall, compile_time=preparation.compile_time,
                          load_time=preparation.load_time, max_stable_dt=max_dt,
                          step_limit=plan.limit, accuracy_dt=plan.accuracy_dt, slip_dt=plan.slip_dt,
                          held_slip_dt=plan.held_slip_dt, slip_steps=int(fine_steps[0]), solver=solver.name,
                          rhs_calls=_rk4_stages(steps, int(fine_steps[0]), plan))
    stats.slip_events = int(event_count[0])
    result = Result(
        compiled=compiled, time=out_t[:rows], states=out_y[:rows],
        roller_outputs=out_roller[:rows], span_outputs=out_span[:rows], statistics=stats,
        events=events[: min(int(event_count[0]), MAX_SLIP_EVENTS)],
    )
    stats.warnings = ([plan.warning] if plan.warning else []) + reversal_warnings(result)
    if progress is not None:
        progress(float(result.time[-1]) if rows else 0.0, scenario.duration)
    if status != K.STATUS_OK:
        element = _failure_element(compiled, int(status), int(element_index))
        t_fail = failed_step * dt
        stats.status = "failed"
        stats.message = failure_message(compiled, int(status), int(failed_step), int(element_index), dt, max_dt)
        raise SimulationError(stats.message, time=t_fail, element=element, partial=result)
    return result


def _rk4_stages(steps: int, fine_steps: int, plan: StepPlan) -> int | None:
    """Right-hand side evaluations of the RK4 engine, at least: 4 per step taken (a
    sub-step counting as a step), the first stage at the start and the last state's
    (kernel/integrate.py ``general_step``). A step's first stage evaluated again after
    a mode switch is not counted (the engine counts nothing for speed). None when
    sub-steps of two sizes make the number of steps they replaced unknown."""
    if fine_steps == 0:
        return 4 * steps + 2
    if plan.substeps == plan.substeps_held:
        return 4 * (steps - fine_steps // plan.substeps + fine_steps) + 2
    return None


def _run_adaptive(line: Line, scenario: Scenario, solver: Adaptive, *, max_memory, on_stage, progress) -> Result:
    """The adaptive driver (:func:`webline.adaptive.simulate_adaptive`), with its kernels made
    ready before it and any compile it still does on first call taken out of its wall time."""
    from . import adaptive

    compiled = compile_line(line, scenario)
    adaptive.check_adaptive_support(compiled)
    preparation = Preparation(on_stage)
    for kernel, arguments in adaptive_kernels(compiled):
        preparation.make_ready(kernel, arguments)
    if on_stage is not None:
        on_stage("running")
    if progress is not None:
        progress(0.0, scenario.duration)
    try:
        with CompileTimer() as compiling:
            result = adaptive.simulate_adaptive(line, scenario, rtol=solver.rtol, atol=solver.atol,
                                                event_tolerance=solver.event_tolerance, method=solver.method,
                                                max_step=solver.max_step, progress=progress)
    except SimulationError as error:
        if error.partial is not None:
            _adaptive_times(error.partial.statistics, preparation, compiling.seconds, solver)
        raise
    _adaptive_times(result.statistics, preparation, compiling.seconds, solver)
    if progress is not None:
        progress(float(result.time[-1]), scenario.duration)
    return result


def _adaptive_times(stats, preparation: Preparation, compiled_inside: float, solver: Adaptive) -> None:
    stats.compile_time = preparation.compile_time + compiled_inside
    stats.load_time = preparation.load_time
    stats.wall_time = max(0.0, stats.wall_time - compiled_inside)
    stats.solver = solver.name


def simulate_adaptive(line: Line, scenario: Scenario, *, rtol: float = 1e-8, atol: float | np.ndarray = 1e-9,
                      event_tolerance: float = 1e-9, method: str = "DOP853", max_step: float = math.inf) -> Result:
    """Deprecated: ``simulate(line, scenario, Adaptive(rtol=..., atol=..., ...))``.

    Parameters
    ----------
    line : Line
        The machine.
    scenario : Scenario
        How it is run.
    rtol : float
        :class:`webline.solvers.Adaptive` ``rtol``.
    atol : float or array_like
        :class:`webline.solvers.Adaptive` ``atol``.
    event_tolerance : float
        :class:`webline.solvers.Adaptive` ``event_tolerance`` [s].
    method : str
        :class:`webline.solvers.Adaptive` ``method``.
    max_step : float
        :class:`webline.solvers.Adaptive` ``max_step`` [s].

    Returns
    -------
    Result
        As :func:`simulate`.
    """
    warnings.warn("simulate_adaptive(line, scenario, rtol=...) is deprecated; use "
                  "simulate(line, scenario, Adaptive(rtol=...)) (webline.solvers)", DeprecationWarning, stacklevel=2)
    return simulate(line, scenario, Adaptive(rtol=rtol, atol=atol, event_tolerance=event_tolerance, method=method,
                                             max_step=max_step))
