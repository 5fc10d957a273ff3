"""What a failed run says: the engine's status codes in words, the element that failed, and
what to try. Shared by the fixed-step driver (:mod:`webline.simulate`), the adaptive one
(:mod:`webline.adaptive`) and the sweep engine, below all three.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .kernel import layout as K

if TYPE_CHECKING:
    from .compile import CompiledLine

#: Slip events kept in a result; later ones are counted in ``statistics.slip_events``.
MAX_SLIP_EVENTS = 100_000

FAILURES = {
    K.STATUS_NOT_FINITE: "a state became NaN or infinite",
    K.STATUS_RUNAWAY_TENSION: "the tension ran away (strain above 5 %)",
    K.STATUS_RUNAWAY_SPEED: "the speed ran away (ten times the top line speed)",
    K.STATUS_CORE_REACHED: "the unwind roll ran down to its core",
    K.STATUS_DANCER_STOP: "the dancer arm reached its mechanical stop (angle_limit)",
}
#: A linear dancer's carriage at its stop (the same status, named for the kind: kinds/linear_dancer.py).
CARRIAGE_STOP = "the linear dancer's carriage reached a stop of its guide (travel_min or travel_max)"


def failure_reason(compiled: CompiledLine, status: int, index: int) -> str:
    """:data:`FAILURES` of ``status``, named for the kind of roller ``index`` where that matters
    (a linear dancer's carriage at its stop)."""
    if status == K.STATUS_DANCER_STOP and compiled.ri[index, K.RI_KIND] == K.KIND_LINEAR_DANCER:
        return CARRIAGE_STOP
    return FAILURES[status]


def failure_element(compiled: CompiledLine, status: int, index: int) -> str:
    """The name of the state, span or roller at ``index``, as ``status`` says which."""
    if status == K.STATUS_NOT_FINITE:
        return compiled.state_names[index][0]
    if status == K.STATUS_RUNAWAY_TENSION:
        return compiled.span_names[index]
    return compiled.roller_names[index]


def failure_message(compiled: CompiledLine, status: int, step: int, element_index: int, dt: float,
                    max_dt: float | None) -> str:
    """What went wrong, when, where, and what to try: the message of a failed run.

    Parameters
    ----------
    compiled : CompiledLine
        The run's compiled line (for the element names).
    status : int
        The engine's ``STATUS_*`` code (:mod:`webline.kernel.layout`).
    step : int
        The step at which it stopped.
    element_index : int
        The failing state, span or roller, as the status says.
    dt : float
        The step [s].
    max_dt : float or None
        The estimated stability limit [s], if it was estimated.

    Returns
    -------
    str
    """
    element = failure_element(compiled, status, element_index)
    t_fail = step * dt
    step_hint = f"try a smaller step, e.g. dt = {dt / 4:.3g} s"
    if max_dt is not None:
        step_hint += f" (estimated stability limit {max_dt:.3g} s)"
    if status in (K.STATUS_NOT_FINITE, K.STATUS_RUNAWAY_TENSION, K.STATUS_RUNAWAY_SPEED):
        hint = f"{step_hint}, or check this element's parameters"
    else:
        hint = (f"check the controller set points, the profile and this element's parameters; "
                f"if the run oscillated before failing, {step_hint}")
    reason = failure_reason(compiled, status, element_index)
    return f"simulation stopped at t = {t_fail:.6g} s at '{element}': {reason}; {hint}"
