"""The nip: two rolls pressed together by a nip force N with the web between them
(physics-notes 10), one or both of them driven, optionally with a wrap on the first roll.

Kinematics (webline's choice, docs/models.md "Nip roller"):

- ``second_roll = "together"`` (the default): the two rolls turn at one surface speed,
  as a geared pair or a pair driven in step does (and a rubber-covered roll pressed on
  a steel one with the web between them, as long as the web does not slide out of the
  nip). The pair is one rotating body seen from the first roll's shaft: its inertia
  ``J1 + J_m / GR^2 + J2 (R1 / R2)^2`` and bearing torque
  ``M1 + M2 R1 / R2 + (B1 + B2 (R1 / R2)^2) omega1`` (the second roll turns at
  ``omega2 = omega1 R1 / R2``; power and kinetic energy carried over). Both roll faces
  grip the web: each transmits up to ``mu N``, so the grip is ``(mu1 + mu2) N`` (the
  ``2 mu N`` of physics-notes 10 for equal faces).
- ``second_roll = "free"``: the second roll is a light pressure roll that rides with the
  web; it cannot hold a tension difference, so only the first roll's face grips:
  ``mu1 N``. Its inertia and bearing load the web, not the first roll; they are not
  modelled (a light roll: the file must leave them at 0).

Traction capacity (physics-notes 10), the largest tension difference the nip holds::

    |t_out - t_in| <= G + t_slack (e^{mu theta} - 1),   G = g mu N

with ``t_slack`` the lower of the two tensions and ``theta`` the wrap on the first roll
(0: the web passes straight through). Written with the slack side, this is the capstan
of a wrap on the slack side of the nip, the lower of the two arrangements (a wrap on the
tight side holds ``(t_slack + G) e^{mu theta}``): webline's capacity is on the safe side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _non_negative, _positive
from .parts import FOREVER, Bearing, Motor, Schedule
from .roller import Roller, roller_parts
from .spec import Kind, ResultColumn, part, profile, quantity, slots, text

#: The second roll's kinematics (``second_roll``): the grip factor g of each.
SECOND_ROLL_GRIP = {"together": 2, "free": 1}


@dataclass(frozen=True, kw_only=True)
class NipRoller(Roller):
    """A nip: two rolls pressed by a force N with the web between them (physics-notes 10).

    The first roll is the roller of :class:`Roller` (``radius``, ``wrap``, ``bearing``,
    ``cof``, ``kinetic_cof``); the second is pressed on it through the web.

    Parameters
    ----------
    inertia : float
        First roll's shaft inertia J1 [kg m^2] (a motor's is added through its gear).
    motor : Motor, optional
        The drive of the pair, on the first roll's shaft. An undriven nip (no control in
        the scenario) needs none, nor does an ideal speed or a shaft torque.
    nip_force : float, optional
        Force N pressing the two rolls together [N], constant.
    nip_force_points : sequence of (time, force), optional
        Instead of ``nip_force``: N(t) piecewise linear through the points [s, N], the
        first force before the first time and the last after the last (as a speed
        profile); two points at one time make a step.
    second_roll : str
        ``"together"``: the two rolls turn at one surface speed (geared, or driven in
        step), both faces grip the web, grip ``(mu1 + mu2) N``; ``"free"``: a light
        pressure roll riding with the web, grip ``mu1 N``.
    second_radius : float, optional
        Second roll's radius R2 [m]; defaults to ``radius``.
    second_inertia : float
        Second roll's inertia J2 [kg m^2], reflected to the first roll as J2 (R1/R2)^2
        (``second_roll = "together"`` only).
    second_bearing : Bearing
        Second roll's bearing, reflected to the first roll's shaft (``"together"`` only;
        no Stribeck term).
    second_cof : float, optional
        Web-to-second-roll coefficient of friction (static); defaults to ``cof``.
    second_kinetic_cof : float, optional
        Its kinetic coefficient; defaults to ``second_cof`` when that is given, else to
        the first roll's ``kinetic_cof``.
    """

    inertia: float = quantity("inertia")
    motor: Motor | None = part(Motor)
    nip_force: float | None = quantity("force", None)
    nip_force_points: tuple[tuple[float, float], ...] | None = profile("force")
    second_roll: str = text("together")
    second_radius: float | None = quantity("length", None)
    second_inertia: float = quantity("inertia", 0.0)
    second_bearing: Bearing = part(Bearing, default_factory=Bearing)
    second_cof: float | None = quantity("dimensionless", None)
    second_kinetic_cof: float | None = quantity("dimensionless", None)

    kind = "nip"

    def __post_init__(self) -> None:
        # A nip needs no wrap: the web may pass straight through it (wrap 0).
        if self.wrap is None or self.wrap == 0.0:
            object.__setattr__(self, "wrap", None)
            super().__post_init__()
            object.__setattr__(self, "wrap", 0.0)
        else:
            super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        self._check_force()
        if self.motor is not None and not isinstance(self.motor, Motor):
            raise LineDefinitionError(self.name, "motor", "must be a Motor", self.motor)
        if self.second_roll not in SECOND_ROLL_GRIP:
            raise LineDefinitionError(self.name, "second_roll", "must be \"together\" (the rolls turn at one surface "
                                      "speed) or \"free\" (a pressure roll riding with the web)", self.second_roll)
        if self.cof is None:
            raise LineDefinitionError(self.name, "cof", "must be given: the nip holds the web by friction "
                                      "(mu N per gripping face)")
        if self.second_radius is not None:
            _positive(self.name, "second_radius", self.second_radius)
        _non_negative(self.name, "second_inertia", self.second_inertia)
        if not isinstance(self.second_bearing, Bearing):
            raise LineDefinitionError(self.name, "second_bearing", "must be a Bearing", self.second_bearing)
        if self.second_bearing.stribeck_speed is not None:
            raise LineDefinitionError(self.name, "second_bearing.stribeck_speed", "is not supported on the second "
                                      "roll (its torque is reflected onto the first roll's shaft as a Coulomb and "
                                      "a viscous part); give the pair's Stribeck term on the first roll's bearing")
        for name in ("second_cof", "second_kinetic_cof"):
            if getattr(self, name) is not None:
                _positive(self.name, name, getattr(self, name))
        if self.second_kinetic_cof is not None and self.second_kinetic_cof > self.second_mu_static:
            raise LineDefinitionError(self.name, "second_kinetic_cof", f"must be <= second_cof "
                                      f"({self.second_mu_static})", self.second_kinetic_cof)
        if self.second_roll == "free":
            bearing = self.second_bearing
            if self.second_inertia != 0.0 or bearing.viscous or bearing.coulomb or bearing.breakaway:
                raise LineDefinitionError(
                    self.name, "second_inertia" if self.second_inertia else "second_bearing",
                    "a free second roll rides with the web: its inertia and bearing are not modelled (leave them "
                    "at 0), or make the rolls turn together (second_roll = \"together\")")
        if self.roughness is not None:
            raise LineDefinitionError(self.name, "roughness", "is not used on a nip: the nip presses the air out "
                                      "(air entrainment is not modelled there); leave it out")
        if self.cof_decay_speed is not None:
            raise LineDefinitionError(self.name, "cof_decay_speed", "is not supported on a nip (its grip uses "
                                      "constant static and kinetic COFs); leave it out")

    def _check_force(self) -> None:
        if self.nip_force_points is None:
            if self.nip_force is None:
                raise LineDefinitionError(self.name, "nip_force", "must be given (or nip_force_points, a profile "
                                          "of (time, force) pairs)")
            _positive(self.name, "nip_force", self.nip_force)
            return
        if self.nip_force is not None:
            raise LineDefinitionError(self.name, "nip_force", "cannot be combined with nip_force_points "
                                      "(give one form)")
        try:
            points = tuple((float(t), float(f)) for t, f in self.nip_force_points)
        except (TypeError, ValueError):
            raise LineDefinitionError(self.name, "nip_force_points", "must be pairs (time, force)",
                                      self.nip_force_points) from None
        if not points:
            raise LineDefinitionError(self.name, "nip_force_points", "must hold at least one (time, force) pair")
        for k, (t, f) in enumerate(points):
            if not (math.isfinite(t) and t >= 0):
                raise LineDefinitionError(self.name, f"nip_force_points[{k}]", "time must be a finite number >= 0 s", t)
            if not (math.isfinite(f) and f > 0):
                raise LineDefinitionError(self.name, f"nip_force_points[{k}]", "force must be a finite number > 0 N "
                                          "(a nip that opens is not modelled)", f)
            if k and t < points[k - 1][0]:
                raise LineDefinitionError(self.name, f"nip_force_points[{k}]",
                                          f"times must not decrease (previous {points[k - 1][0]} s)", t)
        object.__setattr__(self, "nip_force_points", points)

    # -- the nip force ------------------------------------------------------------
    @property
    def lowest_force(self) -> float:
        """N, or the lowest N of the profile [N]: the steady analyses' worst case."""
        if self.nip_force_points is None:
            return self.nip_force
        return min(f for _, f in self.nip_force_points)

    def force_segments(self) -> list[tuple[float, float, float, float]]:
        """N(t) as linear pieces ``(force at start [N], start, end [s], rate [N/s])``, each
        valid in ``[start, end)`` (the kernel's load rows, as a brake's profile)."""
        if self.nip_force_points is None:
            return [(self.nip_force, -FOREVER, FOREVER, 0.0)]
        return Schedule(points=self.nip_force_points)._segments(None)

    def force_at(self, t: float) -> float:
        """N(t) [N]."""
        return sum(value + rate * (t - start) for value, start, end, rate in self.force_segments() if start <= t < end)

    # -- the second roll and the grip ------------------------------------------------
    @property
    def second_roll_radius(self) -> float:
        """R2 [m]."""
        return self.radius if self.second_radius is None else self.second_radius

    @property
    def speed_ratio(self) -> float:
        """omega2 / omega1 = R1 / R2 of rolls turning at one surface speed."""
        return self.radius / self.second_roll_radius

    @property
    def grip_factor(self) -> int:
        """g: the number of roll faces that grip the web (2 together, 1 free; physics-notes 10)."""
        return SECOND_ROLL_GRIP[self.second_roll]

    @property
    def mu_kinetic(self) -> float:
        """First roll's kinetic COF."""
        return self.cof if self.kinetic_cof is None else self.kinetic_cof

    @property
    def second_mu_static(self) -> float:
        return self.cof if self.second_cof is None else self.second_cof

    @property
    def second_mu_kinetic(self) -> float:
        if self.second_kinetic_cof is not None:
            return self.second_kinetic_cof
        return self.second_cof if self.second_cof is not None else self.mu_kinetic

    @property
    def cof_sum_static(self) -> float:
        """mu1 + mu2 (together) or mu1 (free): the grip per newton of nip force, g mu."""
        return self.cof + (self.second_mu_static if self.second_roll == "together" else 0.0)

    @property
    def cof_sum_kinetic(self) -> float:
        """The same with the kinetic COFs."""
        return self.mu_kinetic + (self.second_mu_kinetic if self.second_roll == "together" else 0.0)

    @property
    def grip_static(self) -> float:
        """G_s = (mu1 + mu2) N together, mu1 N free [N]: the nip's part of the capacity
        (at the profile's lowest force when N follows one)."""
        return self.cof_sum_static * self.lowest_force

    @property
    def grip_kinetic(self) -> float:
        """G_k, the same with the kinetic COFs [N]: the nip's pull while the web slides through."""
        return self.cof_sum_kinetic * self.lowest_force

    # -- the pair seen from the first roll's shaft ------------------------------------
    @property
    def total_inertia(self) -> float:
        """J1 + J_m / GR^2 + J2 (R1 / R2)^2 [kg m^2] (the second roll's only when together)."""
        motor = self.motor.reflected_inertia if self.motor is not None else 0.0
        return self.inertia + motor + self.second_inertia * self.speed_ratio**2

    @property
    def reflected_bearing(self) -> Bearing:
        """Both bearings as one on the first roll's shaft: ``M1 + M2 R1/R2`` (Coulomb and
        breakaway), ``B1 + B2 (R1/R2)^2`` (viscous); the first roll's Stribeck speed."""
        first, second, ratio = self.bearing, self.second_bearing, self.speed_ratio
        static = first.breakaway + second.breakaway * ratio
        coulomb = first.coulomb + second.coulomb * ratio
        return Bearing(viscous=first.viscous + second.viscous * ratio**2, coulomb=coulomb,
                       static=static if static != coulomb or first.static is not None else None,
                       stribeck_speed=first.stribeck_speed)

    def capacity(self, tension_in: float, tension_out: float) -> float:
        """Largest |t_out - t_in| the nip holds at these tensions [N]:
        ``G_s + t_slack (e^{mu_s theta} - 1)`` (physics-notes 10)."""
        return self.grip_static + min(tension_in, tension_out) * math.expm1(self.cof * self.wrap)


NIP = Kind(
    name="nip", element=NipRoller, code=7, kernel="KIND_NIP", article="a nip",
    parts=roller_parts(motor=True),
    states=("angular speed",),
    ri=slots(("RI_NIP_PROFILE", "1: the nip's force follows a profile (load rows LOAD_NIP_FORCE), else -1"),),
    rp=slots(
        ("RP_NIP_GRIP_STATIC", "nip: G_s = g mu_s N, the nip's static grip [N] (0 on other rollers)"),
        ("RP_NIP_GRIP_KINETIC", "nip: G_k = g mu_k N, its pull while the web slides through [N]"),
        ("RP_NIP_COF_STATIC", "nip: g mu_s, the static grip per newton of a profiled nip force [-]"),
        ("RP_NIP_COF_KINETIC", "nip: g mu_k [-]"),
    ),
    ro=slots(
        ("RO_NIP_FORCE", "a profiled nip's force N(t) [N]"),
        ("RO_NIP_FORCE_RATE", "its rate dN/dt [N/s]"),
    ),
    results=(ResultColumn("nip force", "N", "RO_NIP_FORCE", lambda r: r.ri("RI_NIP_PROFILE") == 1),),
    controllers=("none", "speed_loop", "ideal", "shaft_torque", "current", "tension_trim"),
)
