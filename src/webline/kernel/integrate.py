"""The paper's fixed-step RK4 with per-step mode evaluation, compiled whole.

Friction modes (stiction) are decided once at the start of each step from the
state there, and held for the four stages: the paper's approach to switching
(its ode45 event location being "problematic"). A roller whose speed crosses zero
during a step while Coulomb friction opposes it is stopped exactly at zero; the
next step then decides whether stiction holds it.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .layout import (
    CTRL_IDEAL, GP_SPEED_RUNAWAY, GP_TENSION_RUNAWAY, KIND_DANCER, KIND_UNWIND, N_RO, N_SO,
    RI_CONTROL, RI_GAMMA, RI_HAS_COULOMB, RI_KIND, RI_OMEGA, RI_RADIUS, RO_SPEED, RO_TORQUE,
    GP_ROUNDING, RP_ANGLE_LIMIT, RP_CORE_RADIUS, RP_STATIC, SI_TENSION,
    STATUS_CORE_REACHED, STATUS_DANCER_STOP, STATUS_NOT_FINITE, STATUS_OK,
    STATUS_RUNAWAY_SPEED, STATUS_RUNAWAY_TENSION, STATUS_SLACK,
)
from .profile import profile_speed_accel
from .rhs import line_rhs_at


@numba.njit(cache=True, error_model="numpy", inline="always")
def update_friction_modes(y, ri, rp, ro, stuck, direction):
    """Decide stiction and the Coulomb torque's sign for the coming step.

    A roller at exactly zero speed stays held while its net driving torque is at
    most the breakaway torque; otherwise it moves off in the torque's direction.
    Returns True if any mode changed (then the first RK4 stage is re-evaluated).
    """
    changed = False
    for i in range(ri.shape[0]):
        if ri[i, RI_HAS_COULOMB] == 0 or ri[i, RI_CONTROL] == CTRL_IDEAL:
            continue
        omega = y[ri[i, RI_OMEGA]]
        new_stuck = 0
        if omega > 0.0:
            new_direction = 1.0
        elif omega < 0.0:
            new_direction = -1.0
        else:
            torque = ro[i, RO_TORQUE]
            if abs(torque) <= rp[i, RP_STATIC]:
                new_stuck = 1
                new_direction = 0.0
            else:
                new_direction = 1.0 if torque > 0.0 else -1.0
        if new_stuck != stuck[i] or new_direction != direction[i]:
            changed = True
            stuck[i] = new_stuck
            direction[i] = new_direction
    return changed


@numba.njit(cache=True, error_model="numpy", inline="always")
def stop_at_zero_crossing(y, ri, stuck, direction):
    """Clamp to zero a roller whose speed crossed zero against its friction."""
    for i in range(ri.shape[0]):
        if ri[i, RI_HAS_COULOMB] == 0 or stuck[i] != 0 or ri[i, RI_CONTROL] == CTRL_IDEAL:
            continue
        k = ri[i, RI_OMEGA]
        if y[k] * direction[i] < 0.0:
            y[k] = 0.0


@numba.njit(cache=True, error_model="numpy", inline="always")
def check_state(y, ri, rp, si, gp, ro):
    """Return (status, element index) for NaN, runaway, slack web, empty roll, dancer stop."""
    total = 0.0
    for j in range(y.shape[0]):
        total += y[j]
    if not math.isfinite(total):
        for j in range(y.shape[0]):
            if not math.isfinite(y[j]):
                return STATUS_NOT_FINITE, j
    runaway = gp[GP_TENSION_RUNAWAY]
    for k in range(si.shape[0]):
        tension = y[si[k, SI_TENSION]]
        if tension > runaway:
            return STATUS_RUNAWAY_TENSION, k
        if tension < 0.0:
            return STATUS_SLACK, k
    speed_limit = gp[GP_SPEED_RUNAWAY]
    for i in range(ri.shape[0]):
        if abs(ro[i, RO_SPEED]) > speed_limit:
            return STATUS_RUNAWAY_SPEED, i
        kind = ri[i, RI_KIND]
        if kind == KIND_UNWIND and y[ri[i, RI_RADIUS]] <= rp[i, RP_CORE_RADIUS]:
            return STATUS_CORE_REACHED, i
        if kind == KIND_DANCER and abs(y[ri[i, RI_GAMMA]]) >= rp[i, RP_ANGLE_LIMIT]:
            return STATUS_DANCER_STOP, i
    return STATUS_OK, -1


@numba.njit(cache=True, error_model="numpy")
def integrate_rk4(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span,
):
    """Integrate ``n_steps`` classical RK4 steps of size ``dt`` from ``(t0, y0)``.

    Every ``save_every`` steps the state and the per-roller / per-span outputs are
    written to the next row of ``out_*`` (row 0 is the initial state).

    Returns
    -------
    (status, failed_step, element_index, rows_written)
        ``status`` is a ``STATUS_*`` code; on failure the state at the failed step
        is the last row written.
    """
    n_y = y0.shape[0]
    n_r = ri.shape[0]
    n_s = si.shape[0]
    y = y0.copy()
    stage = np.empty(n_y)
    k1 = np.empty(n_y)
    k2 = np.empty(n_y)
    k3 = np.empty(n_y)
    k4 = np.empty(n_y)
    ro = np.zeros((n_r, N_RO))
    so = np.zeros((n_s, N_SO))
    stuck = np.zeros(n_r, dtype=np.int64)
    direction = np.zeros(n_r)
    half = 0.5 * dt
    sixth = dt / 6.0
    row = 0

    rounding = gp[GP_ROUNDING]
    v0, a0 = profile_speed_accel(t0, knot_t, knot_v, rounding)
    line_rhs_at(t0, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
    update_friction_modes(y, ri, rp, ro, stuck, direction)

    for n in range(n_steps + 1):
        t = t0 + n * dt
        line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
        if update_friction_modes(y, ri, rp, ro, stuck, direction):
            line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
        status, element = check_state(y, ri, rp, si, gp, ro)
        if n % save_every == 0 or status != STATUS_OK:
            out_t[row] = t
            out_y[row, :] = y
            out_roller[row, :, :] = ro
            out_span[row, :, :] = so
            row += 1
        if status != STATUS_OK:
            return status, n, element, row
        if n == n_steps:
            break
        t_half = t + half
        t_next = t0 + (n + 1) * dt
        v_half, a_half = profile_speed_accel(t_half, knot_t, knot_v, rounding)
        v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)
        for j in range(n_y):
            stage[j] = y[j] + half * k1[j]
        line_rhs_at(t_half, v_half, a_half, stage, k2, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
        for j in range(n_y):
            stage[j] = y[j] + half * k2[j]
        line_rhs_at(t_half, v_half, a_half, stage, k3, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
        for j in range(n_y):
            stage[j] = y[j] + dt * k3[j]
        line_rhs_at(t_next, v0, a0, stage, k4, ri, rp, si, sp, gp, di, df, stuck, direction, ro, so)
        for j in range(n_y):
            y[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
        stop_at_zero_crossing(y, ri, stuck, direction)
    return STATUS_OK, n_steps, -1, row
