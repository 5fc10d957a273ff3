"""The Euclid Web Line (EWL) unwind section, Oklahoma State University.

Layout (paper Figure 2 and "Modeling and measurements"): roller 1 the unwind, rollers
2 and 3 idlers, roller 4 the pendulum dancer, rollers 5 to 9 idlers, roller 10 the
lead S-wrap roller (speed master); span n runs from roller n to roller n+1. The paper
does not give the dancer's position in the section: roller 4 is an assumption.

Every number is in :data:`PARAMETERS` with its unit and its source: the paper where
it gives the value, a datasheet or handbook value, or "assumed" with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..control import DancerTrim, SpeedLoop
from ..elements import Bearing, Dancer, DrivenRoller, Idler, Motor, Span, Unwind, Web
from ..line import Line
from ..profile import SpeedProfile
from ..scenario import Scenario, TorqueDisturbance

FPM = 0.3048 / 60.0  # m/s per ft/min (exact)
LBF = 4.4482216152605  # N per lbf (exact by definition of the pound-force)
INCH = 0.0254  # m (exact)
MIL = 1e-3 * INCH
DEG = math.pi / 180.0


@dataclass(frozen=True)
class Parameter:
    """A number of the example with its unit and where it comes from."""

    value: float
    unit: str
    source: str


def steel_tube_inertia(outer_radius: float, wall: float, face: float, density: float = 7850.0) -> float:
    """Polar inertia of a thin-walled steel roller shell, m (Ro^2 + Ri^2) / 2 [kg m^2]."""
    inner = outer_radius - wall
    mass = density * math.pi * (outer_radius**2 - inner**2) * face
    return 0.5 * mass * (outer_radius**2 + inner**2)


_IDLER_RADIUS = 1.5 * INCH
_IDLER_INERTIA = steel_tube_inertia(_IDLER_RADIUS, wall=0.125 * INCH, face=18 * INCH)
_SET_TENSION = 20.0 * LBF
_ARM = 0.30

#: Every parameter of the EWL example, SI, with provenance.
PARAMETERS: dict[str, Parameter] = {
    # web
    "web modulus": Parameter(4.8e9, "Pa", "datasheet: biaxially oriented PET film, 4-5 GPa (assumed PET web)"),
    "web width": Parameter(6 * INCH, "m", "assumed: 6 in, within the EWL's 16 in capacity (paper); the width physics-notes 7 uses"),
    "web thickness": Parameter(2 * MIL, "m", "assumed: 2 mil PET, a common test film"),
    "web density": Parameter(1390.0, "kg/m^3", "datasheet: PET 1380-1400 kg/m^3"),
    # operating point
    "set tension": Parameter(_SET_TENSION, "N", "assumed: 20 lbf, within the EWL's 50 lbf capacity (paper)"),
    "top speed": Parameter(400 * FPM, "m/s", "paper: start-up from 0 to 400 FPM"),
    "hold time": Parameter(80.0, "s", "paper: held at 400 FPM for about 80 s"),
    "ramp time": Parameter(20.0, "s", "assumed: 20 s industrial ramp (paper gives the ramp shape, not its length)"),
    "ramp rounding": Parameter(2.0, "s", "assumed: 2 s jerk-limited corners"),
    "exit tension": Parameter(_SET_TENSION, "N", "assumed: the S-wrap isolates the unwind section; downstream held at the set tension"),
    # idlers
    "idler radius": Parameter(_IDLER_RADIUS, "m", "paper: 3 inch diameter steel sleeved idlers"),
    "idler inertia": Parameter(_IDLER_INERTIA, "kg m^2", "computed: steel shell 3 in OD, 1/8 in wall (assumed), 18 in face (assumed, for a 16 in web)"),
    "idler coulomb": Parameter(0.01, "N m", "assumed: 0.5 mu_b P d (physics-notes 5) with mu_b 0.0015, P 60 N, d 20 mm is 9e-4 N m a bearing; seals and grease several times more; paper: Coulomb dominates the spin-down"),
    "idler viscous": Parameter(1e-5, "N m s/rad", "assumed: small, the paper's spin-down shows Coulomb friction dominates"),
    "web-roller cof rusty": Parameter(0.24, "-", "paper: coefficient-of-friction test, original rusty roller"),
    "web-roller cof clean": Parameter(0.12, "-", "paper: after rust removal"),
    "idler wrap": Parameter(90 * DEG, "rad", "assumed: 90 deg (the paper gives no wraps)"),
    "idler 6 wrap": Parameter(120 * DEG, "rad", "assumed"),
    "idler 8 wrap": Parameter(60 * DEG, "rad", "assumed"),
    # dancer
    "dancer arm length": Parameter(_ARM, "m", "assumed: 0.3 m pendulum arm"),
    "dancer arm inertia": Parameter(0.30, "kg m^2", "assumed: roller (2.6 kg) at 0.3 m plus an aluminium arm"),
    "dancer pivot damping": Parameter(40.0, "N m s/rad", "assumed: damping ratio about 0.45 of the arm on its two spans' stiffness"),
    "dancer loading torque": Parameter(2 * _ARM * _SET_TENSION, "N m", "computed: f_q = 2 L_arm t for the set tension (physics-notes 7)"),
    "dancer mass": Parameter(4.0, "kg", "assumed"),
    "dancer cg distance": Parameter(0.15, "m", "assumed"),
    "dancer angle limit": Parameter(30 * DEG, "rad", "assumed: +/- 30 deg mechanical stops"),
    # unwind
    "unwind radius": Parameter(5 * INCH, "m", "assumed: 10 in diameter roll at start"),
    "unwind core radius": Parameter(1.5 * INCH, "m", "assumed: standard 3 in core"),
    "unwind core inertia": Parameter(0.02, "kg m^2", "assumed: core, chucks and spindle"),
    "unwind motor Km": Parameter(0.5, "N m/A", "assumed: servo motor datasheet class"),
    "unwind motor inertia": Parameter(5e-4, "kg m^2", "assumed: servo motor datasheet class"),
    "unwind gear ratio": Parameter(0.25, "-", "assumed: 4:1 reduction (GR = shaft turns per motor turn)"),
    "unwind motor damping": Parameter(1e-3, "N m s/rad", "assumed"),
    "unwind bearing viscous": Parameter(1e-3, "N m s/rad", "assumed"),
    "motor current limit": Parameter(30.0, "A", "assumed: drive rating"),
    # lead S-wrap roller
    "lead radius": Parameter(3 * INCH, "m", "assumed: 6 in diameter S-wrap roller"),
    "lead inertia": Parameter(0.05, "kg m^2", "assumed"),
    "lead wrap": Parameter(200 * DEG, "rad", "assumed: S-wrap"),
    "lead motor Km": Parameter(0.5, "N m/A", "assumed"),
    "lead motor inertia": Parameter(5e-4, "kg m^2", "assumed"),
    "lead gear ratio": Parameter(0.25, "-", "assumed"),
    "lead viscous": Parameter(1e-3, "N m s/rad", "assumed"),
    # controllers
    "lead kp": Parameter(8.0, "A/(m/s)", "assumed: about 20 rad/s speed-loop bandwidth on the lead's inertia"),
    "lead ki": Parameter(30.0, "A/m", "assumed: integral corner a quarter of the bandwidth"),
    "unwind kp": Parameter(9.0, "A/(m/s)", "assumed: about 20 rad/s on the full roll's inertia"),
    "unwind ki": Parameter(36.0, "A/m", "assumed"),
    "dancer trim kp": Parameter(0.6, "m/s per rad", "assumed: dancer position loop time constant about 1 s"),
    "dancer trim ki": Parameter(0.2, "m/s per rad s", "assumed"),
}

#: Span lengths [m], assumed from the proportions of the paper's Figure 2 schematic.
SPAN_LENGTHS = (1.0, 0.8, 0.6, 0.6, 1.0, 1.2, 1.0, 0.8, 0.8)


def p(name: str) -> float:
    """Value of a parameter of :data:`PARAMETERS`."""
    return PARAMETERS[name].value


def ewl_line(idler9_cof: float | None = None) -> Line:
    """The EWL unwind section as a :class:`~webline.line.Line`."""
    web = Web(
        modulus=p("web modulus"), width=p("web width"), thickness=p("web thickness"),
        density=p("web density"),
    )
    idler_bearing = Bearing(viscous=p("idler viscous"), coulomb=p("idler coulomb"))
    cof = p("web-roller cof rusty")

    def idler(n: int, wrap: float) -> Idler:
        return Idler(
            name=f"idler {n}", radius=p("idler radius"), inertia=p("idler inertia"),
            wrap=wrap, angle_in=-0.5 * wrap, angle_out=0.5 * wrap, bearing=idler_bearing,
            cof=idler9_cof if (n == 9 and idler9_cof is not None) else cof,
        )

    unwind = Unwind(
        name="unwind 1", radius=p("unwind radius"), core_radius=p("unwind core radius"),
        core_inertia=p("unwind core inertia"),
        bearing=Bearing(viscous=p("unwind bearing viscous")),
        motor=Motor(
            torque_constant=p("unwind motor Km"), inertia=p("unwind motor inertia"),
            gear_ratio=p("unwind gear ratio"), damping=p("unwind motor damping"),
            current_limit=p("motor current limit"),
        ),
    )
    dancer = Dancer(
        name="dancer 4", radius=p("idler radius"), inertia=p("idler inertia"), wrap=math.pi,
        angle_in=-0.5 * math.pi, angle_out=0.5 * math.pi, bearing=idler_bearing, cof=cof,
        arm_length=p("dancer arm length"), arm_inertia=p("dancer arm inertia"),
        pivot_damping=p("dancer pivot damping"), loading_torque=p("dancer loading torque"),
        mass=p("dancer mass"), cg_distance=p("dancer cg distance"), angle_limit=p("dancer angle limit"),
    )
    lead = DrivenRoller(
        name="lead 10", radius=p("lead radius"), inertia=p("lead inertia"), wrap=p("lead wrap"),
        angle_in=-0.5 * p("lead wrap"), angle_out=0.5 * p("lead wrap"),
        bearing=Bearing(viscous=p("lead viscous")), cof=cof,
        motor=Motor(
            torque_constant=p("lead motor Km"), inertia=p("lead motor inertia"),
            gear_ratio=p("lead gear ratio"), current_limit=p("motor current limit"),
        ),
    )
    wraps = {2: p("idler wrap"), 3: p("idler wrap"), 5: p("idler wrap"), 6: p("idler 6 wrap"),
             7: p("idler wrap"), 8: p("idler 8 wrap"), 9: p("idler wrap")}
    rollers = [unwind, idler(2, wraps[2]), idler(3, wraps[3]), dancer]
    rollers += [idler(n, wraps[n]) for n in range(5, 10)] + [lead]
    elements: list = []
    for n, roller in enumerate(rollers, start=1):
        elements.append(roller)
        if n < len(rollers):
            elements.append(Span(name=f"span {n}", length=SPAN_LENGTHS[n - 1]))
    return Line(web=web, elements=elements, name="Euclid Web Line, unwind section")


def ewl_controllers() -> dict:
    """Lead speed loop and dancer-trimmed unwind, as the EWL example runs them."""
    return {
        "lead 10": SpeedLoop(kp=p("lead kp"), ki=p("lead ki"), inertia_feedforward=True),
        "unwind 1": DancerTrim(
            dancer="dancer 4", kp_trim=p("dancer trim kp"), ki_trim=p("dancer trim ki"),
            kp=p("unwind kp"), ki=p("unwind ki"), inertia_feedforward=True,
        ),
    }


def ewl_startup_profile(top_speed: float | None = None) -> SpeedProfile:
    """0 to 400 FPM industrial ramp, 80 s hold, ramp down to rest (120 s in all)."""
    rounding = p("ramp rounding")
    return SpeedProfile.ramp_hold_stop(
        top_speed=p("top speed") if top_speed is None else top_speed, ramp_time=p("ramp time"),
        hold_time=p("hold time"), stop_time=p("ramp time") - 2 * rounding, rounding=rounding,
        start=1.0,
    )


def ewl_startup_scenario(dt: float | None = 1e-4, duration: float = 120.0, **overrides) -> Scenario:
    """The paper's start-up: 0 to 400 FPM, hold about 80 s, stop."""
    settings = dict(
        profile=ewl_startup_profile(), duration=duration, control=ewl_controllers(),
        exit_tension=p("exit tension"), initial_tension=p("set tension"), dt=dt,
        output_interval=0.01, name="EWL start-up 0-400 FPM",
    )
    settings.update(overrides)
    return Scenario(**settings)


__all__ = [
    "PARAMETERS", "SPAN_LENGTHS", "ewl_line", "ewl_controllers", "ewl_startup_profile",
    "ewl_startup_scenario", "TorqueDisturbance", "FPM", "LBF", "INCH", "MIL", "DEG",
]
