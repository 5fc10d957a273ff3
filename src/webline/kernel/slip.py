"""Slip between web and roller: the paper's models and the stick/slip model.

- Whitworth's redistribution {14}, {15}: when a roller's tension ratio leaves the
  capstan cone, the two tensions are replaced by the pair on the cone that keeps the
  two spans' combined elongation ``t_in L_in / EA_in + t_out L_out / EA_out``.
- The SFDR normal force {16}, {22}: the resultant of the two tensions along the wrap
  bisector.
- The stick/slip model's web flux (physics-notes 4 and 7): in slip, the unstretched
  flux over the roller is the algebraic variable that keeps ``t_out = k t_in``
  (``k = e^{Ind mu_k theta}``) for all time; adjacent slipping rollers give a
  tridiagonal system, solved by the Thomas algorithm.
- Capstan limits that change along a run (air entrainment, a COF that falls with
  slip speed): recomputed at each step start from the state there.
- The Dwivedula-Pagilla web speed {2} and the regularized (tanh) capstan traction.
"""

from __future__ import annotations

import math

from .jit import numba

from .contact import TRACTION_LOST_AT  # film height, in roughnesses, where traction is gone
from .friction import in_window, window_level
from .layout import (
    DF_END, DF_RATE, DF_START, DF_TORQUE, DI_KIND, DI_ROLLER, LOAD_NIP_FORCE,
    RI_NIP_PROFILE, RO_NIP_FORCE, RO_NIP_FORCE_RATE, RP_NIP_COF_KINETIC, RP_NIP_COF_STATIC,
    RP_NIP_GRIP_KINETIC, RP_NIP_GRIP_STATIC,
    GP_EXIT_STRAIN, GP_WOUND_STRAIN, KIND_REWIND, RI_KIND,
    RO_CAPSTAN_NOW_KINETIC, RO_CAPSTAN_NOW_STATIC, RO_FILM, RO_FLUX, RO_MU_EFF, RO_SPEED,
    RO_TRI_C, RO_TRI_D, RO_WEB_SPEED, RI_SFDR_TORQUE, RI_SLIP_MODEL, RI_VARIABLE_COF,
    RP_AIR_FILM_COEF, RP_BISECTOR_X, RP_BISECTOR_Y, RP_CAPSTAN_KINETIC, RP_CAPSTAN_STATIC,
    RP_COF_DECAY_SPEED, RP_COS_IN, RP_COS_OUT, RP_DP_B, RP_DP_P, RP_MU_KINETIC, RP_MU_STATIC,
    RP_REG_SPEED, RP_ROUGHNESS, RP_SIN_IN, RP_SIN_OUT, RP_WRAP, SLIP_REGULARIZED, SLIP_SFDR, SLIP_STICK_SLIP,
    SO_LENGTH, SO_LENGTH_RATE, SO_STRAIN, SP_EA,
)



@numba.njit(cache=True, error_model="numpy", inline="always")
def capstan_static(i, ri, rp, ro):
    """e^{mu_s theta} of roller i now (it changes with the air film)."""
    if ri[i, RI_VARIABLE_COF] != 0:
        return ro[i, RO_CAPSTAN_NOW_STATIC]
    return rp[i, RP_CAPSTAN_STATIC]


@numba.njit(cache=True, error_model="numpy", inline="always")
def capstan_kinetic(i, ri, rp, ro):
    """e^{mu_k theta} of roller i now (air film, slip-speed dependent COF)."""
    if ri[i, RI_VARIABLE_COF] != 0:
        return ro[i, RO_CAPSTAN_NOW_KINETIC]
    return rp[i, RP_CAPSTAN_KINETIC]


# -- the nip (physics-notes 10, kinds/nip.py) -------------------------------------------

@numba.njit(cache=True, error_model="numpy", inline="always")
def nip_grip_static(i, ri, rp, ro):
    """G_s = g mu_s N of roller i now [N]: a nip's static grip (its force may follow a
    profile), 0 on every other roller."""
    if ri[i, RI_NIP_PROFILE] == 1:
        return rp[i, RP_NIP_COF_STATIC] * ro[i, RO_NIP_FORCE]
    return rp[i, RP_NIP_GRIP_STATIC]


@numba.njit(cache=True, error_model="numpy", inline="always")
def nip_grip_kinetic(i, ri, rp, ro):
    """G_k = g mu_k N now [N], the nip's pull on the web sliding through it; 0 elsewhere."""
    if ri[i, RI_NIP_PROFILE] == 1:
        return rp[i, RP_NIP_COF_KINETIC] * ro[i, RO_NIP_FORCE]
    return rp[i, RP_NIP_GRIP_KINETIC]


@numba.njit(cache=True, error_model="numpy")
def nip_forces_now(t, ri, di, df, ro):
    """N(t) and dN/dt of every nip whose force follows a profile, from its load rows
    (pieces ``force + rate (t - start)`` in ``[start, end)``, as a brake's level)."""
    for i in range(ri.shape[0]):
        if ri[i, RI_NIP_PROFILE] == 1:
            ro[i, RO_NIP_FORCE] = 0.0
            ro[i, RO_NIP_FORCE_RATE] = 0.0
    for d in range(di.shape[0]):
        if di[d, DI_KIND] == LOAD_NIP_FORCE and in_window(t, df[d, DF_START], df[d, DF_END]):
            i = di[d, DI_ROLLER]
            ro[i, RO_NIP_FORCE] += window_level(t, df[d, DF_START], df[d, DF_TORQUE], df[d, DF_RATE])
            ro[i, RO_NIP_FORCE_RATE] += df[d, DF_RATE]


@numba.njit(cache=True, error_model="numpy", inline="always")
def nip_offset_rate(i, ri, rp, ro, slip_mode, k):
    """d/dt of the offset c of a slipping nip's constraint ``t_out = a t_in + c``
    (``c = G_k`` slip+, ``-G_k / k`` slip-; switching.kinetic_offset): ``g mu_k dN/dt``
    (or ``-g mu_k dN/dt / k``) while its force follows a profile, else 0."""
    if ri[i, RI_NIP_PROFILE] != 1:
        return 0.0
    rate = rp[i, RP_NIP_COF_KINETIC] * ro[i, RO_NIP_FORCE_RATE]
    return rate if slip_mode[i] > 0 else -rate / k


@numba.njit(cache=True, error_model="numpy", inline="always")
def air_traction_factor(film, roughness):
    """mu_eff / mu: 1 up to h0 = sigma, falling linearly to 0 at 3 sigma (physics-notes 4).

    The compiled scalar form of :func:`webline.air.traction_fraction` (vectorised NumPy,
    which numba cannot call); tests/test_slip_models.py checks the two agree."""
    if film <= roughness:
        return 1.0
    if film >= TRACTION_LOST_AT * roughness:
        return 0.0
    return (TRACTION_LOST_AT * roughness - film) / ((TRACTION_LOST_AT - 1.0) * roughness)


@numba.njit(cache=True, error_model="numpy")
def update_contact_limits(i, t_in, t_out, rp, ro):
    """Capstan limits of a variable-COF roller from the state at a step start.

    Air film ``h0 = 0.643 R (12 mu_air U / T_w)^(2/3)`` with ``U`` the mean of web and
    roller surface speeds and ``T_w`` the mean tension per width (coefficient
    precomputed); a slipping roller's kinetic COF falls from mu_s to mu_k as
    ``exp(-|slip velocity| / v_d)``. Returns the new kinetic ratio."""
    factor = 1.0
    coef = rp[i, RP_AIR_FILM_COEF]
    if coef > 0.0:
        mean_speed = abs(0.5 * (ro[i, RO_WEB_SPEED] + ro[i, RO_SPEED]))
        tension = max(0.5 * (t_in + t_out), 1e-12)
        film = coef * (mean_speed / tension) ** (2.0 / 3.0)
        ro[i, RO_FILM] = film
        factor = air_traction_factor(film, rp[i, RP_ROUGHNESS])
    mu_s = rp[i, RP_MU_STATIC]
    mu_k = rp[i, RP_MU_KINETIC]
    decay = rp[i, RP_COF_DECAY_SPEED]
    if decay > 0.0:
        slip_speed = abs(ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED])
        mu_k = mu_k + (mu_s - mu_k) * math.exp(-slip_speed / decay)
    theta = rp[i, RP_WRAP]
    ro[i, RO_MU_EFF] = factor * mu_s
    ro[i, RO_CAPSTAN_NOW_STATIC] = math.exp(factor * mu_s * theta)
    ro[i, RO_CAPSTAN_NOW_KINETIC] = math.exp(factor * mu_k * theta)
    return ro[i, RO_CAPSTAN_NOW_KINETIC]


@numba.njit(cache=True, error_model="numpy", inline="always")
def flux_held_by_capstan(i, ri, slip_mode):
    """True for a slipping stick/slip roller: its web flux is the algebraic variable
    that holds the capstan constraint (solved jointly with slipping neighbours)."""
    return ri[i, RI_SLIP_MODEL] == SLIP_STICK_SLIP and slip_mode[i] != 0


@numba.njit(cache=True, error_model="numpy", inline="always")
def sliding_friction_force(i, t_in, t_out, slip_velocity, ri, rp, slip_mode):
    """Friction force of the web on roller i's surface [N], as its slip model has it.

    ``t_out - t_in`` (adhesion, and a slipping roller under a massless web: exact,
    physics-notes 4); SFDR's ``Ind mu_d F_n`` while an SFDR roller (or a stick/slip one
    with ``stick_slip_torque = "sfdr"``) slips (paper {17}); the regularized model's
    tanh capstan traction at its slip velocity, always.
    """
    model = ri[i, RI_SLIP_MODEL]
    if slip_mode[i] != 0 and (model == SLIP_SFDR or (model == SLIP_STICK_SLIP and ri[i, RI_SFDR_TORQUE] != 0)):
        normal, _, _ = web_force_on_roller(i, t_in, t_out, rp)
        return slip_mode[i] * rp[i, RP_MU_KINETIC] * normal
    if model == SLIP_REGULARIZED:
        return regularized_traction(i, slip_velocity, t_in, rp)
    return t_out - t_in


@numba.njit(cache=True, error_model="numpy", inline="always")
def dwivedula_pagilla_web_speed(i, roller_speed, t_in, t_out, rp):
    """Web speed over a slipping roller from paper {2},
    ``v_r = v + (t_in / b) [1 - p (1 - e^{-mu theta}) - t_out / t_in]``, solved for v.

    The paper's single ``mu`` is taken as the kinetic COF (the web is sliding); the
    model's switching (webline's choice, docs/models.md) uses the static one."""
    retained = 1.0 - rp[i, RP_DP_P] * (1.0 - 1.0 / rp[i, RP_CAPSTAN_KINETIC])
    return roller_speed + (t_out - retained * t_in) / rp[i, RP_DP_B]


@numba.njit(cache=True, error_model="numpy", inline="always")
def regularized_traction(i, slip_velocity, t_in, rp):
    """Tension difference the contact carries at a given slip velocity, the capstan
    with a tanh-smoothed sign: ``t_in (e^{mu_k theta tanh(s / v_s)} - 1)`` [N]."""
    exponent = math.log(rp[i, RP_CAPSTAN_KINETIC]) * math.tanh(slip_velocity / rp[i, RP_REG_SPEED])
    return t_in * (math.exp(exponent) - 1.0)


@numba.njit(cache=True, error_model="numpy", inline="always")
def whitworth_redistribute(t_in, t_out, length_in, length_out, ea_in, ea_out, ratio):
    """Paper {14}, {15}: the tensions on the capstan limit ``t_out = ratio * t_in`` that
    keep the combined elongation of the two spans; ``phi = EA_in / EA_out``."""
    phi = ea_in / ea_out
    slip_in = (t_in * length_in + phi * t_out * length_out) / (length_in + length_out * phi * ratio)
    return slip_in, slip_in * ratio


@numba.njit(cache=True, error_model="numpy", inline="always")
def web_force_on_roller(i, t_in, t_out, rp):
    """Resultant web force on roller ``i`` (the load-cell force) and its component along
    the wrap bisector, the SFDR normal force F_n (paper appendix {20}-{22}).

    The incoming span pulls the roller back along its direction of travel, the
    outgoing span forward along its own: ``F = t_out d_out - t_in d_in``. For a
    symmetric wrap ``|F| = F_n = 2 t sin(theta / 2)``.

    Deliberate deviation from the paper (docs/models.md, SFDR): F_n is the projection
    ``F . b`` of the web force on the wrap bisector b, not {22}'s ``F_x / cos(delta)``
    (delta the bisector's angle from the horizontal). The two agree only for equal
    tensions, when F lies along b; with unequal tensions {22} also counts the part of
    F across the bisector, and it divides by zero when the bisector is vertical (a
    roller wrapped from below or above, the usual idler), where the projection is
    well defined.
    """
    fx = t_out * rp[i, RP_COS_OUT] - t_in * rp[i, RP_COS_IN]
    fy = t_out * rp[i, RP_SIN_OUT] - t_in * rp[i, RP_SIN_IN]
    normal = fx * rp[i, RP_BISECTOR_X] + fy * rp[i, RP_BISECTOR_Y]
    return normal, fx, fy


@numba.njit(cache=True, error_model="numpy", inline="always")
def strains_beside(i, ri, gp, so):
    """Strains of the web on either side of roller i, (upstream, downstream) in the
    forward sense: its two spans, or the section boundary's at an end roller (the
    wound-in or upstream boundary strain before the first roller; after the last, the
    exit strain, or for a rewind the strain of its incoming span, at which its outer
    layers were wound)."""
    n_s = so.shape[0]
    strain_up = so[i - 1, SO_STRAIN] if i > 0 else gp[GP_WOUND_STRAIN]
    if i < n_s:
        strain_down = so[i, SO_STRAIN]
    elif ri[i, RI_KIND] == KIND_REWIND:
        strain_down = so[n_s - 1, SO_STRAIN]
    else:
        strain_down = gp[GP_EXIT_STRAIN]
    return strain_up, strain_down


@numba.njit(cache=True, error_model="numpy", inline="always")
def solve_slip_fluxes(ri, rp, sp, ro, so, slip_mode):
    """Replace the flux of every slipping stick/slip roller by the one that keeps its
    capstan constraint (physics-notes 7, extended to changing span lengths and to
    neighbouring spans of different EA).

    For roller i between spans a = i-1 and b = i, with ``k' = k EA_a / EA_b`` the
    constraint ``de_b/dt = k' de_a/dt`` reads

        (k'/L_a) q_{i-1} - (1/L_b + k'/L_a) q_i + (1/L_b) q_{i+1}
            = -(1 - e_b) L_b'/L_b + k' (1 - e_a) L_a'/L_a

    where the flux of an adhering neighbour is known. Runs of adjacent slipping
    rollers are solved together (Thomas algorithm, forward sweep into RO_TRI_*).

    At an end roller the section boundary holds the tension on its far side constant:
    it acts as a span of infinite length (1/L = 0, its strain never changes), so the
    first roller's row reads ``q_1 - q_0 = -(1 - e_b) L_b'`` (span 1 held at
    ``k t_entry``) and the last roller's ``q_n - q_{n-1} = -(1 - e_a) L_a'`` (its
    incoming span held at ``t_exit / k``): the slipping roller passes exactly the web
    its span's neighbour passes. compile_line refuses lines where every roller, both
    ends included, could slip at once (the run's tensions would be fixed from both
    boundaries: no solution).
    """
    n_r = ri.shape[0]
    n_s = so.shape[0]
    i = 0
    while i < n_r:
        if not flux_held_by_capstan(i, ri, slip_mode):
            i += 1
            continue
        first = i
        while i < n_r and flux_held_by_capstan(i, ri, slip_mode):
            a = i - 1
            b = i
            k = capstan_kinetic(i, ri, rp, ro)
            if slip_mode[i] < 0:
                k = 1.0 / k
            # the boundary beyond an end roller: a span of infinite length (strain constant)
            k_eff = k * sp[a, SP_EA] / sp[b, SP_EA] if a >= 0 and b < n_s else k
            inv_la = 0.0
            inv_lb = 0.0
            rate_a = 0.0
            rate_b = 0.0
            if a >= 0:
                inv_la = 1.0 / so[a, SO_LENGTH]
                rate_a = k_eff * (1.0 - so[a, SO_STRAIN]) * so[a, SO_LENGTH_RATE] * inv_la
            if b < n_s:
                inv_lb = 1.0 / so[b, SO_LENGTH]
                rate_b = (1.0 - so[b, SO_STRAIN]) * so[b, SO_LENGTH_RATE] * inv_lb
            lower = k_eff * inv_la
            diag = -(inv_lb + k_eff * inv_la)
            upper = inv_lb
            rhs = -rate_b + rate_a
            if ri[i, RI_NIP_PROFILE] == 1 and b < n_s:
                # a nip's force profile moves its constraint's offset c: de_b/dt = k' de_a/dt + c'/EA_b
                # (compile_line keeps profiled nips off the section's ends)
                rhs += nip_offset_rate(i, ri, rp, ro, slip_mode, k if slip_mode[i] > 0 else 1.0 / k) / sp[b, SP_EA]
            if i == first:
                if a >= 0:
                    rhs -= lower * ro[i - 1, RO_FLUX]  # adhering upstream neighbour
                c_prev = 0.0
                d_prev = 0.0
                denom = diag
            else:
                c_prev = ro[i - 1, RO_TRI_C]
                d_prev = ro[i - 1, RO_TRI_D]
                denom = diag - lower * c_prev
            if i + 1 >= n_r or not flux_held_by_capstan(i + 1, ri, slip_mode):
                if i + 1 < n_r:
                    rhs -= upper * ro[i + 1, RO_FLUX]  # adhering downstream neighbour
                upper = 0.0
            ro[i, RO_TRI_C] = upper / denom
            ro[i, RO_TRI_D] = (rhs - (lower * d_prev if i != first else 0.0)) / denom
            i += 1
        last = i - 1
        ro[last, RO_FLUX] = ro[last, RO_TRI_D]
        for j in range(last - 1, first - 1, -1):
            ro[j, RO_FLUX] = ro[j, RO_TRI_D] - ro[j, RO_TRI_C] * ro[j + 1, RO_FLUX]
