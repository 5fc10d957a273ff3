"""The linear dancer: a roller on a carriage that runs along a straight guide, loaded by a
force actuator (a pneumatic cylinder), beside the pendulum dancer (issue 15).

The carriage position ``x`` is measured along the guide from the position at which the
two spans have their given lengths, positive in the sense that lengthens them. Moving
the carriage by ``dx`` lengthens the incoming span by ``guide_in dx`` and the outgoing
one by ``guide_out dx``: the projections of the guide on the spans' directions of travel
(``g . d_in`` and ``-g . d_out``), both 1 for the usual parallel spans at 180 deg wrap
with the guide along them. Each tension then pushes the carriage back with
``t dL/dx``, which is what keeps the model energy-consistent (physics-notes 2, as for
the pendulum's moment arms): the carriage equation is

    m x'' = F_actuator(t) - (guide_in t_in + guide_out t_out) - c x' - k x + m g_x

and at rest with parallel spans ``t = F / 2``. ``g_x`` is gravity's component along
``+x`` (``-g sin(guide_angle)``, the drawing's y axis up). The roller turns like an
idler; its surface speed is measured relative to the carriage (the carriage's own motion
enters through dL/dt, as for the pendulum's arm).

The actuator is a pneumatic cylinder (or several side by side): the pressure on the cap
side pushes the piston over the bore area, a back pressure on the rod side over the
annulus, ``F = n (p A_bore - p_back (A_bore - A_rod))``; or a force given directly. A
scenario may make the pressure follow a profile (``Scenario.pressures``). The stops at
``travel_min`` and ``travel_max`` end the run with a clear status (as the pendulum's
``angle_limit``); an impact on the stop is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _finite, _non_negative, _positive
from .parts import Schedule
from .roller import Roller, roller_parts
from .spec import Kind, ResultColumn, profile, quantity, slots


@dataclass(frozen=True, kw_only=True)
class PressureProfile(Schedule):
    """A linear dancer cylinder's cap-side pressure over a run (a scenario's
    ``[pressure."<dancer>"]``, :attr:`webline.Scenario.pressures`): piecewise linear
    through ``points``, the first pressure before the first time and the last after the
    last, two points at one time a step (:class:`~webline.kinds.parts.Schedule`).

    Parameters
    ----------
    points : sequence of (time, pressure)
        (s, Pa) pairs, times not decreasing, gauge pressures >= 0.
    """

    points: tuple[tuple[float, float], ...] | None = profile("pressure")

    def __post_init__(self) -> None:
        if self.points is None:
            raise LineDefinitionError("pressure profile", "points", "must be given: (time, pressure) pairs")
        self._check_schedule("pressure profile", "pressure", None)

    def segments(self) -> list[tuple[float, float, float, float]]:
        """The pressure as linear pieces ``(pressure at start [Pa], start, end [s], rate [Pa/s])``."""
        return self._segments(None)

    def pressure_at(self, t: float) -> float:
        """The pressure at time ``t`` [Pa]."""
        return self._level_at(None, t)


@dataclass(frozen=True, kw_only=True)
class LinearDancer(Roller):
    """A linear dancer: a roller on a carriage along a straight guide, loaded by a force
    actuator (a pneumatic cylinder) (issue 15; docs/models.md, "Linear dancer").

    Parameters
    ----------
    inertia : float
        Dancer roller inertia about its own shaft [kg m^2].
    carriage_mass : float
        m, everything that moves along the guide: carriage, roller, piston and rod [kg].
    damping : float
        c, viscous damping of the carriage along the guide (guide friction, cylinder
        flow) [N s/m].
    spring : float
        k, a spring on the carriage [N/m], relaxed at x = 0.
    force : float, optional
        The actuator's force along +x [N], given directly (instead of a cylinder).
    bore : float, optional
        Cylinder bore diameter [m]; with ``pressure`` it gives the actuator force.
    rod : float
        Piston rod diameter [m]; the back pressure acts on the annulus.
    cylinders : float
        Number of cylinders acting side by side (usually 1 or 2, one at each end).
    pressure : float, optional
        Gauge pressure on the cap side [Pa] (the regulator's setting); a scenario's
        pressure profile replaces it during a run.
    back_pressure : float
        Gauge pressure on the rod side [Pa].
    guide_angle : float, optional
        Direction of +x in the line's drawing [rad], counter-clockwise from its +x axis
        (y up): gravity pulls the carriage along +x by ``-m g sin(guide_angle)``; left
        out: a horizontal guide, no weight along it. With rollers placed by position it
        also gives ``guide_in`` and ``guide_out``.
    guide_in, guide_out : float, optional
        dL/dx of the incoming and outgoing spans; default 1 (parallel spans, 180 deg
        wrap, guide along them).
    initial_position : float
        x at t = 0 [m].
    travel_min, travel_max : float
        The carriage's stops [m]; reaching one stops the run.
    """

    inertia: float = quantity("inertia")
    carriage_mass: float = quantity("mass")
    damping: float = quantity("force per speed", 0.0)
    spring: float = quantity("stiffness", 0.0)
    force: float | None = quantity("force", None)
    bore: float | None = quantity("length", None)
    rod: float = quantity("length", 0.0)
    cylinders: float = quantity("dimensionless", 1.0)
    pressure: float | None = quantity("pressure", None)
    back_pressure: float = quantity("pressure", 0.0)
    guide_angle: float | None = quantity("angle", None)
    guide_in: float | None = quantity("dimensionless", None)
    guide_out: float | None = quantity("dimensionless", None)
    initial_position: float = quantity("length", 0.0)
    travel_min: float = quantity("length")
    travel_max: float = quantity("length")

    kind = "linear_dancer"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        _positive(self.name, "carriage_mass", self.carriage_mass)
        for name in ("damping", "spring", "rod", "back_pressure"):
            _non_negative(self.name, name, getattr(self, name))
        if self.force is not None and (self.bore is not None or self.pressure is not None):
            raise LineDefinitionError(self.name, "force", "give the actuator's force or its cylinder (bore and "
                                      "pressure), not both", self.force)
        if self.force is None and (self.bore is None or self.pressure is None):
            missing = "bore" if self.bore is None else "pressure"
            raise LineDefinitionError(self.name, missing, "must be given: the actuator is a cylinder (bore and "
                                      "pressure) or a force given directly ('force')")
        if self.force is not None:
            _finite(self.name, "force", self.force)
        else:
            _positive(self.name, "bore", self.bore)
            _non_negative(self.name, "pressure", self.pressure)
            if not self.rod < self.bore:
                raise LineDefinitionError(self.name, "rod", f"must be smaller than the bore ({self.bore} m)", self.rod)
        if not (isinstance(self.cylinders, (int, float)) and self.cylinders >= 1 and float(self.cylinders).is_integer()):
            raise LineDefinitionError(self.name, "cylinders", "must be a whole number >= 1", self.cylinders)
        for name in ("guide_angle", "guide_in", "guide_out", "initial_position", "travel_min", "travel_max"):
            value = getattr(self, name)
            if value is not None:
                _finite(self.name, name, value)
        if self.guide_in_rate + self.guide_out_rate <= 0.0:
            raise LineDefinitionError(self.name, "guide_in", "with guide_out must sum to > 0: the web must pull "
                                      "the carriage back against the actuator", self.guide_in_rate)
        if not self.travel_min < self.travel_max:
            raise LineDefinitionError(self.name, "travel_max", f"must exceed travel_min ({self.travel_min} m)",
                                      self.travel_max)
        if not self.travel_min < self.initial_position < self.travel_max:
            raise LineDefinitionError(
                self.name, "initial_position",
                f"must lie between the stops travel_min ({self.travel_min} m) and travel_max ({self.travel_max} m)",
                self.initial_position)

    @property
    def guide_in_rate(self) -> float:
        """dL/dx of the incoming span."""
        return 1.0 if self.guide_in is None else self.guide_in

    @property
    def guide_out_rate(self) -> float:
        """dL/dx of the outgoing span."""
        return 1.0 if self.guide_out is None else self.guide_out

    @property
    def piston_area(self) -> float:
        """Cap-side area of all cylinders, n pi D^2 / 4 [m^2] (0 for a force given directly)."""
        return 0.0 if self.bore is None else self.cylinders * math.pi * self.bore ** 2 / 4.0

    @property
    def annulus_area(self) -> float:
        """Rod-side area of all cylinders, n pi (D^2 - d^2) / 4 [m^2]."""
        return 0.0 if self.bore is None else self.cylinders * math.pi * (self.bore ** 2 - self.rod ** 2) / 4.0

    def actuator_force(self, pressure: float | None = None) -> float:
        """F along +x [N]: ``n (p A_bore - p_back A_annulus)``, at the given cap-side
        ``pressure`` (default: the element's), or the force given directly."""
        if self.force is not None:
            return self.force
        p = self.pressure if pressure is None else pressure
        return p * self.piston_area - self.back_pressure * self.annulus_area

    def gravity_force(self, gravity: float) -> float:
        """The carriage's weight along +x, ``-m g sin(guide_angle)`` [N] (0 without a guide angle)."""
        if self.guide_angle is None:
            return 0.0
        return -self.carriage_mass * gravity * math.sin(self.guide_angle)

    def static_tension(self, gravity: float, position: float | None = None) -> float:
        """The tension both spans hold with the carriage at rest at ``position`` (default
        its initial one) [N]: ``(F + m g_x - k x) / (guide_in + guide_out)``."""
        x = self.initial_position if position is None else position
        load = self.actuator_force() + self.gravity_force(gravity) - self.spring * x
        return load / (self.guide_in_rate + self.guide_out_rate)


LINEAR_DANCER = Kind(
    name="linear_dancer", element=LinearDancer, code=5, kernel="KIND_LINEAR_DANCER", article="a linear dancer",
    parts=roller_parts(),
    states=("angular speed", "carriage position", "carriage speed"),
    ri=slots(
        ("RI_CARRIAGE", "state index of a linear dancer's carriage position, else -1"),
        ("RI_CARRIAGE_RATE", "state index of a linear dancer's carriage speed, else -1"),
    ),
    rp=slots(
        ("RP_GUIDE_IN", "linear dancer: dL/dx of the incoming span"),
        ("RP_GUIDE_OUT", "linear dancer: dL/dx of the outgoing span"),
        ("RP_CARRIAGE_MASS", "m [kg]"),
        ("RP_CARRIAGE_DAMPING", "c [N s/m]"),
        ("RP_CARRIAGE_SPRING", "k [N/m]"),
        ("RP_ACTUATOR_FORCE", "the actuator's constant force along +x [N] (its pressure profile: load rows)"),
        ("RP_CARRIAGE_GRAVITY", "m g_x, the weight along +x [N]"),
        ("RP_TRAVEL_MIN", "[m]"),
        ("RP_TRAVEL_MAX", "[m]"),
    ),
    ro=slots(
        ("RO_ACTUATOR", "linear dancer: the actuator's force at t [N]"),
    ),
    results=(
        ResultColumn("position", "m", "state:RI_CARRIAGE"),
        ResultColumn("carriage speed", "m/s", "state:RI_CARRIAGE_RATE"),
        ResultColumn("actuator force", "N", "RO_ACTUATOR"),
    ),
)
