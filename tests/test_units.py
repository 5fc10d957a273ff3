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


# -- the dimensions of the slip inputs (torque rate, angular speed, force per speed, viscosity) --

@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("1 N m/s", "torque rate", 1.0),
        ("1 lbf in/s", "torque rate", float(Fraction("4.4482216152605") * Fraction("0.0254"))),  # 0.11298482902761670
        ("1 rad/s", "angular speed", 1.0),
        ("1 rpm", "angular speed", 2 * math.pi / 60),     # 2 pi / 60 rad/s; 2 pi is exact in binary
        ("1 revolution/minute", "angular speed", 2 * math.pi / 60),
        ("1 deg/s", "angular speed", math.pi / 180),
        ("1 N s/m", "force per speed", 1.0),
        ("1 lbf/fpm", "force per speed", float(Fraction("4.4482216152605") / (Fraction("0.3048") / 60))),
        ("1 Pa s", "viscosity", 1.0),
        ("1 cP", "viscosity", 1e-3),                      # centipoise: 0.01 x 0.1 Pa s, exact
        ("1 P", "viscosity", 0.1),
    ],
)
def test_slip_input_dimensions_are_exact(text, dimension, si):
    """The four dimensions of the slip inputs live in webline.units with exact factors: one unit
    converts to its SI definition rounded once (==, no tolerance)."""
    assert to_si(text, dimension) == si


def test_slip_input_dimensions_are_registered_without_the_file_schema():
    """webline.units lists the four dimensions itself (no import of webline.files needed), with
    the SI unit a bare number is read in."""
    import subprocess
    import sys

    code = ("import sys; from webline.units import DIMENSIONS, to_si; "
            "assert 'webline.files' not in sys.modules; "
            "print([DIMENSIONS[d].si_unit for d in ('torque rate', 'angular speed', 'force per speed', 'viscosity')]); "
            "print(to_si('0.02 N m/s', 'torque rate'), to_si('200 rpm', 'angular speed'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[0] == "['N m/s', 'rad/s', 'N s/m', 'Pa s']"
    assert out[1] == f"{0.02} {200 * (2 * math.pi / 60)}"


@pytest.mark.parametrize(("text", "dimension", "name"), [
    ("0.02 N m", "torque rate", "a torque"),
    ("20 rad", "angular speed", "dimensionless"),
    ("2000 N", "force per speed", "a force"),
    ("1.8e-5 Pa", "viscosity", "a modulus"),
    ("3 N m/s", "torque", "a torque rate"),
])
def test_slip_input_dimensions_are_checked(text, dimension, name):
    """A value of another dimension is refused, naming what it is and what the field expects."""
    with pytest.raises(UnitError) as info:
        to_si(text, dimension, "field")
    article = "an" if dimension[0] in "aeiou" else "a"
    assert name in str(info.value) and f"this field is {article} {dimension}" in str(info.value)


def test_a_weight_given_as_a_mass_says_to_use_pound_force():
    """'2.245 lb' is pint's pound mass: a force field refuses it and suggests '2.245 lbf'."""
    with pytest.raises(UnitError) as info:
        to_si("2.245 lb", "force", "band_brake.weight")
    message = str(info.value)
    assert "'2.245 lb' is a mass, but this field is a force" in message
    assert "'2.245 lbf'" in message and "pound-force" in message
    assert to_si("2.245 lbf", "force") == 2.245 * 4.4482216152605
