"""Flatten a line and a scenario into the arrays the compiled kernel reads.

This is the only place that knows both the element objects and the array layout
(:mod:`webline.kernel.layout`). The state vector is packed densely: every roller
has an angular speed; wound rolls add a radius; speed loops add an integrator; a
dancer trim adds one more; a dancer adds its angle and rate; spans add their
tensions; two quadratures count the unstretched web paid out and taken up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .air import FOIL_BEARING_CONSTANT, combined_roughness
from .compile_linear_dancer import check_carriage_travel, compile_linear_dancer, linear_dancer_static_tension, pressure_rows
from .compile_nip import compile_nip
from .control import (
    ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TensionTrim, TorqueControl, WinderTension,
)
from .compile_tension import compile_load_cell, compile_tension_control
from .elements import STANDARD_GRAVITY, Dancer, DrivenRoller, LinearDancer, Rewind, Unwind, WoundRoll
from .errors import LineDefinitionError
from .kernel import layout as K
from .kinds import CONTROLLERS, ROLLER_KINDS, SLIP_MODELS, LoadCellIdler, controller_of, kind_of
from .kinds.nip import NipRoller
from .line import Line
from .scenario import Scenario

#: The kernel's kind code of each roller class (a kind built on an existing kernel
#: behaviour, such as the load-cell idler, shares that behaviour's code).
_KIND_CODE = {kind.element: kind.code for kind in ROLLER_KINDS.values()}

#: Strain above which a tension is declared a runaway: no web is elastic at 5 %.
RUNAWAY_STRAIN = 0.05


@dataclass
class CompiledLine:
    """A line and scenario as flat arrays, plus the map back to element names.

    Attributes
    ----------
    ri, rp : ndarray
        Roller integer and float parameters, one row per roller.
    si, sp : ndarray
        Span integer and float parameters, one row per span.
    gp : ndarray
        Global parameters.
    knot_t, knot_v : ndarray
        Line-speed profile corners.
    di, df : ndarray
        Torque disturbances.
    y0 : ndarray
        Initial state.
    state_names : list of (element name, quantity)
        Owner of each state, for messages and results.
    """

    line: Line
    scenario: Scenario
    ri: np.ndarray
    rp: np.ndarray
    si: np.ndarray
    sp: np.ndarray
    gp: np.ndarray
    knot_t: np.ndarray
    knot_v: np.ndarray
    di: np.ndarray
    df: np.ndarray
    y0: np.ndarray
    state_names: list[tuple[str, str]] = field(default_factory=list)

    @property
    def roller_names(self) -> list[str]:
        return [r.name for r in self.line.rollers]

    @property
    def span_names(self) -> list[str]:
        return [s.name for s in self.line.spans]

    def kernel_args(self) -> tuple:
        """The parameter arrays in the order the kernel functions take them."""
        return (self.ri, self.rp, self.si, self.sp, self.gp, self.knot_t, self.knot_v, self.di, self.df)


def default_initial_tension(line: Line, scenario: Scenario) -> float:
    """Tension at rest: given, else the dancer's static tension, else the exit tension [N]."""
    if scenario.initial_tension is not None:
        return scenario.initial_tension
    for roller in line.rollers:
        if isinstance(roller, Dancer):
            return roller.static_tension
        if isinstance(roller, LinearDancer):
            return max(linear_dancer_static_tension(roller, scenario), 0.0)
    return scenario.exit_tension


#: What each control reads from the roller's motor (webline.kinds.controllers, motor_fields):
#: a current is turned into shaft torque through K_m / GR (paper {3}, {4}, {7}), so the
#: controls that command a current need the torque constant; a shaft torque and an ideal
#: speed use no motor.
_MOTOR_FIELD_MEANING = {"torque_constant": "its torque constant K_m [N m/A], which turns the current into torque"}


def _controller_for(roller, scenario: Scenario):
    controller = scenario.control.get(roller.name)
    motorised = bool(kind_of(roller).controllers)  # the kinds that may be given a control
    if controller is None:
        if motorised and "none" not in kind_of(roller).controllers:  # a nip may run undriven
            raise LineDefinitionError(
                roller.name, "control",
                "a driven roller needs a controller in the scenario "
                "(SpeedLoop, IdealSpeed, DancerTrim, TorqueControl, ShaftTorque or ConstantCurrent)",
            )
        return None
    if not motorised:
        raise LineDefinitionError(
            roller.name, "control", f"a {roller.kind} has no motor to control", type(controller).__name__
        )
    allowed = [CONTROLLERS[name].class_name for name in kind_of(roller).controllers]
    if type(controller).__name__ not in allowed:
        names = ", ".join(allowed)
        raise LineDefinitionError(
            roller.name, "control", f"must be one of {names} for a {roller.kind}", type(controller).__name__
        )
    needed = controller_of(controller).motor_fields
    motor = getattr(roller, "motor", None)
    if needed and motor is None:
        raise LineDefinitionError(
            roller.name, "motor", f"{type(controller).__name__} commands a motor current: the roller needs a motor "
            f"with {_MOTOR_FIELD_MEANING[needed[0]]}")
    for name in needed:
        if getattr(motor, name) is None:
            raise LineDefinitionError(
                roller.name, f"motor.{name}", f"must be given: {type(controller).__name__} needs the motor's "
                f"{_MOTOR_FIELD_MEANING[name]}")
    return controller


def _load_rows(line: Line, scenario: Scenario) -> list[tuple[int, int, tuple[float, float, float, float]]]:
    """Every scheduled roller load as rows (roller, kind, (level at start, start, end, rate)):
    the scenario's torque disturbances, then each roller's friction-brake torque and
    band-brake weight profiles, one row per linear piece."""
    rows = []
    for disturbance in scenario.disturbances:
        end = disturbance.end if math.isfinite(disturbance.end) else 1e300
        rows.append((line.roller_index(disturbance.element), K.LOAD_TORQUE,
                     (disturbance.torque, disturbance.start, end, disturbance.rate)))
    rows += pressure_rows(line, scenario)
    for i, roller in enumerate(line.rollers):
        if roller.friction_brake is not None:
            rows += [(i, K.LOAD_FRICTION_BRAKE, piece) for piece in roller.friction_brake.segments()]
        band = getattr(roller, "band_brake", None)
        if band is not None:
            rows += [(i, K.LOAD_BAND_WEIGHT, piece) for piece in band.segments()]
        if isinstance(roller, NipRoller) and roller.nip_force_points is not None:
            rows += [(i, K.LOAD_NIP_FORCE, piece) for piece in roller.force_segments()]
    return rows


def span_directions(roller) -> tuple[float, float]:
    """Directions of travel of the incoming and outgoing spans [rad].

    Given angles are used as they are; when both are left at 0 they default to
    ``-wrap/2`` and ``+wrap/2``, a counter-clockwise wrap symmetric about the +y axis.
    """
    if roller.angle_in == roller.angle_out and roller.wrap is not None:
        return -0.5 * roller.wrap, 0.5 * roller.wrap
    return roller.angle_in, roller.angle_out


def _compile_contact(i, roller, n_r, line, scenario, slip_codes, ri, rp, new_state) -> None:
    """Web-roller contact: friction, wrap, span directions and the slip model."""
    angle_in, angle_out = span_directions(roller)
    rp[i, K.RP_COS_IN], rp[i, K.RP_SIN_IN] = math.cos(angle_in), math.sin(angle_in)
    rp[i, K.RP_COS_OUT], rp[i, K.RP_SIN_OUT] = math.cos(angle_out), math.sin(angle_out)
    bx = rp[i, K.RP_COS_OUT] - rp[i, K.RP_COS_IN]
    by = rp[i, K.RP_SIN_OUT] - rp[i, K.RP_SIN_IN]
    norm = math.hypot(bx, by)
    if norm > 1e-12:
        rp[i, K.RP_BISECTOR_X], rp[i, K.RP_BISECTOR_Y] = bx / norm, by / norm
    ri[i, K.RI_SLIP_MODEL] = K.SLIP_NONE
    ri[i, K.RI_SFDR_TORQUE] = 0
    ri[i, K.RI_VARIABLE_COF] = 0
    requested = scenario.slip_models.get(roller.name, "none")  # asked for this roller by name
    if isinstance(roller, WoundRoll):
        if requested != "none":
            raise LineDefinitionError(
                roller.name, "slip model",
                f"'{requested}': an {roller.kind} cannot slip: the web is wound on it (it leaves or joins "
                "the roll at the roll's surface speed); slip belongs on the rollers after or before it")
        return
    if roller.cof is None:
        if requested != "none":
            raise LineDefinitionError(roller.name, "slip model", f"'{requested}' needs a cof (web-roller friction)")
        return
    model = scenario.slip_models.get(roller.name, scenario.slip_model)
    at_boundary = not 0 < i < n_r - 1
    if at_boundary and model not in ("none", "stick_slip"):
        # The first / last roller has the section boundary's fixed tension on its far side:
        # its slip is the stick/slip flux against an infinitely long span (kernel/slip.py);
        # the projected and web-speed models are formulated between two spans only.
        if requested != "none":
            raise LineDefinitionError(
                roller.name, "slip model",
                f"'{requested}' needs spans on both sides; at the first or last roller of a section only "
                "'stick_slip' slips (against the section boundary's tension)")
        model = "none"
    mu_s = roller.cof
    mu_k = roller.kinetic_cof if roller.kinetic_cof is not None else mu_s
    rp[i, K.RP_MU_STATIC], rp[i, K.RP_MU_KINETIC] = mu_s, mu_k
    rp[i, K.RP_WRAP] = roller.wrap
    rp[i, K.RP_CAPSTAN_STATIC] = math.exp(mu_s * roller.wrap)
    rp[i, K.RP_CAPSTAN_KINETIC] = math.exp(mu_k * roller.wrap)
    ri[i, K.RI_SLIP_MODEL] = slip_codes[model]
    if model == "none":
        return
    if model == "sfdr" or scenario.stick_slip_torque == "sfdr":
        if norm <= 1e-12:
            raise LineDefinitionError(
                roller.name, "angle_out", "must differ from angle_in: the SFDR normal force needs the wrap's bisector"
            )
    ri[i, K.RI_SFDR_TORQUE] = int(model == "stick_slip" and scenario.stick_slip_torque == "sfdr")
    ri[i, K.RI_SLIDE] = new_state(roller.name, "sliding distance", 0.0)
    ri[i, K.RI_ENERGY] = new_state(roller.name, "friction energy", 0.0)
    if model == "dwivedula_pagilla":
        rp[i, K.RP_DP_P] = scenario.dwivedula_pagilla.p
        rp[i, K.RP_DP_B] = scenario.dwivedula_pagilla.b
    if model == "regularized":
        # the web on the arc gets its mass, rho A R theta, so its speed is a state
        web = line.web
        arc_mass = web.density * web.width * web.thickness * roller.radius * roller.wrap
        rp[i, K.RP_INV_ARC_MASS] = 1.0 / arc_mass
        rp[i, K.RP_REG_SPEED] = scenario.regularized_speed
        ri[i, K.RI_WEB_SPEED] = new_state(roller.name, "web speed over roller", 0.0)  # set with omega
    if model == "stick_slip":
        if roller.cof_decay_speed is not None:
            rp[i, K.RP_COF_DECAY_SPEED] = roller.cof_decay_speed
            ri[i, K.RI_VARIABLE_COF] = 1
        sigma = combined_roughness(line.web.roughness, roller.roughness)
        # A roller with no roughness given (neither its own nor the web's) stays dry: the
        # OSU rule needs sigma. One given as 0 is perfectly smooth: any film (h0 > 0)
        # lifts the web off it (air.traction_fraction). compile_line rejects air
        # entrainment that reaches no roller at all.
        if scenario.air_entrainment and sigma is not None:
            # h0 = 0.643 R (12 mu_air U / T_w)^(2/3) with T_w = t / width (physics-notes 4,
            # webline.air): the kernel multiplies this coefficient by (U / t)^(2/3)
            rp[i, K.RP_AIR_FILM_COEF] = (
                FOIL_BEARING_CONSTANT * roller.radius * (12.0 * scenario.air_viscosity * line.web.width) ** (2.0 / 3.0)
            )
            rp[i, K.RP_ROUGHNESS] = float(sigma)
            ri[i, K.RI_VARIABLE_COF] = 1


# --- Kelvin-Voigt web (physics-notes 10; docs/models.md "Slack spans and the Kelvin-Voigt web")
def _compile_span_damping(k: int, line: Line, sp, si) -> None:
    """A span's Kelvin-Voigt retardation time, the web's, and the flag the kernels branch on."""
    retardation = line.web.retardation_time
    sp[k, K.SP_RETARDATION] = retardation
    si[k, K.SI_DAMPED] = int(retardation > 0.0)


def _refuse_damping_with_slip(line: Line, ri) -> None:
    """A damped web with a slip model: refused. The slip models hold (or project onto) a
    capstan ratio between tensions that are the spans' states; a Kelvin-Voigt tension also
    holds their rates, so the stick/slip flux would solve an equation of a higher order
    (and the projected models would move tensions without their dampers)."""
    if line.web.retardation_time > 0.0 and np.any(ri[:, K.RI_SLIP_MODEL] != K.SLIP_NONE):
        slipping = [line.rollers[i].name for i in np.flatnonzero(ri[:, K.RI_SLIP_MODEL] != K.SLIP_NONE)]
        raise LineDefinitionError(
            "web", "retardation_time",
            f"a Kelvin-Voigt (damped) web runs with adhering rollers only; {', '.join(slipping)} "
            "has a slip model: set slip_model = \"none\" (or slip_models) in the scenario, or "
            "retardation_time = \"0 s\"", line.web.retardation_time)


def compile_line(line: Line, scenario: Scenario) -> CompiledLine:
    """Build the kernel's arrays and the initial state (line at rest or at v_line(0))."""
    for name in scenario.control:
        line.element(name)  # unknown names raise with suggestions
    rollers, spans = line.rollers, line.spans
    n_r, n_s = len(rollers), len(spans)
    ri = np.full((n_r, K.N_RI), -1, dtype=np.int64)
    rp = np.zeros((n_r, K.N_RP))
    si = np.full((n_s, K.N_SI), -1, dtype=np.int64)
    sp = np.zeros((n_s, K.N_SP))
    names: list[tuple[str, str]] = []
    y0: list[float] = []

    def new_state(owner: str, quantity: str, value: float) -> int:
        names.append((owner, quantity))
        y0.append(float(value))
        return len(y0) - 1

    for name in scenario.slip_models:
        line.roller_index(name)  # unknown names raise with suggestions
    slip_codes = {name: model.code for name, model in SLIP_MODELS.items()}
    tension0 = default_initial_tension(line, scenario)
    v_line0 = float(scenario.profile(0.0)[0])
    exit_tension = 0.0 if isinstance(rollers[-1], Rewind) else scenario.exit_tension
    # Upstream of the first roller: an unwind's web comes off its roll, wound at its
    # wound-in tension (physics-notes 2); a driven first roller has the section boundary
    # upstream, the web there at the initial tension, which pulls the roller back.
    wound_in = getattr(rollers[0], "wound_in_tension", None)
    wound_in = tension0 if wound_in is None else wound_in
    entry_tension = 0.0 if isinstance(rollers[0], Unwind) else wound_in

    for i, roller in enumerate(rollers):
        controller = _controller_for(roller, scenario)
        ri[i, K.RI_KIND] = _KIND_CODE[type(roller)]
        rp[i, K.RP_RADIUS] = roller.radius
        bearing = roller.bearing
        rp[i, K.RP_COULOMB] = bearing.coulomb
        rp[i, K.RP_STATIC] = bearing.breakaway
        ri[i, K.RI_HAS_COULOMB] = int(bearing.breakaway > 0.0)
        if bearing.stribeck_speed is not None:
            rp[i, K.RP_STRIBECK_SPEED] = bearing.stribeck_speed
        viscous = bearing.viscous
        motor = getattr(roller, "motor", None)
        if isinstance(roller, WoundRoll):
            rp[i, K.RP_INERTIA] = roller.core_inertia + (motor.reflected_inertia if motor is not None else 0.0)
            rp[i, K.RP_WOUND_COEF] = 0.5 * math.pi * line.web.density * line.web.width
            rp[i, K.RP_CORE_RADIUS] = roller.core_radius
            rp[i, K.RP_RADIUS_RATE] = line.web.thickness / (2.0 * math.pi)
        elif isinstance(roller, DrivenRoller):
            rp[i, K.RP_INERTIA] = roller.total_inertia
        else:
            rp[i, K.RP_INERTIA] = roller.inertia
        if motor is not None:
            viscous += motor.damping
            if motor.torque_constant is not None:
                rp[i, K.RP_TORQUE_PER_AMP] = motor.torque_constant / motor.gear_ratio
            rp[i, K.RP_CURRENT_LIMIT] = motor.current_limit
        rp[i, K.RP_VISCOUS] = viscous
        rp[i, K.RP_INV_INERTIA] = 1.0 / rp[i, K.RP_INERTIA]
        if rp[i, K.RP_TORQUE_PER_AMP] > 0:
            rp[i, K.RP_INV_TORQUE_PER_AMP] = 1.0 / rp[i, K.RP_TORQUE_PER_AMP]
        rp[i, K.RP_SPEED_RATIO] = 1.0

        ratio = getattr(controller, "speed_ratio", 1.0)
        ri[i, K.RI_OMEGA] = new_state(roller.name, "angular speed", ratio * v_line0 / roller.radius)
        if isinstance(roller, WoundRoll):
            ri[i, K.RI_RADIUS] = new_state(roller.name, "radius", roller.radius)

        t_in = tension0 if i > 0 else entry_tension
        t_out = tension0 if i < n_s else exit_tension
        holding_torque = -roller.radius * (t_out - t_in)
        if isinstance(controller, IdealSpeed):
            ri[i, K.RI_CONTROL] = K.CTRL_IDEAL
            rp[i, K.RP_SPEED_RATIO] = controller.speed_ratio
        elif isinstance(controller, (SpeedLoop, DancerTrim)):
            ri[i, K.RI_CONTROL] = K.CTRL_SPEED_PI if isinstance(controller, SpeedLoop) else K.CTRL_DANCER_TRIM
            rp[i, K.RP_KP] = controller.kp
            rp[i, K.RP_KI] = controller.ki
            rp[i, K.RP_FEEDFORWARD] = float(controller.inertia_feedforward)
            rp[i, K.RP_SPEED_RATIO] = getattr(controller, "speed_ratio", 1.0)
            # Start the integrator at the current that holds the line at rest in equilibrium.
            ri[i, K.RI_SPEED_INT] = new_state(
                roller.name, "speed loop integrator", holding_torque / rp[i, K.RP_TORQUE_PER_AMP]
            )
            if isinstance(controller, DancerTrim):
                dancer = line.element(controller.dancer)
                if not isinstance(dancer, (Dancer, LinearDancer)):
                    raise LineDefinitionError(
                        roller.name, "control.dancer", "must name a dancer (pendulum or linear)", controller.dancer
                    )
                ri[i, K.RI_TRIM_DANCER] = rollers.index(dancer)  # its watched state: RI_TRIM_POSITION, below
                rp[i, K.RP_TRIM_KP] = controller.kp_trim
                rp[i, K.RP_TRIM_KI] = controller.ki_trim
                rp[i, K.RP_TRIM_SETPOINT] = controller.setpoint
                ri[i, K.RI_TRIM_INT] = new_state(roller.name, "dancer trim integrator", 0.0)
        elif isinstance(controller, TorqueControl):
            ri[i, K.RI_CONTROL] = K.CTRL_TORQUE
            rp[i, K.RP_HOLD_TENSION] = controller.tension
        elif isinstance(controller, ShaftTorque):
            ri[i, K.RI_CONTROL] = K.CTRL_SHAFT_TORQUE
            rp[i, K.RP_SHAFT_TORQUE] = controller.torque
        elif isinstance(controller, ConstantCurrent):
            ri[i, K.RI_CONTROL] = K.CTRL_CURRENT
            rp[i, K.RP_HOLD_TENSION] = controller.current
        elif isinstance(controller, (TensionTrim, WinderTension)):
            compile_tension_control(i, roller, controller, line, ri, rp, new_state, holding_torque)
        else:
            ri[i, K.RI_CONTROL] = K.CTRL_NONE

        _compile_contact(i, roller, n_r, line, scenario, slip_codes, ri, rp, new_state)
        if isinstance(roller, NipRoller):
            compile_nip(i, roller, ri, rp)
        if isinstance(roller, LoadCellIdler):
            compile_load_cell(i, roller, n_r, ri, rp, new_state, tension0)
        if ri[i, K.RI_WEB_SPEED] >= 0:
            y0[ri[i, K.RI_WEB_SPEED]] = ratio * v_line0
        ri[i, K.RI_BAND_BRAKE] = 0
        brake = getattr(roller, "band_brake", None)
        if brake is not None:
            # the weight's profile is in the load table (_load_rows); the window here
            ri[i, K.RI_BAND_BRAKE] = 1
            ri[i, K.RI_HAS_COULOMB] = 1
            rp[i, K.RP_BRAKE_WEIGHT] = brake.weight if brake.weight is not None else 0.0
            rp[i, K.RP_BRAKE_CAPSTAN] = brake.capstan
            rp[i, K.RP_BRAKE_START] = brake.start
            rp[i, K.RP_BRAKE_END] = brake.end if math.isfinite(brake.end) else 1e300
        ri[i, K.RI_FRICTION_BRAKE] = 0
        if roller.friction_brake is not None:
            # Coulomb friction whose level follows the brake's profile: the stiction logic
            # (RI_HAS_COULOMB) holds a stopped roller up to it, so it never drives one
            ri[i, K.RI_FRICTION_BRAKE] = 1
            ri[i, K.RI_HAS_COULOMB] = 1

        if isinstance(roller, Dancer):
            rp[i, K.RP_ARM_IN] = roller.moment_arm_in
            rp[i, K.RP_ARM_OUT] = roller.moment_arm_out
            rp[i, K.RP_ARM_INERTIA] = roller.arm_inertia
            rp[i, K.RP_PIVOT_DAMPING] = roller.pivot_damping
            rp[i, K.RP_SPRING] = roller.spring
            rp[i, K.RP_LOADING] = roller.loading_torque
            rp[i, K.RP_GRAVITY] = roller.mass * STANDARD_GRAVITY * roller.cg_distance
            rp[i, K.RP_ANGLE_LIMIT] = roller.angle_limit
            ri[i, K.RI_GAMMA] = new_state(roller.name, "arm angle", roller.initial_angle)
            ri[i, K.RI_GAMMA_RATE] = new_state(roller.name, "arm rate", 0.0)
        if isinstance(roller, LinearDancer):
            compile_linear_dancer(i, roller, scenario, rp, ri, new_state)

    # a dancer trim watches its dancer's arm angle or carriage position (kinds/controllers.py)
    for i in range(n_r):
        dancer = ri[i, K.RI_TRIM_DANCER]
        if dancer >= 0:
            watched = K.RI_CARRIAGE if ri[dancer, K.RI_KIND] == K.KIND_LINEAR_DANCER else K.RI_GAMMA
            ri[i, K.RI_TRIM_POSITION] = ri[dancer, watched]

    for k, span in enumerate(spans):
        sp[k, K.SP_LENGTH] = span.length
        sp[k, K.SP_EA] = line.span_EA(span)
        sp[k, K.SP_INV_EA] = 1.0 / sp[k, K.SP_EA]
        sp[k, K.SP_INV_LENGTH] = 1.0 / span.length
        si[k, K.SI_TENSION] = new_state(span.name, "tension", tension0)
        si[k, K.SI_DANCER_UP] = k if isinstance(rollers[k], (Dancer, LinearDancer)) else -1
        si[k, K.SI_DANCER_DOWN] = k + 1 if isinstance(rollers[k + 1], (Dancer, LinearDancer)) else -1
        check_carriage_travel(span, rollers[k], rollers[k + 1])
        _compile_span_damping(k, line, sp, si)
        for i in (k, k + 1):
            if isinstance(rollers[i], Dancer):
                arm = rollers[i].moment_arm_out if i == k else rollers[i].moment_arm_in
                if span.length - abs(arm) * math.sin(rollers[i].angle_limit) <= 0:
                    raise LineDefinitionError(
                        span.name, "length",
                        f"is too short for dancer '{rollers[i].name}': at its angle limit the span "
                        "would vanish; lengthen the span or reduce angle_limit", span.length,
                    )

    gp = np.zeros(K.N_GP)
    gp[K.GP_ROUNDING] = scenario.profile.rounding
    gp[K.GP_EXIT_TENSION] = exit_tension
    gp[K.GP_WOUND_STRAIN] = wound_in / sp[0, K.SP_EA]
    gp[K.GP_ENTRY_TENSION] = entry_tension
    # the web beyond the last roller, entering the last span when the line runs backwards
    # (a rewind's own wound strain is its incoming span's, taken in the kernel)
    gp[K.GP_EXIT_STRAIN] = exit_tension / sp[n_s - 1, K.SP_EA]
    gp[K.GP_TENSION_RUNAWAY] = RUNAWAY_STRAIN * float(sp[:, K.SP_EA].min())
    top = max(scenario.profile.top_speed, abs(v_line0))
    gp[K.GP_SPEED_RUNAWAY] = 10.0 * top + 10.0
    gp[K.GP_INFLOW] = new_state(rollers[0].name, "web paid out", 0.0)
    gp[K.GP_OUTFLOW] = new_state(rollers[-1].name, "web taken up", 0.0)
    gp[K.GP_ANY_SLIP] = float(np.any(ri[:, K.RI_SLIP_MODEL] != K.SLIP_NONE))
    _refuse_damping_with_slip(line, ri)
    gp[K.GP_NIP_PROFILE] = float(np.any(ri[:, K.RI_NIP_PROFILE] == 1))
    held = ri[:, K.RI_SLIP_MODEL] == K.SLIP_STICK_SLIP
    if n_r > 1 and bool(np.all(held)):
        raise LineDefinitionError(
            rollers[-1].name, "slip model",
            "every roller of this section, the first and the last included, can slip (stick_slip with a cof): "
            "with the tensions fixed at both section boundaries the spans' tensions would be over-determined "
            "once all slip together; leave one roller adhering (slip_models, \"none\") or without a cof")
    if scenario.air_entrainment and not np.any(rp[:, K.RP_AIR_FILM_COEF] > 0.0):
        raise LineDefinitionError(
            "scenario", "air_entrainment",
            "reaches no roller: it acts on stick_slip rollers with a roughness (Rq) given, their "
            "own or the web's (0 is a perfectly smooth face); give one, or turn air entrainment off", True,
        )

    loads = _load_rows(line, scenario)
    di = np.zeros((len(loads), K.N_DI), dtype=np.int64)
    df = np.zeros((len(loads), K.N_DF))
    for d, (roller_index, kind, (level, start, end, rate)) in enumerate(loads):
        di[d, K.DI_ROLLER] = roller_index
        di[d, K.DI_KIND] = kind
        df[d, K.DF_TORQUE] = level
        df[d, K.DF_START] = start
        df[d, K.DF_END] = end
        df[d, K.DF_RATE] = rate

    return CompiledLine(
        line=line, scenario=scenario, ri=ri, rp=rp, si=si, sp=sp, gp=gp,
        knot_t=scenario.profile.knot_times, knot_v=scenario.profile.knot_speeds,
        di=di, df=df, y0=np.array(y0), state_names=names,
    )
