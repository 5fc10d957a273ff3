"""webline.paths: one reading of a parameter path ("idler 9.band_brake.cof") for sweeps,
calibration and the command line."""

from __future__ import annotations

import dataclasses

import pytest

from webline import Line
from webline.errors import LineDefinitionError
from webline.examples.ewl import ewl_line
from webline.paths import apply, get_parameter, parse_assignment, path_owner, set_parameter, split_path


def _with_dotted_name() -> Line:
    """The EWL with idler 9 renamed 'idler 9.5': a name with a dot inside."""
    line = ewl_line()
    elements = [dataclasses.replace(e, name="idler 9.5") if e.name == "idler 9" else e for e in line.elements]
    return Line(web=line.web, elements=elements, name=line.name)


def test_the_longest_element_name_owns_the_path():
    names = ["idler 9", "idler 9.5", "web"]
    assert path_owner("idler 9.5.wrap", names) == "idler 9.5"
    assert split_path("idler 9.5.band_brake.cof", names) == ("idler 9.5", ("band_brake", "cof"))
    assert split_path("idler 9.wrap", names) == ("idler 9", ("wrap",))
    assert split_path("web.modulus", ["idler 2"]) == ("web", ("modulus",))


def test_calibration_reads_a_dotted_element_name_as_the_sweep_does():
    """Before, calibration split at the first dot ('idler 9' + '5.wrap') while the sweep took
    the longest element name; now both set idler 9.5's wrap."""
    line = _with_dotted_name()
    changed = set_parameter(line, "idler 9.5.wrap", 1.25)
    assert changed.element("idler 9.5").wrap == 1.25
    assert get_parameter(changed, "idler 9.5.wrap") == 1.25
    assert changed.element("idler 8").wrap == line.element("idler 8").wrap  # nothing else moved


def test_nested_fields_and_the_web():
    line = apply(ewl_line(), {"idler 2.bearing.coulomb": 0.02, "web.modulus": 5.0e9})
    assert line.element("idler 2").bearing.coulomb == 0.02 and line.web.modulus == 5.0e9
    assert get_parameter(line, "idler 2.bearing.coulomb") == 0.02


def test_bad_paths_name_the_path_and_what_is_expected():
    line = ewl_line()
    with pytest.raises(LineDefinitionError, match="did you mean 'wrap'"):
        set_parameter(line, "idler 2.wrapp", 1.0)
    with pytest.raises(LineDefinitionError, match="add it first"):
        set_parameter(line, "idler 2.band_brake.cof", 0.3)  # idler 2 has no band brake
    with pytest.raises(LineDefinitionError, match="must name a field"):
        set_parameter(line, "idler 2", 1.0)


def test_assignments():
    assert parse_assignment("idler 9.roughness=1 um:0.3 um:6 um", bounds=True) == (
        "idler 9.roughness", ["1 um", "0.3 um", "6 um"])
    assert parse_assignment(" idler 9.wrap = 90 deg") == ("idler 9.wrap", ["90 deg"])
    with pytest.raises(ValueError, match="INITIAL:LOWER:UPPER"):
        parse_assignment("idler 9.wrap=1:2", bounds=True)
    with pytest.raises(ValueError, match="PATH=VALUE"):
        parse_assignment("wrap=1")
