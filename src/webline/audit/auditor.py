"""The slip audit of a line at steady operating points: tensions, drag, capacity, safety
factors, critical speeds and acceleration limits of every roller (see :mod:`webline.audit`)."""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from ..air import AIR_VISCOSITY, TRACTION_LOST_AT, effective_friction, speed_for_film_height
from ..elements import DrivenRoller
from ..errors import LineDefinitionError
from ..guards import check_audit_size
from ..line import Line
from ..steady import air_film, capacity_factor
from .results import LineAudit, PointAudit, RollerAudit
from .walk import DANCER_KINDS, _LineArrays, dancer_static_tension

#: Roller kinds the audit checks for slip (the rollers the web alone must turn).
AUDITED_KINDS = ("idler", "dancer", "nip", "linear_dancer")  # a nip without a motor (one with a motor is driven)

#: Speeds scanned for the critical speed with air entrainment [m/s], log-spaced:
#: 1 mm/s to 100 km/s covers any line (1 m/s is 197 FPM).
_SCAN_SPEEDS = np.geomspace(1e-3, 1e5, 1201)


def _margin_branches(radius, factor, tension_in, drag, grip=0.0):
    """The two affine branches whose minimum is ``capacity - |drag|`` [N m].

    drag >= 0: slack side incoming, ``R f t_in - drag``; drag < 0: slack side outgoing
    (``t_out = t_in + drag / R``), ``R f t_in + (1 + f) drag``. A nip adds its grip
    ``R G_s`` to both (``grip`` = G_s [N], physics-notes 10; pass 0 for the slopes).
    """
    a = radius * factor * tension_in - drag
    b = radius * factor * tension_in + (1.0 + factor) * drag
    if np.any(grip):
        return a + radius * grip, b + radius * grip
    return a, b


def _superlevel_interval(c0a, c1a, c0b, c1b) -> tuple[float, float]:
    """The interval of p where ``min(c0a + c1a p, c0b + c1b p) >= 0`` (``(nan, nan)`` if empty)."""
    lo, hi = -math.inf, math.inf
    for c0, c1 in ((c0a, c1a), (c0b, c1b)):
        if c1 > 0:
            lo = max(lo, -c0 / c1)
        elif c1 < 0:
            hi = min(hi, -c0 / c1)
        elif c0 < 0:
            return math.nan, math.nan
    return (lo, hi) if lo <= hi else (math.nan, math.nan)


def _optional(value) -> float | None:
    value = float(value)
    return None if math.isnan(value) else value


class _Auditor:
    """Audits one line; one call per operating point."""

    def __init__(self, line: Line, *, span_tensions, applied_torques, air, default_cof,
                 air_viscosity, entry_tension=None, exit_tension=None):
        if not isinstance(line, Line):
            raise LineDefinitionError("audit", "line", "must be a webline Line", type(line).__name__)
        self.arrays = arrays = _LineArrays(line, default_cof, air_viscosity)
        # beyond an unwind or a rewind the web is wound on the roll: no free web to slip on
        first, last = arrays.rollers[0], arrays.rollers[-1]
        self.entry_tension = None
        self.exit_tension = None
        if entry_tension is not None and (isinstance(first, DrivenRoller) or arrays.is_driven_nip(0)):
            self.entry_tension = _tension_value(entry_tension, "entry_tension")
        if exit_tension is not None and (isinstance(last, DrivenRoller) or arrays.is_driven_nip(len(arrays.rollers) - 1)):
            self.exit_tension = _tension_value(exit_tension, "exit_tension")
        self.air = bool(air)
        n = len(arrays.rollers)
        self.applied = np.zeros(n)
        for name, torque in (applied_torques or {}).items():
            i = line.roller_index(name)
            if not (isinstance(torque, (int, float)) and math.isfinite(torque)):
                raise LineDefinitionError(name, "applied torque", "must be a finite torque [N m]", torque)
            self.applied[i] = torque
        self.fixed: dict[int, float] = {}
        for name, value in (span_tensions or {}).items():
            span = line.element(name)
            if span not in line.spans:
                raise LineDefinitionError(name, "kind", "span_tensions must name spans, not rollers")
            k = line.spans.index(span)
            segment = next(s for s in arrays.segments if s.first <= k <= s.last)
            if segment.dancer is not None:
                raise LineDefinitionError(
                    name, "span tension",
                    f"its section is held by the dancer {arrays.rollers[segment.dancer].name!r}; "
                    "give the dancer's tension with tension=... instead")
            if any(segment.first <= j <= segment.last for j in self.fixed):
                raise LineDefinitionError(name, "span tension", "one given tension per section between "
                                          "driven rollers (the walk sets the others)")
            self.fixed[k] = _tension_value(value, f"span_tensions[{name!r}]")
        self.dancer_static = np.array([dancer_static_tension(r) if isinstance(r, DANCER_KINDS) else np.nan
                                       for r in arrays.rollers])
        dancers = [r for r in arrays.rollers if isinstance(r, DANCER_KINDS)]
        self.default_reference = dancer_static_tension(dancers[0]) if dancers else None
        self.needs_reference = any(s.dancer is None and not any(s.first <= k <= s.last for k in self.fixed)
                                   and s.last >= s.first for s in arrays.segments)

    def _references(self, tension: float | None) -> tuple[float | None, np.ndarray]:
        if tension is None:
            if self.needs_reference and self.default_reference is None:
                raise LineDefinitionError(
                    "audit", "tension",
                    "give the reference tension (e.g. tension=89.0 N, or --tension '20 lbf'): the line has no "
                    "dancer to set it")
            return self.default_reference, self.dancer_static
        dancers = np.where(np.isnan(self.dancer_static), np.nan, tension)
        return tension, dancers

    def tensions(self, speed: float, acceleration: float, tension: float | None):
        """Span tensions and the drag parts at one operating point."""
        arrays = self.arrays
        reference, dancers = self._references(tension)
        parts = arrays.drag_parts(speed, acceleration, self.applied)
        drag = parts[0] + parts[1] + parts[2] - parts[3]
        spans = arrays.walk(drag / arrays.radius, reference, dancers, self.fixed)
        return spans, parts, drag, reference

    def _slopes(self, per_unit_drag: np.ndarray) -> np.ndarray:
        """Span tensions per unit of a parameter that adds ``per_unit_drag`` to each roller's drag."""
        arrays = self.arrays
        zero_dancers = np.where(np.isnan(self.dancer_static), np.nan, 0.0)
        return arrays.walk(per_unit_drag / arrays.radius, 0.0, zero_dancers, {k: 0.0 for k in self.fixed})

    @staticmethod
    def _roller_tensions(spans: np.ndarray, n: int):
        tension_in = np.concatenate([[np.nan], spans])
        tension_out = np.concatenate([spans, [np.nan]])
        return tension_in[:n], tension_out[:n]

    def point(self, speed: float, acceleration: float, tension: float | None) -> PointAudit:
        arrays = self.arrays
        rollers = arrays.rollers
        n = len(rollers)
        spans, (viscous, coulomb, inertia, applied), drag, reference = self.tensions(speed, acceleration, tension)
        t_in, t_out = self._roller_tensions(spans, n)
        # the section boundaries' tensions beyond the end rollers, where given
        if self.entry_tension is not None:
            t_in[0] = self.entry_tension
        if self.exit_tension is not None:
            t_out[n - 1] = self.exit_tension
        # The film forms under the mean of the two tensions (as in the engine); under a
        # boundary roller, where only one span is known, under that span's tension.
        t_film = np.where(np.isnan(t_in), t_out, np.where(np.isnan(t_out), t_in, 0.5 * (t_in + t_out)))
        factor, height, mu_eff = arrays.capacity_factor(speed, t_film, self.air)
        t_low = np.minimum(t_in, t_out)  # NaN where a side is missing (end rollers)

        # Tensions and drags are affine in v (for v > 0) and in a: slopes by the linear walk.
        drag_per_speed = np.where(arrays.audited, arrays.viscous / arrays.radius, 0.0)
        drag_per_accel = np.where(arrays.audited, arrays.inertia / arrays.radius, 0.0)
        t_in_per_speed = self._roller_tensions(self._slopes(drag_per_speed), n)[0]
        t_in_per_accel = self._roller_tensions(self._slopes(drag_per_accel), n)[0]
        # Intercepts at v -> 0+ from a moving state (at rest the breakaway torque acts instead).
        moving_speed = speed if speed > 0 else 1.0
        moving_spans, _, moving_drag, _ = self.tensions(moving_speed, acceleration, tension)
        moving_t_in = self._roller_tensions(moving_spans, n)[0]
        t_in_at_zero = moving_t_in - t_in_per_speed * moving_speed  # v -> 0+ (running Coulomb torque)
        drag_at_zero = moving_drag - drag_per_speed * moving_speed

        audits = []
        for i, roller in enumerate(rollers):
            base = dict(number=i + 1, name=roller.name, kind=roller.kind, radius=roller.radius,
                        wrap=_optional(arrays.wrap[i]), tension_in=_optional(t_in[i]),
                        tension_out=_optional(t_out[i]), cof=_optional(arrays.cof[i]),
                        roughness=_optional(arrays.roughness[i]))
            sigma = arrays.roughness[i]
            assessed = bool(self.air and np.isfinite(sigma))
            film = dict(film_height=_optional(height[i]), air_assessed=assessed,
                        film_ratio=_optional(height[i] / sigma) if sigma > 0 else None,
                        effective_cof=_optional(mu_eff[i]))
            empty = dict(drag_viscous=None, drag_coulomb=None, drag_inertia=None, applied_torque=None, drag=None,
                         safety_factor=None, critical_speed_bearing=None, critical_speed_air=None,
                         max_acceleration=None, max_deceleration=None)
            side_tension = t_film[i]
            speeds = dict(traction_fall_speed=None, traction_lost_speed=None)
            if np.isfinite(sigma) and side_tension > 0:
                for key, multiple in (("traction_fall_speed", 1.0), ("traction_lost_speed", TRACTION_LOST_AT)):
                    speeds[key] = float(speed_for_film_height(multiple * sigma, roller.radius,
                                                              side_tension / arrays.width,
                                                              air_viscosity=arrays.air_viscosity))
            grip = float(arrays.grip[i])
            nip = dict(nip_grip=grip) if roller.kind == "nip" else {}
            if nip:  # no air film forms under a nip: none reported
                film = dict(film_height=None, air_assessed=False, film_ratio=None, effective_cof=_optional(mu_eff[i]))
            driven = isinstance(roller, DrivenRoller) or arrays.is_driven_nip(i)
            if driven and not (math.isnan(t_low[i]) or math.isnan(arrays.cof[i])):
                # A driven roller's motor turns it; what its contact must carry is the tension
                # step between its two sides, R (t_out - t_in) (the web on a massless arc,
                # physics-notes 4): the steady (or accelerating) tensions the walk gives on
                # either side, or the section boundary's beyond an end roller.
                transmitted = float(roller.radius * (t_out[i] - t_in[i]))
                capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
                if nip:  # the nip's grip G_s = g mu_s N on top of the wrap's capstan (physics-notes 10)
                    capacity += float(roller.radius * grip)
                safety = capacity / abs(transmitted) if transmitted != 0 else math.inf
                status = "slack" if t_low[i] <= 0 else ("ok" if safety >= 1.0 else "slips")
                audits.append(RollerAudit(status=status, capacity_factor=float(factor[i]),
                                          traction_capacity=capacity,
                                          **base, **film, **{**empty, "drag": transmitted, "safety_factor": safety},
                                          **speeds, **nip))
                continue
            if not arrays.audited[i]:
                status = "boundary" if i in (0, n - 1) and roller.kind in AUDITED_KINDS else "driven"
                # capacity only where both tensions are known (the far side is then an assumption)
                capacity = None
                cap_factor = _optional(factor[i])
                if not math.isnan(t_low[i]) and cap_factor is not None:
                    capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
                    if nip:
                        capacity += float(roller.radius * grip)
                audits.append(RollerAudit(status=status, capacity_factor=cap_factor, traction_capacity=capacity,
                                          **base, **film, **empty, **speeds, **nip))
                continue
            if math.isnan(arrays.cof[i]):
                audits.append(RollerAudit(status="no cof", capacity_factor=None, traction_capacity=None,
                                          **base, **film, **{**empty, "drag": float(drag[i])}, **speeds))
                continue

            capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
            if nip:
                capacity += float(roller.radius * grip)
            safety = capacity / abs(drag[i]) if drag[i] != 0 else math.inf
            status = "slack" if t_low[i] <= 0 else ("ok" if safety >= 1.0 else "slips")
            f_full = math.expm1(arrays.cof[i] * arrays.wrap[i])
            critical_bearing = self._critical_speed_bearing(
                roller.radius, f_full, t_in_at_zero[i], t_in_per_speed[i], drag_at_zero[i], drag_per_speed[i], grip)
            critical_air = None
            if assessed:
                critical_air = self._critical_speed_air(
                    i, t_in_at_zero[i], t_in_per_speed[i], drag_at_zero[i], drag_per_speed[i])
            max_accel, max_decel = self._acceleration_limits(
                i, speed, acceleration, t_in[i], t_in_per_accel[i], drag[i], drag_per_accel[i])
            audits.append(RollerAudit(
                status=status, capacity_factor=float(factor[i]), traction_capacity=capacity,
                drag_viscous=float(viscous[i]), drag_coulomb=float(coulomb[i]), drag_inertia=float(inertia[i]),
                applied_torque=float(applied[i]), drag=float(drag[i]), safety_factor=float(safety),
                critical_speed_bearing=critical_bearing, critical_speed_air=critical_air,
                max_acceleration=max_accel, max_deceleration=max_decel, **base, **film, **speeds, **nip))
        return PointAudit(speed=float(speed), acceleration=float(acceleration),
                          reference_tension=None if reference is None else float(reference),
                          span_tensions=tuple(float(t) for t in spans), rollers=tuple(audits))

    @staticmethod
    def _critical_speed_bearing(radius, factor, t0, t1, d0, d1, grip=0.0) -> float:
        """Lowest v > 0 with ``capacity < |drag|``, full mu: exact on the affine branches."""
        a0, b0 = _margin_branches(radius, factor, t0, d0, grip)
        a1, b1 = _margin_branches(radius, factor, t1, d1)
        lo, hi = _superlevel_interval(a0, a1, b0, b1)
        if math.isnan(lo) or lo > 0:
            return 0.0  # slips already as the line starts to move
        return hi

    def _margin_air(self, i, speeds, t0, t1, d0, d1):
        arrays = self.arrays
        t_in = t0 + t1 * speeds
        drag = d0 + d1 * speeds
        t_film = t_in + 0.5 * drag / arrays.radius[i]  # mean of t_in and t_out = t_in + drag / R
        with np.errstate(invalid="ignore", divide="ignore"):
            height = air_film(arrays.radius[i], speeds, t_film, arrays.width, air_viscosity=arrays.air_viscosity)
        factor = capacity_factor(effective_friction(arrays.cof[i], height, arrays.roughness[i]), arrays.wrap[i])
        a, b = _margin_branches(arrays.radius[i], factor, np.maximum(t_in, 0.0), drag)
        margin = np.minimum(a, b)
        return np.where(t_in > 0, margin, -np.abs(drag) - 1e-300)  # a slack web carries nothing

    def _critical_speed_air(self, i, t0, t1, d0, d1) -> float:
        """Lowest v > 0 with ``capacity < |drag|`` under the air film: scan, then bracketed root."""
        from scipy.optimize import brentq

        margin = self._margin_air(i, _SCAN_SPEEDS, t0, t1, d0, d1)
        negative = np.flatnonzero(margin < 0)
        if negative.size == 0:
            return math.inf
        j = int(negative[0])
        if j == 0:
            return 0.0
        def scalar(v):
            return float(self._margin_air(i, np.array([v]), t0, t1, d0, d1)[0])
        return float(brentq(scalar, _SCAN_SPEEDS[j - 1], _SCAN_SPEEDS[j], xtol=1e-12, rtol=1e-12))

    def _acceleration_limits(self, i, speed, acceleration, t_in, t_in_slope, drag, drag_slope):
        """Largest acceleration and deceleration at this speed: exact, with mu_eff iterated for air."""
        arrays = self.arrays
        radius = arrays.radius[i]
        t0 = t_in - t_in_slope * acceleration
        d0 = drag - drag_slope * acceleration

        def interval(factor):
            a0, b0 = _margin_branches(radius, factor, t0, d0, arrays.grip[i])
            a1, b1 = _margin_branches(radius, factor, t_in_slope, drag_slope)
            return _superlevel_interval(a0, a1, b0, b1)

        def factor_at(a):
            # mu_eff depends on the film, i.e. on the mean tension at that acceleration
            tension = np.full(len(arrays.rollers), t0 + t_in_slope * a + 0.5 * (d0 + drag_slope * a) / radius)
            return arrays.capacity_factor(speed, tension, self.air)[0][i]

        limits = []
        for side in (1, 0):  # upper limit (acceleration), lower limit (deceleration)
            a = acceleration
            value = math.nan
            for _ in range(50):
                bounds = interval(factor_at(a))
                value = bounds[side]
                if not math.isfinite(value) or abs(value - a) <= 1e-12 * (1.0 + abs(value)):
                    break
                a = value
            limits.append(value)
        high, low = limits
        return float(high), (float(-low) if not math.isnan(low) else math.nan)


def _tension_value(value, where: str) -> float:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise LineDefinitionError("audit", where, "must be a tension >= 0 [N]", value)
    return float(value)


def _values(value, name: str, *, allow_none: bool = False) -> list:
    if value is None:
        if allow_none:
            return [None]
        raise LineDefinitionError("audit", name, "must be given")
    values = list(np.atleast_1d(np.asarray(value, dtype=float))) if not isinstance(value, (int, float)) \
        else [float(value)]
    if not values:
        raise LineDefinitionError("audit", name, "needs at least one value")
    for v in values:
        if not math.isfinite(v):
            raise LineDefinitionError("audit", name, "must be finite", v)
    return [float(v) for v in values]


def audit(line: Line, speed, tension=None, accel=0.0, applied_torques: Mapping[str, float] | None = None,
          air: bool = True, *, span_tensions: Mapping[str, float] | None = None,
          default_cof: float | None = None, air_viscosity: float = AIR_VISCOSITY,
          entry_tension: float | None = None, exit_tension: float | None = None) -> LineAudit:
    """Slip audit of every roller of a line at one or more steady operating points.

    Parameters
    ----------
    line : Line
        The line.
    speed : float or sequence of float
        Line speed(s) v [m/s], >= 0.
    tension : float or sequence of float, optional
        Reference tension(s) [N]: the tension each dancer is loaded for, and the
        tension of the first span of every section without a dancer. Default: each
        dancer's own loading (``Dancer.static_tension``); a line without a dancer
        needs it (or ``span_tensions``).
    accel : float or sequence of float
        Line acceleration(s) a [m/s^2]; negative for deceleration.
    applied_torques : mapping of roller name to float, optional
        Torques on rollers [N m], positive in the direction of web travel (a brake
        such as the paper's cloth is negative), as :class:`~webline.TorqueDisturbance`.
    air : bool
        Include air entrainment (rollers for which neither the web nor the face has a
        roughness given are not assessed).
    span_tensions : mapping of span name to float, optional
        The tension [N] of one span in a section without a dancer (overrides the
        reference tension there).
    default_cof : float, optional
        Coefficient of friction for rollers without ``cof``; rollers with neither are
        reported with status ``"no cof"``.
    air_viscosity : float
        [Pa s], default :data:`webline.air.AIR_VISCOSITY`.
    entry_tension, exit_tension : float, optional
        Tension [N] of the web beyond the first / last roller (the section boundaries, as
        the scenario's ``exit_tension``), used where that roller is a driven roller: it is
        then audited like an interior one (an unwind or rewind has its web wound on it).

    Returns
    -------
    LineAudit
        One :class:`PointAudit` per combination of speed, tension and acceleration.

    Raises
    ------
    LineDefinitionError
        A negative or non-finite speed, a negative tension, an unknown roller or span
        name, two dancers in one section, or no reference tension where one is needed.

    Examples
    --------
    >>> from webline.examples.ewl import ewl_line
    >>> result = audit(ewl_line(), speed=2.032)          # 400 FPM at the dancer's tension
    >>> result.points[0].worst.name                       # doctest: +SKIP
    """
    speeds = _values(speed, "speed")
    for v in speeds:
        if v < 0:
            raise LineDefinitionError("audit", "speed", "must be >= 0 m/s (the line runs forward)", v)
    tensions = _values(tension, "tension", allow_none=True)
    for t in tensions:
        if t is not None:
            _tension_value(t, "tension")
    accelerations = _values(accel, "accel")
    if not (math.isfinite(air_viscosity) and air_viscosity > 0):
        raise LineDefinitionError("audit", "air_viscosity", "must be a positive viscosity [Pa s]", air_viscosity)
    if default_cof is not None and not (math.isfinite(default_cof) and default_cof > 0):
        raise LineDefinitionError("audit", "default_cof", "must be a positive coefficient", default_cof)
    auditor = _Auditor(line, span_tensions=span_tensions, applied_torques=applied_torques,
                       air=air, default_cof=default_cof, air_viscosity=air_viscosity,
                       entry_tension=entry_tension, exit_tension=exit_tension)
    points = tuple(auditor.point(v, a, t) for v in speeds for t in tensions for a in accelerations)
    return LineAudit(line=line.name, air=bool(air), air_viscosity=air_viscosity, points=points)


def audit_speed_range(line: Line, start: float, stop: float, step: float, *, max_points: int | None = None,
                      **options) -> LineAudit:
    """:func:`audit` at speeds ``start, start + step, ...`` up to ``stop`` (included) [m/s].

    Parameters
    ----------
    line : Line
    start, stop, step : float
        Speeds [m/s]; ``step > 0``, ``stop >= start``.
    max_points : int, optional
        Most speeds to audit (default :data:`webline.guards.MAX_AUDIT_POINTS`); more are
        refused before anything is computed.
    **options
        Passed to :func:`audit` (``tension``, ``accel``, ``applied_torques``, ``air``, ...).

    Returns
    -------
    LineAudit
    """
    if not (math.isfinite(step) and step > 0):
        raise LineDefinitionError("audit", "speed range", "the step must be a positive speed", step)
    if not (math.isfinite(start) and math.isfinite(stop) and stop >= start):
        raise LineDefinitionError("audit", "speed range", f"must run upwards from {start} m/s", stop)
    count = math.floor((stop - start) / step * (1 + 1e-12)) + 1
    check_audit_size(line, count, max_points)  # webline.guards, before any point is built
    return audit(line, start + step * np.arange(count), **options)


# -- paper {18}: one roller at a fixed tension ------------------------------------------
