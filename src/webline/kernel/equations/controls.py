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


# --- tension control (issue 15; physics-notes 2 and 10) -----------------------------------

@numba.njit(cache=True, error_model="numpy")
def cell_force(t_in, t_out, cos_in, sin_in, cos_out, sin_out, axis_x, axis_y):
    """The load cell's force ``(t_out d_out - t_in d_in) . n`` [N]: the web's resultant on
    the roller along the cell's axis (physics-notes 10; kinds/load_cell.py)."""
    return (t_out * (cos_out * axis_x + sin_out * axis_y) - t_in * (cos_in * axis_x + sin_in * axis_y))


@numba.njit(cache=True, error_model="numpy")
def cell_filter_rate(force, filtered, inverse_time_constant):
    """First-order filter of the cell amplifier: dF_f/dt = (F - F_f) / tau."""
    return (force - filtered) * inverse_time_constant


@numba.njit(cache=True, error_model="numpy")
def table_tension(x, xs, ys, n):
    """Piecewise-linear (x, tension) table of n points: the first value before the first
    x, the last after the last; two points at one x make a step (control.table_value)."""
    if x < xs[0]:
        return ys[0]
    for k in range(n - 1):
        if x < xs[k + 1]:
            return ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k])
    return ys[n - 1]


@numba.njit(cache=True, error_model="numpy")
def taper_tension(tension0, taper, core_radius, inverse_radius):
    """Hyperbolic taper T(R) = T0 (1 - k (1 - R_core / R)) (physics-notes 10), given 1 / R
    (the winder torque's too: one division for both, the kernel's cost is its divisions)."""
    return tension0 * (1.0 - taper * (1.0 - core_radius * inverse_radius))


@numba.njit(cache=True, error_model="numpy")
def winder_torque(sense, tension, radius, inverse_radius, inertia, line_acceleration, viscous, coulomb, omega,
                  line_speed, radius_rate_coef, inertia_comp, friction_comp):
    """Indirect winder torque at the shaft, ``s T R + J(R) domega_ref/dt + B omega +
    M_c sgn(v_line)`` (physics-notes 10; each compensation switchable): the torque that
    holds the web at T while the roll (of inertia J(R), physics-notes 2) turns at
    ``omega_ref = v_line / R``. Its rate is ``a / R`` (physics-notes 10's ``J(R) a / R``)
    minus the slowing of a growing roll at constant surface speed, ``v_line dR/dt / R^2``
    with ``dR/dt = s h v_line / (2 pi R)`` (physics-notes 2; ``radius_rate_coef`` = h / 2 pi):
    on a thick web's core that second part is a sizeable share of the tension. The Coulomb
    part takes its sign from the line-speed reference, as drives do: a sign of the measured
    speed would switch at every zero crossing (chatter at standstill)."""
    torque = sense * tension * radius
    if inertia_comp != 0.0:  # inverse_radius = 1 / R: given, the taper's (taper_tension)
        growth = sense * radius_rate_coef * line_speed * line_speed * (inverse_radius * inverse_radius * inverse_radius)
        torque += inertia * (line_acceleration * inverse_radius - growth)
    if friction_comp != 0.0:
        torque += viscous * omega
        if line_speed > 0.0:
            torque += coulomb
        elif line_speed < 0.0:
            torque -= coulomb
    return torque


@numba.njit(cache=True, error_model="numpy")
def trim_integrates(current, limit, error, anti_windup):
    """Conditional integration of an outer (tension) loop: hold while the drive sits at its
    current limit and the error (signed so that + raises the current) pushes it further."""
    if anti_windup == 0.0:
        return True
    if current >= limit and error > 0.0:
        return False
    if current <= -limit and error < 0.0:
        return False
    return True


@numba.njit(cache=True, error_model="numpy")
def computed_radius_rate(radius_estimate, line_speed, omega, inverse_time_constant, hold_speed):
    """Diameter calculator of a drive: R_c follows v_line / omega through a first-order
    filter; held (rate 0) while the line or the roll's surface (omega R_c) runs slower than
    hold_speed, where omega is too small to divide by (a stopped roll, a start)."""
    if abs(line_speed) < hold_speed or abs(omega * radius_estimate) < hold_speed or omega == 0.0:
        return 0.0
    return (line_speed / omega - radius_estimate) * inverse_time_constant
