"""Slip inputs in line and scenario files: every slip model, per-roller overrides, the
stick/slip torque, model parameters, disturbance rates, the parasitic example, and one
clear error per bad slip input."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from file_cases import LINE, SCENARIO, edit, write_case
from webline import scenario as scenario_module
from webline import simulate
from webline.elements import BandBrake, Bearing, Idler, Roller
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.files import FileFormatError, load_scenario
from webline.files.schema import (
    BandBrakeTable, BearingTable, DisturbanceTable, DwivedulaPagillaTable, IdlerTable, RollerTable,
    ScenarioFileTable,
)
from webline.scenario import SLIP_MODELS, Scenario, TorqueDisturbance

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FPM = 0.00508
LBF = 4.4482216152605
INCH = 0.0254

#: The test line with a web-roller COF on its idler, so the idler may slip.
SLIP_LINE = edit(LINE, 'bearing = { coulomb = "0.01 N m" }\n',
                 'bearing = { coulomb = "0.01 N m" }\ncof = 0.24\nkinetic_cof = 0.2\n')
#: Constants of paper {2} for the tests that need them: illustrative numbers, not the authors'.
DP_TABLE = '\n[dwivedula_pagilla]\np = 0.5\nb = "2000 N s/m"\n'


def scenario_with(tmp_path, *top: str, tables: str = "", line: str = SLIP_LINE):
    """SCENARIO with extra top-level fields (before any table) and extra tables, loaded."""
    text = edit(SCENARIO, 'name = "test run"\n', 'name = "test run"\n' + "".join(f"{t}\n" for t in top))
    _, path = write_case(tmp_path, line, text + tables)
    return load_scenario(path)


def scenario_error(tmp_path, *top: str, tables: str = "", line: str = SLIP_LINE) -> str:
    with pytest.raises(FileFormatError) as caught:
        scenario_with(tmp_path, *top, tables=tables, line=line)
    return str(caught.value)


# -- every model, every field ------------------------------------------------------------

@pytest.mark.parametrize("model", SLIP_MODELS)
def test_every_slip_model_loads_from_a_file(tmp_path, model):
    """Each model the engine runs (scenario.SLIP_MODELS, read at test time) is accepted as the
    scenario's slip_model and as a per-roller override, and compiles with the line."""
    _, scenario = scenario_with(tmp_path, f'slip_model = "{model}"', tables=DP_TABLE)
    assert scenario.slip_model == model
    _, scenario = scenario_with(tmp_path, tables=f'\n[slip_models]\n"idler 2" = "{model}"\n' + DP_TABLE)
    assert scenario.slip_model == "none" and scenario.slip_models == {"idler 2": model}


def test_overrides_and_stick_slip_torque(tmp_path):
    """[slip_models] overrides the scenario-wide model by roller name; stick_slip_torque is passed
    through; the line's cof and kinetic_cof reach the idler."""
    line, scenario = scenario_with(tmp_path, 'slip_model = "stick_slip"', 'stick_slip_torque = "sfdr"',
                                   tables='\n[slip_models]\n"idler 2" = "whitworth"\n')
    assert scenario.slip_models == {"idler 2": "whitworth"}
    assert scenario.stick_slip_torque == "sfdr"
    assert line.element("idler 2").cof == 0.24 and line.element("idler 2").kinetic_cof == 0.2


def test_disturbance_rate_with_units(tmp_path):
    """A disturbance's rate takes a torque per time in any unit, converted exactly: '0.2 lbf in/s'
    is the float product 0.2 * (4.4482216152605 * 0.0254), as Python would write it; a bare number
    is N m/s."""
    tables = ('\n[[disturbance]]\nelement = "idler 2"\ntorque = "-0.1 N m"\nrate = "0.2 lbf in/s"\n'
              'start = "0.1 s"\nend = "0.5 s"\n'
              '\n[[disturbance]]\nelement = "idler 2"\ntorque = 0\nrate = -0.02\n')
    _, scenario = scenario_with(tmp_path, tables=tables)
    first, second = scenario.disturbances
    assert first == TorqueDisturbance(element="idler 2", torque=-0.1, rate=0.2 * (LBF * INCH), start=0.1, end=0.5)
    assert second.rate == -0.02


def test_slip_model_parameters_load(tmp_path):
    """The Scenario's slip parameters are reachable from the file, with units: the regularized
    model's velocity scale, air entrainment and the air's viscosity, and the Dwivedula-Pagilla
    constants p and b. (Air entrainment needs a roughness on some slipping roller: idler 2 has one.)"""
    top = ['slip_model = "stick_slip"', 'regularized_speed = "2 fpm"', "air_entrainment = true",
           'air_viscosity = "1.8e-5 Pa s"']
    rough = edit(SLIP_LINE, "kinetic_cof = 0.2\n", 'kinetic_cof = 0.2\nroughness = "0.4 um"\n')
    _, scenario = scenario_with(tmp_path, *top, tables=DP_TABLE, line=rough)
    assert scenario.regularized_speed == 2 * FPM
    assert scenario.air_entrainment is True and scenario.air_viscosity == 1.8e-5
    assert scenario.dwivedula_pagilla == scenario_module.DwivedulaPagilla(p=0.5, b=2000.0)


def test_roller_slip_inputs_load(tmp_path):
    """Per-roller slip inputs on the line: cof, kinetic_cof, roughness and the slip-speed COF
    decay, with units."""
    extra = 'roughness = "0.4 um"\ncof_decay_speed = "10 fpm"\n'
    line_text = edit(SLIP_LINE, "kinetic_cof = 0.2\n", "kinetic_cof = 0.2\n" + extra)
    line, _ = scenario_with(tmp_path, line=line_text)
    idler = line.element("idler 2")
    # 1e-15: '0.4 um' is 0.4 times the micrometre's factor, which may round one ulp (2.2e-16) off
    # the literal 0.4e-6
    assert idler.roughness == pytest.approx(0.4e-6, rel=1e-15)
    assert idler.cof_decay_speed == 10 * FPM


@pytest.mark.parametrize("python_class, table, file_only", [
    (Scenario, ScenarioFileTable, {"disturbances": "disturbance", "pressures": "pressure"}),
    (TorqueDisturbance, DisturbanceTable, {}),
    (Roller, RollerTable, {}),
    (Idler, IdlerTable, {}),
    (Bearing, BearingTable, {}),
    (BandBrake, BandBrakeTable, {}),
])
def test_every_python_field_is_reachable_from_files(python_class, table, file_only):
    """Each field of the Python classes behind the slip inputs (Scenario, TorqueDisturbance, every
    roller, an idler with its band brake, Bearing, BandBrake) has a file field: a parameter added
    in Python and not to the files fails here."""
    fields = {file_only.get(f.name, f.name) for f in dataclasses.fields(python_class)}
    missing = fields - set(table.model_fields)
    assert not missing, f"{python_class.__name__} fields without a file field: {sorted(missing)}"


def test_dwivedula_pagilla_constants_are_reachable():
    """DwivedulaPagilla's fields (p, b) are the [dwivedula_pagilla] table's."""
    fields = {f.name for f in dataclasses.fields(scenario_module.DwivedulaPagilla)}
    assert fields <= set(DwivedulaPagillaTable.model_fields)


# -- the parasitic example ---------------------------------------------------------------------

def parasitic_in_python() -> Scenario:
    """examples/ewl/parasitic.toml written in Python: the start-up, stick/slip, 1.7 N m on idler 9."""
    return ewl_startup_scenario(
        slip_model="stick_slip", stick_slip_torque="tension",
        disturbances=[TorqueDisturbance(element="idler 9", torque=-1.7, start=15.0, end=15.3)],
        name="EWL parasitic torque on idler 9, 0-400 FPM",
    )


def test_parasitic_file_is_the_python_scenario():
    """examples/ewl/parasitic.toml builds exactly the Python scenario with the same numbers
    (dataclass ==, so every float is bit-identical) on exactly ewl_line()."""
    line, scenario = load_scenario(EXAMPLES / "ewl" / "parasitic.toml")
    assert line == ewl_line()
    assert scenario == parasitic_in_python()


def test_parasitic_example_slips_slows_and_resticks():
    """What the example's comments promise, over its first 20 s: only idler 9 slips, once (stick ->
    slip+ -> stick); it slips when the torque is applied (within the first 10 ms, the torque being 8 %
    beyond the capacity), loses more than 100 FPM against the web without stopping, and re-sticks
    within 0.1 s after the torque ends, then has zero slip velocity. The file and the Python
    scenario give identical arrays (no tolerance: the inputs are bit-identical)."""
    line, scenario = load_scenario(EXAMPLES / "ewl" / "parasitic.toml", duration=20.0)
    result = simulate(line, scenario)
    events = result.slip_events()
    assert [(e["roller"], e["from"], e["to"]) for e in events] == [("idler 9", 0, 1), ("idler 9", 1, 0)]
    assert 15.0 <= events[0]["time [s]"] < 15.01
    assert 15.3 < events[1]["time [s]"] < 15.4
    speed, web = result.speed("idler 9"), result.web_speed("idler 9")
    window = (result.time > 15.0) & (result.time < 15.4)
    assert np.max(web[window] - speed[window]) > 100 * FPM
    assert np.min(speed[result.time > 5.0]) > 0
    after = result.time > events[1]["time [s]"]
    assert np.all(result.slip_velocity("idler 9")[after] == 0.0)
    python = simulate(ewl_line(), dataclasses.replace(parasitic_in_python(), duration=20.0))
    np.testing.assert_array_equal(result.to_pandas().to_numpy(), python.to_pandas().to_numpy())


# -- errors ------------------------------------------------------------------------------

def test_misspelt_slip_model_suggests_the_model(tmp_path):
    """A misspelt model names the file, the field, the value, the models and the closest one."""
    message = scenario_error(tmp_path, 'slip_model = "stik_slip"')
    assert "run.toml: slip_model: unknown slip model 'stik_slip'; did you mean 'stick_slip'?" in message
    assert all(model in message for model in SLIP_MODELS)


def test_misspelt_override_suggests_the_model(tmp_path):
    """The same in [slip_models], at the roller's quoted path."""
    message = scenario_error(tmp_path, tables='\n[slip_models]\n"idler 2" = "whitwort"\n')
    assert "run.toml: slip_models.\"idler 2\": unknown slip model 'whitwort'; did you mean 'whitworth'?" in message


@pytest.mark.parametrize("entry, expected", [
    ('"idler 3" = "sfdr"', "slip_models.\"idler 3\": no element called 'idler 3'; did you mean 'idler 2'"),
    ('"span 1" = "sfdr"', 'slip_models."span 1": must name a roller, not a span'),
    ('"pull 1" = "sfdr"', "slip_models.\"pull 1\": 'sfdr' needs spans on both sides of the roller; 'pull 1' is the first roller"),
    ('"idler 2" = 3', 'slip_models."idler 2": must be a valid string; got 3'),
])
def test_bad_override_is_reported_at_its_roller(tmp_path, entry, expected):
    """An override naming an unknown element, a span, a roller that cannot slip, or not a name."""
    message = scenario_error(tmp_path, tables=f"\n[slip_models]\n{entry}\n")
    assert expected in message and message.startswith(str(tmp_path / "run.toml"))


def test_override_on_a_roller_without_cof(tmp_path):
    """A slip model on a roller with no web-roller COF says to give the line a cof."""
    message = scenario_error(tmp_path, tables='\n[slip_models]\n"idler 2" = "stick_slip"\n', line=LINE)
    assert "slip_models.\"idler 2\": 'stick_slip' needs the roller's web-roller friction: give 'idler 2' a 'cof'" in message


def test_bad_stick_slip_torque(tmp_path):
    """stick_slip_torque is 'tension' or 'sfdr', with a suggestion."""
    message = scenario_error(tmp_path, 'stick_slip_torque = "sfrd"')
    assert "stick_slip_torque: must be 'tension'" in message and "got 'sfrd'; did you mean 'sfdr'?" in message


def test_disturbance_rate_of_the_wrong_dimension(tmp_path):
    """A rate given as a torque is an error that names the field and the dimension expected."""
    message = scenario_error(tmp_path, tables='\n[[disturbance]]\nelement = "idler 2"\ntorque = 0\nrate = "0.02 N m"\n')
    assert "disturbance[1].rate: '0.02 N m' is a torque, but this field is a torque rate" in message
    assert "N m/s" in message


def test_kinetic_cof_above_static_is_reported_at_the_line_field(tmp_path):
    """kinetic_cof > cof is the core's error, reported against the line file's field."""
    bad = edit(SLIP_LINE, "kinetic_cof = 0.2", "kinetic_cof = 0.3")
    message = scenario_error(tmp_path, line=bad)
    assert "line.toml: element[3] 'idler 2'.kinetic_cof: must be <= cof (0.24); got 0.3" in message


def test_dwivedula_pagilla_needs_its_constants(tmp_path):
    """The Dwivedula-Pagilla model without p and b is an error saying what to add (no defaults
    exist); p out of [0, 1] is the core's error at dwivedula_pagilla.p; b in the wrong unit names
    its dimension."""
    message = scenario_error(tmp_path, 'slip_model = "dwivedula_pagilla"')
    assert "needs its constants: add [dwivedula_pagilla] with p" in message
    message = scenario_error(tmp_path, 'slip_model = "dwivedula_pagilla"',
                             tables='\n[dwivedula_pagilla]\np = 1.5\nb = "2000 N s/m"\n')
    assert "dwivedula_pagilla.p: must be a number in [0, 1]; got 1.5" in message
    message = scenario_error(tmp_path, 'slip_model = "dwivedula_pagilla"',
                             tables='\n[dwivedula_pagilla]\np = 0.5\nb = "2000 N"\n')
    assert "dwivedula_pagilla.b: '2000 N' is a force, but this field is a force per speed" in message


def test_unknown_slip_field_suggests_the_field(tmp_path):
    """A misspelt slip field of the scenario is an unknown field with the closest name."""
    message = scenario_error(tmp_path, 'slip_modle = "stick_slip"')
    assert "unknown field 'slip_modle'; did you mean 'slip_model'" in message
