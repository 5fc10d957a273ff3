"""Right-hand side of the line's equations of motion (adhesion model).

Paper equations {3}-{10} with the settlements of physics-notes sections 1, 2 and 5.
The span equations are written with the unstretched web flux ``q`` through each
roller (physics-notes 7): ``L de_k/dt = q_{k+1} - q_k + (1 - e_k) dL_k/dt``. For an
adhering roller ``q_n = v_n (1 - e_{n-1})``, which turns this into the paper's
{5} / {9} / {10} exactly; slip models replace ``q_n`` of a slipping roller without
touching the rest (that is why the flux is carried explicitly).

This function is the hot loop: reciprocals of constant parameters are precomputed
(divisions dominate its cost otherwise) and each strain is computed once.
"""

from __future__ import annotations

import math

from .jit import numba
from .parts import ALL_PARTS

from .layout import (
    CTRL_CURRENT, CTRL_DANCER_TRIM, CTRL_IDEAL, CTRL_NONE, CTRL_SHAFT_TORQUE, CTRL_SPEED_PI, CTRL_TORQUE,
    GP_ANY_SLIP, GP_ENTRY_TENSION, GP_EXIT_STRAIN, GP_EXIT_TENSION, GP_INFLOW, GP_NIP_PROFILE, GP_OUTFLOW, GP_ROUNDING,
    GP_WOUND_STRAIN,
    KIND_DANCER, KIND_REWIND, KIND_UNWIND,
    RI_CONTROL, RI_GAMMA, RI_GAMMA_RATE, RI_KIND, RI_OMEGA, RI_RADIUS, RI_SPEED_INT,
    RI_ENERGY, RI_SLIDE, RI_SLIP_MODEL, RI_TRIM_INT, RI_WEB_SPEED,
    RO_COS_GAMMA, RO_CURRENT, RO_RADIUS, RO_SIN_GAMMA, RO_SPEED, RO_SPEED_REF, RO_STUCK,
    RO_BAND_WEIGHT, RO_BRAKE_TORQUE, RO_FLUX, RO_TORQUE, RO_WEB_SPEED, RO_WEB_SPEED_OUT,
    RP_ARM_IN, RP_ARM_INERTIA, RP_ARM_OUT, RP_CORE_RADIUS, RP_CURRENT_LIMIT,
    RP_FEEDFORWARD, RP_GRAVITY, RP_HOLD_TENSION, RP_INERTIA, RP_INV_INERTIA,
    RP_INV_TORQUE_PER_AMP, RP_KI, RP_KP, RP_LOADING, RP_PIVOT_DAMPING, RP_RADIUS,
    RP_RADIUS_RATE, RP_SPEED_RATIO, RP_SPRING, RP_TORQUE_PER_AMP, RP_TRIM_KI, RP_TRIM_KP,
    RP_INV_ARC_MASS, RP_SHAFT_TORQUE, RP_TRIM_SETPOINT, RP_VISCOUS, RP_WOUND_COEF,
    SLIP_DWIVEDULA_PAGILLA, SLIP_REGULARIZED, SI_DANCER_DOWN, SI_DANCER_UP, SI_TENSION, SO_LENGTH, SO_LENGTH_RATE, SO_STRAIN,
    SP_EA, SP_INV_EA, SP_INV_LENGTH, SP_LENGTH,
    SI_DAMPED, SO_SLACK, SO_TENSION, SP_RETARDATION,
)
from .equations.controls import (
    constant_current, feedforward_current, held_tension_current, speed_loop_current, trimmed_reference,
)
from .equations.dancer import arm_acceleration
from .equations.roller import (
    angular_acceleration, inverse_inertia, radius_rate, set_speed_acceleration, shaft_torque,
)
from .equations.span import dancer_lengthening, span_strain, tension_rate, tension_rate_moving, upwind_flux
from .equations.span import kelvin_voigt_tension, slack_length, span_tension
from .profile import profile_speed_accel
# the linear dancer (kinds/linear_dancer.py)
from .actuator import scheduled_actuator_force
from .equations.dancer import carriage_acceleration, carriage_lengthening
from .layout import (
    KIND_LINEAR_DANCER, RI_CARRIAGE, RI_CARRIAGE_RATE, RI_TRIM_POSITION, RO_ACTUATOR, RP_ACTUATOR_FORCE,
    RP_CARRIAGE_DAMPING, RP_CARRIAGE_GRAVITY, RP_CARRIAGE_MASS, RP_CARRIAGE_SPRING, RP_GUIDE_IN, RP_GUIDE_OUT,
)
from .friction import running_friction, scheduled_loads
# --- tension control (issue 15) ---
from .layout import CTRL_TENSION_TRIM, CTRL_WINDER_TENSION, RI_CELL_FILTER
from .tension_control import load_cell_filter, tension_control_current
# --- end tension control ---
from .slip import (
    dwivedula_pagilla_web_speed, flux_held_by_capstan, nip_forces_now, sliding_friction_force, solve_slip_fluxes,
    strains_beside,
)


@numba.njit(cache=True, error_model="numpy", inline="always")
def tension_beyond_last(i, gp, ri):
    """The tension beyond the last roller, pulling it forward: 0 for a rewind (the web is
    wound on), else the section boundary's exit tension."""
    return 0.0 if ri[i, RI_KIND] == KIND_REWIND else gp[GP_EXIT_TENSION]


@numba.njit(cache=True, error_model="numpy", inline="always")
def felt_tensions_around(i, so, gp, ri):
    """Roller i's incoming and outgoing tensions as the rollers feel them in a right-hand
    side: the spans' ``SO_TENSION`` (>= 0; a Kelvin-Voigt span's includes its damper), and
    at the ends the section boundary's (entry tension; :func:`tension_beyond_last`)."""
    t_in = so[i - 1, SO_TENSION] if i > 0 else gp[GP_ENTRY_TENSION]
    t_out = so[i, SO_TENSION] if i < so.shape[0] else tension_beyond_last(i, gp, ri)
    return t_in, t_out


@numba.njit(cache=True, error_model="numpy")
def slip_fluxes(y, ri, rp, si, sp, gp, ro, so, slip_mode):
    """Web flux and speeds over rollers whose web moves independently of them.

    Dwivedula-Pagilla rollers in slip take the web speed of {2}; regularized rollers
    the web-on-the-arc state (always); slipping stick/slip rollers the flux that holds
    their capstan constraint (jointly for neighbours). The web arrives with the strain
    of the span it comes from and leaves with that of the span it goes to, upwind in
    its direction of travel (physics-notes 9): ``q/(1 - e_from)`` arriving,
    ``q/(1 - e_to)`` leaving (the arc stretches it).

    Kept out of line (not inlined) so that the adhesion hot loop stays small.
    """
    n_r = ri.shape[0]
    for i in range(n_r):
        model = ri[i, RI_SLIP_MODEL]
        web_speed = 0.0
        if model == SLIP_DWIVEDULA_PAGILLA and slip_mode[i] != 0:
            web_speed = dwivedula_pagilla_web_speed(
                i, ro[i, RO_SPEED], so[i - 1, SO_TENSION], so[i, SO_TENSION], rp)
        elif model == SLIP_REGULARIZED:
            web_speed = y[ri[i, RI_WEB_SPEED]]
        else:
            continue
        strain_up, strain_down = strains_beside(i, ri, gp, so)
        ro[i, RO_WEB_SPEED] = web_speed
        if web_speed >= 0.0:
            ro[i, RO_FLUX] = web_speed * (1.0 - strain_up)
            ro[i, RO_WEB_SPEED_OUT] = ro[i, RO_FLUX] / (1.0 - strain_down)
        else:
            ro[i, RO_FLUX] = web_speed * (1.0 - strain_down)
            ro[i, RO_WEB_SPEED_OUT] = ro[i, RO_FLUX] / (1.0 - strain_up)
    solve_slip_fluxes(ri, rp, sp, ro, so, slip_mode)
    for i in range(n_r):
        if flux_held_by_capstan(i, ri, slip_mode):
            strain_up, strain_down = strains_beside(i, ri, gp, so)
            flux = ro[i, RO_FLUX]
            if flux >= 0.0:
                ro[i, RO_WEB_SPEED] = flux / (1.0 - strain_up)
                ro[i, RO_WEB_SPEED_OUT] = flux / (1.0 - strain_down)
            else:
                ro[i, RO_WEB_SPEED] = flux / (1.0 - strain_down)
                ro[i, RO_WEB_SPEED_OUT] = flux / (1.0 - strain_up)


@numba.njit(cache=True, error_model="numpy")
def slipping_friction_force(i, t_in, t_out, y, dy, ri, rp, ro, slip_mode):
    """Friction force the web exerts on a slipping (or regularized) roller's surface [N],
    and the rates of its sliding distance, friction energy and arc web speed.

    On a slipping roller ``t_out - t_in`` is exact for a massless web on the arc
    (physics-notes 4); SFDR drives it by ``Ind mu_d F_n`` instead (paper {17}); the
    regularized model by its tanh capstan traction, the arc web obeying
    ``m dw/dt = t_out - t_in - traction``.
    """
    slip_velocity = ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED]
    friction_force = sliding_friction_force(i, t_in, t_out, slip_velocity, ri, rp, slip_mode)
    if ri[i, RI_SLIP_MODEL] == SLIP_REGULARIZED:
        dy[ri[i, RI_WEB_SPEED]] = (t_out - t_in - friction_force) * rp[i, RP_INV_ARC_MASS]
    k_slide = ri[i, RI_SLIDE]
    if k_slide >= 0:
        dy[k_slide] = abs(slip_velocity)
        dy[ri[i, RI_ENERGY]] = abs(friction_force * slip_velocity)
    return friction_force


# Not inlined (numba's inline="always" would re-type and re-compile the whole right-hand
# side at each of its call sites: five in the general step alone); a call per stage costs
# little beside the right-hand side itself.
@numba.njit(cache=True, error_model="numpy")
def line_rhs_at(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so,
                parts=ALL_PARTS):
    """Evaluate dy/dt at (t, y) given the line speed and acceleration at t.

    The integrator evaluates the profile once per distinct time (three per RK4 step,
    one shared between steps) and passes it in; :func:`line_rhs` is the plain form.

    ``stuck`` and ``direction`` are the per-step friction modes (held by stiction;
    sign of the Coulomb torque's opposition), fixed for the whole RK4 step.
    ``ro[:, RO_TORQUE]`` receives every roller's net torque excluding Coulomb
    friction, which the mode update uses to decide breakaway.

    ``parts``: None compiles it without the optional elements' code (for a line that
    has none of them: :func:`webline.kernel.parts.needed_parts`); ``ALL_PARTS``, the
    default, with all of it. The general step gives ``ALL_PARTS`` (a short run of a plain
    line compiles both forms: the stability estimate's pruned one and the general step's
    whole one).
    """
    n_r = ri.shape[0]
    n_s = si.shape[0]
    for j in range(dy.shape[0]):
        dy[j] = 0.0

    # Roller kinematics: radius, surface speed, and a dancer's sin and cos.
    for i in range(n_r):
        k_radius = ri[i, RI_RADIUS]
        radius = y[k_radius] if k_radius >= 0 else rp[i, RP_RADIUS]
        ro[i, RO_RADIUS] = radius
        if ri[i, RI_CONTROL] == CTRL_IDEAL:
            ro[i, RO_SPEED] = rp[i, RP_SPEED_RATIO] * v_line
        else:
            ro[i, RO_SPEED] = radius * y[ri[i, RI_OMEGA]]
        ro[i, RO_STUCK] = stuck[i]
        if ri[i, RI_KIND] == KIND_DANCER:
            gamma = y[ri[i, RI_GAMMA]]
            ro[i, RO_SIN_GAMMA] = math.sin(gamma)
            ro[i, RO_COS_GAMMA] = math.cos(gamma)

    # Span strains, lengths and length rates: a dancer lengthens both its spans by
    # arm * sin(gamma) (paper {9}, {10}; physics-notes 2 for the cos(gamma) in the rate).
    # The state is the virtual tension z; the web carries max(z, 0) and its strain
    # (physics-notes 10: a slack span's web is unstretched, and so is what leaves it).
    for k in range(n_s):
        tension = span_tension(y[si[k, SI_TENSION]])
        so[k, SO_TENSION] = tension
        so[k, SO_STRAIN] = span_strain(tension, sp[k, SP_INV_EA])
        length = sp[k, SP_LENGTH]
        rate = 0.0
        up = si[k, SI_DANCER_UP]
        if parts is not None and up >= 0 and ri[up, RI_KIND] == KIND_LINEAR_DANCER:  # a carriage: by guide_out x
            length, rate = carriage_lengthening(length, rate, rp[up, RP_GUIDE_OUT], y[ri[up, RI_CARRIAGE]],
                                                y[ri[up, RI_CARRIAGE_RATE]])
        elif up >= 0:
            length, rate = dancer_lengthening(length, rate, rp[up, RP_ARM_OUT], ro[up, RO_SIN_GAMMA],
                                              ro[up, RO_COS_GAMMA], y[ri[up, RI_GAMMA_RATE]])
        down = si[k, SI_DANCER_DOWN]
        if parts is not None and down >= 0 and ri[down, RI_KIND] == KIND_LINEAR_DANCER:
            length, rate = carriage_lengthening(length, rate, rp[down, RP_GUIDE_IN], y[ri[down, RI_CARRIAGE]],
                                                y[ri[down, RI_CARRIAGE_RATE]])
        elif down >= 0:
            length, rate = dancer_lengthening(length, rate, rp[down, RP_ARM_IN], ro[down, RO_SIN_GAMMA],
                                              ro[down, RO_COS_GAMMA], y[ri[down, RI_GAMMA_RATE]])
        so[k, SO_LENGTH] = length
        so[k, SO_LENGTH_RATE] = rate
        so[k, SO_SLACK] = slack_length(y[si[k, SI_TENSION]], sp[k, SP_INV_EA], length)

    # Web flux over each roller. Adhesion: the web moves with the roller surface and
    # carries over it the strain of the span it comes from (strain transport, the
    # v_n t_{n-1} term of {5}), upwind in the direction of travel (physics-notes 9):
    # q_n = v_n (1 - e_{n-1}) when v_n >= 0, q_n = v_n (1 - e_n) when v_n < 0. At the
    # ends the web comes from the section boundary: the unwind's wound-in strain (or the
    # upstream boundary's) running forward, the exit strain running backwards (a rewind:
    # the strain of its incoming span, at which its outer layers were wound). A slipping
    # stick/slip roller's flux is instead the one that holds its capstan constraint
    # (physics-notes 4).
    strain_up = gp[GP_WOUND_STRAIN]
    if ri[n_r - 1, RI_KIND] == KIND_REWIND:
        strain_exit = so[n_s - 1, SO_STRAIN]
    else:
        strain_exit = gp[GP_EXIT_STRAIN]
    for i in range(n_r):
        speed = ro[i, RO_SPEED]
        strain_down = so[i, SO_STRAIN] if i < n_s else strain_exit
        ro[i, RO_FLUX] = upwind_flux(speed, strain_up, strain_down)
        ro[i, RO_WEB_SPEED] = speed
        ro[i, RO_WEB_SPEED_OUT] = speed
        strain_up = strain_down
    any_slip = gp[GP_ANY_SLIP] != 0.0
    if parts is not None and gp[GP_NIP_PROFILE] != 0.0:
        nip_forces_now(t, ri, di, df, ro)  # a nip's force profile: N(t), dN/dt (kinds/nip.py)
    if parts is not None and any_slip:
        slip_fluxes(y, ri, rp, si, sp, gp, ro, so, slip_mode)

    # Span tensions, paper {5} / {9} / {10} in flux form (physics-notes 7), on the virtual
    # tension z: its own strain z / EA in the (1 - e) L' term keeps the web inventory
    # L (1 - z / EA) = L + S exact through slack (physics-notes 10).
    for k in range(n_s):
        k_z = si[k, SI_TENSION]
        strain = span_strain(y[k_z], sp[k, SP_INV_EA])
        if si[k, SI_DANCER_UP] >= 0 or si[k, SI_DANCER_DOWN] >= 0:
            dy[k_z] = tension_rate_moving(sp[k, SP_EA], ro[k, RO_FLUX], ro[k + 1, RO_FLUX],
                                          strain, so[k, SO_LENGTH_RATE], so[k, SO_LENGTH])
        else:
            dy[k_z] = tension_rate(sp[k, SP_EA], ro[k, RO_FLUX], ro[k + 1, RO_FLUX],
                                   strain, so[k, SO_LENGTH_RATE], sp[k, SP_INV_LENGTH])
        if si[k, SI_DAMPED] > 0:
            # Kelvin-Voigt: the rollers feel z + d_r dz/dt, the span's own rate (physics-notes 10)
            so[k, SO_TENSION] = kelvin_voigt_tension(y[k_z], dy[k_z], sp[k, SP_RETARDATION])
    dy[int(gp[GP_INFLOW])] = ro[0, RO_FLUX]
    dy[int(gp[GP_OUTFLOW])] = ro[n_r - 1, RO_FLUX]

    # Rollers: torques, controllers, and the dancer arm.
    has_loads = di.shape[0] > 0
    for i in range(n_r):
        kind = ri[i, RI_KIND]
        control = ri[i, RI_CONTROL]
        radius = ro[i, RO_RADIUS]
        t_in, t_out = felt_tensions_around(i, so, gp, ri)  # what the web carries, >= 0
        k_omega = ri[i, RI_OMEGA]
        omega = y[k_omega]

        # Web tension torque (paper {3}, {4}, {6}, {7} divided by R) and viscous drag.
        # On a slipping roller the same R (t_out - t_in) is exact for a massless web on
        # the arc (physics-notes 4); the SFDR model drives it by sliding friction
        # Ind mu_d F_n R instead (paper {17}).
        friction_force = t_out - t_in
        if parts is not None and any_slip and (slip_mode[i] != 0 or ri[i, RI_WEB_SPEED] >= 0):
            friction_force = slipping_friction_force(i, t_in, t_out, y, dy, ri, rp, ro, slip_mode)
        torque = shaft_torque(radius, friction_force, rp[i, RP_VISCOUS], omega)
        # Scheduled loads at t: applied torques (disturbances) add to the torque; the
        # brakes' levels set their Coulomb friction (running_friction, and the stiction
        # decision, which reads them from ro).
        brake_torque = 0.0
        band_weight = 0.0
        if has_loads:
            applied, brake_torque, band_weight = scheduled_loads(i, t, di, df)
            torque += applied
        ro[i, RO_BRAKE_TORQUE] = brake_torque
        ro[i, RO_BAND_WEIGHT] = band_weight

        if control == CTRL_NONE:
            ro[i, RO_TORQUE] = torque
            if stuck[i] == 0:
                if direction[i] != 0.0:  # only rollers with Coulomb-type friction get a direction
                    torque -= running_friction(
                        i, omega, direction[i], brake_torque, band_weight, ri, rp) * direction[i]
                dy[k_omega] = angular_acceleration(torque, rp[i, RP_INV_INERTIA])
        else:
            speed = ro[i, RO_SPEED]
            inv_inertia = inverse_inertia(radius, rp[i, RP_WOUND_COEF], rp[i, RP_INV_INERTIA], rp[i, RP_INERTIA],
                                          rp[i, RP_CORE_RADIUS])
            current = 0.0
            reference = 0.0
            if control == CTRL_SPEED_PI or control == CTRL_DANCER_TRIM:
                reference = rp[i, RP_SPEED_RATIO] * v_line
                if control == CTRL_DANCER_TRIM:
                    # the watched dancer's arm angle or carriage position (compile.py)
                    angle_error = rp[i, RP_TRIM_SETPOINT] - y[ri[i, RI_TRIM_POSITION]]
                    k_trim = ri[i, RI_TRIM_INT]
                    reference = trimmed_reference(reference, rp[i, RP_TRIM_KP], angle_error, y[k_trim])
                    dy[k_trim] = rp[i, RP_TRIM_KI] * angle_error
                error = reference - speed
                feedforward = 0.0
                if rp[i, RP_FEEDFORWARD] != 0.0:
                    # current that gives the roller the profile's angular acceleration
                    feedforward = feedforward_current(rp[i, RP_SPEED_RATIO], a_line, radius, inv_inertia,
                                                      rp[i, RP_INV_TORQUE_PER_AMP])
                k_int = ri[i, RI_SPEED_INT]
                current, integrate = speed_loop_current(rp[i, RP_KP], rp[i, RP_CURRENT_LIMIT], error, y[k_int],
                                                        feedforward)
                if integrate:
                    dy[k_int] = rp[i, RP_KI] * error
            elif control == CTRL_TORQUE:
                # Open-loop torque holding a tension: braking at the unwind, pulling at the rewind.
                sense = -1.0 if kind == KIND_UNWIND else 1.0
                current = held_tension_current(sense, rp[i, RP_HOLD_TENSION], radius, rp[i, RP_INV_TORQUE_PER_AMP],
                                               rp[i, RP_CURRENT_LIMIT])
            elif control == CTRL_CURRENT:
                # Open-loop current, saturated at the drive's limit: shaft torque K_m u / GR.
                current = constant_current(rp[i, RP_HOLD_TENSION], rp[i, RP_CURRENT_LIMIT])
            elif parts is not None and (control == CTRL_TENSION_TRIM or control == CTRL_WINDER_TENSION):
                # Tension control (issue 15): draw control or winder tension (kernel/tension_control.py).
                current, reference = tension_control_current(i, control, kind, t, v_line, a_line, y, dy, ri, rp, so,
                                                             radius, speed, omega, inv_inertia)
            torque += rp[i, RP_TORQUE_PER_AMP] * current
            if control == CTRL_SHAFT_TORQUE:
                # Open-loop torque given at the shaft: no motor constant involved; the
                # current shown is the one a motor would draw for it (0 without one).
                torque += rp[i, RP_SHAFT_TORQUE]
                current = rp[i, RP_SHAFT_TORQUE] * rp[i, RP_INV_TORQUE_PER_AMP]
            ro[i, RO_CURRENT] = current
            ro[i, RO_SPEED_REF] = reference
            ro[i, RO_TORQUE] = torque
            if control == CTRL_IDEAL:
                dy[k_omega] = set_speed_acceleration(rp[i, RP_SPEED_RATIO], a_line, radius)
            elif stuck[i] == 0:
                if direction[i] != 0.0:
                    torque -= running_friction(
                        i, omega, direction[i], brake_torque, band_weight, ri, rp) * direction[i]
                dy[k_omega] = angular_acceleration(torque, inv_inertia)

            k_radius = ri[i, RI_RADIUS]
            if k_radius >= 0:
                # One web thickness per turn: dR/dt = -/+ h v / (2 pi R) (physics-notes 2).
                sense = -1.0 if kind == KIND_UNWIND else 1.0
                dy[k_radius] = radius_rate(sense, rp[i, RP_RADIUS_RATE], omega)

        if kind == KIND_DANCER:
            gamma = y[ri[i, RI_GAMMA]]
            gamma_rate = y[ri[i, RI_GAMMA_RATE]]
            # Paper {8}, with each tension's moment arm equal to dL/dgamma (physics-notes 2).
            dy[ri[i, RI_GAMMA]] = gamma_rate
            dy[ri[i, RI_GAMMA_RATE]] = arm_acceleration(
                gamma, gamma_rate, t_in, t_out, ro[i, RO_SIN_GAMMA], ro[i, RO_COS_GAMMA], rp[i, RP_PIVOT_DAMPING],
                rp[i, RP_SPRING], rp[i, RP_LOADING], rp[i, RP_ARM_IN], rp[i, RP_ARM_OUT], rp[i, RP_GRAVITY],
                rp[i, RP_ARM_INERTIA])
        elif parts is not None and kind == KIND_LINEAR_DANCER:
            # The carriage: m x'' = F - (guide_in t_in + guide_out t_out) - c x' - k x + m g_x
            # (kinds/linear_dancer.py; each tension's force is its span's dL/dx, physics-notes 2).
            actuator = rp[i, RP_ACTUATOR_FORCE]
            if has_loads:
                actuator += scheduled_actuator_force(i, t, di, df)
            ro[i, RO_ACTUATOR] = actuator
            carriage_speed = y[ri[i, RI_CARRIAGE_RATE]]
            dy[ri[i, RI_CARRIAGE]] = carriage_speed
            dy[ri[i, RI_CARRIAGE_RATE]] = carriage_acceleration(
                y[ri[i, RI_CARRIAGE]], carriage_speed, t_in, t_out, actuator, rp[i, RP_CARRIAGE_DAMPING],
                rp[i, RP_CARRIAGE_SPRING], rp[i, RP_GUIDE_IN], rp[i, RP_GUIDE_OUT], rp[i, RP_CARRIAGE_GRAVITY],
                rp[i, RP_CARRIAGE_MASS])

        # Tension control (issue 15): a load cell's first-order filter.
        if parts is not None and ri[i, RI_CELL_FILTER] >= 0:
            load_cell_filter(i, t_in, t_out, y, dy, ri, rp)


@numba.njit(cache=True, error_model="numpy")
def line_rhs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
             parts=ALL_PARTS):
    """Evaluate dy/dt at (t, y); fill the per-roller (ro) and per-span (so) outputs.

    ``stuck`` and ``direction`` are the per-step friction modes (held by stiction;
    sign of the Coulomb torque's opposition). ``ro[:, RO_TORQUE]`` receives every
    roller's net torque excluding Coulomb friction. ``parts``: as :func:`line_rhs_at`.
    """
    v_line, a_line = profile_speed_accel(t, knot_t, knot_v, gp[GP_ROUNDING])
    line_rhs_at(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, parts)
