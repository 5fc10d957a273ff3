"""The fixed-step kernel's per-step switching: friction modes (stiction, the Coulomb sign,
the stop at a zero crossing), the stick/slip transitions with the projection of a run
of slipping rollers onto its kinetic capstan limits, and Whitworth's projection.

Decided once at the start of each step from the state there and held for the four
stages: the paper's approach to switching (its ode45 event location being
"problematic"). The rules themselves are :mod:`webline.kernel.equations.modes`, which
the adaptive driver uses too.
"""

from __future__ import annotations

import math

from .jit import numba

from .layout import (
    CTRL_IDEAL, GP_ENTRY_TENSION, GP_EXIT_TENSION, GP_INFLOW, GP_OUTFLOW, RI_CONTROL, RI_ENERGY, RI_HAS_COULOMB,
    RI_SLIDE, RI_OMEGA, RI_SLIP_MODEL, RI_VARIABLE_COF, RO_CAPSTAN_NOW_KINETIC, SLIP_DWIVEDULA_PAGILLA, RO_RADIUS,
    RO_SLIP_MODE, RO_SLIP_VELOCITY, RO_SPEED, RO_TORQUE, RO_WEB_SPEED, RP_CAPSTAN_STATIC, SI_TENSION, SLIP_SFDR,
    SLIP_STICK_SLIP, SLIP_WHITWORTH, SO_LENGTH, SP_EA,
)
from .equations.modes import cone_exit, cone_exit_with_grip, friction_mode, restick_speed, slip_ends
from .equations.span import span_tension
from .friction import breakaway_torque, dry_friction_acts
from .slip import (
    capstan_kinetic, capstan_static, flux_held_by_capstan, nip_grip_kinetic, nip_grip_static, sliding_friction_force,
    update_contact_limits, whitworth_redistribute,
)
from .outputs import span_tensions_around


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
        torque = ro[i, RO_TORQUE]
        new_stuck, new_direction = friction_mode(dry_friction_acts(i, ri, rp, ro), y[ri[i, RI_OMEGA]], torque,
                                                 breakaway_torque(i, torque, ri, rp, ro))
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
def kinetic_ratio(j, ri, rp, ro, slip_mode):
    """t_out / t_in that slipping roller j holds: e^{Ind mu_k theta}."""
    k = capstan_kinetic(j, ri, rp, ro)
    return k if slip_mode[j] > 0 else 1.0 / k


@numba.njit(cache=True, error_model="numpy", inline="always")
def kinetic_offset(j, ri, rp, ro, slip_mode):
    """The nip's part of slipping roller j's constraint ``t_out = ratio t_in + offset``
    (physics-notes 10): the slack side's tension times the capstan plus the nip's pull
    G_k = g mu_k N, so ``+G_k`` when the tension rises across the roller (slack side
    upstream: ``t_out = k t_in + G_k``) and ``-G_k / k`` when it falls (slack side
    downstream: ``t_in = k t_out + G_k``). 0 on a roller without a nip."""
    grip = nip_grip_kinetic(j, ri, rp, ro)
    if slip_mode[j] > 0:
        return grip
    return -grip / capstan_kinetic(j, ri, rp, ro)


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
                tension = tension * kinetic_ratio(j, ri, rp, ro, slip_mode) + kinetic_offset(j, ri, rp, ro, slip_mode)
                k_t = si[j, SI_TENSION]
                released += so[j, SO_LENGTH] * (tension - y[k_t]) / sp[j, SP_EA]
                y[k_t] = tension
            y[int(gp[GP_INFLOW])] -= released
        else:
            tension = gp[GP_EXIT_TENSION]
            for j in range(last, first - 1, -1):  # roller j and the span before it
                tension = (tension - kinetic_offset(j, ri, rp, ro, slip_mode)) / kinetic_ratio(j, ri, rp, ro, slip_mode)
                k_t = si[j - 1, SI_TENSION]
                released += so[j - 1, SO_LENGTH] * (tension - y[k_t]) / sp[j - 1, SP_EA]
                y[k_t] = tension
            y[int(gp[GP_OUTFLOW])] += released
        return
    # t_j = factor_j t_{first-1} + offset_j along the run (offsets: nips, physics-notes 10;
    # 0.0 elsewhere, which leaves the numbers of rollers without a nip as they were)
    factor = 1.0
    offset = 0.0
    elongation = 0.0
    weight = 0.0
    shift = 0.0
    for j in range(first - 1, last + 1):
        if j >= first:
            ratio = kinetic_ratio(j, ri, rp, ro, slip_mode)
            factor *= ratio
            offset = offset * ratio + kinetic_offset(j, ri, rp, ro, slip_mode)
        compliance = so[j, SO_LENGTH] / sp[j, SP_EA]
        elongation += y[si[j, SI_TENSION]] * compliance
        weight += factor * compliance
        shift += offset * compliance
    base = (elongation - shift) / weight
    factor = 1.0
    offset = 0.0
    for j in range(first - 1, last + 1):
        if j >= first:
            ratio = kinetic_ratio(j, ri, rp, ro, slip_mode)
            factor *= ratio
            offset = offset * ratio + kinetic_offset(j, ri, rp, ro, slip_mode)
        y[si[j, SI_TENSION]] = base * factor + offset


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
            # the static cone, widened by a nip's grip g mu_s N (0 elsewhere; physics-notes 10)
            new = cone_exit_with_grip(t_in, t_out, capstan_static(i, ri, rp, ro), nip_grip_static(i, ri, rp, ro))
            if new != 0:
                slip_mode[i] = new
                record_event(t, i, 0, new, events, event_count)
                changed = True
                if model == SLIP_STICK_SLIP:
                    project = True
                    ro[i, RO_SLIP_MODE] = 2.0  # mark: entered slip this step
        else:
            if slip_ends(mode, ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED], False):
                if model == SLIP_STICK_SLIP and ri[i, RI_CONTROL] != CTRL_IDEAL:
                    # the roller takes the web's speed (a speed-set roller keeps its own)
                    y[ri[i, RI_OMEGA]] = restick_speed(ro[i, RO_WEB_SPEED], ro[i, RO_RADIUS])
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
        # the criteria on the tensions the web carries (a slack span's is 0, physics-notes 10);
        # the redistribution below on the states, which keeps the inventory with slack too
        if span_tension(t_out) - span_tension(t_in) * limit > 0.0:  # {13}: web faster than roller
            new = 1
        elif span_tension(t_out) - span_tension(t_in) / limit < 0.0:  # {12}: web slower than roller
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
            slip_velocity = flux / (1.0 - span_tension(y[k_in]) / ea_in)
            k_slide = ri[i, RI_SLIDE]
            if k_slide >= 0:
                friction_force = sliding_friction_force(i, span_tension(y[k_in]), span_tension(y[k_out]),
                                                        slip_velocity, ri, rp, slip_mode)
                y[k_slide] += abs(slip_velocity) * dt
                y[ri[i, RI_ENERGY]] += abs(friction_force * slip_velocity) * dt
        ro[i, RO_SLIP_VELOCITY] = slip_velocity
