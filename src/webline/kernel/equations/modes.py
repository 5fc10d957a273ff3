"""The switching rules, once: stiction of dry friction and the stick/slip capstan cone.

Used by the fixed-step kernel's per-step mode updates (:mod:`webline.kernel.integrate`),
the generated kernel, and the event-located adaptive driver (:mod:`webline.adaptive`),
which calls them at its located switches.
"""

from __future__ import annotations

from ..jit import numba


@numba.njit(cache=True, error_model="numpy")
def friction_mode(dry, omega, torque, breakaway):
    """(stuck, direction) of a roller with Coulomb-type friction for the coming step.

    Without dry friction now (``dry`` False) it is free: not held, no direction. Turning,
    friction opposes the motion's sign. At exactly zero speed it stays held while its net
    driving torque is at most the breakaway torque, else moves off in the torque's sense
    (physics-notes 5)."""
    if not dry:
        return 0, 0.0
    if omega > 0.0:
        return 0, 1.0
    if omega < 0.0:
        return 0, -1.0
    if abs(torque) <= breakaway:
        return 1, 0.0
    return 0, 1.0 if torque > 0.0 else -1.0


@numba.njit(cache=True, error_model="numpy")
def cone_exit(t_in, t_out, limit):
    """+1 / -1 when the tension ratio has left the static capstan cone
    ``1 / limit <= t_out / t_in <= limit`` (``limit = e^{mu_s theta}``) upward / downward,
    0 inside it: stick -> slip+ / slip- (physics-notes 4). Strict inequalities: a ratio
    exactly on the cone still sticks."""
    if t_out > limit * t_in:
        return 1
    if t_out * limit < t_in:
        return -1
    return 0


@numba.njit(cache=True, error_model="numpy")
def cone_exit_with_grip(t_in, t_out, limit, grip):
    """:func:`cone_exit` of a roller that also grips the web in a nip (physics-notes 10):
    it holds ``|t_out - t_in| <= grip + t_slack (limit - 1)``, i.e. the cone
    ``(t_in - grip) / limit <= t_out <= limit t_in + grip``, the slack side being the
    upstream span when the tension rises across it and the downstream one when it falls
    (``grip = g mu_s N``; 0 on a roller without a nip, where this is :func:`cone_exit`)."""
    if t_out > limit * t_in + grip:
        return 1
    if t_out * limit + grip < t_in:
        return -1
    return 0


@numba.njit(cache=True, error_model="numpy")
def slip_ends(mode, slip_velocity, at_switch):
    """Slip -> stick: the slip velocity has reached zero or crossed it against the mode.

    ``at_switch`` (the adaptive driver, right after a located switch, where a roller
    that just entered slip tangentially sits at exactly zero): only a crossing counts."""
    push = mode * slip_velocity
    return push < 0.0 or (push == 0.0 and not at_switch)


@numba.njit(cache=True, error_model="numpy")
def restick_speed(web_speed, radius):
    """Angular speed of a stick/slip roller that re-sticks: it takes the web's speed."""
    return web_speed / radius
