"""The roller controls, declared as one family: each is a short declaration of the kernel
code, columns and states of a class of :mod:`webline.control` (which holds the objects;
the kernel holds their equations, kernel/rhs.py). One module for the family because a
control's declaration is a few lines and the codes are the kernel's one switch."""

from __future__ import annotations

from .spec import Controller, slots

_SPEED_PI = slots(
    ("RI_SPEED_INT", "state index of the speed-loop integrator, else -1"),
) + slots(
    ("RP_KP", "speed loop proportional gain [A/(m/s)]"),
    ("RP_KI", "speed loop integral gain [A/m]"),
    ("RP_FEEDFORWARD", "1.0: add inertia feed-forward J a / R"),
)

#: Undriven rollers (an idler, a dancer roller): no controller.
NONE = Controller("none", "", 0, "CTRL_NONE", "undriven (idler, dancer roller)")

SPEED_LOOP = Controller(
    "speed_loop", "SpeedLoop", 1, "CTRL_SPEED_PI", "PI speed loop on the roller's surface speed",
    ri=_SPEED_PI[:1], rp=_SPEED_PI[1:], states=("speed loop integrator",), motor_fields=("torque_constant",))

IDEAL = Controller("ideal", "IdealSpeed", 2, "CTRL_IDEAL", "surface speed prescribed exactly")

DANCER_TRIM = Controller(
    "dancer_trim", "DancerTrim", 3, "CTRL_DANCER_TRIM",
    "speed PI with a dancer-position PI trim on its reference",
    ri=_SPEED_PI[:1] + slots(
        ("RI_TRIM_INT", "state index of the dancer-trim integrator, else -1"),
        ("RI_TRIM_DANCER", "roller index of the dancer the trim watches, else -1"),
        ("RI_TRIM_POSITION", "state index of the watched position: a dancer's arm angle or a linear dancer's carriage"),
    ),
    rp=_SPEED_PI[1:] + slots(
        ("RP_TRIM_KP", "dancer trim [m/s per rad], linear dancer [m/s per m]"),
        ("RP_TRIM_KI", "dancer trim [m/s per rad s], linear dancer [m/s per m s]"),
        ("RP_TRIM_SETPOINT", "dancer angle set point [rad], linear dancer position set point [m]"),
    ),
    states=("speed loop integrator", "dancer trim integrator"), motor_fields=("torque_constant",))

_HOLD = slots(("RP_HOLD_TENSION", "open-loop torque: tension to hold [N]; constant current: [A]"),)

TORQUE = Controller(
    "torque", "TorqueControl", 4, "CTRL_TORQUE", "open-loop torque holding a tension: |torque| = tension * R",
    rp=_HOLD, motor_fields=("torque_constant",))

CURRENT = Controller(
    "current", "ConstantCurrent", 5, "CTRL_CURRENT",
    "constant motor current (RP_HOLD_TENSION [A]), clipped at the current limit",
    rp=_HOLD, motor_fields=("torque_constant",))

SHAFT_TORQUE = Controller(
    "shaft_torque", "ShaftTorque", 6, "CTRL_SHAFT_TORQUE",
    "constant torque at the roller shaft (RP_SHAFT_TORQUE), no motor constant used",
    rp=slots(("RP_SHAFT_TORQUE", "shaft-torque control: torque at the roller shaft [N m], + in the web direction"),))

# --- tension control (issue 15; physics-notes 2 and 10) -------------------------------
#: Most points of a set-point profile (time, tension) or a taper table (radius, tension)
#: the kernel holds per roller (fixed columns: the kernel's arrays have one row per roller).
TABLE_POINTS = 8

_TABLE = slots(("RP_TABLE_N", "number of points of the roller's control table (0: none)")) + slots(
    *((f"RP_TABLE_X{k}", f"control table point {k}: time [s] (set-point profile) or radius [m] (taper)")
      for k in range(TABLE_POINTS))) + slots(
    *((f"RP_TABLE_Y{k}", f"control table point {k}: tension [N]") for k in range(TABLE_POINTS)))

TENSION_TRIM = Controller(
    "tension_trim", "TensionTrim", 7, "CTRL_TENSION_TRIM",
    "draw control: speed PI whose reference a load-cell tension PI trims",
    ri=_SPEED_PI[:1] + slots(
        ("RI_TENSION_INT", "state index of the tension-trim integrator, else -1"),
        ("RI_TENSION_CELL", "roller index of the load cell a tension loop reads, else -1"),
    ),
    rp=_SPEED_PI[1:] + slots(
        ("RP_TENSION_KP", "tension trim proportional gain [m/s per N] (draw) or [A/N] (winder)"),
        ("RP_TENSION_KI", "tension trim integral gain [m/s per N s] (draw) or [A/(N s)] (winder)"),
        ("RP_TENSION_SENSE", "+1: more speed / torque raises the measured tension, -1: lowers it"),
        ("RP_ANTI_WINDUP", "1.0: the tension integrator holds while the drive is saturated"),
    ) + _TABLE,
    states=("speed loop integrator", "tension trim integrator"), motor_fields=("torque_constant",))

WINDER_TENSION = Controller(
    "winder_tension", "WinderTension", 8, "CTRL_WINDER_TENSION",
    "winder torque from the diameter (indirect), with a load-cell PI trim (direct)",
    ri=slots(
        ("RI_TENSION_INT", "state index of the tension-trim integrator, else -1"),
        ("RI_TENSION_CELL", "roller index of the load cell a tension loop reads, else -1"),
        ("RI_DIAMETER", "state index of the drive's computed radius, else -1 (ideal: the true radius)"),
    ),
    rp=slots(
        ("RP_TENSION_KP", ""), ("RP_TENSION_KI", ""), ("RP_TENSION_SENSE", ""), ("RP_ANTI_WINDUP", ""),
        ("RP_TAPER_TENSION", "winder set tension at the core, T0 [N]"),
        ("RP_TAPER", "hyperbolic taper k: T(R) = T0 (1 - k (1 - R_core / R))"),
        ("RP_INERTIA_COMP", "1.0: add J(R) a / R to the winder torque"),
        ("RP_FRICTION_COMP", "1.0: add the bearing's and motor's friction torque"),
        ("RP_DIAMETER_INV_TAU", "1 / time constant of the computed radius' filter [1/s]"),
        ("RP_DIAMETER_HOLD", "line speed below which the computed radius is held [m/s]"),
    ) + _TABLE,
    states=("tension trim integrator", "computed radius"), motor_fields=("torque_constant",))

#: In the order of their codes.
ALL = (NONE, SPEED_LOOP, IDEAL, DANCER_TRIM, TORQUE, CURRENT, SHAFT_TORQUE, TENSION_TRIM, WINDER_TENSION)
