"""Brakes, open-loop drives and roughness in line and scenario files: unit strings, the
points table, optional motor fields, and the errors naming the field (issue 10)."""

from __future__ import annotations

import dataclasses
import json

import pytest
from typer.testing import CliRunner

from file_cases import LINE, SCENARIO, edit, write_case
from webline.cli import app
from webline.control import ConstantCurrent, ShaftTorque
from webline.elements import FrictionBrake
from webline.files import FileFormatError, load_scenario
from webline.files.schema import FrictionBrakeTable

LBF_IN = 4.4482216152605 * 0.0254
IDLER = 'bearing = { coulomb = "0.01 N m" }\n'


def load(tmp_path, line=LINE, scenario=SCENARIO):
    _, path = write_case(tmp_path, line, scenario)
    return load_scenario(path)


def test_friction_brake_reads_unit_strings_and_a_points_table(tmp_path):
    """A friction brake in torque units, as a window with a rate and as points (s, N m)."""
    window = edit(LINE, IDLER, IDLER + 'friction_brake = { torque = "2 lbf in", rate = "0.5 N m/s", '
                                       'start = "0.2 s", end = "3 s" }\n')
    line, _ = load(tmp_path, window)
    brake = line.element("idler 2").friction_brake
    assert brake.torque == pytest.approx(2 * LBF_IN, rel=1e-15)
    assert (brake.rate, brake.start, brake.end, brake.points) == (0.5, 0.2, 3.0, None)
    points = edit(LINE, IDLER, IDLER + 'friction_brake = { points = [["0 s", "0 N m"], ["2 s", "12 lbf in"]] }\n')
    line, _ = load(tmp_path, points)
    brake = line.element("idler 2").friction_brake
    assert brake.points[0] == (0.0, 0.0)
    assert brake.points[1] == (2.0, pytest.approx(12 * LBF_IN, rel=1e-15))
    assert brake.torque_at(1.0) == pytest.approx(6 * LBF_IN, rel=1e-14)


def test_friction_brake_table_mirrors_the_dataclass():
    """Every FrictionBrake field has a file field."""
    fields = {f.name for f in dataclasses.fields(FrictionBrake)}
    assert fields <= set(FrictionBrakeTable.model_fields)


def test_bad_friction_brake_names_the_field(tmp_path):
    """Mixing the window and points forms, and a torque in the wrong unit, are errors naming the field."""
    mixed = edit(LINE, IDLER, IDLER + 'friction_brake = { torque = "1 N m", points = [["0 s", "1 N m"]] }\n')
    with pytest.raises(FileFormatError, match=r"friction_brake.*torque.*points"):
        load(tmp_path, mixed)
    wrong = edit(LINE, IDLER, IDLER + 'friction_brake = { torque = "1 N" }\n')
    with pytest.raises(FileFormatError, match=r"friction_brake.torque"):
        load(tmp_path, wrong)
    backwards = edit(LINE, IDLER, IDLER + 'friction_brake = { points = [["2 s", "1 N m"], ["1 s", "1 N m"]] }\n')
    with pytest.raises(FileFormatError, match=r"friction_brake.points\[2\]: times must not decrease"):
        load(tmp_path, backwards)  # the second point, counted from 1 as in files


def test_open_loop_controls_in_files_need_no_unused_motor_field(tmp_path):
    """type = "shaft_torque" (N m at the shaft) on a roller without a motor, type = "current"
    on one whose motor has a torque constant; a current control on a motor without one is
    an error naming the line file's motor.torque_constant."""
    line = edit(LINE, 'name = "pull 3"\nradius = "3 in"\ninertia = "0.05 kg m^2"\n',
                'name = "pull 3"\nradius = "3 in"\ninertia = "0.05 kg m^2"\n'
                'motor = { torque_constant = "0.5 N m/A", current_limit = "10 A" }\n')
    scenario = edit(SCENARIO, '[control."pull 1"]\ntype = "ideal"\n', '[control."pull 1"]\ntype = "shaft_torque"\n'
                    'torque = "-3 lbf in"\n')
    scenario = edit(scenario, '[control."pull 3"]\ntype = "ideal"\nspeed_ratio = 1.001\n',
                    '[control."pull 3"]\ntype = "current"\ncurrent = "4 A"\n')
    _, loaded = load(tmp_path, line, scenario)
    assert isinstance(loaded.control["pull 1"], ShaftTorque)
    assert loaded.control["pull 1"].torque == pytest.approx(-3 * LBF_IN, rel=1e-15)
    assert loaded.control["pull 3"] == ConstantCurrent(current=4.0)
    no_constant = edit(line, 'motor = { torque_constant = "0.5 N m/A", current_limit = "10 A" }',
                       'motor = { current_limit = "10 A" }')
    with pytest.raises(FileFormatError, match=r"line.toml.*pull 3.*motor\.torque_constant.*must be given"):
        load(tmp_path, no_constant, scenario)


def test_roughness_absent_is_none_and_zero_is_smooth(tmp_path):
    """A roughness left out is None (not given); "0 um" is a perfectly smooth face (0.0)."""
    line, _ = load(tmp_path)
    assert line.web.roughness is None and line.element("idler 2").roughness is None
    smooth = edit(LINE, IDLER, IDLER + 'roughness = "0 um"\n')
    line, _ = load(tmp_path, smooth)
    assert line.element("idler 2").roughness == 0.0


def test_webline_run_prints_the_reversal_warning(tmp_path):
    """`webline run` of a scenario whose disturbance drives the idler backwards prints the
    warning and writes it to summary.json."""
    line = edit(LINE, IDLER, IDLER + "cof = 0.24\n")
    scenario = edit(SCENARIO, 'name = "test run"\n', 'name = "test run"\nslip_model = "stick_slip"\n')
    # -3 N m against a web that can drive the idler with at most R t_in (e^{mu theta} - 1) = 1.55 N m:
    # it stops at about 0.13 s and turns backwards; 0.3 s keep it below the runaway speed
    scenario += '\n[[disturbance]]\nelement = "idler 2"\ntorque = "-3 N m"\nstart = "0.1 s"\n'
    _, path = write_case(tmp_path, line, scenario)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(path), "-o", str(out), "--no-plots", "--duration", "0.3 s"],
                                terminal_width=400)
    assert result.exit_code == 0, result.output
    assert "warning" in result.output and "'idler 2' was driven backwards" in result.output
    warnings = json.loads((out / "summary.json").read_text())["statistics"]["warnings"]
    assert len(warnings) == 1 and "'idler 2'" in warnings[0]
