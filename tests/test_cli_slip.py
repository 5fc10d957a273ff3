"""`webline run` with slip: the slip plots, the summary's slip section and the terminal
summary on a small slipping case, nothing of it on a case without slip, and one clear
error for a bad slip input."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from typer.testing import CliRunner

from file_cases import LINE, SCENARIO, edit, write_case
from test_cli import assert_valid_png
from webline import simulate
from webline.cli import app
from webline.files import load_scenario
from webline.scenario import SLIP_MODELS

SLIP_PLOTS = ("slip_velocity.png", "slip_modes.png", "tension_ratio.png")
#: The test line with a web-roller COF on its idler (capacity about 1.55 N m at 20 lbf, 90 deg).
SLIP_LINE = edit(LINE, 'bearing = { coulomb = "0.01 N m" }\n', 'bearing = { coulomb = "0.01 N m" }\ncof = 0.24\n')
STICK_SLIP = edit(SCENARIO, 'name = "test run"\n', 'name = "test run"\nslip_model = "stick_slip"\n')
#: 2 N m for 50 ms: beyond the idler's capacity, short enough that it slows without stopping.
OVERLOAD = '\n[[disturbance]]\nelement = "idler 2"\ntorque = "-2 N m"\nstart = "0.2 s"\nend = "0.25 s"\n'
#: 0.5 N m: a third of the capacity, the idler sticks.
LIGHT_LOAD = OVERLOAD.replace('"-2 N m"', '"-0.5 N m"')


def run(folder, scenario: str, *options: str):
    """`webline run run.toml -o out` on SLIP_LINE and ``scenario``; (CLI result, out folder, run.toml)."""
    _, path = write_case(folder, SLIP_LINE, scenario)
    out = folder / "out"
    result = CliRunner().invoke(app, ["run", str(path), "-o", str(out), *options], catch_exceptions=False)
    return result, out, path


@pytest.fixture(scope="module")
def slipping(tmp_path_factory):
    return run(tmp_path_factory.mktemp("slipping"), STICK_SLIP + OVERLOAD)


def test_slipping_run_writes_the_slip_plots(slipping):
    """A run in which the idler slips exits 0 and writes the three slip plots as valid PNGs."""
    result, out, _ = slipping
    assert result.exit_code == 0, result.output
    for name in SLIP_PLOTS:
        assert_valid_png(out / name)


def test_summary_lists_the_slip_events(slipping):
    """summary.json's slip events are the result's located mode changes (time, roller, from, to),
    here stick -> slip+ -> stick on the idler; the statistics count them."""
    _, out, path = slipping
    summary = json.loads((out / "summary.json").read_text())
    slip = summary["slip"]
    expected = simulate(*load_scenario(path)).slip_events()
    assert slip["events"] == expected
    assert [(e["roller"], e["from"], e["to"]) for e in slip["events"]] == [("idler 2", 0, 1), ("idler 2", 1, 0)]
    assert slip["slipped"] is True and slip["model"] == "stick_slip"
    assert slip["events total"] == summary["statistics"]["slip events"] == 2


def test_summary_slip_figures_agree_with_the_table(slipping):
    """The idler's slip figures are those of result.parquet (max |slip velocity| in m/s and FPM,
    final sliding distance and friction energy, smallest traction margin and when), and its time
    out of stick is the span between its two events; exact but for the JSON round trip (1e-12)."""
    _, out, _ = slipping
    frame = pd.read_parquet(out / "result.parquet")
    slip = json.loads((out / "summary.json").read_text())["slip"]
    idler = slip["rollers"]["idler 2"]
    speed = frame["slip velocity idler 2 [m/s]"].abs()
    margin = frame["traction margin idler 2 [N m]"]
    assert idler["events"] == 2 and idler["slipped"] is True
    assert idler["max |slip velocity| [m/s]"] == pytest.approx(speed.max(), rel=1e-12)
    assert idler["max |slip velocity| [FPM]"] == pytest.approx(speed.max() / 0.00508, rel=1e-12)
    assert idler["max |slip velocity| [m/s]"] > 0
    assert idler["sliding distance [m]"] == pytest.approx(frame["sliding distance idler 2 [m]"].iloc[-1], rel=1e-12)
    assert idler["sliding distance [m]"] > 0
    assert idler["friction energy [J]"] == pytest.approx(frame["friction energy idler 2 [J]"].iloc[-1], rel=1e-12)
    assert idler["min traction margin [N m]"] == pytest.approx(margin.min(), rel=1e-12)
    assert idler["min traction margin at [s]"] == frame["time [s]"][margin.idxmin()]
    first, last = slip["events"]
    assert idler["time slipping [s]"] == pytest.approx(last["time [s]"] - first["time [s]"], rel=1e-12)


def test_terminal_summary_mentions_the_slip(slipping):
    """The command's output names the slipping roller, its onset and the slip plots."""
    result, _, _ = slipping
    assert "slip" in result.output and "idler 2 (stick_slip) slipped from 0.21 s (slip+)" in result.output
    assert "slip_velocity.png" in result.output


def test_run_without_slip_writes_no_slip_plots(tmp_path):
    """With the stick/slip model but a load the idler can carry: no slip plots (and none left over
    from an earlier slipping run whose set it replaces, --overwrite), an empty events table, and the
    terminal says no roller slipped."""
    result, out, _ = run(tmp_path, STICK_SLIP + OVERLOAD)
    assert all((out / name).is_file() for name in SLIP_PLOTS)
    result, out, _ = run(tmp_path, STICK_SLIP + LIGHT_LOAD, "--overwrite")
    assert result.exit_code == 0, result.output
    assert not any((out / name).exists() for name in SLIP_PLOTS)
    assert (out / "speeds.png").is_file()
    slip = json.loads((out / "summary.json").read_text())["slip"]
    assert slip["events"] == [] and slip["slipped"] is False
    assert slip["rollers"]["idler 2"]["events"] == 0
    assert slip["rollers"]["idler 2"]["sliding distance [m]"] == 0.0
    assert "slip: none (1 roller(s) may slip; smallest traction margin" in result.output


def test_adhesion_run_reports_no_slip(tmp_path):
    """slip_model "none" (the default): no slip plots; the summary still gives the idler's traction
    margin, and the terminal says slip was not modelled."""
    result, out, _ = run(tmp_path, SCENARIO + LIGHT_LOAD)
    assert result.exit_code == 0, result.output
    assert not any((out / name).exists() for name in SLIP_PLOTS)
    slip = json.loads((out / "summary.json").read_text())["slip"]
    assert slip["model"] == "none" and slip["events"] == []
    assert "sliding distance [m]" not in slip["rollers"]["idler 2"]
    assert 'slip: not modelled (slip_model = "none")' in result.output


def test_bad_slip_model_is_one_clear_error(tmp_path):
    """A misspelt slip model on the command line: exit status 1, one error line naming the file,
    the field and the closest model, no traceback."""
    result, _, path = run(tmp_path, STICK_SLIP.replace('"stick_slip"', '"stick-slip"'))
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in result.output
    assert lines[0] == (f"error: {path}: slip_model: unknown slip model 'stick-slip'; did you mean 'stick_slip'? "
                        f"(models: {', '.join(SLIP_MODELS)})")
