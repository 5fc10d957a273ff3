"""The parts a roller may carry: a bearing, a motor, a friction brake, a band brake.

Each is a dataclass (its fields, with their dimensions, written once) and a
:class:`~webline.kinds.spec.Part` declaration: the kernel columns it fills and the
result columns it adds. Every quantity is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _finite, _non_negative, _positive
from .spec import Part, ResultColumn, profile, quantity, slots


@dataclass(frozen=True, kw_only=True)
class Bearing:
    """Bearing friction on a roller shaft (physics-notes section 5).

    Torque opposing rotation: ``viscous * omega + M(omega) sgn(omega)`` with the
    running friction ``M = coulomb`` or, with a Stribeck speed, the Stribeck curve
    ``M = coulomb + (static - coulomb) exp(-(omega / stribeck_speed)^2)`` that falls
    from the breakaway torque at rest to the Coulomb level. A stopped roller stays
    stopped while the net driving torque is at most ``static`` (true stiction;
    ``static`` defaults to ``coulomb``).

    Parameters
    ----------
    viscous : float
        Viscous coefficient B [N m s/rad].
    coulomb : float
        Coulomb (running) friction torque M_c [N m].
    static : float, optional
        Breakaway torque M_s >= M_c [N m]; defaults to ``coulomb``.
    stribeck_speed : float, optional
        Angular speed omega_s [rad/s] of the Stribeck decay from ``static`` to
        ``coulomb``; none by default.
    """

    viscous: float = quantity("rotational damping", 0.0)
    coulomb: float = quantity("torque", 0.0)
    static: float | None = quantity("torque", None)
    stribeck_speed: float | None = quantity("angular speed", None)

    def __post_init__(self) -> None:
        _non_negative("bearing", "viscous", self.viscous)
        _non_negative("bearing", "coulomb", self.coulomb)
        if self.static is not None:
            _non_negative("bearing", "static", self.static)
            if self.static < self.coulomb:
                raise LineDefinitionError(
                    "bearing", "static", f"must be >= coulomb ({self.coulomb} N m)", self.static
                )
        if self.stribeck_speed is not None:
            _positive("bearing", "stribeck_speed", self.stribeck_speed)

    @property
    def breakaway(self) -> float:
        """Static (breakaway) torque [N m]."""
        return self.coulomb if self.static is None else self.static

    def running_torque(self, omega: float) -> float:
        """Friction torque magnitude at angular speed ``omega`` != 0, without the viscous part [N m]."""
        if self.stribeck_speed is None:
            return self.coulomb
        return self.coulomb + (self.breakaway - self.coulomb) * math.exp(-((omega / self.stribeck_speed) ** 2))



#: A schedule's open end in the kernel's arrays (they hold no infinity).
FOREVER = 1e300


@dataclass(frozen=True, kw_only=True)
class Schedule:
    """How a brake's level (a torque, a weight) follows time: the common part of
    :class:`FrictionBrake` and :class:`BandBrake`.

    Two forms. A *window*: the level ``value + rate (t - start)`` for
    ``start <= t < end`` and 0 outside (a constant with ``rate = 0``; a ramp otherwise),
    the value being the brake's own field (``torque``, ``weight``). Or *points*
    ``[(t_0, v_0), (t_1, v_1), ...]``: piecewise linear through them, ``v_0`` before
    ``t_0`` and the last value after the last time, like the line-speed profile; two
    points at the same time make a step. A level is never negative.

    Parameters
    ----------
    rate : float
        Slope of the window form [level unit per s].
    start, end : float
        The window [s]; ``end`` defaults to never.
    points : sequence of (time, level), optional
        The points form; then the value, ``rate``, ``start`` and ``end`` are not given.
    """

    rate: float = 0.0
    start: float = quantity("time", 0.0)
    end: float = quantity("time", math.inf)
    points: tuple[tuple[float, float], ...] | None = None

    def _check_schedule(self, owner: str, level_name: str, level: float | None) -> None:
        if self.points is None:
            if level is None:
                raise LineDefinitionError(owner, level_name, f"must be given (or give 'points', a {level_name} profile)")
            _non_negative(owner, level_name, level)
            _finite(owner, "rate", self.rate)
            _non_negative(owner, "start", self.start)
            if not self.end > self.start:
                raise LineDefinitionError(owner, "end", f"must be after start ({self.start} s)", self.end)
            last = level + self.rate * (self.end - self.start) if math.isfinite(self.end) else (
                level if self.rate >= 0 else -math.inf)
            if last < 0:
                raise LineDefinitionError(
                    owner, "rate", f"makes the {level_name} negative before the window ends (a brake's level is >= 0; "
                    "give an end or use 'points')", self.rate)
            return
        given = [name for name, value, default in (
            (level_name, level, None), ("rate", self.rate, 0.0), ("start", self.start, 0.0), ("end", self.end, math.inf))
            if value != default]
        if given:
            raise LineDefinitionError(owner, given[0], "cannot be combined with 'points' (give one form)")
        try:
            points = tuple((float(t), float(v)) for t, v in self.points)
        except (TypeError, ValueError):
            raise LineDefinitionError(owner, "points", "must be pairs (time, level)", self.points) from None
        object.__setattr__(self, "points", points)
        if not points:
            raise LineDefinitionError(owner, "points", "must hold at least one (time, level) pair", self.points)
        for k, (t, v) in enumerate(points):
            if not (math.isfinite(t) and t >= 0):
                raise LineDefinitionError(owner, f"points[{k}]", "time must be a finite number >= 0 s", t)
            if not (math.isfinite(v) and v >= 0):
                raise LineDefinitionError(owner, f"points[{k}]", f"{level_name} must be a finite number >= 0", v)
            if k and t < points[k - 1][0]:
                raise LineDefinitionError(owner, f"points[{k}]", f"times must not decrease (previous {points[k - 1][0]} s)", t)

    def _segments(self, level: float | None) -> list[tuple[float, float, float, float]]:
        """The level as linear pieces ``(value at start, start, end, rate)``, each valid in
        ``[start, end)`` and 0 outside; the kernel sums the pieces that hold at ``t``."""
        if self.points is None:
            return [(level, self.start, self.end if math.isfinite(self.end) else FOREVER, self.rate)]
        pieces = [(self.points[0][1], -FOREVER, self.points[0][0], 0.0)]
        for (t0, v0), (t1, v1) in zip(self.points, self.points[1:]):
            if t1 > t0:  # equal times: a step, no piece
                pieces.append((v0, t0, t1, (v1 - v0) / (t1 - t0)))
        pieces.append((self.points[-1][1], self.points[-1][0], FOREVER, 0.0))
        return [piece for piece in pieces if piece[2] > piece[1]]

    def _level_at(self, level: float | None, t: float) -> float:
        """The level at time ``t`` (the kernel's rule, in Python)."""
        return sum(value + rate * (t - start) for value, start, end, rate in self._segments(level) if start <= t < end)



@dataclass(frozen=True, kw_only=True)
class FrictionBrake(Schedule):
    """A friction brake on a roller's shaft (a caliper or shoe brake) whose torque
    follows a profile (:class:`Schedule`).

    Coulomb friction at the level of the profile (physics-notes 5): while the roller
    turns, the brake's torque ``T_b(t)`` opposes the motion; a stopped roller is held
    while the net torque driving it is at most ``T_b(t)`` (plus the bearing's
    breakaway), so a brake slows, stops and holds a roller but never drives it
    backwards.

    Parameters
    ----------
    torque : float, optional
        Brake torque [N m] (the window form's value).
    rate, start, end, points :
        As :class:`Schedule`; ``points`` in (s, N m).
    """

    torque: float | None = quantity("torque", None)
    rate: float = quantity("torque rate", 0.0)
    points: tuple[tuple[float, float], ...] | None = profile("torque")

    def __post_init__(self) -> None:
        self._check_schedule("friction_brake", "torque", self.torque)

    def segments(self) -> list[tuple[float, float, float, float]]:
        """The torque profile as linear pieces ``(torque at start [N m], start, end [s], rate [N m/s])``."""
        return self._segments(self.torque)

    def torque_at(self, t: float) -> float:
        """Brake torque at time ``t`` [N m]."""
        return self._level_at(self.torque, t)



@dataclass(frozen=True, kw_only=True)
class BandBrake(Schedule):
    """A cloth draped over a roller, a hanging weight on one end and a force meter on the
    other: the paper's parasitic-torque device (physics-notes 6).

    While the roller turns in the web direction the cloth slides on it: the meter
    (tight side) reads ``W e^{mu_c theta_c}`` and the drag at the roller surface is
    ``W (e^{mu_c theta_c} - 1)`` (the capstan equation on the cloth). Turning backwards
    the weight is the tight side: drag ``W (1 - e^{-mu_c theta_c})``. A stopped roller
    is held by the cloth's static friction up to the same forces; the cloth never
    drives the roller. The weight may follow a profile (:class:`Schedule`): ``W(t)``.

    Parameters
    ----------
    weight : float, optional
        Hanging weight W [N] (a force: 2.245 lbf, not a mass); the window form's value.
    wrap : float
        Cloth wrap angle theta_c [rad], in (0, 2 pi).
    cof : float
        Cloth-roller coefficient of friction mu_c.
    rate, start, end, points :
        As :class:`Schedule`: the window in which the weight hangs (``end`` defaults to
        never), its rate [N/s], or ``points`` in (s, N).
    """

    weight: float | None = quantity("force", None)
    rate: float = quantity("force rate", 0.0)
    points: tuple[tuple[float, float], ...] | None = profile("force")
    wrap: float = quantity("angle")
    cof: float = quantity("dimensionless")

    def __post_init__(self) -> None:
        self._check_schedule("band_brake", "weight", self.weight)
        if not (math.isfinite(self.wrap) and 0.0 < self.wrap < 2.0 * math.pi):
            raise LineDefinitionError("band_brake", "wrap", "must be an angle in (0, 2 pi) rad", self.wrap)
        _positive("band_brake", "cof", self.cof)

    @property
    def capstan(self) -> float:
        """e^{mu_c theta_c}."""
        return math.exp(self.cof * self.wrap)

    def segments(self) -> list[tuple[float, float, float, float]]:
        """The weight profile as linear pieces ``(weight at start [N], start, end [s], rate [N/s])``."""
        return self._segments(self.weight)

    def weight_at(self, t: float) -> float:
        """Hanging weight at time ``t`` [N] (0 outside the window)."""
        return self._level_at(self.weight, t)

    def drag_force_at(self, t: float) -> float:
        """Drag at the roller surface while it turns forward, W(t) (e^{mu_c theta_c} - 1) [N]."""
        return self.weight_at(t) * (self.capstan - 1.0)

    @property
    def drag_force(self) -> float:
        """Drag at the roller surface while it turns forward, W (e^{mu_c theta_c} - 1) [N]
        (the window form's weight)."""
        return self._constant_weight("drag_force") * (self.capstan - 1.0)

    @property
    def meter_reading(self) -> float:
        """Force meter while the roller turns forward, W e^{mu_c theta_c} [N] (the window
        form's weight)."""
        return self._constant_weight("meter_reading") * self.capstan

    def _constant_weight(self, what: str) -> float:
        if self.points is not None:
            raise LineDefinitionError("band_brake", "weight", f"follows points, so {what} has no single value: "
                                      "use weight_at(t)")
        return self.weight



@dataclass(frozen=True, kw_only=True)
class Motor:
    """A drive motor with gearbox (paper {3}, {4}, {7}).

    Parameters
    ----------
    torque_constant : float, optional
        K_m [N m/A] at the motor shaft. Needed by the controls that command a
        current (speed loop, dancer trim, tension-holding torque, constant current);
        a shaft-torque control does not use it.
    inertia : float
        Motor rotor inertia J_m [kg m^2]; reflects onto the roller shaft as
        ``J_m / gear_ratio**2``.
    gear_ratio : float
        GR = shaft rotations per motor rotation; shaft torque = K_m u / GR.
    damping : float
        Motor damping C_m reflected to the roller shaft [N m s/rad].
    current_limit : float
        Largest current magnitude the drive delivers [A].
    """

    torque_constant: float | None = quantity("torque constant", None)
    inertia: float = quantity("inertia", 0.0)
    gear_ratio: float = quantity("dimensionless", 1.0)
    damping: float = quantity("rotational damping", 0.0)
    current_limit: float = quantity("current", math.inf)

    def __post_init__(self) -> None:
        if self.torque_constant is not None:
            _positive("motor", "torque_constant", self.torque_constant)
        _non_negative("motor", "inertia", self.inertia)
        _positive("motor", "gear_ratio", self.gear_ratio)
        _non_negative("motor", "damping", self.damping)
        if not self.current_limit > 0:
            raise LineDefinitionError("motor", "current_limit", "must be > 0", self.current_limit)

    @property
    def reflected_inertia(self) -> float:
        """Motor inertia seen at the roller shaft, J_m / GR^2 [kg m^2]."""
        return self.inertia / self.gear_ratio**2



BEARING = Part(
    "bearing", "bearing friction: viscous, Coulomb, breakaway and Stribeck (physics-notes 5)",
    rp=slots(
        ("RP_VISCOUS", "bearing B plus motor damping C_m [N m s/rad]"),
        ("RP_COULOMB", "running Coulomb torque [N m]"),
        ("RP_STATIC", "breakaway torque [N m]"),
        ("RP_STRIBECK_SPEED", "bearing Stribeck speed [rad/s]; 0: no Stribeck term"),
    ),
    element=Bearing,
)

MOTOR = Part(
    "motor", "a drive motor and gearbox (paper {3}, {4}, {7})",
    rp=slots(
        ("RP_TORQUE_PER_AMP", "K_m / GR [N m/A] at the roller shaft"),
        ("RP_CURRENT_LIMIT", "[A]"),
        ("RP_INV_TORQUE_PER_AMP", "1 / RP_TORQUE_PER_AMP (0 if no motor)"),
    ),
    ro=slots(
        ("RO_CURRENT", "motor current [A]"),
        ("RO_SPEED_REF", "speed-loop reference [m/s] (driven rollers)"),
    ),
    results=(ResultColumn("current", "A", "RO_CURRENT"), ResultColumn("speed reference", "m/s", "RO_SPEED_REF")),
    element=Motor,
)

FRICTION_BRAKE = Part(
    "friction_brake", "a shaft brake whose Coulomb torque follows a schedule (any roller)",
    ri=slots(("RI_FRICTION_BRAKE", "1 if a friction brake (a Coulomb torque following a schedule) acts on the roller"),),
    ro=slots(("RO_BRAKE_TORQUE", "friction brake's torque level at the evaluation time [N m]"),),
    results=(ResultColumn("brake torque", "N m", "RO_BRAKE_TORQUE", lambda r: r.ri("RI_FRICTION_BRAKE") == 1),),
    element=FrictionBrake,
)

BAND_BRAKE = Part(
    "band_brake", "a hanging-weight cloth over the roller, the paper's parasitic torque (physics-notes 6)",
    ri=slots(("RI_BAND_BRAKE", "1 if a band brake (hanging-weight cloth) acts on the roller"),),
    rp=slots(
        ("RP_BRAKE_WEIGHT", "band brake: hanging weight W of the window form [N] (the kernel reads the schedule, di/df)"),
        ("RP_BRAKE_CAPSTAN", "band brake: e^{mu_c theta_c}"),
        ("RP_BRAKE_START", "band brake window [s] (points form: 0)"),
        ("RP_BRAKE_END", "[s] (points form: 1e300)"),
    ),
    ro=slots(
        ("RO_BRAKE_METER", "band brake: force meter reading [N]"),
        ("RO_BAND_WEIGHT", "band brake's hanging weight at the evaluation time [N]"),
    ),
    results=(ResultColumn("meter force", "N", "RO_BRAKE_METER", lambda r: r.ri("RI_BAND_BRAKE") == 1),),
    element=BandBrake,
)
