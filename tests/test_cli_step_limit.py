"""`webline run` says which limit set the step (summary.json and the terminal) and warns
when a given dt is above the accuracy limit of the Whitworth / SFDR models."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from file_cases import SCENARIO, edit, write_case
from test_cli_slip import OVERLOAD, SLIP_LINE
from webline.cli import app

WHITWORTH = edit(SCENARIO, 'name = "test run"\n', 'name = "test run"\nslip_model = "whitworth"\n')


def run(folder, scenario: str):
    _, path = write_case(folder, SLIP_LINE, scenario)
    out = folder / "out"
    result = CliRunner().invoke(app, ["run", str(path), "-o", str(out)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return result, json.loads((out / "summary.json").read_text())["statistics"]


def test_whitworth_run_states_the_accuracy_limit_and_its_slip(tmp_path):
    """The default step of a slipping Whitworth run: limit "accuracy", both limits given,
    the sub-steps counted; the slip figures are the projection's, not zeros."""
    result, stats = run(tmp_path, WHITWORTH + OVERLOAD)
    assert stats["step limit"] == "accuracy"
    assert stats["slip dt [s]"] <= stats["accuracy dt [s]"] < stats["dt [s]"] <= stats["max stable dt [s]"]
    assert stats["slip steps"] > 0
    assert "step limit: accuracy" in result.output and "stability limit" in result.output
    assert "warning" not in result.output
    assert "idler 2 (whitworth) slipped" in result.output and "max slip 0 FPM" not in result.output


def test_given_dt_above_the_accuracy_limit_warns_on_the_terminal(tmp_path):
    """A scenario dt above the accuracy limit runs as given, with a warning line."""
    given = edit(WHITWORTH, 'duration = "1 s"\n', 'duration = "0.3 s"\ndt = "1e-4 s"\n')
    result, stats = run(tmp_path, given + OVERLOAD)
    assert stats["step limit"] == "given" and stats["dt [s]"] == 1e-4
    assert "warning: scenario dt = 0.0001 s is above the accuracy limit" in " ".join(result.output.split())


def test_stick_slip_run_is_stability_limited(tmp_path):
    """Without Whitworth or SFDR rollers the step is the stability one; no accuracy limit."""
    stick_slip = WHITWORTH.replace('"whitworth"', '"stick_slip"')
    result, stats = run(tmp_path, stick_slip + OVERLOAD)
    assert stats["step limit"] == "stability" and stats["accuracy dt [s]"] is None
    assert "step limit: stability" in result.output
