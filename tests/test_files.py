"""Line and scenario files (webline.files): the shipped examples, geometry by position, errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from file_cases import LINE, SCENARIO, edit, write_case
from webline import simulate
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.files import FileFormatError, load_line, load_scenario, read_line, read_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


# -- the shipped examples ----------------------------------------------------------------

def test_ewl_line_file_is_the_python_example():
    """examples/ewl/line.toml, in inches, lbf and degrees, builds exactly ewl_line() (dataclass ==)."""
    assert load_line(EXAMPLES / "ewl" / "line.toml") == ewl_line()


def test_ewl_startup_file_is_the_python_scenario():
    """examples/ewl/startup.toml builds exactly ewl_startup_scenario() and names the same line."""
    line, scenario = load_scenario(EXAMPLES / "ewl" / "startup.toml")
    assert line == ewl_line()
    assert scenario == ewl_startup_scenario()


def test_ewl_files_simulate_identically_to_python():
    """3 s of the start-up from the files and from Python give identical arrays: the SI values are
    bit-identical (x * unit is the same float product Python writes), so no tolerance is needed."""
    line, scenario = load_scenario(EXAMPLES / "ewl" / "startup.toml", duration=3.0)
    from_files = simulate(line, scenario).to_pandas()
    from_python = simulate(ewl_line(), ewl_startup_scenario(duration=3.0)).to_pandas()
    assert list(from_files.columns) == list(from_python.columns)
    np.testing.assert_array_equal(from_files.to_numpy(), from_python.to_numpy())


def test_positioned_example_computes_geometry():
    """examples/dancer-line places rollers by position: the dancer's spans hang vertically, 0.7 m
    long, with 180 deg of wrap; the incoming span is on the pivot side (arm L - R), the outgoing
    on the far side (L + R); the spans were added between consecutive rollers."""
    loaded = read_line(EXAMPLES / "dancer-line" / "line.toml")
    line = loaded.line
    assert [s.name for s in line.spans] == ["span 1", "span 2", "span 3", "span 4"]
    dancer = line.element("dancer 3")
    radius = 1.5 * 0.0254
    # positions are given to 0.1 mm, so the spans are vertical to 1e-4 m / 0.7 m
    assert line.element("span 2").length == pytest.approx(0.7, abs=1e-9)
    assert dancer.wrap == pytest.approx(math.pi, abs=1e-9)
    assert dancer.arm_length == pytest.approx(0.3, abs=1e-12)
    assert dancer.arm_in == pytest.approx(0.3 - radius, abs=1e-9)
    assert dancer.arm_out == pytest.approx(0.3 + radius, abs=1e-9)
    assert dancer.loading_torque == pytest.approx(20 * 4.4482216152605 * 0.6, rel=1e-12)
    assert loaded.layout is not None and 2 in loaded.layout.arms


def test_positioned_example_scenario_loads():
    """The dancer-line run uses the points form of the profile and a braking disturbance."""
    line, scenario = load_scenario(EXAMPLES / "dancer-line" / "run.toml")
    assert scenario.profile.top_speed == pytest.approx(200 * 0.00508, rel=1e-15)
    assert scenario.disturbances[0].torque == -0.05
    assert scenario.disturbances[0].element == "idler 4"


# -- features ----------------------------------------------------------------------------

def test_defaults_and_sources_tables(tmp_path):
    """[defaults.idler] fills idler fields an element leaves out (nested tables merged), and
    `sources` tables record provenance by field path."""
    text = edit(LINE, 'kind = "idler"\nname = "idler 2"\nradius = "1.5 in"\ninertia = "0.0035 kg m^2"\n',
                'kind = "idler"\nname = "idler 2"\nsources = { wrap = "assumed: 90 deg" }\n')
    text = edit(text, "[[element]]\nkind = \"driven\"\nname = \"pull 1\"",
                '[defaults.idler]\nradius = "1.5 in"\ninertia = "0.0035 kg m^2"\n'
                'bearing = { viscous = "1e-5 N m s/rad" }\n\n[[element]]\nkind = "driven"\nname = "pull 1"')
    line_path, _ = write_case(tmp_path, text, None)
    loaded = read_line(line_path)
    idler = loaded.line.element("idler 2")
    assert idler.radius == 1.5 * 0.0254 and idler.inertia == 0.0035
    assert idler.bearing.coulomb == 0.01 and idler.bearing.viscous == 1e-5  # merged
    assert loaded.sources == {"element[3] 'idler 2'.wrap": "assumed: 90 deg"}


def test_inline_line_and_tension_per_width(tmp_path):
    """A scenario may hold its line inline ([line] table); a tension in pli is times the web width."""
    inline = "[line]\n" + LINE.replace("[web]", "[line.web]").replace("[[element]]", "[[line.element]]")
    scenario = edit(SCENARIO, 'line = "line.toml"\n', "").replace('exit_tension = "20 lbf"', 'exit_tension = "2 pli"')
    path = tmp_path / "run.toml"
    path.write_text(scenario + "\n" + inline.replace('name = "test line"\n', ""))
    line, loaded = load_scenario(path)
    assert loaded.exit_tension == pytest.approx(2 * 4.4482216152605 / 0.0254 * 6 * 0.0254, rel=1e-15)
    assert [e.name for e in line.elements][0] == "pull 1"


def test_ramp_shorthand_maps_to_ramp_hold_stop(tmp_path):
    """top_speed / ramp_time / hold_time is SpeedProfile.ramp_hold_stop with the same numbers."""
    from webline import SpeedProfile

    scenario = edit(SCENARIO, 'points = [["0 s", "100 fpm"]]',
                    'top_speed = "100 fpm"\nramp_time = "2 s"\nhold_time = "1 s"\nrounding = "0.5 s"')
    _, path = write_case(tmp_path, LINE, scenario)
    _, loaded = load_scenario(path)
    assert loaded.profile == SpeedProfile.ramp_hold_stop(100 * 0.00508, 2.0, 1.0, rounding=0.5)


def test_duration_override(tmp_path):
    """load_scenario(duration=...) replaces the file's duration and nothing else."""
    _, path = write_case(tmp_path)
    _, scenario = load_scenario(path, duration=0.25)
    assert scenario.duration == 0.25 and scenario.exit_tension == 20 * 4.4482216152605


# -- errors (the Python API; the command line is tested in test_cli.py) -------------------

def line_error(tmp_path, text: str) -> str:
    line_path, _ = write_case(tmp_path, text, None)
    with pytest.raises(FileFormatError) as info:
        load_line(line_path)
    return str(info.value)


def scenario_error(tmp_path, scenario: str, line: str = LINE) -> str:
    _, path = write_case(tmp_path, line, scenario)
    with pytest.raises(FileFormatError) as info:
        load_scenario(path)
    return str(info.value)


def test_unknown_field_suggests_the_close_name(tmp_path):
    """A misspelt field is an error at its path, with the close match suggested."""
    message = line_error(tmp_path, edit(LINE, 'bearing = { coulomb = "0.01 N m" }', 'bearing = { coulom = "0.01 N m" }'))
    assert message == ("" + str(tmp_path / "line.toml") + ": element[3] 'idler 2'.bearing: unknown field "
                       "'coulom'; did you mean 'coulomb'?")


def test_misspelt_kind_suggests_the_kind(tmp_path):
    """kind = "idlr" names the element and suggests "idler"."""
    message = line_error(tmp_path, edit(LINE, 'kind = "idler"', 'kind = "idlr"'))
    assert "element[3] 'idler 2'.kind: unknown element kind 'idlr'; did you mean 'idler'?" in message


def test_wrong_dimension_names_field_value_and_expectation(tmp_path):
    """A radius in lbf: the message names the field path, the value and the expected dimension."""
    message = line_error(tmp_path, edit(LINE, 'radius = "1.5 in"', 'radius = "1.5 lbf"'))
    assert "element[3] 'idler 2'.radius: '1.5 lbf' is a force, but this field is a length" in message


def test_negative_length_is_reported_with_file_and_value_as_written(tmp_path):
    """The core's own check (Span: positive length) comes back with the file, path and value given."""
    message = line_error(tmp_path, edit(LINE, 'name = "span 2"\nlength = "1 m"', 'name = "span 2"\nlength = "-3 in"'))
    assert message.startswith(str(tmp_path / "line.toml") + ": element[4] 'span 2'.length: must be a positive")
    assert "'-3 in' (= -0.0762 in SI)" in message


def test_missing_web_table(tmp_path):
    """A line file without [web] says which table is missing and what it holds."""
    message = line_error(tmp_path, LINE.replace("[web]\n", "[webb]\n"))
    assert "missing the [web] table" in message


def test_wrap_out_of_range(tmp_path):
    """A wrap of 400 deg is outside (0, 360) deg: the core's message, with file and path."""
    message = line_error(tmp_path, edit(LINE, 'wrap = "90 deg"', 'wrap = "400 deg"'))
    assert "element[3] 'idler 2'.wrap: must be an angle in (0, 2 pi) rad" in message


def test_malformed_toml_gives_line_and_column(tmp_path):
    """A TOML syntax error names the file and the line and column."""
    message = line_error(tmp_path, LINE.replace('length = "1 m"', 'length = "1 m', 1))
    assert "not valid TOML" in message and "(at line 17, column 14)" in message


def test_missing_line_file(tmp_path):
    """A scenario naming a line file that does not exist says which and where it looked."""
    message = scenario_error(tmp_path, edit(SCENARIO, 'line = "line.toml"', 'line = "nope.toml"'))
    assert "run.toml: line: the line file 'nope.toml' was not found" in message


def test_controller_type_and_roller_names_are_checked(tmp_path):
    """A misspelt controller type and a controller for a roller not in the line are both named."""
    message = scenario_error(tmp_path, edit(SCENARIO, 'type = "ideal"\nspeed_ratio', 'type = "idael"\nspeed_ratio'))
    assert "control.\"pull 3\": unknown controller type 'idael'; did you mean 'ideal'?" in message
    message = scenario_error(tmp_path, edit(SCENARIO, '[control."pull 3"]', '[control."pul 3"]'))
    assert "control.\"pul 3\": no element called 'pul 3'; did you mean 'pull 3'" in message


def test_missing_controller_is_reported_against_the_scenario(tmp_path):
    """A driven roller without a controller: the core's compile check, with the scenario's path."""
    message = scenario_error(tmp_path, SCENARIO.split('[control."pull 3"]')[0])
    assert "control.\"pull 3\": a driven roller needs a controller" in message


def test_speed_in_force_units_in_a_scenario(tmp_path):
    """A profile speed given in lbf names profile.points[1][2] (counting from 1)."""
    message = scenario_error(tmp_path, edit(SCENARIO, '"100 fpm"', '"100 lbf"'))
    assert "profile.points[1][2]: '100 lbf' is a force, but this field is a speed" in message


def test_several_problems_are_listed_together(tmp_path):
    """All field errors of one table are reported in one message, one per line."""
    text = edit(LINE, 'radius = "1.5 in"', 'radius = "1.5 lbf"\ncolour = "red"')
    message = line_error(tmp_path, text)
    assert "2 problems" in message and "unknown field 'colour'" in message and "'1.5 lbf'" in message


def test_position_mode_rejects_values_it_computes(tmp_path):
    """With roller positions, a span length or a middle roller's wrap is computed: giving one is
    an error that says so; a missing wrap_side is named."""
    text = (EXAMPLES / "dancer-line" / "line.toml").read_text()
    message = line_error(tmp_path, edit(text, 'name = "idler 2"\n', 'name = "idler 2"\nwrap = "90 deg"\n'))
    assert "'idler 2'.wrap: is computed from the roller positions" in message
    message = line_error(tmp_path, edit(text, 'wrap_side = "under"\n', ""))
    assert "'dancer 3': missing 'wrap_side'" in message


def test_dancer_arm_length_must_match_positions(tmp_path):
    """An explicit arm_length that disagrees with the pivot-to-centre distance is an error."""
    text = (EXAMPLES / "dancer-line" / "line.toml").read_text()
    message = line_error(tmp_path, edit(text, 'pivot = ["1.2 m", "0.3 m"]', 'pivot = ["1.2 m", "0.3 m"]\narm_length = "0.4 m"'))
    assert "arm_length: is 0.4 m, but the pivot is 0.3 m from the roller's position" in message


def test_overlapping_rollers(tmp_path):
    """Rollers placed too close for a web to run between them: both are named."""
    text = (EXAMPLES / "dancer-line" / "line.toml").read_text()
    message = line_error(tmp_path, edit(text, 'position = ["1.5 m", "0.3 m"]', 'position = ["1.45 m", "0.97 m"]'))
    assert "too close" in message and "'idler 2'" in message


def test_profile_errors_from_the_core_count_points_from_one(tmp_path):
    """Times that do not increase: SpeedProfile's own check, reported at profile.points[2]."""
    message = scenario_error(tmp_path, edit(SCENARIO, 'points = [["0 s", "100 fpm"]]',
                                            'points = [["1 s", "0 fpm"], ["1 s", "100 fpm"]]'))
    assert "run.toml: profile.points[2]: times must increase strictly" in message


def test_inline_line_errors_are_prefixed_with_line(tmp_path):
    """An error inside an inline [line] table has the path line.element[...]."""
    inline = "[line]\n" + LINE.replace("[web]", "[line.web]").replace("[[element]]", "[[line.element]]")
    inline = edit(inline, 'wrap = "90 deg"', 'wrap = "90 fpm"')
    path = tmp_path / "run.toml"
    path.write_text(edit(SCENARIO, 'line = "line.toml"\n', "") + "\n" + inline.replace('name = "test line"\n', ""))
    with pytest.raises(FileFormatError, match=r"line\.element\[3\] 'idler 2'\.wrap: '90 fpm' is a speed"):
        load_scenario(path)
