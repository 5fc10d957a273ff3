"""The paper's fixed-step RK4 with per-step mode evaluation, compiled whole.

Friction modes (stiction) are decided once at the start of each step from the
state there, and held for the four stages: the paper's approach to switching
(its ode45 event location being "problematic"). A roller whose speed crosses zero
during a step while Coulomb friction opposes it is stopped exactly at zero; the
next step then decides whether stiction holds it.
"""

from __future__ import annotations

import math
import os

import numba
import numpy as np

from .layout import (
    CTRL_IDEAL, GP_ANY_SLIP, GP_ENTRY_TENSION, GP_EXIT_TENSION, GP_INFLOW, GP_OUTFLOW, GP_ROUNDING, GP_SPEED_RUNAWAY, GP_TENSION_RUNAWAY,
    KIND_DANCER, KIND_REWIND, KIND_UNWIND, N_RO, N_SO,
    RI_CONTROL, RI_ENERGY, RI_GAMMA, RI_HAS_COULOMB, RI_SLIDE, RI_KIND, RI_OMEGA, RI_RADIUS, RI_SLIP_MODEL, RI_VARIABLE_COF, RI_WEB_SPEED, RO_BRAKE_METER, RO_CAPSTAN_NOW_KINETIC,
    RO_CAPSTAN_NOW_STATIC, RP_REG_SPEED,
    SLIP_DWIVEDULA_PAGILLA,
    RO_CAPACITY, RO_FRICTION_FORCE, RO_LOAD_X, RO_LOAD_Y, RO_MARGIN, RO_NORMAL_FORCE, RO_RADIUS,
    RO_SLIP_MODE, RO_SLIP_VELOCITY, RO_SPEED, RO_TORQUE, RO_WEB_SPEED,
    RP_ANGLE_LIMIT, RP_CAPSTAN_KINETIC, RP_CAPSTAN_STATIC, RP_CORE_RADIUS, RP_MU_STATIC, SI_TENSION, SLIP_SFDR, SLIP_STICK_SLIP, SLIP_WHITWORTH, SO_LENGTH, SP_EA,
    STATUS_CORE_REACHED, STATUS_DANCER_STOP, STATUS_NOT_FINITE, STATUS_OK,
    STATUS_RUNAWAY_SPEED, STATUS_RUNAWAY_TENSION, STATUS_SLACK,
)
from .friction import band_brake_meter, breakaway_torque, dry_friction_acts
from .profile import profile_speed_accel
from .rhs import line_rhs_at
from .specialise import specialised_kernel
from .slip import (
    capstan_kinetic, capstan_static, flux_held_by_capstan, sliding_friction_force,
    update_contact_limits, web_force_on_roller, whitworth_redistribute,
)


@numba.njit(cache=True, error_model="numpy", inline="always")
def update_friction_modes(t, y, ri, rp, ro, stuck, direction):
    """Decide stiction and the Coulomb torque's sign for the coming step.

    A roller at exactly zero speed stays held while its net driving torque is at
    most the breakaway torque (bearing, friction brake and band brake, at the brake
    levels of the last right-hand side, evaluated at ``t``); otherwise it moves off in
    the torque's direction. A roller without dry friction at ``t`` (a brake outside its
    window, no Coulomb bearing) is free, as a roller that never had any: not held, no
    direction (so the zero-crossing clamp leaves it alone).
    Returns True if any mode changed (then the first RK4 stage is re-evaluated).
    """
    changed = False
    for i in range(ri.shape[0]):
        if ri[i, RI_HAS_COULOMB] == 0 or ri[i, RI_CONTROL] == CTRL_IDEAL:
            continue
        omega = y[ri[i, RI_OMEGA]]
        new_stuck = 0
        new_direction = 0.0  # free while no dry friction acts
        if dry_friction_acts(i, ri, rp, ro):
            if omega > 0.0:
                new_direction = 1.0
            elif omega < 0.0:
                new_direction = -1.0
            else:
                torque = ro[i, RO_TORQUE]
                if abs(torque) <= breakaway_torque(i, torque, ri, rp, ro):
                    new_stuck = 1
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


@numba.njit(cache=True, error_model="numpy", inline="always")
def record_event(t, i, old, new, events, event_count):
    """Append (time, roller, from mode, to mode) to the slip-event table."""
    n = event_count[0]
    if n < events.shape[0]:
        events[n, 0] = t
        events[n, 1] = i
        events[n, 2] = old
        events[n, 3] = new
    event_count[0] = n + 1


@numba.njit(cache=True, error_model="numpy", inline="always")
def span_tensions_around(i, y, si, gp, ri):
    """Tensions of roller i's incoming and outgoing spans; at the ends the section
    boundary's (the entry tension, 0 for an unwind; the exit tension, 0 for a rewind)."""
    n_s = si.shape[0]
    t_in = y[si[i - 1, SI_TENSION]] if i > 0 else gp[GP_ENTRY_TENSION]
    if i < n_s:
        t_out = y[si[i, SI_TENSION]]
    elif ri[i, RI_KIND] == KIND_REWIND:
        t_out = 0.0
    else:
        t_out = gp[GP_EXIT_TENSION]
    return t_in, t_out


@numba.njit(cache=True, error_model="numpy", inline="always")
def kinetic_ratio(j, ri, rp, ro, slip_mode):
    """t_out / t_in that slipping roller j holds: e^{Ind mu_k theta}."""
    k = capstan_kinetic(j, ri, rp, ro)
    return k if slip_mode[j] > 0 else 1.0 / k


@numba.njit(cache=True, error_model="numpy")
def project_slipping_run(first, last, y, ri, rp, si, sp, gp, so, ro, slip_mode):
    """Put the spans around slipping rollers ``first..last`` on their kinetic capstan
    limits, keeping the run's combined elongation sum L_j t_j / EA_j (so the web
    inventory). One roller: Whitworth's {14}, {15}; a run of neighbours: the same
    balance with every ratio imposed at once (projecting them one by one would break
    the constraint of the roller already slipping).

    A run that includes an end roller is held by the section boundary's fixed tension
    (an infinitely long span, physics-notes 7 extended): its spans' tensions follow
    from it through the ratios, and the unstretched web they release or take up
    crosses that boundary: it is booked on the paid-out (first roller) or taken-up
    (last roller) quadrature, so the inventory balance stays exact."""
    n_r = ri.shape[0]
    if first == 0 or last == n_r - 1:
        released = 0.0  # unstretched web the spans give up: sum L_j (e_new - e_old)
        if first == 0:
            tension = gp[GP_ENTRY_TENSION]
            for j in range(first, last + 1):  # roller j and the span after it
                tension *= kinetic_ratio(j, ri, rp, ro, slip_mode)
                k_t = si[j, SI_TENSION]
                released += so[j, SO_LENGTH] * (tension - y[k_t]) / sp[j, SP_EA]
                y[k_t] = tension
            y[int(gp[GP_INFLOW])] -= released
        else:
            tension = gp[GP_EXIT_TENSION]
            for j in range(last, first - 1, -1):  # roller j and the span before it
                tension /= kinetic_ratio(j, ri, rp, ro, slip_mode)
                k_t = si[j - 1, SI_TENSION]
                released += so[j - 1, SO_LENGTH] * (tension - y[k_t]) / sp[j - 1, SP_EA]
                y[k_t] = tension
            y[int(gp[GP_OUTFLOW])] += released
        return
    factor = 1.0
    elongation = 0.0
    weight = 0.0
    for j in range(first - 1, last + 1):
        if j >= first:
            factor *= kinetic_ratio(j, ri, rp, ro, slip_mode)
        compliance = so[j, SO_LENGTH] / sp[j, SP_EA]
        elongation += y[si[j, SI_TENSION]] * compliance
        weight += factor * compliance
    base = elongation / weight
    factor = 1.0
    for j in range(first - 1, last + 1):
        if j >= first:
            factor *= kinetic_ratio(j, ri, rp, ro, slip_mode)
        y[si[j, SI_TENSION]] = base * factor


@numba.njit(cache=True, error_model="numpy")
def update_stick_slip_modes(t, y, ri, rp, si, sp, gp, so, ro, slip_mode, events, event_count):
    """Stick/slip transitions at the start of a step (physics-notes 4), for the
    ``stick_slip`` and ``dwivedula_pagilla`` models.

    Stick -> slip+/- when the tension ratio leaves the static cone
    ``e^{-mu_s theta} <= t_out / t_in <= e^{mu_s theta}``. In the stick/slip model the
    tensions are then put on the kinetic limit ``e^{Ind mu_k theta}`` keeping the
    spans' combined elongation (Whitworth's {14}, {15}; the web inventory is
    unchanged), jointly with slipping neighbours; they are put back on it whenever
    the limit itself moves (air film, slip-speed dependent COF). Slip -> stick when
    the slip velocity has crossed zero; a stick/slip roller then takes the web's
    speed (the stick inequality holds there since mu_k <= mu_s), except a speed-set
    (ideal) one, whose speed stays prescribed. Dwivedula-Pagilla rollers keep their
    tensions (their slip law {2} fixes the web speed instead). End rollers (compile_line
    allows only stick_slip there) test their cone against the section boundary's
    tension, and a run that reaches a boundary is held by it (project_slipping_run).
    Returns True if a mode changed.
    """
    n_r = ri.shape[0]
    changed = False
    project = False
    for i in range(n_r):
        model = ri[i, RI_SLIP_MODEL]
        if model != SLIP_STICK_SLIP and model != SLIP_DWIVEDULA_PAGILLA:
            continue
        mode = slip_mode[i]
        t_in, t_out = span_tensions_around(i, y, si, gp, ri)
        if ri[i, RI_VARIABLE_COF] != 0:
            before = ro[i, RO_CAPSTAN_NOW_KINETIC]
            after = update_contact_limits(i, t_in, t_out, rp, ro)
            if mode != 0 and after != before:
                ro[i, RO_SLIP_MODE] = 2.0  # the limit moved: put the run back on it
                project = True
        if mode == 0:
            limit = capstan_static(i, ri, rp, ro)
            new = 0
            if t_out > limit * t_in:
                new = 1
            elif t_out * limit < t_in:
                new = -1
            if new != 0:
                slip_mode[i] = new
                record_event(t, i, 0, new, events, event_count)
                changed = True
                if model == SLIP_STICK_SLIP:
                    project = True
                    ro[i, RO_SLIP_MODE] = 2.0  # mark: entered slip this step
        else:
            slip_velocity = ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED]
            if mode * slip_velocity <= 0.0:
                if model == SLIP_STICK_SLIP and ri[i, RI_CONTROL] != CTRL_IDEAL:
                    # the roller takes the web's speed (a speed-set roller keeps its own)
                    y[ri[i, RI_OMEGA]] = ro[i, RO_WEB_SPEED] / ro[i, RO_RADIUS]
                slip_mode[i] = 0
                ro[i, RO_SLIP_MODE] = 0.0
                record_event(t, i, mode, 0, events, event_count)
                changed = True
    if project:
        i = 0
        while i < n_r:
            if not flux_held_by_capstan(i, ri, slip_mode):
                i += 1
                continue
            first = i
            marked = False
            while i < n_r and flux_held_by_capstan(i, ri, slip_mode):
                if ro[i, RO_SLIP_MODE] == 2.0:
                    marked = True
                    ro[i, RO_SLIP_MODE] = slip_mode[i]
                i += 1
            if marked:
                project_slipping_run(first, i - 1, y, ri, rp, si, sp, gp, so, ro, slip_mode)
                changed = True
    return changed


@numba.njit(cache=True, error_model="numpy")
def whitworth_projection(t, dt, y, ri, rp, si, sp, so, ro, slip_mode, events, event_count):
    """After each step: Whitworth's criteria {12}, {13} on the adhesion tensions, and
    redistribution {14}, {15} where one holds (the Whitworth and SFDR models).

    The criteria use mu (static = dynamic in the paper). Adjacent slipping rollers are
    redistributed one after the other, upstream first (the paper treats one roller).

    The slip the projection stands for (docs/outputs.md): moving the tension of the
    incoming span a from its adhesion value t_a to t_a' takes the elongation
    ``L_a (t_a' - t_a) / EA_a`` of web out of span a over the roller (and into span b:
    {14} keeps their sum), which the adhesion step had not let through. Spread over the
    step it is an extra flux ``dq = L_a (t_a' - t_a) / (EA_a dt)`` on top of the
    roller's ``v (1 - e_a)``, so the web arrives at ``v + dq / (1 - e_a)``: the slip
    velocity ``dq / (1 - e_a)`` goes to ``ro[:, RO_SLIP_VELOCITY]`` (0 where the roller
    adheres), and the roller's sliding distance and friction energy states advance by
    ``|s| dt`` and ``|F s| dt``, F the friction force of its model
    (:func:`~webline.kernel.slip.sliding_friction_force`: ``t_out - t_in``, SFDR's
    ``Ind mu_d F_n``) at the projected tensions.
    """
    for i in range(1, ri.shape[0] - 1):
        model = ri[i, RI_SLIP_MODEL]
        if model != SLIP_WHITWORTH and model != SLIP_SFDR:
            continue
        k_in = si[i - 1, SI_TENSION]
        k_out = si[i, SI_TENSION]
        t_in = y[k_in]
        t_out = y[k_out]
        limit = rp[i, RP_CAPSTAN_STATIC]
        new = 0
        if t_out - t_in * limit > 0.0:  # {13}: web faster than roller
            new = 1
        elif t_out - t_in / limit < 0.0:  # {12}: web slower than roller
            new = -1
        if new != slip_mode[i]:
            record_event(t, i, slip_mode[i], new, events, event_count)
            slip_mode[i] = new
        slip_velocity = 0.0
        if new != 0:
            ratio = limit if new > 0 else 1.0 / limit
            length_in, ea_in = so[i - 1, SO_LENGTH], sp[i - 1, SP_EA]
            y[k_in], y[k_out] = whitworth_redistribute(
                t_in, t_out, length_in, so[i, SO_LENGTH], ea_in, sp[i, SP_EA], ratio)
            flux = length_in * (y[k_in] - t_in) / (ea_in * dt)
            slip_velocity = flux / (1.0 - y[k_in] / ea_in)
            k_slide = ri[i, RI_SLIDE]
            if k_slide >= 0:
                friction_force = sliding_friction_force(i, y[k_in], y[k_out], slip_velocity, ri, rp, slip_mode)
                y[k_slide] += abs(slip_velocity) * dt
                y[ri[i, RI_ENERGY]] += abs(friction_force * slip_velocity) * dt
        ro[i, RO_SLIP_VELOCITY] = slip_velocity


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
def record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode):
    """Slip outputs at a save point: mode, slip velocity, traction capacity and margin,
    normal force, load-cell force, friction force and the band brake's meter.

    The regularized model has no modes; it is reported slipping (+-1) where its
    |slip velocity| exceeds 3 v_s, the speed at which tanh reaches 0.995."""
    for i in range(ri.shape[0]):
        t_in, t_out = span_tensions_around(i, y, si, gp, ri)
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
            ro[i, RO_CAPACITY] = capacity
            ro[i, RO_MARGIN] = capacity - radius * abs(t_out - t_in)
        else:
            ro[i, RO_CAPACITY] = 0.0
            ro[i, RO_MARGIN] = 0.0
        ro[i, RO_BRAKE_METER] = band_brake_meter(
            i, y[ri[i, RI_OMEGA]], stuck[i], ro[i, RO_TORQUE], ri, rp, ro)


@numba.njit(cache=True, error_model="numpy")
def refresh_outputs(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so):
    """The per-roller and per-span outputs at a save point, as the general kernel has
    them there: its right-hand side at (t, y), then :func:`record_roller_outputs`.
    The generated kernels keep their intermediates in scalars and call this (out of
    line) only when they save."""
    line_rhs_at(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode)


@numba.njit(cache=True, error_model="numpy")
def check_outputs(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so):
    """:func:`check_state` on the general kernel's outputs at (t, y): the generated
    kernels call it when their own branch-free test flags a possible failure."""
    line_rhs_at(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    return check_state(y, ri, rp, si, gp, ro)


@numba.njit(cache=True, error_model="numpy")
def general_step(
    n, n_steps, save_every, t0, dt, half, sixth, t, v0, a0, row, y, stage, k1, k2, k3, k4,
    ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
    out_t, out_y, out_roller, out_span, events, event_count,
):
    """One step of :func:`integrate_rk4_general` on its arrays, from the state ``y`` at
    ``t = t0 + n dt`` (``v0``, ``a0``: the profile there): the slip and friction mode
    updates, the first stage, the check, the save (row ``row`` of ``out_*`` when due or
    on failure), and unless it failed or ``n == n_steps`` the four RK4 stages, the
    zero-crossing clamp and Whitworth's projection, ``y`` becoming the state at
    ``t0 + (n + 1) dt``. Returns (status, element, rows written, v0, a0 at the next step).

    The general kernel's loop body, shared with the generated kernels (their slow path:
    steps that start with a roller slipping or entering slip) so that the two cannot
    drift apart. Out of line (numba cannot inline a function of this many arguments),
    which also keeps it off the register allocation of the generated fast path."""
    n_y = y.shape[0]
    any_slip = gp[GP_ANY_SLIP] != 0.0
    rounding = gp[GP_ROUNDING]
    line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    changed = False
    if any_slip:
        changed = update_stick_slip_modes(t, y, ri, rp, si, sp, gp, so, ro, slip_mode, events, event_count)
    if update_friction_modes(t, y, ri, rp, ro, stuck, direction) or changed:
        line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    status, element = check_state(y, ri, rp, si, gp, ro)
    if n % save_every == 0 or status != STATUS_OK:
        record_roller_outputs(t, y, ri, rp, si, gp, ro, stuck, slip_mode)
        out_t[row] = t
        out_y[row, :] = y
        out_roller[row, :, :] = ro
        out_span[row, :, :] = so
        row += 1
    if status != STATUS_OK or n == n_steps:
        return status, element, row, v0, a0
    t_half = t + half
    t_next = t0 + (n + 1) * dt
    v_half, a_half = profile_speed_accel(t_half, knot_t, knot_v, rounding)
    v0, a0 = profile_speed_accel(t_next, knot_t, knot_v, rounding)
    for j in range(n_y):
        stage[j] = y[j] + half * k1[j]
    line_rhs_at(t_half, v_half, a_half, stage, k2, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    for j in range(n_y):
        stage[j] = y[j] + half * k2[j]
    line_rhs_at(t_half, v_half, a_half, stage, k3, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    for j in range(n_y):
        stage[j] = y[j] + dt * k3[j]
    line_rhs_at(t_next, v0, a0, stage, k4, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    for j in range(n_y):
        y[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
    stop_at_zero_crossing(y, ri, stuck, direction)
    if any_slip:
        whitworth_projection(t_next, dt, y, ri, rp, si, sp, so, ro, slip_mode, events, event_count)
    return status, element, row, v0, a0


#: Runs this long (or longer) use the generated kernel by default: at about 0.5 us
#: saved per step, 100,000 steps are worth a compilation that is then cached.
SPECIALISE_FROM_STEPS = 100_000


def integrate_rk4(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps=1, substeps_held=1, fine_steps=None,
):
    """Integrate ``n_steps`` RK4 steps: the kernel generated for this line's topology
    where there is one (:mod:`webline.kernel.specialise`: adhesion runs, and stick/slip
    and Dwivedula-Pagilla runs with constant capstan limits, which take the general
    step while a roller slips; the same numbers, faster and independent of memory
    placement), else
    :func:`integrate_rk4_general`. Same arguments and result as the latter.

    A new topology's kernel takes 5 to 30 s to compile (once: it is cached on disk),
    so by default only runs of at least ``SPECIALISE_FROM_STEPS`` steps use it.
    ``WEBLINE_KERNEL=general`` or ``=specialised`` in the environment forces one.

    ``substeps > 1`` (lines with Whitworth or SFDR rollers, which the generated kernels
    do not cover): :func:`integrate_rk4_substepped`, ``fine_steps[0]`` receiving the
    number of sub-steps taken."""
    kernel, args = rk4_engine(y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                              out_t, out_y, out_roller, out_span, events, event_count, substeps, substeps_held,
                              fine_steps)
    return kernel(*args)


def rk4_engine(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps=1, substeps_held=1, fine_steps=None,
):
    """The compiled function :func:`integrate_rk4` calls for these arguments, and its
    arguments: ``kernel(*args)`` is the run (:mod:`webline.kernel.loading` compiles or
    loads ``kernel`` for them before a timed run). Generates the topology's kernel
    source where one is used."""
    if substeps > 1:
        if fine_steps is None:
            fine_steps = np.zeros(1, dtype=np.int64)
        return integrate_rk4_substepped, (y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di,
                                          df, out_t, out_y, out_roller, out_span, events, event_count, substeps,
                                          substeps_held, fine_steps)
    choice = os.environ.get("WEBLINE_KERNEL", "auto")
    kernel = None
    if choice == "specialised" or (choice != "general" and n_steps >= SPECIALISE_FROM_STEPS):
        kernel = specialised_kernel(ri, si, gp, di, y0.shape[0])
    if kernel is None:
        kernel = integrate_rk4_general
    return kernel, (y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                    out_t, out_y, out_roller, out_span, events, event_count)


# nogil: a run's one long call releases the GIL, so that the command's main thread can
# act on Ctrl-C or SIGTERM while it runs (webline.signals.interruptible).
@numba.njit(cache=True, error_model="numpy", nogil=True)
def integrate_rk4_general(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count,
):
    """Integrate ``n_steps`` classical RK4 steps of size ``dt`` from ``(t0, y0)``.

    Every ``save_every`` steps the state and the per-roller / per-span outputs are
    written to the next row of ``out_*`` (row 0 is the initial state). Slip-mode
    changes are appended to ``events`` (time, roller, from, to); ``event_count[0]``
    counts them all, also those beyond the table's length.

    Returns
    -------
    (status, failed_step, element_index, rows_written)
        ``status`` is a ``STATUS_*`` code; on failure the state at the failed step
        is the last row written.
    """
    fine_steps = np.zeros(1, dtype=np.int64)
    return integrate_rk4_substepped(y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
                                    out_t, out_y, out_roller, out_span, events, event_count, 1, 1, fine_steps)


@numba.njit(cache=True, error_model="numpy", inline="always")
def projected_slip_state(ri, slip_mode, stuck):
    """0 while no Whitworth or SFDR roller slips (its last projection moved nothing),
    1 while those that slip are all held at rest by stiction, 2 while one of them turns."""
    state = 0
    for i in range(1, ri.shape[0] - 1):
        model = ri[i, RI_SLIP_MODEL]
        if (model == SLIP_WHITWORTH or model == SLIP_SFDR) and slip_mode[i] != 0:
            if stuck[i] == 0:
                return 2
            state = 1
    return state


@numba.njit(cache=True, error_model="numpy", nogil=True)  # nogil: as integrate_rk4_general
def integrate_rk4_substepped(
    y0, t0, dt, n_steps, save_every, ri, rp, si, sp, gp, knot_t, knot_v, di, df,
    out_t, out_y, out_roller, out_span, events, event_count, substeps, substeps_held, fine_steps,
):
    """:func:`integrate_rk4_general`, except that a step that starts with a Whitworth or
    SFDR roller slipping is taken as ``substeps`` steps of ``dt / substeps``
    (``substeps_held`` while every such roller is held at rest by stiction).

    Physics-notes 8: one adhering step at a roller slipping at speed s moves its span
    tensions by about EA |s| dt / L before the projection puts them back, an error of
    that order; the accuracy-limited step bounds it where it arises, while the rest of
    the run keeps the stability-limited ``dt`` (:func:`webline.simulate.plan_step`).
    A turning roller integrates that error into its speed; one held at rest does not
    move, and its neighbours' tensions carry a bounded error of the same order, so it
    may take the coarser ``substeps_held``.
    The samples stay on the ``dt`` grid; ``fine_steps[0]`` counts the sub-steps taken.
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
    slip_mode = np.zeros(n_r, dtype=np.int64)
    half = 0.5 * dt
    sixth = dt / 6.0
    row = 0

    rounding = gp[GP_ROUNDING]
    v0, a0 = profile_speed_accel(t0, knot_t, knot_v, rounding)
    line_rhs_at(t0, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
    update_friction_modes(t0, y, ri, rp, ro, stuck, direction)
    for i in range(n_r):
        ro[i, RO_CAPSTAN_NOW_STATIC] = rp[i, RP_CAPSTAN_STATIC]
        ro[i, RO_CAPSTAN_NOW_KINETIC] = rp[i, RP_CAPSTAN_KINETIC]

    for n in range(n_steps + 1):
        t = t0 + n * dt
        count = 1
        if substeps > 1 and n < n_steps:
            state = projected_slip_state(ri, slip_mode, stuck)
            if state == 2:
                count = substeps
            elif state == 1:
                count = substeps_held
        if count > 1:
            # general_step on the fine grid t + j h: its step index is shifted by
            # ``offset`` (and its grid origin back by offset h) so that only the first
            # sub-step saves, and only when step n is due (n' % (count + 1) == 0
            # exactly for n' = count + 1); -1 as its last step: it never ends the run.
            fine_dt = dt / count
            fine_half = 0.5 * fine_dt
            fine_sixth = fine_dt / 6.0
            offset = count + 1 if n % save_every == 0 else 1
            fine_t0 = t - offset * fine_dt
            for j in range(count):
                status, element, row, v0, a0 = general_step(
                    j + offset, -1, count + 1, fine_t0, fine_dt, fine_half, fine_sixth, t + j * fine_dt, v0, a0,
                    row, y, stage, k1, k2, k3, k4,
                    ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
                    out_t, out_y, out_roller, out_span, events, event_count)
                if status != STATUS_OK:
                    return status, n, element, row
            fine_steps[0] += count
            continue
        status, element, row, v0, a0 = general_step(
            n, n_steps, save_every, t0, dt, half, sixth, t, v0, a0, row, y, stage, k1, k2, k3, k4,
            ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
            out_t, out_y, out_roller, out_span, events, event_count)
        if status != STATUS_OK:
            return status, n, element, row
        if n == n_steps:
            break
    return STATUS_OK, n_steps, -1, row
