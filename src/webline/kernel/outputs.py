"""What the fixed-step kernel reports and checks at a state: the tensions beside a roller,
the failure checks (non-finite state, runaway, empty roll, dancer stop; a slack web is not a
failure but physics, physics-notes 10) and
the per-roller slip outputs at a save point (mode, slip velocity, capacity and margin,
normal and load-cell force, friction force, the band brake's meter).
"""

from __future__ import annotations

import math

import numpy as np

from .jit import numba

from .layout import (
    GP_ENTRY_TENSION, GP_SPEED_RUNAWAY, GP_TENSION_RUNAWAY, KIND_DANCER, KIND_REWIND, KIND_UNWIND,
    RI_GAMMA, RI_KIND, RI_OMEGA, RI_RADIUS, RI_SLIP_MODEL, RI_WEB_SPEED, RO_BRAKE_METER, RP_REG_SPEED, RO_CAPACITY,
    RO_FRICTION_FORCE, RO_LOAD_X, RO_LOAD_Y, RO_MARGIN, RO_NORMAL_FORCE, RO_RADIUS, RO_SLIP_MODE, RO_SLIP_VELOCITY,
    RO_SPEED, RO_TORQUE, RO_WEB_SPEED, RP_ANGLE_LIMIT, RP_CORE_RADIUS, RP_MU_STATIC, SI_TENSION, SLIP_SFDR,
    N_RO, N_SO, RO_CAPSTAN_NOW_KINETIC, RO_CAPSTAN_NOW_STATIC, RP_CAPSTAN_KINETIC, RP_CAPSTAN_STATIC,
    SLIP_WHITWORTH, STATUS_CORE_REACHED, STATUS_DANCER_STOP, STATUS_NOT_FINITE, STATUS_OK, STATUS_RUNAWAY_SPEED,
    STATUS_RUNAWAY_TENSION,
)
from .equations.span import span_tension
from .friction import band_brake_meter
from .layout import KIND_LINEAR_DANCER, RI_CARRIAGE, RP_TRAVEL_MAX, RP_TRAVEL_MIN  # the linear dancer's stops
from .rhs import ALL_PARTS, felt_tensions_around, line_rhs, tension_beyond_last
from .slip import capstan_static, nip_grip_static, sliding_friction_force, web_force_on_roller


@numba.njit(cache=True, error_model="numpy", inline="always")
def span_tensions_around(i, y, si, gp, ri):
    """Tensions of roller i's incoming and outgoing spans; at the ends the section
    boundary's (the entry tension, 0 for an unwind; the exit tension, 0 for a rewind).
    A slack span's is 0 (its state, the virtual tension, is negative: physics-notes 10)."""
    t_in = span_tension(y[si[i - 1, SI_TENSION]]) if i > 0 else gp[GP_ENTRY_TENSION]
    t_out = span_tension(y[si[i, SI_TENSION]]) if i < si.shape[0] else tension_beyond_last(i, gp, ri)
    return t_in, t_out


@numba.njit(cache=True, error_model="numpy", inline="always")
def check_state(y, ri, rp, si, gp, ro):
    """Return (status, element index) for NaN, runaway, empty roll, dancer stop. A slack
    span (virtual tension < 0) runs on (physics-notes 10)."""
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
    speed_limit = gp[GP_SPEED_RUNAWAY]
    for i in range(ri.shape[0]):
        if abs(ro[i, RO_SPEED]) > speed_limit:
            return STATUS_RUNAWAY_SPEED, i
        kind = ri[i, RI_KIND]
        if kind == KIND_UNWIND and y[ri[i, RI_RADIUS]] <= rp[i, RP_CORE_RADIUS]:
            return STATUS_CORE_REACHED, i
        if kind == KIND_DANCER and abs(y[ri[i, RI_GAMMA]]) >= rp[i, RP_ANGLE_LIMIT]:
            return STATUS_DANCER_STOP, i
        if kind == KIND_LINEAR_DANCER and not rp[i, RP_TRAVEL_MIN] < y[ri[i, RI_CARRIAGE]] < rp[i, RP_TRAVEL_MAX]:
            return STATUS_DANCER_STOP, i
    return STATUS_OK, -1


@numba.njit(cache=True, error_model="numpy", inline="always")
def web_on_both_sides(i, ri):
    """True if free web meets roller i on both sides (a span, or at an end roller the
    section boundary's web): every roller but an unwind or a rewind, whose web is wound
    on them."""
    if i == 0:
        return ri[i, RI_KIND] != KIND_UNWIND
    if i == ri.shape[0] - 1:
        return ri[i, RI_KIND] != KIND_REWIND
    return True


@numba.njit(cache=True, error_model="numpy")
def record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode, so):
    """Slip outputs at a save point: mode, slip velocity, traction capacity and margin,
    normal force, load-cell force, friction force and the band brake's meter.

    The regularized model has no modes; it is reported slipping (+-1) where its
    |slip velocity| exceeds 3 v_s, the speed at which tanh reaches 0.995. The tensions are
    those the right-hand side just evaluated at (t, y) left in ``so`` (what the roller feels)."""
    for i in range(ri.shape[0]):
        t_in, t_out = felt_tensions_around(i, so, gp, ri)
        model = ri[i, RI_SLIP_MODEL]
        if model == SLIP_WHITWORTH or model == SLIP_SFDR:
            # their web moves with the roller inside a step; the slip is the one their
            # projection made over the last step (whitworth_projection)
            slip_velocity = ro[i, RO_SLIP_VELOCITY]
            ro[i, RO_WEB_SPEED] = ro[i, RO_SPEED] + slip_velocity
        else:
            slip_velocity = ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED]
        mode = float(slip_mode[i])
        if ri[i, RI_WEB_SPEED] >= 0 and abs(slip_velocity) > 3.0 * rp[i, RP_REG_SPEED]:
            mode = 1.0 if slip_velocity > 0.0 else -1.0
        ro[i, RO_SLIP_MODE] = mode
        ro[i, RO_SLIP_VELOCITY] = slip_velocity
        normal, fx, fy = web_force_on_roller(i, t_in, t_out, rp)
        ro[i, RO_LOAD_X] = fx
        ro[i, RO_LOAD_Y] = fy
        ro[i, RO_NORMAL_FORCE] = normal
        radius = ro[i, RO_RADIUS]
        ro[i, RO_FRICTION_FORCE] = sliding_friction_force(i, t_in, t_out, slip_velocity, ri, rp, slip_mode)
        if rp[i, RP_MU_STATIC] > 0.0 and web_on_both_sides(i, ri):
            # capstan: the tight side can exceed the slack side by t_low (e^{mu theta} - 1)
            capacity = radius * min(t_in, t_out) * (capstan_static(i, ri, rp, ro) - 1.0)
            capacity += radius * nip_grip_static(i, ri, rp, ro)  # a nip's grip g mu_s N (physics-notes 10), else 0
            ro[i, RO_CAPACITY] = capacity
            ro[i, RO_MARGIN] = capacity - radius * abs(t_out - t_in)
        else:
            ro[i, RO_CAPACITY] = 0.0
            ro[i, RO_MARGIN] = 0.0
        ro[i, RO_BRAKE_METER] = band_brake_meter(
            i, y[ri[i, RI_OMEGA]], stuck[i], ro[i, RO_TORQUE], ri, rp, ro)


@numba.njit(cache=True, error_model="numpy")
def refresh_outputs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
                    parts=ALL_PARTS):
    """The per-roller and per-span outputs at a save point, as the general kernel has
    them there: its right-hand side at (t, y), then :func:`record_roller_outputs`.
    The generated kernels keep their intermediates in scalars and call this (out of
    line) only when they save.

    It calls :func:`webline.kernel.rhs.line_rhs`, the compiled function the stability
    estimate uses too, rather than inlining the right-hand side: a run then compiles the
    general right-hand side once, not once per caller (the profile at t it evaluates is
    the one the caller has: the same function of the same t). ``parts``: as
    :func:`webline.kernel.rhs.line_rhs_at` (a generated kernel passes its line's)."""
    line_rhs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so, parts)
    record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode, so)


@numba.njit(cache=True, error_model="numpy")
def check_outputs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
                  parts=ALL_PARTS):
    """:func:`check_state` on the general kernel's outputs at (t, y): the generated
    kernels call it when their own branch-free test flags a possible failure (``parts``: as
    :func:`refresh_outputs`)."""
    line_rhs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so, parts)
    return check_state(y, ri, rp, si, gp, ro)


@numba.njit(cache=True, error_model="numpy")
def save_row(row, t, y, ro, so, out_t, out_y, out_roller, out_span):
    """Row ``row`` of the saved outputs: the time, the state and the per-roller and
    per-span outputs (the caller has refreshed ``ro`` and ``so`` at (t, y)).

    Element by element, not ``out_y[row, :] = y``: numba compiles a slice assignment
    from an array with its shape-mismatch error message (``str``/``join`` of the
    shapes), several seconds of compile per caller for an error that cannot happen
    here (the output arrays are allocated from the same sizes)."""
    out_t[row] = t
    for j in range(y.shape[0]):
        out_y[row, j] = y[j]
    for i in range(ro.shape[0]):
        for c in range(ro.shape[1]):
            out_roller[row, i, c] = ro[i, c]
    for k in range(so.shape[0]):
        for c in range(so.shape[1]):
            out_span[row, k, c] = so[k, c]


@numba.njit(cache=True, error_model="numpy", inline="always")
def start_capstan_limits(ro, rp):
    """The capstan limits in force at the start of a run, each roller's own (``ro``'s
    working columns, which a slip model with a varying COF moves during the run)."""
    for i in range(ro.shape[0]):
        ro[i, RO_CAPSTAN_NOW_STATIC] = rp[i, RP_CAPSTAN_STATIC]
        ro[i, RO_CAPSTAN_NOW_KINETIC] = rp[i, RP_CAPSTAN_KINETIC]


@numba.njit(cache=True, error_model="numpy")
def save_state_row(row, t, y, stuck, direction, out_t, out_y, out_stuck, out_direction):
    """Row ``row`` of a run that computes its outputs afterwards (:func:`fill_outputs`): the
    time, the state and each roller's friction mode (stuck, Coulomb sign), all the
    outputs at a save point depend on in a line without slip models."""
    out_t[row] = t
    for j in range(y.shape[0]):
        out_y[row, j] = y[j]
    for i in range(stuck.shape[0]):
        out_stuck[row, i] = stuck[i]
        out_direction[row, i] = direction[i]


@numba.njit(cache=True, error_model="numpy", nogil=True)  # nogil: called by a run's engine thread
def fill_outputs(rows, out_t, out_y, out_stuck, out_direction, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                 out_roller, out_span, parts=ALL_PARTS):
    """The per-roller and per-span outputs of rows ``0 .. rows - 1``, from the saved time,
    state and friction modes (:func:`save_state_row`): :func:`refresh_outputs` on each row
    in order, the calls a kernel makes at its save points, on the same arrays and values,
    so the numbers are the same bit for bit.

    For a line without slip models (no slip mode, no carried slip velocity), where the
    outputs at a save point are a function of these alone. A generated kernel for such a
    line saves only them and calls this after its loop: its loop then needs no general
    right-hand side, and compiles apart from it (:mod:`webline.compile_ahead`)."""
    n_r, n_y = ri.shape[0], out_y.shape[1]
    y = np.empty(n_y)
    dy = np.empty(n_y)
    ro = np.zeros((n_r, N_RO))
    so = np.zeros((si.shape[0], N_SO))
    stuck = np.zeros(n_r, dtype=np.int64)
    direction = np.zeros(n_r)
    slip_mode = np.zeros(n_r, dtype=np.int64)
    start_capstan_limits(ro, rp)
    for row in range(rows):
        for j in range(n_y):
            y[j] = out_y[row, j]
        for i in range(n_r):
            stuck[i] = out_stuck[row, i]
            direction[i] = out_direction[row, i]
        t = out_t[row]
        refresh_outputs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
                        parts)
        save_row(row, t, y, ro, so, out_t, out_y, out_roller, out_span)
