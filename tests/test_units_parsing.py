"""The units of measured data and of command-line lists, read in webline.units (one place
for the spin-down and capstan experiments and the command line)."""

from __future__ import annotations

import math

import pytest

from webline.errors import LineDefinitionError
from webline.units import (
    ANGLE_UNITS, ANGULAR_SPEED_UNITS, FPM, LBF, SURFACE_SPEED_UNITS, TIME_UNITS, UnitError, name_without_unit,
    to_si, to_si_list, to_si_range, unit_factor, unit_in_name, unit_text,
)


def test_measured_data_units_are_the_exact_definitions():
    """1 rpm = 2 pi / 60 rad/s, 1 fpm = 0.3048 / 60 m/s = 0.00508 m/s, 1 deg = pi / 180 rad,
    the same floats as the file parser's (webline.units.to_si) for the same units."""
    assert ANGULAR_SPEED_UNITS["rpm"] == 2.0 * math.pi / 60.0
    assert SURFACE_SPEED_UNITS["fpm"] == FPM == to_si("1 fpm", "speed")
    assert ANGLE_UNITS["deg"] == to_si("1 deg", "angle")
    assert TIME_UNITS["min"] == 60.0


def test_an_unknown_unit_names_what_is_accepted_and_the_closest():
    with pytest.raises(LineDefinitionError, match=r"one of s, ms, min") as error:
        unit_factor("mins", TIME_UNITS, "time unit", "spin-down run 1")
    assert "did you mean 'min'" in str(error.value) and "spin-down run 1" in str(error.value)
    assert unit_factor(" RPM ", ANGULAR_SPEED_UNITS, "speed unit", "x") == ANGULAR_SPEED_UNITS["rpm"]


def test_units_in_column_names_and_strings():
    assert unit_in_name("speed [FPM]") == "FPM" and unit_in_name("speed") is None
    assert name_without_unit("run 1 [rpm]") == "run 1" and name_without_unit("[s]") == "[s]"
    assert unit_text("1.5 in") == "in" and unit_text("-2e-3 N m") == "N m" and unit_text("4") == ""
    assert unit_text("fast") is None


def test_a_list_takes_one_unit_for_its_bare_numbers():
    assert to_si_list("0, 1.745, 2.245 lbf", "force", "--weights") == [0.0, 1.745 * LBF, 2.245 * LBF]
    with pytest.raises(UnitError, match="--weights: give every item in one unit"):
        to_si_list("1 lbf, 2 N", "force", "--weights")


def test_a_range_takes_the_unit_of_its_other_parts():
    assert to_si_range("100 fpm:1500 fpm:50", "speed", "--speed-range", "e") == (100 * FPM, 1500 * FPM, 50 * FPM)
    with pytest.raises(UnitError, match="must be START:STOP:STEP"):
        to_si_range("1:2", "speed", "--speed-range", "100 fpm:1500 fpm:50")
