"""What the slip audit finds: one roller at one operating point, the rollers at one point,
and the audit of a line over many points (tables, JSON). SI units throughout."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..units import DEG, FPM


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
    nip_grip : float or None
        A nip's grip ``G_s = g mu_s N`` [N] (physics-notes 10), included in its traction
        capacity ``R (G_s + t_low (e^{mu theta} - 1))``; None on other rollers.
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
    nip_grip: float | None = None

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

    def worst_cases(self) -> list[tuple[str, PointAudit, RollerAudit, int]]:
        """Each audited roller's worst operating point, for the tables of many points.

        Returns
        -------
        list of (name, point, roller audit at that point, points slipping)
            In web order; the worst point is the one of the lowest safety factor, and
            "points slipping" counts the points at which it slips or the web is slack.
        """
        cases = []
        for index, name in enumerate(self.roller_names):
            pairs = [(point, point.rollers[index]) for point in self.points]
            if not pairs[0][1].audited:
                continue
            point, worst = min(pairs, key=lambda pair: pair[1].safety_factor)
            slipping = sum(1 for _, r in pairs if r.status in ("slips", "slack"))
            cases.append((name, point, worst, slipping))
        return cases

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
