"""The machine elements of a web line, as readable Python objects.

Every quantity is SI (m, kg, s, N, rad). Conversions from shop-floor units happen at
the file boundary (:mod:`webline.units`), never here. Indexing follows the paper
(physics-notes section 1): roller ``n`` has incoming span ``n-1`` and outgoing span
``n``; web travels from the unwind (roller 1) downstream.

Each element validates itself on construction and raises
:class:`~webline.errors.LineDefinitionError` naming the element and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .errors import LineDefinitionError

STANDARD_GRAVITY = 9.80665  # m/s^2, ISO 80000-3


def _positive(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise LineDefinitionError(owner, name, "must be a positive finite number", value)


def _non_negative(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise LineDefinitionError(owner, name, "must be a finite number >= 0", value)


def _finite(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value)):
        raise LineDefinitionError(owner, name, "must be a finite number", value)


@dataclass(frozen=True, kw_only=True)
class Web:
    """The web material, uniform along the line.

    Parameters
    ----------
    modulus : float
        Young's modulus E [Pa].
    width : float
        Web width [m].
    thickness : float
        Web thickness h [m]; sets the unwind/rewind radius rate (physics-notes 2).
    density : float
        Material density [kg/m^3]; sets the wound roll's inertia.
    roughness : float, optional
        RMS surface roughness Rq [m], used by air entrainment (physics-notes 4).
        ``None`` (the default): not given; ``0``: perfectly smooth.
    """

    modulus: float
    width: float
    thickness: float
    density: float = 1390.0
    roughness: float | None = None

    def __post_init__(self) -> None:
        for name in ("modulus", "width", "thickness", "density"):
            _positive("web", name, getattr(self, name))
        if self.roughness is not None:
            _non_negative("web", "roughness", self.roughness)

    @property
    def EA(self) -> float:
        """Axial stiffness E * width * thickness [N]."""
        return self.modulus * self.width * self.thickness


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

    viscous: float = 0.0
    coulomb: float = 0.0
    static: float | None = None
    stribeck_speed: float | None = None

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
    start: float = 0.0
    end: float = math.inf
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

    torque: float | None = None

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

    weight: float | None = None
    wrap: float
    cof: float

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

    torque_constant: float | None = None
    inertia: float = 0.0
    gear_ratio: float = 1.0
    damping: float = 0.0
    current_limit: float = math.inf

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


@dataclass(frozen=True, kw_only=True)
class Roller:
    """What every roller has: a name, a radius, a wrap and a bearing.

    Parameters
    ----------
    name : str
        Unique element name, used in results (``"speed idler 9 [m/s]"``).
    radius : float
        Roller radius R [m] (for wound rolls, the initial radius).
    wrap : float, optional
        Wrap angle theta_w [rad], in (0, 2 pi). Needed on rollers with spans on
        both sides; ignored at a wound roll.
    angle_in, angle_out : float
        Directions of travel of the incoming and outgoing spans [rad], measured
        counter-clockwise from the +x axis of the line's drawing (the paper's
        theta_in, theta_on of appendix {21}, Figure 16). For a counter-clockwise wrap
        ``angle_out = angle_in + wrap``. Used for the normal (load-cell) force under
        slip; files with roller positions compute them.
    bearing : Bearing
        Bearing friction model.
    cof : float, optional
        Web-roller coefficient of friction (static); used by the slip models.
    kinetic_cof : float, optional
        Kinetic coefficient of friction (defaults to ``cof``).
    roughness : float, optional
        RMS roughness Rq of the roller face [m] (air entrainment). ``None`` (the
        default): not given; ``0``: a perfectly smooth (polished) face.
    cof_decay_speed : float, optional
        Velocity-dependent friction in the ``stick_slip`` model: while slipping the
        COF is ``kinetic_cof + (cof - kinetic_cof) exp(-|slip velocity| / cof_decay_speed)``
        [m/s]; without it the COF in slip is ``kinetic_cof``.
    friction_brake : FrictionBrake, optional
        A shaft brake whose friction torque follows a profile (any kind of roller).
    """

    name: str
    radius: float
    wrap: float | None = None
    angle_in: float = 0.0
    angle_out: float = 0.0
    bearing: Bearing = field(default_factory=Bearing)
    cof: float | None = None
    kinetic_cof: float | None = None
    roughness: float | None = None
    cof_decay_speed: float | None = None
    friction_brake: FrictionBrake | None = None

    kind = "roller"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise LineDefinitionError(f"{self.kind}", "name", "must be a non-empty string", self.name)
        _positive(self.name, "radius", self.radius)
        if self.wrap is not None and not (
            math.isfinite(self.wrap) and 0.0 < self.wrap < 2.0 * math.pi
        ):
            raise LineDefinitionError(
                self.name, "wrap", "must be an angle in (0, 2 pi) rad, i.e. (0, 360) deg", self.wrap
            )
        _finite(self.name, "angle_in", self.angle_in)
        _finite(self.name, "angle_out", self.angle_out)
        if self.cof is not None:
            _positive(self.name, "cof", self.cof)
        if self.kinetic_cof is not None:
            _positive(self.name, "kinetic_cof", self.kinetic_cof)
            if self.cof is not None and self.kinetic_cof > self.cof:
                raise LineDefinitionError(
                    self.name, "kinetic_cof", f"must be <= cof ({self.cof})", self.kinetic_cof
                )
        if self.roughness is not None:
            _non_negative(self.name, "roughness", self.roughness)
        if self.cof_decay_speed is not None:
            _positive(self.name, "cof_decay_speed", self.cof_decay_speed)
        if self.friction_brake is not None and not isinstance(self.friction_brake, FrictionBrake):
            raise LineDefinitionError(self.name, "friction_brake", "must be a FrictionBrake", self.friction_brake)


@dataclass(frozen=True, kw_only=True)
class Idler(Roller):
    """An undriven roller (paper {6}) with a bearing.

    Parameters
    ----------
    inertia : float
        Rotational inertia J about the shaft [kg m^2].
    band_brake : BandBrake, optional
        A hanging-weight cloth brake on the roller (the paper's parasitic torque).
    """

    inertia: float
    band_brake: BandBrake | None = None

    kind = "idler"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        if self.band_brake is not None and not isinstance(self.band_brake, BandBrake):
            raise LineDefinitionError(self.name, "band_brake", "must be a BandBrake", self.band_brake)


@dataclass(frozen=True, kw_only=True)
class DrivenRoller(Roller):
    """A motor-driven roller such as the lead S-wrap roller (paper {7}).

    Parameters
    ----------
    inertia : float
        Roller shaft inertia J_s [kg m^2] (the motor's is added through its gear).
    motor : Motor
        The drive. A scenario may instead prescribe the speed exactly
        (:class:`~webline.control.IdealSpeed`), then the motor is not used.
    """

    inertia: float
    motor: Motor | None = None

    kind = "driven"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)

    @property
    def total_inertia(self) -> float:
        """Shaft inertia plus reflected motor inertia [kg m^2]."""
        return self.inertia + (self.motor.reflected_inertia if self.motor else 0.0)


@dataclass(frozen=True, kw_only=True)
class WoundRoll(Roller):
    """Common part of the unwind and the rewind: a roll whose radius is a state.

    Inertia ``J(R) = core_inertia + J_m/GR^2 + (pi/2) rho w (R^4 - R_core^4)``
    (physics-notes section 2). Radius rate ``dR/dt = -/+ h v / (2 pi R)``.

    Parameters
    ----------
    core_radius : float
        Radius of the core [m]; the run stops with an error if the unwind reaches it.
    core_inertia : float
        Core plus spindle inertia [kg m^2].
    motor : Motor, optional
        The roll's drive. A shaft-torque control needs none (the torque is given at
        the shaft); the controls that command a current need one.
    """

    core_radius: float
    core_inertia: float
    motor: Motor | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "core_radius", self.core_radius)
        _positive(self.name, "core_inertia", self.core_inertia)
        if self.motor is not None and not isinstance(self.motor, Motor):
            raise LineDefinitionError(self.name, "motor", "must be a Motor", self.motor)


@dataclass(frozen=True, kw_only=True)
class Unwind(WoundRoll):
    """The unwind roll and its motor (paper {3}, radius as a state).

    Parameters
    ----------
    wound_in_tension : float, optional
        Tension the web was wound with [N]; the web leaves the roll at this strain
        (physics-notes 2). Defaults to the initial tension of span 1.
    """

    wound_in_tension: float | None = None

    kind = "unwind"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.radius <= self.core_radius:
            raise LineDefinitionError(
                self.name, "radius", f"must exceed core_radius ({self.core_radius} m)", self.radius
            )
        if self.wound_in_tension is not None:
            _non_negative(self.name, "wound_in_tension", self.wound_in_tension)


@dataclass(frozen=True, kw_only=True)
class Rewind(WoundRoll):
    """The rewind roll and its motor (paper {4}, radius as a state)."""

    kind = "rewind"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.radius < self.core_radius:
            raise LineDefinitionError(
                self.name, "radius", f"must be >= core_radius ({self.core_radius} m)", self.radius
            )


@dataclass(frozen=True, kw_only=True)
class Dancer(Roller):
    """A pendulum dancer: a roller on a pivoted arm (paper {8}, {9}, {10}).

    The arm angle gamma lengthens the incoming span by ``arm_in * sin(gamma)`` and the
    outgoing span by ``arm_out * sin(gamma)``; each tension acts on the arm with the
    moment arm ``dL/dgamma = arm * cos(gamma)``, which keeps the model
    energy-consistent (physics-notes 2; the paper's {8} is the small-angle form).
    The dancer roller's surface speed is measured relative to the arm (it is the
    speed {9} and {10} transport web with); that is what makes the defaults
    ``L_arm +/- R`` consistent: the roller centre's own motion enters through dL/dt.

    Parameters
    ----------
    inertia : float
        Dancer roller inertia about its own shaft [kg m^2].
    arm_length : float
        L_arm, pivot to roller centre [m].
    arm_inertia : float
        J_p, arm plus roller about the pivot [kg m^2].
    pivot_damping : float
        C_p [N m s/rad].
    spring : float
        K_p torsional spring [N m/rad].
    loading_torque : float
        f_q, the loading torque about the pivot [N m]; sets the tension
        ``f_q / (arm_in + arm_out)`` = ``f_q / (2 L_arm)`` at gamma = 0.
    mass : float
        m_p [kg].
    cg_distance : float
        l_cg, pivot to centre of gravity [m]; torque ``+m_p g l_cg sin(gamma)`` as in {8}.
    arm_in, arm_out : float, optional
        dL/dgamma of the incoming and outgoing spans at gamma = 0 [m]; default
        ``L_arm + R`` and ``L_arm - R`` (parallel spans, 180 deg wrap).
    initial_angle : float
        gamma at t = 0 [rad].
    angle_limit : float
        The arm's mechanical stops, +/- [rad]; reaching one stops the run.
    """

    inertia: float
    arm_length: float
    arm_inertia: float
    pivot_damping: float = 0.0
    spring: float = 0.0
    loading_torque: float
    mass: float = 0.0
    cg_distance: float = 0.0
    arm_in: float | None = None
    arm_out: float | None = None
    initial_angle: float = 0.0
    angle_limit: float = math.radians(30.0)

    kind = "dancer"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        _positive(self.name, "arm_length", self.arm_length)
        if self.arm_length <= self.radius:
            raise LineDefinitionError(
                self.name, "arm_length", f"must exceed the roller radius ({self.radius} m)", self.arm_length
            )
        _positive(self.name, "arm_inertia", self.arm_inertia)
        for name in ("pivot_damping", "spring", "loading_torque", "mass", "cg_distance"):
            _non_negative(self.name, name, getattr(self, name))
        for name in ("arm_in", "arm_out"):
            value = getattr(self, name)
            if value is not None:
                _finite(self.name, name, value)
        _positive(self.name, "angle_limit", self.angle_limit)
        if not abs(self.initial_angle) < self.angle_limit:
            raise LineDefinitionError(
                self.name, "initial_angle", f"must lie within +/- angle_limit ({self.angle_limit} rad)",
                self.initial_angle,
            )

    @property
    def moment_arm_in(self) -> float:
        """dL/dgamma of the incoming span at gamma = 0 [m]."""
        return self.arm_length + self.radius if self.arm_in is None else self.arm_in

    @property
    def moment_arm_out(self) -> float:
        """dL/dgamma of the outgoing span at gamma = 0 [m]."""
        return self.arm_length - self.radius if self.arm_out is None else self.arm_out

    @property
    def static_tension(self) -> float:
        """Tension that balances the loading torque at gamma = 0 [N] (physics-notes 7)."""
        return self.loading_torque / (self.moment_arm_in + self.moment_arm_out)


@dataclass(frozen=True, kw_only=True)
class Span:
    """A free span of web between two rollers (paper {5}; {9}, {10} at a dancer).

    Parameters
    ----------
    name : str
        Unique element name (``"span 8"``).
    length : float
        Free length L [m] (at dancer angle 0 for a dancer's spans).
    EA : float, optional
        Axial stiffness [N]; defaults to the web's E * width * thickness.
    """

    name: str
    length: float
    EA: float | None = None

    kind = "span"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise LineDefinitionError("span", "name", "must be a non-empty string", self.name)
        _positive(self.name, "length", self.length)
        if self.EA is not None:
            _positive(self.name, "EA", self.EA)


ROLLER_KINDS = {cls.kind: cls for cls in (Unwind, Idler, Dancer, DrivenRoller, Rewind)}
ELEMENT_KINDS = {**ROLLER_KINDS, "span": Span}
