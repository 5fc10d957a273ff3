"""The band brake (the paper's hanging-weight cloth) in line files: units, defaults, one clear
error per bad input, only on idlers; and examples/ewl/parasitic-brake.toml, the paper's
parasitic-torque experiment at 2.245 lbf, against the Python construction of
webline.experiments.parasitic."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from file_cases import LINE, edit, write_case
from webline import BandBrake, simulate
from webline.cli import app
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.experiments.parasitic import default, run_once, with_band_brake
from webline.files import FileFormatError, load_line, load_scenario, read_line

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
LBF = 4.4482216152605
FPM = 0.00508

IDLER = 'bearing = { coulomb = "0.01 N m" }\n'


def line_with(tmp_path, idler_extra: str = "", *, text: str = LINE) -> Path:
    """The test line with ``idler_extra`` added to idler 2's table; returns the file."""
    path, _ = write_case(tmp_path, edit(text, IDLER, IDLER + idler_extra), None)
    return path


def line_error(tmp_path, idler_extra: str = "", *, text: str = LINE) -> str:
    with pytest.raises(FileFormatError) as caught:
        load_line(line_with(tmp_path, idler_extra, text=text))
    return str(caught.value)


# -- reading ----------------------------------------------------------------------------------

def test_band_brake_inline_table_with_units(tmp_path):
    """An inline band_brake reaches Idler.band_brake in SI, bit for bit what Python writes:
    2.245 lbf = 2.245 * 4.4482216152605 N, 180 deg = pi, start and end in any time unit."""
    idler = load_line(line_with(
        tmp_path, 'band_brake = { weight = "2.245 lbf", wrap = "180 deg", cof = 0.5, start = "0.5 min", end = "40 s" }\n',
    )).element("idler 2")
    assert idler.band_brake == BandBrake(weight=2.245 * LBF, wrap=math.pi, cof=0.5, start=30.0, end=40.0)


def test_band_brake_sub_table_bare_si_and_core_defaults(tmp_path):
    """``[element.band_brake]`` as a sub-table; bare numbers are SI (N, rad); start and end left
    out take BandBrake's defaults (from 0, never ending)."""
    # a sub-table belongs to the [[element]] above it: insert it right after idler 2's table
    idler_last = edit(LINE, '[[element]]\nkind = "span"\nname = "span 2"', '[element.band_brake]\nweight = 10.0\n'
                      'wrap = 3.0\ncof = 0.4\n\n[[element]]\nkind = "span"\nname = "span 2"')
    path, _ = write_case(tmp_path, idler_last, None)
    assert load_line(path).element("idler 2").band_brake == BandBrake(weight=10.0, wrap=3.0, cof=0.4)


def test_band_brake_from_defaults_and_sources(tmp_path):
    """``[defaults.idler.band_brake]`` is merged key by key with the element's own table, and a
    ``sources`` table inside band_brake is kept by field path."""
    text = edit(LINE, "[[element]]\nkind = \"driven\"\nname = \"pull 1\"",
                '[defaults.idler]\nband_brake = { wrap = "180 deg", cof = 0.5 }\n\n'
                "[[element]]\nkind = \"driven\"\nname = \"pull 1\"")
    path = line_with(tmp_path, 'band_brake = { weight = "1 lbf", sources = { weight = "paper: Figure 9" } }\n',
                     text=text)
    loaded = read_line(path)
    assert loaded.line.element("idler 2").band_brake == BandBrake(weight=LBF, wrap=math.pi, cof=0.5)
    assert loaded.sources["element[3] 'idler 2'.band_brake.weight"] == "paper: Figure 9"


# -- errors -----------------------------------------------------------------------------------

def test_a_weight_in_pounds_mass_says_to_write_lbf(tmp_path):
    """'2.245 lb' is a mass: the error names the file, the field path, the value, the dimension
    expected and what to write instead."""
    message = line_error(tmp_path, 'band_brake = { weight = "2.245 lb", wrap = "180 deg", cof = 0.5 }\n')
    assert message.startswith(str(tmp_path / "line.toml") + ": element[3] 'idler 2'.band_brake.weight: ")
    assert "'2.245 lb' is a mass, but this field is a force (a bare number is in N)" in message
    assert "write it in pound-force or newtons, e.g. '2.245 lbf'" in message


@pytest.mark.parametrize("table, expected", [
    ('{ weight = "1 lbf", wrap = "400 deg", cof = 0.5 }',
     "band_brake.wrap: must be an angle in (0, 2 pi) rad; got '400 deg' (= 6.98132 in SI)"),
    ('{ weight = "1 lbf", wrap = "180 deg", cof = 0 }', "band_brake.cof: must be a positive finite number; got 0"),
    ('{ weight = "-1 lbf", wrap = "180 deg", cof = 0.5 }', "band_brake.weight: must be"),
    ('{ weight = "1 lbf", wrap = "180 deg", cof = 0.5, start = "10 s", end = "5 s" }',
     "band_brake.end: must be after start (10.0 s); got '5 s'"),
    ('{ weight = "1 lbf", wrap = "180 deg", cof = 0.5, wieght = 2 }',
     "band_brake: unknown field 'wieght'; did you mean 'weight'?"),
    ('{ weight = "1 lbf", cof = 0.5 }', "band_brake: missing required field 'wrap' (an angle"),
    ('{ weight = "1 lbf", wrap = "180 deg", cof = "0.5 N" }', "band_brake.cof: '0.5 N' is a force, but this field is"),
    ('"1 lbf"', "band_brake: must be a table"),
])
def test_bad_band_brake_values(tmp_path, table, expected):
    """Each bad value gives one error at element[3] 'idler 2'.band_brake..., with the value given
    and what is expected (range checks are BandBrake's own)."""
    message = line_error(tmp_path, f"band_brake = {table}\n")
    assert f"line.toml: element[3] 'idler 2'.{expected}" in message, message


@pytest.mark.parametrize("roller, kind", [("pull 1", "a driven roller"), ("pull 3", "a driven roller")])
def test_only_idlers_take_a_band_brake(tmp_path, roller, kind):
    """A band brake on any other kind is an error saying only idlers carry one."""
    text = edit(LINE, f'name = "{roller}"\n',
                f'name = "{roller}"\nband_brake = {{ weight = "1 lbf", wrap = "180 deg", cof = 0.5 }}\n')
    path, _ = write_case(tmp_path, text, None)
    with pytest.raises(FileFormatError) as caught:
        load_line(path)
    message = str(caught.value)
    assert f"'{roller}'.band_brake: only an idler (kind = \"idler\") can carry a band brake" in message
    assert f"'{roller}' is {kind}" in message


def test_band_brake_on_a_dancer_from_defaults_is_reported_at_the_default(tmp_path):
    """The dancer of the EWL line given a band brake through [defaults.dancer]: the error points
    at the default, where the value was written."""
    text = (EXAMPLES / "ewl" / "line.toml").read_text()
    text = edit(text, "[defaults.idler]\n", '[defaults.dancer]\nband_brake = { weight = "1 lbf", wrap = "180 deg", '
                'cof = 0.5 }\n\n[defaults.idler]\n')
    path, _ = write_case(tmp_path, text, None)
    with pytest.raises(FileFormatError) as caught:
        load_line(path)
    assert "line.toml: defaults.dancer.band_brake: only an idler" in str(caught.value)
    assert "'dancer 4' is a dancer" in str(caught.value)


def test_command_line_reports_a_bad_band_brake_without_traceback(tmp_path):
    """`webline check` on a line with a pound-mass weight: exit status 1, one error line."""
    path = line_with(tmp_path, 'band_brake = { weight = "2 lb", wrap = "180 deg", cof = 0.5 }\n')
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert "band_brake.weight: '2 lb' is a mass" in result.output


# -- the example: the paper's experiment at 2.245 lbf -----------------------------------------------

def experiment_in_python():
    """The 2.245 lbf stick/slip run of webline.experiments.parasitic with its calibrated cloth and
    roughness (CLOTH_DEFAULTS), as the parasitic sweep makes it: (result, summary, scenario)."""
    return run_once(ewl_line(), ewl_startup_scenario(), "idler 9", "stick_slip", 2.245 * LBF,
                    cloth_cof=default("cloth cof"), cloth_wrap=default("cloth wrap"),
                    roughness=default("roller roughness"))


@pytest.fixture(scope="module")
def example_runs():
    line, scenario = load_scenario(EXAMPLES / "ewl" / "parasitic-brake.toml")
    return line, scenario, simulate(line, scenario), experiment_in_python()


def test_example_line_is_the_experiment_line():
    """line-parasitic.toml is ewl_line() with the calibrated cloth and roughness on idler 9
    (dataclass ==: every float bit-identical), and otherwise line.toml's line."""
    line = load_line(EXAMPLES / "ewl" / "line-parasitic.toml")
    expected = with_band_brake(ewl_line(), "idler 9", 2.245 * LBF, cloth_cof=default("cloth cof"),
                               cloth_wrap=default("cloth wrap"), roughness=default("roller roughness"))
    assert line.elements == expected.elements and line.web == expected.web
    plain = load_line(EXAMPLES / "ewl" / "line.toml")
    different = [a.name for a, b in zip(line.elements, plain.elements) if a != b]
    assert different == ["idler 9"]


def test_example_scenario_and_arrays_equal_the_python_construction(example_runs):
    """parasitic-brake.toml is the experiment module's scenario (only idler 9 on stick_slip, air
    entrainment, the engine's default step) but for its name, and gives identical arrays."""
    _, scenario, result, (python, _, python_scenario) = example_runs
    assert scenario == dataclasses.replace(python_scenario, name=scenario.name)
    assert scenario.slip_model == "none" and scenario.slip_models == {"idler 9": "stick_slip"}
    assert scenario.air_entrainment is True and scenario.dt is None
    frame, expected = result.to_pandas(), python.to_pandas()
    assert list(frame.columns) == list(expected.columns)
    np.testing.assert_array_equal(frame.to_numpy(), expected.to_numpy())


def test_example_idler_9_slips_as_the_paper_saw(example_runs):
    """At 2.245 lbf idler 9, and only idler 9, slips (paper Figure 9: slip at 2.245 lbf on the
    rusty roller) and runs below the line speed during the hold without stopping (the paper saw
    the stop only at 2.569 lbf); the meter reads W e^{mu_c theta_c} while it turns."""
    line, _, result, (_, summary, _) = example_runs
    events = result.slip_events()
    assert events and {e["roller"] for e in events} == {"idler 9"}
    assert events[0]["to"] == 1  # slip+: the web faster than the braked roller
    assert summary.slipped and not summary.stopped
    # 253 FPM measured (docs/validation.md); the band is wide, the fact is "well below 400, above 0"
    assert 150 * FPM < summary.quasi_steady_speed < 350 * FPM
    brake = line.element("idler 9").band_brake
    hold = result.time > 30.0
    hold &= result.time < 90.0
    np.testing.assert_allclose(result.brake_meter("idler 9")[hold], brake.meter_reading, rtol=1e-12)
