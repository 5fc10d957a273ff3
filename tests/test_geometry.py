"""Web-path geometry from roller positions (webline.geometry) against hand calculations."""

from __future__ import annotations

import math

import pytest

from webline.geometry import CCW, CW, Circle, GeometryError, solve_layout, tangent, wrap_angle

# Float tolerance for closed-form geometry: a handful of roundings on O(1) m numbers.
EXACT = 1e-12


def three_rollers(senses):
    """Rollers of radius 0.1 m at (0, 0), (1, 1) and (2, 0), with the given senses."""
    return [
        Circle("roller 1", (0.0, 0.0), 0.1, senses[0]),
        Circle("roller 2", (1.0, 1.0), 0.1, senses[1]),
        Circle("roller 3", (2.0, 0.0), 0.1, senses[2]),
    ]


def test_same_sense_gives_external_tangent_parallel_to_centre_line():
    """Equal radii turned the same way: the span is parallel to the centre line, L = |D| = sqrt 2,
    and the web over the middle roller turns from +45 to -45 deg: a 90 deg wrap."""
    layout = solve_layout(three_rollers([CW, CW, CW]))
    first, second = layout.spans
    assert first.length == pytest.approx(math.sqrt(2.0), abs=EXACT)
    assert first.angle == pytest.approx(math.pi / 4, abs=EXACT)
    assert second.angle == pytest.approx(-math.pi / 4, abs=EXACT)
    # clockwise: contact point on the upper-left side of the centre line, C - R m
    assert first.start == pytest.approx((-0.1 / math.sqrt(2), 0.1 / math.sqrt(2)), abs=EXACT)
    assert layout.wraps[1] == pytest.approx(math.pi / 2, abs=EXACT)
    assert layout.wraps[0] is None and layout.wraps[2] is None


def test_opposite_senses_give_internal_tangent():
    """Under, over, under: the crossing tangent has L = sqrt(|D|^2 - (R1 + R2)^2) = sqrt(2 - 0.04)
    = 1.4 m, direction (0.6, 0.8) (hand-solved D = L d - drho m), leaves roller 1 at its lower
    right (0.08, -0.06), and the wrap over roller 2 is 2 atan(4/3) = 106.26 deg."""
    layout = solve_layout(three_rollers([CCW, CW, CCW]))
    first, second = layout.spans
    assert first.length == pytest.approx(1.4, abs=EXACT)
    assert first.direction == pytest.approx((0.6, 0.8), abs=EXACT)
    assert first.start == pytest.approx((0.08, -0.06), abs=EXACT)
    assert first.end == pytest.approx((0.92, 1.06), abs=EXACT)
    assert second.direction == pytest.approx((0.6, -0.8), abs=EXACT)
    assert second.length == pytest.approx(1.4, abs=EXACT)
    assert layout.wraps[1] == pytest.approx(2 * math.atan(4 / 3), abs=EXACT)
    assert layout.angles_in[1] == pytest.approx(math.atan2(0.8, 0.6), abs=EXACT)
    assert layout.angles_out[1] == pytest.approx(math.atan2(-0.8, 0.6), abs=EXACT)


def test_unequal_radii_external_tangent_length():
    """Radii 0.2 and 0.05 m, centres 1 m apart, same sense: L = sqrt(1 - 0.15^2)."""
    span = tangent(Circle("a", (0.0, 0.0), 0.2, CW), Circle("b", (1.0, 0.0), 0.05, CW))
    assert span.length == pytest.approx(math.sqrt(1 - 0.15**2), abs=EXACT)
    # both contact points lie on the tangent: perpendicular to the radius at each
    for centre, point in (((0.0, 0.0), span.start), ((1.0, 0.0), span.end)):
        radial = (point[0] - centre[0], point[1] - centre[1])
        assert radial[0] * span.direction[0] + radial[1] * span.direction[1] == pytest.approx(0, abs=EXACT)


def test_wrap_angle_is_measured_in_the_rollers_sense():
    """Turning from 0 to +90 deg is 90 deg of wrap counter-clockwise and 270 deg clockwise."""
    assert wrap_angle(CCW, 0.0, math.pi / 2) == pytest.approx(math.pi / 2, abs=EXACT)
    assert wrap_angle(CW, 0.0, math.pi / 2) == pytest.approx(1.5 * math.pi, abs=EXACT)


def test_overlapping_rollers_are_an_error_naming_both():
    """No internal tangent exists between circles closer than the sum of their radii."""
    with pytest.raises(GeometryError, match="'a' and 'b' are too close"):
        tangent(Circle("a", (0.0, 0.0), 0.1, CW), Circle("b", (0.15, 0.0), 0.1, CCW))


def paper_dancer(arm=0.3, radius=0.05):
    """The paper's {8} layout: pivot at the origin, arm along +x, spans vertical, 180 deg wrap."""
    return [
        Circle("roller 3", (arm + radius + 0.1, -1.0), 0.1, CW),
        Circle("dancer", (arm, 0.0), radius, CCW),
        Circle("roller 5", (arm - radius - 0.1, -1.0), 0.1, CW),
    ]


def test_paper_dancer_layout_gives_the_core_default_moment_arms():
    """Parallel spans perpendicular to the arm: arm_in = L_arm + R, arm_out = L_arm - R (the
    core's default, paper {8}), 180 deg of wrap, and positive gamma lifts the roller (CCW)."""
    layout = solve_layout(paper_dancer(), {1: (0.0, 0.0)})
    arm = layout.arms[1]
    assert arm.arm_length == pytest.approx(0.3, abs=EXACT)
    assert arm.arm_in == pytest.approx(0.35, abs=EXACT)
    assert arm.arm_out == pytest.approx(0.25, abs=EXACT)
    assert arm.sense == CCW
    assert layout.wraps[1] == pytest.approx(math.pi, abs=EXACT)
    assert [s.length for s in layout.spans] == pytest.approx([1.0, 1.0], abs=EXACT)


def _arc(circle: Circle, angle_from: float, angle_to: float) -> float:
    """Length of web on ``circle`` travelling in its sense from one polar angle to another."""
    return circle.radius * ((circle.sense * (angle_to - angle_from)) % (2 * math.pi))


def _polar(circle: Circle, point) -> float:
    return math.atan2(point[1] - circle.centre[1], point[0] - circle.centre[0])


def test_dancer_moment_arms_equal_the_web_taken_up_per_radian():
    """arm_in, arm_out are dL/dgamma: the finite difference, in arm angle, of the web-path length
    between a mark on the fixed neighbour and a mark on the dancer roller (turning with the arm),
    on a tilted, asymmetric layout. Central difference with h = 1e-6 rad: truncation ~1e-12 m,
    rounding ~1e-10 m, so 1e-7 m is a safe tolerance."""
    upstream = Circle("roller 2", (-0.4, -0.9), 0.06, CW)
    dancer0 = Circle("dancer 3", (0.25, 0.1), 0.04, CCW)
    downstream = Circle("roller 4", (0.5, -0.8), 0.05, CCW)
    pivot = (-0.05, 0.25)
    layout = solve_layout([upstream, dancer0, downstream], {1: pivot})
    arm = layout.arms[1]
    # material marks: on the fixed rollers a little before/after the contact, on the dancer mid-wrap
    mark_up = _polar(upstream, layout.spans[0].start) - upstream.sense * 0.5
    mark_down = _polar(downstream, layout.spans[1].end) + downstream.sense * 0.5
    mid_wrap = _polar(dancer0, layout.spans[0].end) + dancer0.sense * 0.5 * layout.wraps[1]

    def web_between_marks(gamma):
        turn = arm.sense * gamma
        cx, cy = dancer0.centre[0] - pivot[0], dancer0.centre[1] - pivot[1]
        centre = (pivot[0] + cx * math.cos(turn) - cy * math.sin(turn),
                  pivot[1] + cx * math.sin(turn) + cy * math.cos(turn))
        dancer = Circle(dancer0.name, centre, dancer0.radius, dancer0.sense)
        mark = mid_wrap + turn  # the roller turns with the arm
        incoming, outgoing = tangent(upstream, dancer), tangent(dancer, downstream)
        web_in = (_arc(upstream, mark_up, _polar(upstream, incoming.start)) + incoming.length
                  + _arc(dancer, _polar(dancer, incoming.end), mark))
        web_out = (_arc(dancer, mark, _polar(dancer, outgoing.start)) + outgoing.length
                   + _arc(downstream, _polar(downstream, outgoing.end), mark_down))
        return web_in, web_out

    h = 1e-6
    (in_plus, out_plus), (in_minus, out_minus) = web_between_marks(h), web_between_marks(-h)
    assert arm.arm_in == pytest.approx((in_plus - in_minus) / (2 * h), abs=1e-7)
    assert arm.arm_out == pytest.approx((out_plus - out_minus) / (2 * h), abs=1e-7)
    assert arm.arm_in + arm.arm_out > 0  # positive gamma takes up web


def test_dancer_whose_arm_takes_up_no_web_is_an_error():
    """A pivot placed so that the two spans' moment arms cancel cannot hold tension."""
    rollers = [
        Circle("a", (-1.0, 0.0), 0.05, CW),
        Circle("dancer", (0.0, 0.0), 0.05, CW),
        Circle("b", (1.0, 0.0), 0.05, CW),
    ]
    with pytest.raises(GeometryError, match="neither takes up nor pays out"):
        solve_layout(rollers, {1: (0.0, 0.5)})
