"""The drives' controllers: speed loop (PI with saturation and anti-windup), dancer trim,
feedforward, open-loop torque and current. Each returns the motor current [A]."""

from __future__ import annotations

from ..jit import numba


@numba.njit(cache=True, error_model="numpy")
def trimmed_reference(reference, trim_kp, angle_error, trim_integral):
    """A dancer-trim loop adds ``K_p (gamma_set - gamma) + integral`` to the speed reference
    (a linear dancer's: ``K_p (x_set - x) + integral``, the carriage position x)."""
    return reference + (trim_kp * angle_error + trim_integral)


@numba.njit(cache=True, error_model="numpy")
def feedforward_current(speed_ratio, line_acceleration, radius, inverse_inertia, inverse_torque_per_amp):
    """Current that gives the roller the profile's angular acceleration: J a / (R K_t)."""
    accel_ref = speed_ratio * line_acceleration
    return accel_ref / (radius * inverse_inertia) * inverse_torque_per_amp


@numba.njit(cache=True, error_model="numpy")
def speed_loop_current(kp, limit, error, integral, feedforward):
    """PI current command with saturation; returns (current, integrate?): conditional
    integration (anti-windup), only errors that unwind a saturated command count."""
    command = kp * error + integral + feedforward
    if command > limit:
        return limit, error < 0.0
    if command < -limit:
        return -limit, error > 0.0
    return command, True


@numba.njit(cache=True, error_model="numpy")
def held_tension_current(sense, hold_tension, radius, inverse_torque_per_amp, limit):
    """Open-loop torque holding a tension, ``sense`` -1 braking (unwind), +1 pulling
    (rewind); saturated at the drive's limit."""
    current = sense * hold_tension * radius * inverse_torque_per_amp
    return min(max(current, -limit), limit)


@numba.njit(cache=True, error_model="numpy")
def constant_current(current, limit):
    """Open-loop current, saturated at the drive's limit."""
    return min(max(current, -limit), limit)
