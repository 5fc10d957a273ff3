"""Web-path geometry from roller centre positions: spans, wraps and dancer arms.

A line file may place each roller by its centre instead of listing span lengths and
wrap angles. The web then runs along the common tangent of consecutive rollers, and
everything the dynamic model needs follows from plane geometry:

- span lengths: the length of the tangent from the upstream roller to the
  downstream one, an external tangent when both turn the same way and an internal
  (crossing) tangent when they turn opposite ways;
- wrap angles: the angle the web turns through on a roller, from the incoming
  span's direction to the outgoing span's, in the roller's sense of rotation;
- span directions (``angle_in``, ``angle_out``): the direction of web travel of the
  incoming and outgoing span, counter-clockwise from the +x axis;
- a dancer's moment arms ``arm_in``, ``arm_out`` (``dL/dgamma`` of its two spans).

Coordinates are x to the right and y up, in metres. A roller's *sense* is the way the
web goes round it: counter-clockwise (``+1``) or clockwise (``-1``). Positions are
those at t = 0 (a wound roll at its initial radius, a dancer at gamma = 0).

Tangent construction
--------------------
Give each roller the signed radius ``rho = sense * R``. Travelling round a circle
counter-clockwise at direction ``d``, the contact point lies at ``C + R m`` with
``m = (d_y, -d_x)`` (the right-hand normal of ``d``); clockwise at ``C - R m``. So the
tangent from roller A to roller B leaves at ``P_A = C_A + rho_A m`` and arrives at
``P_B = C_B + rho_B m``, and ``P_B - P_A = L d`` gives, with ``D = C_B - C_A`` and
``drho = rho_B - rho_A``::

    L = sqrt(|D|^2 - drho^2),   d = [[L, drho], [-drho, L]] D / |D|^2

(``D = L d - drho m`` is a scaled rotation of ``d``). Equal senses make
``|drho| = |R_B - R_A|`` (external tangent), opposite senses ``R_A + R_B`` (internal).

Dancer moment arms
------------------
The core model (:class:`webline.elements.Dancer`) lengthens the incoming and outgoing
spans by ``arm_in sin(gamma)`` and ``arm_out sin(gamma)``, with the dancer roller's
surface speed measured on the arm; its default ``L_arm +/- R`` is the paper's {8}
layout (parallel spans perpendicular to the arm, 180 degrees of wrap). The web pulled
out of a span per unit arm rotation, with the roller turning with the arm, is the
moment arm of the span's line of action about the pivot ``O`` (virtual work: the
tension along the span does work ``t dL``)::

    arm_in  =  sigma (P_in  - O) x d_in
    arm_out = -sigma (P_out - O) x d_out

with ``P`` the tangent points on the dancer and ``sigma`` the rotation sense of
positive gamma. Positive gamma is the rotation that takes up web (``arm_in + arm_out
> 0``), as in the core, where the loading torque is balanced by
``(arm_in + arm_out) t``. For the paper's layout this gives exactly ``L_arm + R`` and
``L_arm - R``; tests check it, and check the general case against a finite
difference of the web-path length between material marks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .errors import WeblineError

CCW = 1
CW = -1

#: Names a file may use for a roller's sense. "over" and "under" read as seen with the
#: web running left to right (+x): over the top of a roller is clockwise.
SENSES = {"ccw": CCW, "cw": CW, "under": CCW, "over": CW}

Point = tuple[float, float]


class GeometryError(WeblineError, ValueError):
    """The roller positions do not make a web path (overlapping rollers, no tangent)."""


@dataclass(frozen=True)
class Circle:
    """A roller as the web path sees it.

    Parameters
    ----------
    name : str
        Element name.
    centre : (float, float)
        Centre [m].
    radius : float
        Radius [m].
    sense : int
        ``+1`` the web goes round counter-clockwise, ``-1`` clockwise.
    """

    name: str
    centre: Point
    radius: float
    sense: int

    @property
    def signed_radius(self) -> float:
        """``sense * radius`` [m]."""
        return self.sense * self.radius


@dataclass(frozen=True)
class Tangent:
    """A free span: the straight web between two rollers.

    Attributes
    ----------
    start, end : (float, float)
        Where the web leaves the upstream roller and meets the downstream one [m].
    length : float
        Free span length [m].
    direction : (float, float)
        Unit vector of web travel.
    """

    start: Point
    end: Point
    length: float
    direction: Point

    @property
    def angle(self) -> float:
        """Direction of web travel, counter-clockwise from +x, in (-pi, pi] [rad]."""
        return math.atan2(self.direction[1], self.direction[0])


@dataclass(frozen=True)
class DancerArm:
    """The pendulum arm of a dancer placed by positions.

    Attributes
    ----------
    pivot : (float, float)
        Pivot position [m].
    arm_length : float
        Pivot to roller centre [m].
    arm_in, arm_out : float
        dL/dgamma of the incoming and outgoing spans at gamma = 0 [m].
    sense : int
        Rotation sense of positive gamma (``+1`` counter-clockwise).
    """

    pivot: Point
    arm_length: float
    arm_in: float
    arm_out: float
    sense: int


@dataclass(frozen=True)
class Layout:
    """The web path of a line placed by roller positions.

    Attributes
    ----------
    circles : tuple of Circle
        Rollers in web order.
    spans : tuple of Tangent
        ``spans[k]`` runs from ``circles[k]`` to ``circles[k + 1]``.
    wraps : tuple of float or None
        Wrap angle of each roller [rad]; None at the first and last roller, which
        have a span on one side only.
    angles_in, angles_out : tuple of float or None
        Direction of travel of each roller's incoming and outgoing span [rad].
    arms : dict of int to DancerArm
        The dancer arms, by roller index.
    """

    circles: tuple[Circle, ...]
    spans: tuple[Tangent, ...]
    wraps: tuple[float | None, ...]
    angles_in: tuple[float | None, ...]
    angles_out: tuple[float | None, ...]
    arms: dict[int, DancerArm] = field(default_factory=dict)


def _cross(a: Point, b: Point) -> float:
    return a[0] * b[1] - a[1] * b[0]


def tangent(upstream: Circle, downstream: Circle) -> Tangent:
    """The span from ``upstream`` to ``downstream`` (module docstring for the construction).

    Raises
    ------
    GeometryError
        When the rollers overlap so that no such tangent exists.
    """
    dx = downstream.centre[0] - upstream.centre[0]
    dy = downstream.centre[1] - upstream.centre[1]
    distance2 = dx * dx + dy * dy
    drho = downstream.signed_radius - upstream.signed_radius
    if distance2 - drho * drho <= 0.0:
        kind = "internal (crossing)" if upstream.sense != downstream.sense else "external"
        raise GeometryError(
            f"rollers '{upstream.name}' and '{downstream.name}' are too close for the web to run "
            f"between them: their centres are {math.sqrt(distance2):.4g} m apart, and the "
            f"{kind} tangent needs more than {abs(drho):.4g} m; move them apart or change a wrap_side"
        )
    length = math.sqrt(distance2 - drho * drho)
    ux = (length * dx + drho * dy) / distance2
    uy = (-drho * dx + length * dy) / distance2
    m = (uy, -ux)
    start = (upstream.centre[0] + upstream.signed_radius * m[0],
             upstream.centre[1] + upstream.signed_radius * m[1])
    end = (downstream.centre[0] + downstream.signed_radius * m[0],
           downstream.centre[1] + downstream.signed_radius * m[1])
    return Tangent(start=start, end=end, length=length, direction=(ux, uy))


def wrap_angle(sense: int, angle_in: float, angle_out: float) -> float:
    """Angle the web turns through on a roller, in its sense, in [0, 2 pi) [rad].

    Parameters
    ----------
    sense : int
        ``+1`` counter-clockwise, ``-1`` clockwise.
    angle_in, angle_out : float
        Directions of travel of the incoming and outgoing spans [rad].
    """
    return (sense * (angle_out - angle_in)) % (2.0 * math.pi)


def dancer_arm(pivot: Point, centre: Point, incoming: Tangent, outgoing: Tangent, name: str = "dancer") -> DancerArm:
    """Moment arms of a dancer's spans about its pivot (module docstring).

    Parameters
    ----------
    pivot : (float, float)
        Arm pivot [m].
    centre : (float, float)
        Dancer roller centre at gamma = 0 [m].
    incoming, outgoing : Tangent
        The dancer's two spans.
    name : str
        For messages.

    Raises
    ------
    GeometryError
        If the pivot is at the roller centre, or turning the arm takes up no web.
    """
    arm_length = math.hypot(centre[0] - pivot[0], centre[1] - pivot[1])
    if arm_length == 0.0:
        raise GeometryError(f"dancer '{name}': the pivot is at the roller centre; the arm has no length")
    r_in = (incoming.end[0] - pivot[0], incoming.end[1] - pivot[1])
    r_out = (outgoing.start[0] - pivot[0], outgoing.start[1] - pivot[1])
    ccw_in = _cross(r_in, incoming.direction)
    ccw_out = -_cross(r_out, outgoing.direction)
    total = ccw_in + ccw_out
    if abs(total) <= 1e-9 * arm_length:
        raise GeometryError(
            f"dancer '{name}': turning the arm neither takes up nor pays out web (the two spans' "
            "moment arms about the pivot cancel), so the arm cannot hold tension; move the pivot"
        )
    sense = CCW if total > 0 else CW
    return DancerArm(pivot=pivot, arm_length=arm_length, arm_in=sense * ccw_in,
                     arm_out=sense * ccw_out, sense=sense)


def solve_layout(circles: list[Circle] | tuple[Circle, ...], pivots: dict[int, Point] | None = None) -> Layout:
    """Spans, wraps, span directions and dancer arms of a web path through ``circles``.

    Parameters
    ----------
    circles : sequence of Circle
        Rollers in web order (at least two).
    pivots : dict of int to (float, float), optional
        Dancer pivots by roller index.

    Returns
    -------
    Layout
    """
    circles = tuple(circles)
    if len(circles) < 2:
        raise GeometryError("a web path needs at least two rollers")
    spans = tuple(tangent(a, b) for a, b in zip(circles[:-1], circles[1:]))
    n = len(circles)
    angles_in = tuple(spans[i - 1].angle if i > 0 else None for i in range(n))
    angles_out = tuple(spans[i].angle if i < n - 1 else None for i in range(n))
    wraps = tuple(
        wrap_angle(circles[i].sense, angles_in[i], angles_out[i]) if 0 < i < n - 1 else None
        for i in range(n)
    )
    arms = {}
    for index, pivot in (pivots or {}).items():
        if not 0 < index < n - 1:
            raise GeometryError(f"dancer '{circles[index].name}' needs spans on both sides")
        arms[index] = dancer_arm(pivot, circles[index].centre, spans[index - 1], spans[index],
                                 circles[index].name)
    return Layout(circles=circles, spans=spans, wraps=wraps, angles_in=angles_in,
                  angles_out=angles_out, arms=arms)


def straight_layout(names: list[str], radii: list[float], lengths: list[float]) -> Layout:
    """A schematic layout for a line given by span lengths only: rollers in a row.

    The rollers sit on the x axis, each span drawn to length between the rollers'
    tops (all turned clockwise). Wraps are not represented; it is a drawing aid only.
    """
    x = 0.0
    circles = []
    for i, (name, radius) in enumerate(zip(names, radii)):
        if i:
            x += lengths[i - 1]
        circles.append(Circle(name=name, centre=(x, 0.0), radius=radius, sense=CW))
    spans = []
    for a, b, length in zip(circles[:-1], circles[1:], lengths):
        spans.append(Tangent(start=(a.centre[0], a.radius), end=(b.centre[0], b.radius),
                             length=length, direction=(1.0, 0.0)))
    n = len(circles)
    none = tuple(None for _ in range(n))
    return Layout(circles=tuple(circles), spans=tuple(spans), wraps=none, angles_in=none, angles_out=none)


__all__ = [
    "CCW", "CW", "Circle", "DancerArm", "GeometryError", "Layout", "SENSES", "Tangent",
    "dancer_arm", "solve_layout", "straight_layout", "tangent", "wrap_angle",
]
