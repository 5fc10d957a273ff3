"""Unit conversion at the file boundary (webline.units): exact golden constants, dimension checks."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from webline.units import UnitError, to_si


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("1 fpm", "speed", 0.00508),            # foot/minute = 0.3048 m / 60 s, exact
        ("1 FPM", "speed", 0.00508),
        ("1 ft/min", "speed", 0.00508),
        ("1 lbf", "force", 4.4482216152605),    # 0.45359237 kg * 9.80665 m/s^2, exact
        ("1 in", "length", 0.0254),             # exact by definition
        ("1 mil", "length", 25.4e-6),           # a thousandth of an inch (not pint's angular mil)
        ("1 GPa", "modulus", 1e9),
        ("90 deg", "angle", math.pi / 2),
        ("1 kg m^2", "inertia", 1.0),
        ("1 N m s/rad", "rotational damping", 1.0),
    ],
)
def test_golden_constants_are_exact(text, dimension, si):
    """One unit of each shop-floor unit converts to its SI definition exactly (==, no tolerance)."""
    assert to_si(text, dimension) == si


def test_pli_is_pound_force_per_inch_correctly_rounded():
    """1 pli = 4.4482216152605 / 0.0254 N/m: equal to the correctly rounded exact quotient, and within
    one ulp (2.9e-14 N/m at 175) of the float division of the two constants, which rounds twice."""
    exact = float(Fraction("4.4482216152605") / Fraction("0.0254"))
    assert to_si("1 pli", "force per width") == exact
    assert to_si("1 pli", "force per width") == pytest.approx(4.4482216152605 / 0.0254, rel=2e-16, abs=0)
    assert to_si("1 lbf/in", "force per width") == exact


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("400 fpm", "speed", 400 * 0.00508),
        ("400 ft/min", "speed", 400 * 0.00508),
        ("1.5 in", "length", 1.5 * 0.0254),
        ("20 lbf", "force", 20 * 4.4482216152605),
        ("2 mil", "length", 2 * 25.4e-6),
        ("4.8 GPa", "modulus", 4.8e9),
        ("0.05 N m", "torque", 0.05),
        ("3 kg m^2", "inertia", 3.0),
        ("0.01 N m s/rad", "rotational damping", 0.01),
        ("1e-4 s", "time", 1e-4),
        ("2 min", "time", 120.0),
        ("8 A/(m/s)", "current per speed", 8.0),
    ],
)
def test_value_times_unit_matches_python_arithmetic(text, dimension, si):
    """'x unit' is x times the unit's SI factor, bit for bit what Python code writes (x * UNIT)."""
    assert to_si(text, dimension) == si


def test_bare_numbers_are_si():
    """A bare number (or a number in quotes) is taken as SI already; angles in radians."""
    assert to_si(2.032, "speed") == 2.032
    assert to_si(3, "length") == 3.0
    assert to_si("0.5", "angle") == 0.5


def test_tension_accepts_force_or_force_per_width():
    """A tension given per width (pli, N/m) is multiplied by the web width; a force is kept."""
    width = 6 * 0.0254
    assert to_si("20 lbf", "tension", width=width) == 20 * 4.4482216152605
    assert to_si("2 pli", "tension", width=width) == pytest.approx(2 * 175.12683524647636 * width, rel=1e-15)
    assert to_si("350 N/m", "tension", width=0.2) == pytest.approx(70.0, rel=1e-15)
    with pytest.raises(UnitError, match="web width is needed"):
        to_si("2 pli", "tension")


def test_wrong_dimension_names_field_and_expected_dimension():
    """A speed given in lbf is an error naming the field, the dimension given and the one expected."""
    with pytest.raises(UnitError) as info:
        to_si("400 lbf", "speed", "profile.top_speed")
    message = str(info.value)
    assert message.startswith("profile.top_speed: ")
    assert "'400 lbf' is a force" in message and "a speed" in message and "m/s" in message


@pytest.mark.parametrize("bad", ["3 foo", "", "abc m", True, [1, 2], float("nan"), "inf m"])
def test_unreadable_values_are_unit_errors(bad):
    """Unknown units, empty strings, booleans, arrays and non-finite numbers are UnitErrors."""
    with pytest.raises(UnitError):
        to_si(bad, "length", "web.width")


def test_force_per_width_is_not_a_force():
    """'2 pli' is refused where a plain force (not a tension) is expected, such as EA."""
    with pytest.raises(UnitError, match="force per width"):
        to_si("2 pli", "force", "span.EA")
