"""Slip audit of a whole line at steady operating points, without simulating.

For each roller the audit asks the question of the paper's {18}: can the web, through
friction over the wrap, supply the torque the roller needs? At an operating point
(line speed ``v``, line acceleration ``a``, a reference tension) it finds every span
tension from closed forms, and for every idler and dancer roller:

- the **drag torque** the web must supply: bearing ``B omega + M_c`` (physics-notes 5),
  the inertia ``J a / R`` of a roller following the line's acceleration, minus any
  applied torque (positive in the direction of web travel, as
  :class:`~webline.TorqueDisturbance`);
- the **traction capacity** ``R t_low (e^{mu_eff theta} - 1)``, the largest torque the
  web can transmit without slipping (see below), with ``mu_eff`` the friction left by
  the entrained air film (:mod:`webline.air`);
- the **safety factor** capacity / |drag|, the **critical speeds** at which it falls
  to 1 (from bearing drag alone, and with air entrainment too), and the **largest
  acceleration and deceleration** of the line the roller follows without slipping.

Capacity
--------
The capstan (Euler-Eytelwein) limit of a web over a wrap ``theta`` is
``t_high / t_low <= e^{mu theta}`` (paper {12}, {13}). The torque the web exchanges
with the roller is ``R (t_high - t_low)``, so the limit is
``R (t_high - t_low) <= R t_low (e^{mu theta} - 1)``: the capacity is written with the
**lower** of the two tensions. A dragging idler (drag > 0) has ``t_out > t_in`` and the
slack side is the incoming span, as in the paper's {18} (``B v = R^2 (t_n - t_{n-1})``
and slip when ``t_n > t_{n-1} e^{mu theta}``); a roller that must be braked by the web
(deceleration, a driving applied torque) has its slack side downstream. Written with
the incoming tension only, the capacity would be overstated by the factor
``t_in / t_out`` in the braking case.

Tensions without simulating
---------------------------
In steady motion an idler's equation {6} (with Coulomb bearing, inertia and applied
torque) gives the tension step across it (paper {18}, physics-notes 7)::

    t_out - t_in = (B v / R + M_c + J a / R - tau) / R

The audit starts from a reference and walks the line upstream and downstream,
adding or removing each step. Assumptions:

- **Dancer**: its arm holds ``arm_in t_in + arm_out t_out = f_q`` (paper {8} at
  ``gamma = 0``, spring and gravity torques zero there); with the roller's own step
  this fixes both of its spans. With ``tension`` given, the dancer is taken as loaded
  for it, ``f_q = (arm_in + arm_out) tension``; otherwise its own ``loading_torque``.
- **Driven rollers, wound rolls and the two end rollers isolate** the line into
  segments. A segment without a dancer takes the reference tension in its first span
  (just downstream of the roll or driven roller that feeds it, as a tension-controlled
  unwind sets span 1), unless ``span_tensions`` names one of its spans. The tension on
  the far side of a driven roller is therefore an assumption, not a result.
- **A driven roller** (lead S-wrap, pull roll) is audited on the tension step its
  contact must carry, ``R |t_out - t_in|`` from the walked tensions on either side (its
  motor supplies its own bearing and inertia torques; the web on the arc is massless,
  physics-notes 4), against the same capacity ``R t_low (e^{mu_eff theta} - 1)``. At
  the first or last roller the far side is the section boundary: audited when
  ``entry_tension`` / ``exit_tension`` give it, else reported ``"driven"`` with no
  safety factor. No critical speeds or acceleration limits are computed for them.
- Every roller turns at the line speed (draw between driven rollers, a few parts in a
  thousand of strain, is neglected), so ``omega = v / R`` and the air film forms at
  ``U = v``.
- At ``v = 0`` the bearing's breakaway torque ``M_s`` opposes the start (the line about
  to move forward); at ``v > 0`` the running Coulomb torque ``M_c``.
- The film height is computed with the mean of the two span tensions, ``T_w =
  (t_in + t_out) / (2 width)``, as the engine's ``stick_slip`` model does
  (``webline.kernel.slip.update_contact_limits``), so that the audit predicts the
  simulation (physics-notes 4 names "the tension per width" without saying which; the
  two differ by ``drag / (2 R)``, a fraction of a percent at the air critical speed,
  up to ``(e^{mu theta} - 1) / 2`` at a dry acceleration limit). At a roller with one
  span only, that span's tension.
- Rollers and web with no roughness given (neither has one) are not assessed for
  air: ``mu_eff = mu`` is used (``air assessed`` is False in the table). A roughness
  of 0 is a perfectly smooth surface: any film lifts the web off it (``mu_eff = 0``
  as soon as ``h0 > 0``).

With these, span tensions are affine in ``v`` and in ``a`` (the bearing drag is
``B v / R + M_c``), and so are the two branches of the margin
``capacity - |drag| = min(R f t_in - drag, R f t_in + (1 + f) drag)`` with
``f = e^{mu theta} - 1``: the critical speed from bearing drag and the acceleration
limits are found exactly. With air, ``f`` depends on the film and the critical speed
is found by a scan and a bracketed root.

The audit is checked against simulations with the ``stick_slip`` model in
``tests/test_audit_simulation.py`` (docs/audit.md, "Audit against simulation").
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .air import AIR_VISCOSITY, TRACTION_LOST_AT, combined_roughness, effective_friction, film_height
from .air import speed_for_film_height
from .elements import Dancer, DrivenRoller, Idler
from .errors import LineDefinitionError
from .guards import check_audit_size
from .line import Line

FPM = 0.00508  # m/s per ft/min, exact
DEG = math.pi / 180.0

#: Roller kinds the audit checks for slip (the rollers the web alone must turn).
AUDITED_KINDS = ("idler", "dancer")

#: Speeds scanned for the critical speed with air entrainment [m/s], log-spaced:
#: 1 mm/s to 100 km/s covers any line (1 m/s is 197 FPM).
_SCAN_SPEEDS = np.geomspace(1e-3, 1e5, 1201)


@dataclass(frozen=True)
class RollerAudit:
    """One roller at one operating point. SI units throughout.

    Attributes
    ----------
    number : int
        1-based position in the line (the paper's roller number).
    name, kind : str
        The element's name and kind.
    status : str
        ``"ok"`` (safety factor >= 1), ``"slips"`` (< 1), ``"slack"`` (a tension <= 0),
        ``"driven"`` (a wound roll, or a driven roller with a side of unknown tension: not audited),
        ``"boundary"`` (first or last roller: one span only), ``"no cof"`` (no
        coefficient of friction given).
    radius, wrap : float
        R [m] and theta [rad] (wrap None at a boundary roller without one).
    tension_in, tension_out : float or None
        Incoming and outgoing span tensions [N] (None where the roller has no such span).
    cof, effective_cof : float or None
        mu (static) and mu_eff under the air film.
    film_height : float or None
        Foil-bearing film height h0 [m] at the mean of the two span tensions.
    roughness : float or None
        Combined roughness sigma [m] (None: not given; 0: perfectly smooth).
    film_ratio : float or None
        h0 / sigma (None when sigma is 0 or not given).
    air_assessed : bool
        Whether mu_eff accounts for the film (air on and a roughness given).
    capacity_factor : float or None
        ``e^{mu_eff theta} - 1``.
    traction_capacity : float or None
        ``R t_low (e^{mu_eff theta} - 1)`` [N m], t_low the lower of the two tensions.
    drag_viscous, drag_coulomb, drag_inertia, applied_torque : float or None
        ``B v / R``, ``M_c`` (``M_s`` at rest), ``J a / R`` and the applied torque [N m].
    drag : float or None
        Torque the web must supply, ``viscous + coulomb + inertia - applied`` [N m]; at
        a driven roller the torque its contact transmits, ``R (t_out - t_in)``.
    safety_factor : float or None
        capacity / |drag| (inf without drag).
    critical_speed_bearing : float or None
        Lowest line speed [m/s] at which the roller slips from its drag with the full
        mu (no air), the other conditions held: paper {18} generalised. inf: never.
    critical_speed_air : float or None
        The same with air entrainment (mu_eff falling with speed); None if air is not
        assessed.
    traction_fall_speed, traction_lost_speed : float or None
        Speeds [m/s] at which the film reaches sigma (traction starts to fall) and
        3 sigma (traction gone), at the film tension of this point (the mean of the two).
    max_acceleration : float or None
        Largest line acceleration [m/s^2] without slip at this speed (NaN: slips at any).
    max_deceleration : float or None
        Largest line deceleration [m/s^2, as a positive number] without slip; negative
        if the roller slips unless the line accelerates.
    """

    number: int
    name: str
    kind: str
    status: str
    radius: float
    wrap: float | None
    tension_in: float | None
    tension_out: float | None
    cof: float | None
    effective_cof: float | None
    film_height: float | None
    roughness: float | None
    film_ratio: float | None
    air_assessed: bool
    capacity_factor: float | None
    traction_capacity: float | None
    drag_viscous: float | None
    drag_coulomb: float | None
    drag_inertia: float | None
    applied_torque: float | None
    drag: float | None
    safety_factor: float | None
    critical_speed_bearing: float | None
    critical_speed_air: float | None
    traction_fall_speed: float | None
    traction_lost_speed: float | None
    max_acceleration: float | None
    max_deceleration: float | None

    @property
    def audited(self) -> bool:
        """Whether the roller was checked for slip (idlers, dancers and driven rollers with a cof
        and both tensions known)."""
        return self.status in ("ok", "slips", "slack")


@dataclass(frozen=True)
class PointAudit:
    """Every roller at one operating point.

    Attributes
    ----------
    speed : float
        Line speed v [m/s].
    acceleration : float
        Line acceleration a [m/s^2].
    reference_tension : float or None
        The reference tension [N] (None: each dancer's own loading).
    span_tensions : tuple of float
        Tension of every span [N], in web order.
    rollers : tuple of RollerAudit
    """

    speed: float
    acceleration: float
    reference_tension: float | None
    span_tensions: tuple[float, ...]
    rollers: tuple[RollerAudit, ...]

    @property
    def worst(self) -> RollerAudit | None:
        """The audited roller with the lowest safety factor (None if none is audited)."""
        audited = [r for r in self.rollers if r.audited]
        return min(audited, key=lambda r: r.safety_factor) if audited else None


#: Columns of :meth:`LineAudit.to_pandas`: attribute, column name, scale from SI.
_COLUMNS: tuple[tuple[str, str, float], ...] = (
    ("number", "number", 1.0),
    ("name", "roller", 1.0),
    ("kind", "kind", 1.0),
    ("status", "status", 1.0),
    ("radius", "radius [m]", 1.0),
    ("wrap", "wrap [deg]", 1 / DEG),
    ("tension_in", "tension in [N]", 1.0),
    ("tension_out", "tension out [N]", 1.0),
    ("cof", "cof", 1.0),
    ("effective_cof", "effective cof", 1.0),
    ("film_height", "film height [m]", 1.0),
    ("roughness", "roughness [m]", 1.0),
    ("film_ratio", "film/roughness", 1.0),
    ("air_assessed", "air assessed", 1.0),
    ("capacity_factor", "capacity factor e^(mu theta)-1", 1.0),
    ("traction_capacity", "traction capacity [N m]", 1.0),
    ("drag_viscous", "drag viscous [N m]", 1.0),
    ("drag_coulomb", "drag coulomb [N m]", 1.0),
    ("drag_inertia", "drag inertia [N m]", 1.0),
    ("applied_torque", "applied torque [N m]", 1.0),
    ("drag", "drag [N m]", 1.0),
    ("safety_factor", "safety factor", 1.0),
    ("critical_speed_bearing", "critical speed bearing [m/s]", 1.0),
    ("critical_speed_bearing", "critical speed bearing [FPM]", 1 / FPM),
    ("critical_speed_air", "critical speed air [m/s]", 1.0),
    ("critical_speed_air", "critical speed air [FPM]", 1 / FPM),
    ("traction_fall_speed", "traction falls above [m/s]", 1.0),
    ("traction_lost_speed", "traction lost above [m/s]", 1.0),
    ("max_acceleration", "max acceleration [m/s^2]", 1.0),
    ("max_deceleration", "max deceleration [m/s^2]", 1.0),
)


def _json_value(value: Any) -> Any:
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.bool_):
        return bool(value)
    return value


@dataclass(frozen=True)
class LineAudit:
    """The slip audit of a line over one or more operating points.

    Attributes
    ----------
    line : str
        The line's name.
    air : bool
        Whether air entrainment was included.
    air_viscosity : float
        [Pa s].
    points : tuple of PointAudit
        In the order speed-major, then tension, then acceleration.
    """

    line: str
    air: bool
    air_viscosity: float
    points: tuple[PointAudit, ...]

    @property
    def roller_names(self) -> tuple[str, ...]:
        """Roller names in web order."""
        return tuple(r.name for r in self.points[0].rollers)

    def to_pandas(self):
        """One row per operating point and roller; columns carry their units.

        Returns
        -------
        pandas.DataFrame
            Speeds also in FPM. Values not defined for a roller (a driven roller's
            drag, a boundary roller's incoming tension) are NaN; inf means "never".
        """
        import pandas as pd

        rows = []
        for point in self.points:
            for roller in point.rollers:
                row: dict[str, Any] = {
                    "speed [m/s]": point.speed, "speed [FPM]": point.speed / FPM,
                    "acceleration [m/s^2]": point.acceleration,
                    "reference tension [N]": math.nan if point.reference_tension is None
                    else point.reference_tension,
                }
                for attribute, column, scale in _COLUMNS:
                    value = getattr(roller, attribute)
                    if isinstance(value, float) and scale != 1.0:
                        value = value * scale
                    row[column] = math.nan if value is None else value
                rows.append(row)
        return pd.DataFrame(rows)

    def to_dict(self) -> dict:
        """JSON-ready dictionary: SI values, keys with units; inf and NaN become null."""
        return {
            "line": self.line,
            "air entrainment": self.air,
            "air viscosity [Pa s]": self.air_viscosity,
            "units": "SI (m, s, N, N m, rad); null = not defined or infinite (never)",
            "points": [
                {
                    "speed [m/s]": point.speed,
                    "speed [FPM]": point.speed / FPM,
                    "acceleration [m/s^2]": point.acceleration,
                    "reference tension [N]": point.reference_tension,
                    "span tensions [N]": [_json_value(t) for t in point.span_tensions],
                    "lowest safety factor": _json_value(point.worst.safety_factor) if point.worst else None,
                    "lowest safety factor roller": point.worst.name if point.worst else None,
                    "rollers": [{k: _json_value(v) for k, v in asdict(r).items()} for r in point.rollers],
                }
                for point in self.points
            ],
        }


# -- the line as arrays -----------------------------------------------------------------

@dataclass(frozen=True)
class _Segment:
    """Spans ``first..last`` (0-based, inclusive) between two isolating rollers."""

    first: int
    last: int
    dancer: int | None  # roller index of the segment's dancer


class _LineArrays:
    """What the audit needs of a line, per roller (0-based index i, between spans i-1 and i)."""

    def __init__(self, line: Line, default_cof: float | None, air_viscosity: float):
        self.line = line
        self.rollers = line.rollers
        n = len(self.rollers)
        self.n_spans = len(line.spans)
        self.width = line.web.width
        self.air_viscosity = air_viscosity
        self.radius = np.array([r.radius for r in self.rollers])
        self.wrap = np.array([np.nan if r.wrap is None else r.wrap for r in self.rollers])
        self.cof = np.array([
            (r.cof if r.cof is not None else (default_cof if default_cof is not None else np.nan))
            for r in self.rollers
        ])
        # NaN: no roughness given (neither web nor roller), not assessed for air
        sigmas = [combined_roughness(line.web.roughness, r.roughness) for r in self.rollers]
        self.roughness = np.array([np.nan if sigma is None else sigma for sigma in sigmas], dtype=float)
        self.audited = np.array([
            isinstance(r, (Idler, Dancer)) and 0 < i < n - 1 for i, r in enumerate(self.rollers)
        ])
        self.inertia = np.array([getattr(r, "inertia", 0.0) if self.audited[i] else 0.0
                                 for i, r in enumerate(self.rollers)])
        self.viscous = np.array([r.bearing.viscous for r in self.rollers])
        self.coulomb = np.array([r.bearing.coulomb for r in self.rollers])
        self.breakaway = np.array([r.bearing.breakaway for r in self.rollers])
        self.segments = self._segments()

    def _segments(self) -> list[_Segment]:
        segments, first = [], 0
        for i in range(1, len(self.rollers)):
            if not self.audited[i]:  # isolating roller: span i-1 ends a segment
                dancers = [j for j in range(first + 1, i) if isinstance(self.rollers[j], Dancer)]
                if len(dancers) > 1:
                    names = ", ".join(repr(self.rollers[j].name) for j in dancers)
                    raise LineDefinitionError(
                        "audit", "line",
                        f"dancers {names} share one section between driven rollers: both cannot hold "
                        "their tension in steady state; audit them in separate lines")
                segments.append(_Segment(first, i - 1, dancers[0] if dancers else None))
                first = i
        return segments

    def drag_parts(self, speed: float, acceleration: float, applied: np.ndarray):
        """Viscous, Coulomb, inertia and applied torques [N m] of every audited roller."""
        audited = self.audited
        viscous = np.where(audited, self.viscous * speed / self.radius, 0.0)  # B omega
        # Running Coulomb torque in motion; the breakaway torque opposes the start at rest.
        coulomb = np.where(audited, self.coulomb if speed > 0 else self.breakaway, 0.0)
        inertia = np.where(audited, self.inertia * acceleration / self.radius, 0.0)  # J a / R
        applied = np.where(audited, applied, 0.0)
        return viscous, coulomb, inertia, applied

    def walk(self, steps: np.ndarray, reference: float | None, dancer_tensions: np.ndarray,
             fixed: Mapping[int, float]) -> np.ndarray:
        """Span tensions from the per-roller steps ``t_out - t_in`` [N] (linear in its inputs).

        Parameters
        ----------
        steps : ndarray
            ``drag / R`` of every audited roller (ignored elsewhere).
        reference : float or None
            Tension of the first span of a segment without a dancer.
        dancer_tensions : ndarray
            The static tension each dancer is loaded for (by roller index).
        fixed : mapping of span index to tension
            Spans whose tension is given.
        """
        tensions = np.full(self.n_spans, np.nan)
        for segment in self.segments:
            given = [k for k in fixed if segment.first <= k <= segment.last]
            if segment.dancer is not None:
                d = segment.dancer
                dancer = self.rollers[d]
                arm_in, arm_out = dancer.moment_arm_in, dancer.moment_arm_out
                # paper {8} at gamma = 0: arm_in t_in + arm_out t_out = (arm_in + arm_out) t_static,
                # with t_out = t_in + step (the dancer roller's own drag)
                tensions[d - 1] = dancer_tensions[d] - arm_out * steps[d] / (arm_in + arm_out)
                tensions[d] = tensions[d - 1] + steps[d]
                start = d - 1
            elif given:
                start = given[0]
                tensions[start] = fixed[start]
            else:
                start = segment.first
                tensions[start] = reference
            for k in range(start, segment.first, -1):  # upstream: roller k sits between spans k-1 and k
                tensions[k - 1] = tensions[k] - steps[k]
            for k in range(start + 1, segment.last + 1):  # downstream
                if np.isnan(tensions[k]):
                    tensions[k] = tensions[k - 1] + steps[k]
        return tensions

    def capacity_factor(self, speed, tension_in, air: bool):
        """``e^{mu_eff theta} - 1``, the film height and mu_eff, for every roller."""
        tension_in = np.asarray(tension_in, dtype=float)
        with np.errstate(invalid="ignore"):
            height = film_height(self.radius, speed, tension_in / self.width, air_viscosity=self.air_viscosity)
        assessed = air & np.isfinite(self.roughness)
        mu_eff = np.where(assessed, effective_friction(self.cof, height, self.roughness), self.cof)
        return np.expm1(mu_eff * self.wrap), height, mu_eff


def _margin_branches(radius, factor, tension_in, drag):
    """The two affine branches whose minimum is ``capacity - |drag|`` [N m].

    drag >= 0: slack side incoming, ``R f t_in - drag``; drag < 0: slack side outgoing
    (``t_out = t_in + drag / R``), ``R f t_in + (1 + f) drag``.
    """
    return radius * factor * tension_in - drag, radius * factor * tension_in + (1.0 + factor) * drag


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
        if entry_tension is not None and isinstance(first, DrivenRoller):
            self.entry_tension = _tension_value(entry_tension, "entry_tension")
        if exit_tension is not None and isinstance(last, DrivenRoller):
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
        self.dancer_static = np.array([r.static_tension if isinstance(r, Dancer) else np.nan
                                       for r in arrays.rollers])
        dancers = [r for r in arrays.rollers if isinstance(r, Dancer)]
        self.default_reference = dancers[0].static_tension if dancers else None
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
            if isinstance(roller, DrivenRoller) and not (math.isnan(t_low[i]) or math.isnan(arrays.cof[i])):
                # A driven roller's motor turns it; what its contact must carry is the tension
                # step between its two sides, R (t_out - t_in) (the web on a massless arc,
                # physics-notes 4): the steady (or accelerating) tensions the walk gives on
                # either side, or the section boundary's beyond an end roller.
                transmitted = float(roller.radius * (t_out[i] - t_in[i]))
                capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
                safety = capacity / abs(transmitted) if transmitted != 0 else math.inf
                status = "slack" if t_low[i] <= 0 else ("ok" if safety >= 1.0 else "slips")
                audits.append(RollerAudit(status=status, capacity_factor=float(factor[i]),
                                          traction_capacity=capacity,
                                          **base, **film, **{**empty, "drag": transmitted, "safety_factor": safety},
                                          **speeds))
                continue
            if not arrays.audited[i]:
                status = "boundary" if i in (0, n - 1) and roller.kind in AUDITED_KINDS else "driven"
                # capacity only where both tensions are known (the far side is then an assumption)
                capacity = None
                cap_factor = _optional(factor[i])
                if not math.isnan(t_low[i]) and cap_factor is not None:
                    capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
                audits.append(RollerAudit(status=status, capacity_factor=cap_factor, traction_capacity=capacity,
                                          **base, **film, **empty, **speeds))
                continue
            if math.isnan(arrays.cof[i]):
                audits.append(RollerAudit(status="no cof", capacity_factor=None, traction_capacity=None,
                                          **base, **film, **{**empty, "drag": float(drag[i])}, **speeds))
                continue

            capacity = float(roller.radius * max(t_low[i], 0.0) * factor[i])
            safety = capacity / abs(drag[i]) if drag[i] != 0 else math.inf
            status = "slack" if t_low[i] <= 0 else ("ok" if safety >= 1.0 else "slips")
            f_full = math.expm1(arrays.cof[i] * arrays.wrap[i])
            critical_bearing = self._critical_speed_bearing(
                roller.radius, f_full, t_in_at_zero[i], t_in_per_speed[i], drag_at_zero[i], drag_per_speed[i])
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
                max_acceleration=max_accel, max_deceleration=max_decel, **base, **film, **speeds))
        return PointAudit(speed=float(speed), acceleration=float(acceleration),
                          reference_tension=None if reference is None else float(reference),
                          span_tensions=tuple(float(t) for t in spans), rollers=tuple(audits))

    @staticmethod
    def _critical_speed_bearing(radius, factor, t0, t1, d0, d1) -> float:
        """Lowest v > 0 with ``capacity < |drag|``, full mu: exact on the affine branches."""
        a0, b0 = _margin_branches(radius, factor, t0, d0)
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
            height = film_height(arrays.radius[i], speeds, t_film / arrays.width, air_viscosity=arrays.air_viscosity)
        factor = np.expm1(effective_friction(arrays.cof[i], height, arrays.roughness[i]) * arrays.wrap[i])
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
            a0, b0 = _margin_branches(radius, factor, t0, d0)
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

def critical_speed_from_bearing(radius, tension, cof, wrap, viscous, coulomb=0.0):
    """Line speed at which bearing drag alone makes an idler slip, paper {18} [m/s].

    In steady motion the idler's equation {6} is ``B v = R^2 (t_n - t_{n-1})`` (paper
    {18}); with a Coulomb torque too, ``B v / R + M_c = R (t_n - t_{n-1})``. Slip starts
    when the tension step reaches the capstan limit ``t_{n-1} (e^{mu theta} - 1)``
    (paper {13}), so with the slack-side tension ``t = t_{n-1}`` held fixed::

        v_crit = R (R t (e^{mu theta} - 1) - M_c) / B

    Unlike :func:`audit`, the tension does not change with speed here (the paper's
    reading of {18}).

    Parameters
    ----------
    radius : float or array_like
        Roller radius R [m].
    tension : float or array_like
        Slack-side (incoming) tension t [N].
    cof : float or array_like
        Coefficient of friction mu.
    wrap : float or array_like
        Wrap theta [rad].
    viscous : float or array_like
        Bearing viscous coefficient B [N m s/rad].
    coulomb : float or array_like
        Bearing Coulomb torque M_c [N m].

    Returns
    -------
    ndarray or float
        v_crit [m/s]: inf when ``B = 0`` (a Coulomb torque does not grow with speed:
        it slips at every speed or at none), 0 when the Coulomb torque alone exceeds
        the capacity.
    """
    radius, tension, cof, wrap, viscous, coulomb = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (radius, tension, cof, wrap, viscous, coulomb)))
    spare = radius * tension * np.expm1(cof * wrap) - coulomb  # torque left for viscous drag [N m]
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(viscous > 0, radius * spare / viscous, np.inf)  # paper {18}
    speed = np.where(spare > 0, speed, 0.0)
    return speed[()] if speed.ndim == 0 else speed


def viscous_coefficient_for_critical_speed(speed, radius, tension, cof, wrap, coulomb=0.0):
    """The bearing viscous coefficient B that puts the paper's {18} critical speed at ``speed``.

    The inverse of :func:`critical_speed_from_bearing`:
    ``B = R (R t (e^{mu theta} - 1) - M_c) / v``.

    Parameters
    ----------
    speed : float or array_like
        The critical speed v [m/s], > 0.
    radius, tension, cof, wrap, coulomb
        As in :func:`critical_speed_from_bearing`.

    Returns
    -------
    ndarray or float
        B [N m s/rad]; negative when the Coulomb torque alone exceeds the capacity.
    """
    speed = np.asarray(speed, dtype=float)
    spare = np.asarray(radius, dtype=float) * np.asarray(tension, dtype=float) * np.expm1(
        np.asarray(cof, dtype=float) * np.asarray(wrap, dtype=float)) - np.asarray(coulomb, dtype=float)
    value = np.asarray(radius, dtype=float) * spare / speed
    return value[()] if np.ndim(value) == 0 else value


# the plots live in webline.audit_plots (the names stay importable from here)
from .audit_plots import plot_safety_against_speed, plot_safety_along_line  # noqa: E402


__all__ = [
    "AUDITED_KINDS", "LineAudit", "PointAudit", "RollerAudit", "audit", "audit_speed_range",
    "critical_speed_from_bearing", "plot_safety_against_speed", "plot_safety_along_line",
    "viscous_coefficient_for_critical_speed",
]
