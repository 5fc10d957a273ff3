"""Bad parameters raise a clear error naming the element and the field."""

from __future__ import annotations

import math

import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import (
    Bearing, Dancer, Idler, Line, LineDefinitionError, Scenario, Span, SpeedProfile, simulate,
)
from webline.elements import Motor, Unwind


def expect(element: str, field: str, **match):
    return pytest.raises(LineDefinitionError, match=rf"^{element}: field '{field}'")


def test_negative_span_length_names_the_span():
    with expect("span 3", "length"):
        Span(name="span 3", length=-0.5)


def test_zero_inertia_names_the_idler():
    with expect("idler 9", "inertia"):
        Idler(name="idler 9", radius=0.0381, inertia=0.0, wrap=1.0)


@pytest.mark.parametrize("wrap", [0.0, -0.1, 2 * math.pi, 7.0, math.nan])
def test_wrap_outside_open_interval_0_2pi(wrap):
    with expect("idler 2", "wrap"):
        Idler(name="idler 2", radius=0.0381, inertia=1e-3, wrap=wrap)


def test_roller_with_no_span_after_it():
    a = ideal_roller("roller A")
    with expect("roller A", "next element"):
        Line(web=WEB, elements=[a, ideal_roller("roller B"), Span(name="s", length=1.0), ideal_roller("C")])


def test_line_ending_in_a_span():
    with expect("span 2", "next element"):
        Line(web=WEB, elements=[ideal_roller("A"), Span(name="span 1", length=1.0), ideal_roller("B"),
                                Span(name="span 2", length=1.0)])


def test_unknown_element_kind():
    with pytest.raises(LineDefinitionError, match=r"element 2: field 'kind': must be one of"):
        Line(web=WEB, elements=[ideal_roller("A"), {"kind": "spam"}, ideal_roller("B")])


def test_missing_web():
    with expect("line", "web"):
        Line(web=None, elements=[ideal_roller("A"), Span(name="s", length=1.0), ideal_roller("B")])


def test_idler_needs_a_wrap():
    with expect("idler", "wrap"):
        Line(web=WEB, elements=[ideal_roller("A"), Span(name="a", length=1.0),
                                Idler(name="idler", radius=0.04, inertia=1e-3),
                                Span(name="b", length=1.0), ideal_roller("B")])


def test_static_friction_below_coulomb():
    with expect("bearing", "static"):
        Bearing(coulomb=0.02, static=0.01)


def test_unwind_radius_inside_core():
    with expect("unwind 1", "radius"):
        Unwind(name="unwind 1", radius=0.03, core_radius=0.04, core_inertia=0.01,
               motor=Motor(torque_constant=0.5))


def test_dancer_arm_shorter_than_roller():
    with expect("dancer 4", "arm_length"):
        Dancer(name="dancer 4", radius=0.05, inertia=1e-3, wrap=math.pi, arm_length=0.04,
               arm_inertia=0.1, loading_torque=10.0)


def test_duplicate_names():
    with expect("A", "name"):
        Line(web=WEB, elements=[ideal_roller("A"), Span(name="s", length=1.0), ideal_roller("A")])


def test_driven_roller_without_controller():
    line = idler_section()
    scenario = Scenario(profile=SpeedProfile([(0.0, 1.0)]), duration=1.0,
                        control={"roller A": ideal_control()["roller A"]})
    with expect("roller C", "control"):
        simulate(line, scenario)


def test_unknown_element_name_suggests_close_match():
    line = idler_section()
    control = ideal_control()
    control["idlr"] = control["roller A"]
    scenario = Scenario(profile=SpeedProfile([(0.0, 1.0)]), duration=1.0, control=control)
    with pytest.raises(LineDefinitionError, match="did you mean 'idler'"):
        simulate(line, scenario)


def test_profile_times_must_increase():
    with expect("profile", r"points\[1\]"):
        SpeedProfile([(1.0, 0.0), (1.0, 2.0)])


def test_profile_rounding_longer_than_a_segment():
    with expect("profile", "rounding"):
        SpeedProfile([(1.0, 0.0), (2.0, 2.0)], rounding=3.0)
