"""The general kernel's tension controls: load-cell filters, draw control (a tension PI
trimming a speed loop) and winder tension control (torque from the diameter, taper,
compensations, a load-cell trim). Issue 15; physics-notes 2 and 10.

Array reading only: every equation is a scalar function of
:mod:`webline.kernel.equations.controls`. Kept out of :mod:`webline.kernel.rhs`'s hot loop
(its calls are out of line) so that lines without tension control run the code they ran
before. The generated kernel writes the same calls on its scalars
(:func:`webline.kernel.generate_rhs.emit_tension_control`): keep the two in step.
"""

from __future__ import annotations

from .jit import numba

from .layout import (
    CTRL_TENSION_TRIM, KIND_UNWIND,
    RI_CELL_FILTER, RI_DIAMETER, RI_SPEED_INT, RI_TENSION_CELL, RI_TENSION_INT,
    RP_ANTI_WINDUP, RP_CELL_AXIS_X, RP_CELL_AXIS_Y, RP_CELL_INV_CALIBRATION, RP_CELL_INV_TAU,
    RP_CORE_RADIUS, RP_COS_IN, RP_COS_OUT, RP_COULOMB, RP_CURRENT_LIMIT, RP_DIAMETER_HOLD, RP_DIAMETER_INV_TAU,
    RP_FEEDFORWARD, RP_FRICTION_COMP, RP_INERTIA, RP_INERTIA_COMP, RP_INV_TORQUE_PER_AMP, RP_KI,
    RP_KP, RP_RADIUS_RATE, RP_SIN_IN, RP_SIN_OUT, RP_SPEED_RATIO, RP_TABLE_N, RP_TABLE_X0, RP_TABLE_Y0, RP_TAPER,
    RP_TAPER_TENSION, RP_TENSION_KI, RP_TENSION_KP, RP_TENSION_SENSE, RP_VISCOUS, RP_WOUND_COEF,
    SO_TENSION,
)
from .equations.controls import (
    cell_filter_rate, cell_force, computed_radius_rate, feedforward_current, speed_loop_current, table_tension,
    taper_tension, trim_integrates, winder_torque,
)
from .equations.roller import wound_inertia

#: Columns of a control table (kinds/controllers.py, TABLE_POINTS).
_TABLE_POINTS = RP_TABLE_Y0 - RP_TABLE_X0


@numba.njit(cache=True, error_model="numpy")
def load_cell_filter(i, t_in, t_out, y, dy, ri, rp):
    """A filtered load cell's state rate: tau dF_f/dt = F . n - F_f."""
    force = cell_force(t_in, t_out, rp[i, RP_COS_IN], rp[i, RP_SIN_IN], rp[i, RP_COS_OUT], rp[i, RP_SIN_OUT],
                       rp[i, RP_CELL_AXIS_X], rp[i, RP_CELL_AXIS_Y])
    k = ri[i, RI_CELL_FILTER]
    dy[k] = cell_filter_rate(force, y[k], rp[i, RP_CELL_INV_TAU])


@numba.njit(cache=True, error_model="numpy")
def load_cell_reading(j, y, ri, rp, so):
    """The tension load cell ``j`` shows a drive: its (filtered) force over its calibration.
    Unfiltered, the force is that of the tensions the web carries (``so``: >= 0 while a span
    is slack, with a Kelvin-Voigt web's damper), as the filter's input is."""
    k = ri[j, RI_CELL_FILTER]
    if k >= 0:
        force = y[k]
    else:
        force = cell_force(so[j - 1, SO_TENSION], so[j, SO_TENSION], rp[j, RP_COS_IN], rp[j, RP_SIN_IN],
                           rp[j, RP_COS_OUT], rp[j, RP_SIN_OUT], rp[j, RP_CELL_AXIS_X], rp[j, RP_CELL_AXIS_Y])
    return force * rp[j, RP_CELL_INV_CALIBRATION]


@numba.njit(cache=True, error_model="numpy")
def _table(i, x, rp):
    n = int(rp[i, RP_TABLE_N])
    return table_tension(x, rp[i, RP_TABLE_X0:RP_TABLE_X0 + _TABLE_POINTS],
                         rp[i, RP_TABLE_Y0:RP_TABLE_Y0 + _TABLE_POINTS], n)


@numba.njit(cache=True, error_model="numpy")
def tension_control_current(i, control, kind, t, v_line, a_line, y, dy, ri, rp, so, radius, speed, omega,
                            inv_inertia):
    """Motor current and speed reference of a tension-controlled roller, and the rates of
    its controller states (the integrators, a computed radius)."""
    limit = rp[i, RP_CURRENT_LIMIT]
    cell = ri[i, RI_TENSION_CELL]
    k_trim = ri[i, RI_TENSION_INT]
    if control == CTRL_TENSION_TRIM:
        # Draw control: speed reference ratio * v_line + s (kp e + integral), e = T_set(t) - T_cell.
        error = rp[i, RP_TENSION_SENSE] * (_table(i, t, rp) - load_cell_reading(cell, y, ri, rp, so))
        reference = rp[i, RP_SPEED_RATIO] * v_line + rp[i, RP_TENSION_KP] * error + y[k_trim]
        speed_error = reference - speed
        feedforward = 0.0
        if rp[i, RP_FEEDFORWARD] != 0.0:
            feedforward = feedforward_current(rp[i, RP_SPEED_RATIO], a_line, radius, inv_inertia,
                                              rp[i, RP_INV_TORQUE_PER_AMP])
        k_int = ri[i, RI_SPEED_INT]
        current, integrate = speed_loop_current(rp[i, RP_KP], limit, speed_error, y[k_int], feedforward)
        if integrate:
            dy[k_int] = rp[i, RP_KI] * speed_error
        # the trim raises the reference, hence the current, when error > 0
        if trim_integrates(current, limit, error, rp[i, RP_ANTI_WINDUP]):
            dy[k_trim] = rp[i, RP_TENSION_KI] * error
        return current, reference
    # Winder tension: the drive's radius (true, or computed from speeds), the set point T(R)
    # (taper or table), the indirect torque and the direct trim.
    k_diameter = ri[i, RI_DIAMETER]
    drive_radius = radius
    if k_diameter >= 0:
        drive_radius = y[k_diameter]
        dy[k_diameter] = computed_radius_rate(drive_radius, v_line, omega, rp[i, RP_DIAMETER_INV_TAU],
                                              rp[i, RP_DIAMETER_HOLD])
    # J(R) at the radius the drive knows, for the inertia compensation
    drive_inertia = wound_inertia(drive_radius, rp[i, RP_WOUND_COEF], rp[i, RP_INERTIA], rp[i, RP_CORE_RADIUS])
    inverse_radius = 1.0 / drive_radius  # the taper's and the torque's
    if rp[i, RP_TABLE_N] > 0.0:
        tension = _table(i, drive_radius, rp)
    else:
        tension = taper_tension(rp[i, RP_TAPER_TENSION], rp[i, RP_TAPER], rp[i, RP_CORE_RADIUS], inverse_radius)
    sense = -1.0 if kind == KIND_UNWIND else 1.0
    torque = winder_torque(sense, tension, drive_radius, inverse_radius, drive_inertia, a_line, rp[i, RP_VISCOUS],
                           rp[i, RP_COULOMB], omega, v_line, rp[i, RP_RADIUS_RATE], rp[i, RP_INERTIA_COMP],
                           rp[i, RP_FRICTION_COMP])
    feedforward = torque * rp[i, RP_INV_TORQUE_PER_AMP]
    if cell < 0:
        return min(max(feedforward, -limit), limit), 0.0
    error = sense * (tension - load_cell_reading(cell, y, ri, rp, so))
    current, integrate = speed_loop_current(rp[i, RP_TENSION_KP], limit, error, y[k_trim], feedforward)
    if integrate or rp[i, RP_ANTI_WINDUP] == 0.0:
        dy[k_trim] = rp[i, RP_TENSION_KI] * error
    return current, 0.0
