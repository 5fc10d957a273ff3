"""Drive controllers: how each motor-driven roller is commanded.

The paper gives no controllers; these are what a line engineer expects
(physics-notes section 2). Gains are in SI: current per speed error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import LineDefinitionError


def _check(owner: str, **values: float) -> None:
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
            raise LineDefinitionError(owner, name, "must be a finite number >= 0", value)


@dataclass(frozen=True, kw_only=True)
class SpeedLoop:
    """PI speed loop following the line-speed profile (the master / lead roller).

    ``current = kp * e + ki * integral(e) + feed-forward``, ``e = ratio * v_line - v``,
    with conditional-integration anti-windup at the motor's current limit.

    Parameters
    ----------
    kp : float
        Proportional gain [A per m/s].
    ki : float
        Integral gain [A per m].
    inertia_feedforward : bool
        Add the current that accelerates the roller's inertia along the profile.
    speed_ratio : float
        Surface speed reference as a multiple of the line speed (draw).
    """

    kp: float
    ki: float
    inertia_feedforward: bool = True
    speed_ratio: float = 1.0

    def __post_init__(self) -> None:
        _check("speed loop", kp=self.kp, ki=self.ki, speed_ratio=self.speed_ratio)


@dataclass(frozen=True, kw_only=True)
class IdealSpeed:
    """The roller's surface speed follows ``speed_ratio * v_line(t)`` exactly.

    Parameters
    ----------
    speed_ratio : float
        Surface speed over line speed (a draw: 1.001 pulls 0.1 % faster).
    """

    speed_ratio: float = 1.0

    def __post_init__(self) -> None:
        _check("ideal speed", speed_ratio=self.speed_ratio)


@dataclass(frozen=True, kw_only=True)
class DancerTrim:
    """Unwind speed loop whose reference is the line speed plus a dancer trim.

    The unwind surface-speed reference is ``v_line + kp_trim * (g0 - gamma) +
    ki_trim * integral(g0 - gamma)`` (equivalently an angular-speed reference
    ``v_line / R`` that follows the shrinking roll), and a PI speed loop turns it
    into motor current. A dancer below its set point means the web is being pulled
    out of the dancer faster than the unwind pays it out, so the unwind speeds up.

    Parameters
    ----------
    dancer : str
        Name of the dancer whose angle is watched (of a linear dancer: its carriage
        position; then the gains are per m, the set point in m).
    kp_trim : float
        [m/s per rad] ([m/s per m] for a linear dancer).
    ki_trim : float
        [m/s per rad s] ([m/s per m s] for a linear dancer).
    kp, ki : float
        Inner speed-loop gains [A per m/s], [A per m].
    setpoint : float
        Dancer angle set point [rad].
    inertia_feedforward : bool
        Add the current that accelerates the roll's inertia along the profile.
    """

    dancer: str
    kp_trim: float
    ki_trim: float
    kp: float
    ki: float
    setpoint: float = 0.0
    inertia_feedforward: bool = True

    def __post_init__(self) -> None:
        _check("dancer trim", kp_trim=self.kp_trim, ki_trim=self.ki_trim, kp=self.kp, ki=self.ki)


@dataclass(frozen=True, kw_only=True)
class TorqueControl:
    """Open-loop torque that would hold ``tension`` at the current roll radius.

    Motor torque ``tension * R`` braking at an unwind, pulling at a rewind.

    Parameters
    ----------
    tension : float
        The tension to hold [N].
    """

    tension: float

    def __post_init__(self) -> None:
        _check("torque control", tension=self.tension)


@dataclass(frozen=True, kw_only=True)
class ShaftTorque:
    """Open loop: a constant torque at the roller shaft, whatever the speed.

    The net drive torque delivered to the roller (after the gearbox), positive in the
    direction of web travel: a brake on an unwind is negative, a rewind's pull positive.
    No motor constant is used (the torque is given where it acts), so the roller needs
    no motor; a motor's inertia and damping still count if one is given.

    Parameters
    ----------
    torque : float
        [N m] at the roller shaft.
    """

    torque: float

    def __post_init__(self) -> None:
        if not (isinstance(self.torque, (int, float)) and math.isfinite(self.torque)):
            raise LineDefinitionError("shaft torque", "torque", "must be a finite torque [N m]", self.torque)


@dataclass(frozen=True, kw_only=True)
class ConstantCurrent:
    """Open loop: the drive holds a constant motor current.

    Shaft torque ``K_m u / GR`` (paper {3}, {4}, {7}; GR = shaft rotations per motor
    rotation, physics-notes 1), with ``u`` clipped to the motor's current limit.

    Parameters
    ----------
    current : float
        Commanded current u [A], positive driving the roller in the direction of web travel.
    """

    current: float

    def __post_init__(self) -> None:
        if not (isinstance(self.current, (int, float)) and math.isfinite(self.current)):
            raise LineDefinitionError("constant current", "current", "must be a finite current [A]", self.current)


# --- tension control (issue 15; physics-notes 2 and 10) ---------------------------------

#: Most points of a set-point profile or a taper table (the kernel's fixed columns).
TABLE_POINTS = 8


def _points(owner: str, name: str, points, x_name: str, x_min: float) -> tuple[tuple[float, float], ...]:
    """Checked (x, tension) pairs: x not decreasing and >= x_min, tensions >= 0, at most
    TABLE_POINTS of them."""
    try:
        pairs = tuple((float(x), float(value)) for x, value in points)
    except (TypeError, ValueError):
        raise LineDefinitionError(owner, name, f"must be pairs ({x_name}, tension)", points) from None
    if not 1 <= len(pairs) <= TABLE_POINTS:
        raise LineDefinitionError(owner, name, f"must hold 1 to {TABLE_POINTS} ({x_name}, tension) pairs", points)
    for k, (x, value) in enumerate(pairs):
        if not (math.isfinite(x) and x >= x_min):
            raise LineDefinitionError(owner, f"{name}[{k}]", f"{x_name} must be a finite number >= {x_min}", x)
        if not (math.isfinite(value) and value >= 0):
            raise LineDefinitionError(owner, f"{name}[{k}]", "tension must be a finite number >= 0 N", value)
        if k and x < pairs[k - 1][0]:
            raise LineDefinitionError(owner, f"{name}[{k}]",
                                      f"the {x_name} must not decrease from point to point (previous {pairs[k - 1][0]})", x)
    return pairs


def table_value(points, x: float) -> float:
    """The kernel's rule for a (x, tension) table, in Python: piecewise linear through the
    points, the first value before the first x and the last after the last x; two points
    at the same x make a step (the later one holds from that x on)."""
    if x < points[0][0]:
        return points[0][1]
    for (x0, v0), (x1, v1) in zip(points, points[1:]):
        if x < x1:
            return v0 + (v1 - v0) * (x - x0) / (x1 - x0)
    return points[-1][1]


@dataclass(frozen=True, kw_only=True)
class TensionTrim:
    """Draw control: a load-cell tension PI trims a driven roller's speed reference.

    The roller's surface-speed reference is ``speed_ratio * v_line + s (kp_tension e +
    ki_tension integral(e))`` with ``e = T_set(t) - T_cell`` the set point minus the load
    cell's (filtered) reading; a PI speed loop (as :class:`SpeedLoop`) turns it into motor
    current. ``s`` is +1 when the roller is downstream of the load cell (pulling faster
    raises the tension there) and -1 upstream, chosen from the line's order. Anti-windup
    at the current limit: while the speed loop is saturated and the tension error would
    drive it further, the tension integrator holds (conditional integration; the speed
    loop's own integrator does the same).

    Parameters
    ----------
    load_cell : str
        Name of the load-cell idler whose reading is controlled.
    kp_tension : float
        Tension-loop proportional gain [m/s per N].
    ki_tension : float
        Tension-loop integral gain [m/s per N s].
    kp, ki : float
        Inner speed-loop gains [A per m/s], [A per m].
    setpoint : float, optional
        Constant tension set point [N].
    setpoint_points : sequence of (time, tension), optional
        Set-point profile instead (piecewise linear, at most 8 points; two at one time make
        a step, e.g. a splice's tension step).
    speed_ratio : float
        Surface speed reference as a multiple of the line speed before the trim (draw).
    inertia_feedforward : bool
        Add the current that accelerates the roller's inertia along the profile.
    anti_windup : bool
        Hold the tension integrator while the drive is saturated (off only to compare).
    """

    load_cell: str
    kp_tension: float
    ki_tension: float
    kp: float
    ki: float
    setpoint: float | None = None
    setpoint_points: tuple[tuple[float, float], ...] | None = None
    speed_ratio: float = 1.0
    inertia_feedforward: bool = True
    anti_windup: bool = True

    def __post_init__(self) -> None:
        _check("tension trim", kp_tension=self.kp_tension, ki_tension=self.ki_tension, kp=self.kp, ki=self.ki,
               speed_ratio=self.speed_ratio)
        if (self.setpoint is None) == (self.setpoint_points is None):
            raise LineDefinitionError("tension trim", "setpoint", "give either setpoint (a tension) or "
                                      "setpoint_points [(time, tension), ...], one of the two", self.setpoint)
        if self.setpoint is not None:
            _check("tension trim", setpoint=self.setpoint)
        else:
            object.__setattr__(self, "setpoint_points",
                               _points("tension trim", "setpoint_points", self.setpoint_points, "time", 0.0))

    @property
    def points(self) -> tuple[tuple[float, float], ...]:
        """The set point as (time, tension) points (one for a constant)."""
        return ((0.0, self.setpoint),) if self.setpoint is not None else self.setpoint_points

    def setpoint_at(self, t: float) -> float:
        """The tension set point at time ``t`` [N]."""
        return table_value(self.points, t)


#: How a winder drive knows its roll's radius.
DIAMETER_CALCULATORS = ("ideal", "computed")


@dataclass(frozen=True, kw_only=True)
class WinderTension:
    """Winder tension control: torque from the diameter, with taper, compensations and an
    optional load-cell trim (physics-notes 10).

    Indirect (no ``load_cell``): the motor torque at the shaft is

        M = s T(R) R + J(R) (a / R - s h v_line^2 / (2 pi R^3)) + B omega + M_c sgn(v_line)

    with ``s`` = +1 at a rewind (pulling), -1 at an unwind (braking), ``a`` the line
    acceleration of the profile, ``J(R)`` the roll's inertia at radius R (physics-notes 2),
    ``J(R) a / R`` physics-notes 10's inertia compensation and the ``h`` term the slowing
    (speeding) of a growing (shrinking) roll at constant surface speed, ``d(v/R)/dt``
    and ``B``, ``M_c`` the bearing's (and motor's) viscous and Coulomb friction, the
    Coulomb part signed by the line-speed reference (no chatter at standstill). Each
    compensation can be switched off. Direct (``load_cell`` given): the same plus a PI on
    ``s (T(R) - T_cell)`` in motor current, clipped at the current limit with conditional
    integration (anti-windup).

    The set point ``T(R)`` is the hyperbolic taper ``T0 (1 - k (1 - R_core / R))``, or a
    (radius, tension) table interpolated linearly (held beyond its ends). The radius the
    drive uses is the true one (``diameter = "ideal"``) or computed as drives do
    (``"computed"``): ``R_c = v_line / omega`` through a first-order filter, held while
    the line (or the roll's surface, ``omega R_c``) runs slower than ``diameter_hold_speed``,
    starting at the roll's radius.

    Parameters
    ----------
    tension : float, optional
        T0 [N]: the set tension (at the core when tapered). Required unless a table is given.
    taper : float
        k in [0, 1] of the hyperbolic taper (0: constant tension). Rewinds only.
    taper_points : sequence of (radius, tension), optional
        Taper table by radius [m], [N] (at most 8 points), instead of the hyperbolic law.
    taper_diameter_points : sequence of (diameter, tension), optional
        The same table by diameter.
    inertia_compensation : bool
        Add J(R) a / R.
    friction_compensation : bool
        Add the roll's viscous and Coulomb friction torque.
    diameter : str
        "ideal" or "computed".
    diameter_time_constant : float
        Filter of the computed radius [s].
    diameter_hold_speed : float
        Below this line speed [m/s] the computed radius is held (omega too small to divide by).
    load_cell : str, optional
        Load-cell idler of the direct control.
    kp : float
        Direct control's proportional gain [A per N].
    ki : float
        Direct control's integral gain [A per N s].
    anti_windup : bool
        Hold the integrator while the current is saturated (off only to compare).
    """

    tension: float | None = None
    taper: float = 0.0
    taper_points: tuple[tuple[float, float], ...] | None = None
    taper_diameter_points: tuple[tuple[float, float], ...] | None = None
    inertia_compensation: bool = True
    friction_compensation: bool = True
    diameter: str = "ideal"
    diameter_time_constant: float = 0.5
    diameter_hold_speed: float = 0.05
    load_cell: str | None = None
    kp: float = 0.0
    ki: float = 0.0
    anti_windup: bool = True

    def __post_init__(self) -> None:
        owner = "winder tension"
        if self.taper_points is not None and self.taper_diameter_points is not None:
            raise LineDefinitionError(owner, "taper_diameter_points", "give taper_points (by radius) or "
                                      "taper_diameter_points, not both", self.taper_diameter_points)
        table = self.taper_points is not None or self.taper_diameter_points is not None
        if table:
            name = "taper_points" if self.taper_points is not None else "taper_diameter_points"
            object.__setattr__(self, name, _points(owner, name, getattr(self, name),
                                                    "radius" if name == "taper_points" else "diameter", 0.0))
            if self.taper != 0.0 or self.tension is not None:
                raise LineDefinitionError(owner, "tension" if self.tension is not None else "taper",
                                          f"cannot be combined with {name} (the table is the set point)")
        elif self.tension is None:
            raise LineDefinitionError(owner, "tension", "must be given (the set tension T0), or a taper table")
        else:
            _check(owner, tension=self.tension)
        if not (isinstance(self.taper, (int, float)) and 0.0 <= self.taper <= 1.0):
            raise LineDefinitionError(owner, "taper", "must be in [0, 1] (T(R) = T0 (1 - k (1 - R_core / R)))",
                                      self.taper)
        if self.diameter not in DIAMETER_CALCULATORS:
            raise LineDefinitionError(owner, "diameter", "must be 'ideal' (the true radius) or 'computed' "
                                      "(line speed / angular speed, filtered)", self.diameter)
        _check(owner, kp=self.kp, ki=self.ki, diameter_hold_speed=self.diameter_hold_speed)
        if not (isinstance(self.diameter_time_constant, (int, float)) and math.isfinite(self.diameter_time_constant)
                and self.diameter_time_constant > 0):
            raise LineDefinitionError(owner, "diameter_time_constant", "must be a positive time [s]",
                                      self.diameter_time_constant)
        if self.load_cell is None and (self.kp or self.ki):
            raise LineDefinitionError(owner, "load_cell", "must be given for kp / ki: the direct control trims "
                                      "from a load cell's reading")

    @property
    def direct(self) -> bool:
        """Direct control: a load-cell trim on the indirect torque."""
        return self.load_cell is not None

    @property
    def table(self) -> tuple[tuple[float, float], ...] | None:
        """The taper table by radius [m], [N], or None (hyperbolic law)."""
        if self.taper_diameter_points is not None:
            return tuple((0.5 * d, value) for d, value in self.taper_diameter_points)
        return self.taper_points

    def set_tension(self, radius: float, core_radius: float) -> float:
        """T(R) [N] (physics-notes 10)."""
        if self.table is not None:
            return table_value(self.table, radius)
        return self.tension * (1.0 - self.taper * (1.0 - core_radius / radius))


Controller = (SpeedLoop | IdealSpeed | DancerTrim | TorqueControl | ShaftTorque | ConstantCurrent | TensionTrim
              | WinderTension)
