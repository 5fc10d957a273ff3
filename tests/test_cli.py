"""The `webline` command: outputs of a run, check and draw, and one clear error per bad input."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from file_cases import LINE, SCENARIO, edit, write_case
from webline.cli import app

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def invoke(runner: CliRunner, *args: str):
    return runner.invoke(app, [str(a) for a in args], catch_exceptions=False)


def assert_valid_png(path: Path) -> None:
    """A PNG file that both PIL and matplotlib can decode, with a plausible size."""
    from matplotlib import image
    from PIL import Image

    assert path.read_bytes()[:8] == PNG_SIGNATURE
    with Image.open(path) as picture:
        picture.verify()
    pixels = image.imread(path)
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100


# -- webline run ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ewl_run(tmp_path_factory):
    """`webline run examples/ewl/startup.toml --duration '2 s' --csv`, once for the module."""
    out = tmp_path_factory.mktemp("ewl-run")
    result = CliRunner().invoke(app, ["run", str(EXAMPLES / "ewl" / "startup.toml"), "-o", str(out),
                                      "--csv", "--duration", "2 s"], catch_exceptions=False)
    return result, out


def test_run_writes_every_output(ewl_run):
    """The run exits 0 and writes the table (Parquet and CSV), the summary and four valid PNG plots."""
    result, out = ewl_run
    assert result.exit_code == 0, result.output
    for name in ("result.parquet", "result.csv", "summary.json"):
        assert (out / name).is_file(), name
    for name in ("speeds.png", "tensions.png", "dancer.png", "currents.png"):
        assert_valid_png(out / name)


def test_summary_agrees_with_the_table(ewl_run):
    """summary.json's min / max / final per roller speed, span tension and dancer angle equal those
    of result.parquet (same numbers through JSON: compared to 1e-12 relative for the text round trip,
    which is exact for repr'd floats anyway), and the statistics count the 2 s at dt = 1e-4 s."""
    _, out = ewl_run
    frame = pd.read_parquet(out / "result.parquet")
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["rollers"]) == {c[len("speed "):-len(" [m/s]")] for c in frame.columns
                                      if c.startswith("speed ") and c.endswith("[m/s]") and "reference" not in c}
    for name, entry in summary["rollers"].items():
        series = frame[f"speed {name} [m/s]"]
        expected = {"min": series.min(), "max": series.max(), "final": series.iloc[-1]}
        assert entry["speed [m/s]"] == pytest.approx(expected, rel=1e-12, abs=0)
        assert entry["speed [FPM]"]["max"] == pytest.approx(series.max() / 0.00508, rel=1e-12)
    for name, entry in summary["spans"].items():
        series = frame[f"tension {name} [N]"]
        assert entry["tension [N]"] == pytest.approx(
            {"min": series.min(), "max": series.max(), "final": series.iloc[-1]}, rel=1e-12, abs=0)
        assert entry["tension [lbf]"]["final"] == pytest.approx(series.iloc[-1] / 4.4482216152605, rel=1e-12)
    angle = frame["angle dancer 4 [rad]"]
    assert summary["rollers"]["dancer 4"]["angle [deg]"]["max"] == pytest.approx(math.degrees(angle.max()), rel=1e-12)
    stats = summary["statistics"]
    assert stats["status"] == "finished"
    assert stats["steps"] == 20000 and stats["dt [s]"] == 1e-4
    assert stats["samples"] == len(frame) and stats["simulated time [s]"] == pytest.approx(2.0, abs=1e-12)
    csv = pd.read_csv(out / "result.csv")
    assert list(csv.columns) == list(frame.columns) and len(csv) == len(frame)


def test_run_refuses_a_line_file(runner, tmp_path):
    """`webline run` on a line file (no scenario) says to run a scenario file."""
    result = invoke(runner, "run", EXAMPLES / "ewl" / "line.toml", "-o", tmp_path)
    assert result.exit_code == 1
    assert "is a line file; run a scenario file" in result.stderr


# -- webline check and draw --------------------------------------------------------------

def test_check_json_reports_frequencies_time_constants_and_stable_step(runner):
    """check --json on the EWL start-up: idler 2's omega_n^2 = R^2 (EA/L1 + EA/L2)/J (physics-notes 7),
    span 1's L/v at 400 FPM, and a stable step above the scenario's 1e-4 s."""
    result = invoke(runner, "check", EXAMPLES / "ewl" / "startup.toml", "--json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    idler = report["rollers"][1]
    assert idler["name"] == "idler 2"
    ea = 4.8e9 * 6 * 0.0254 * 2 * 25.4e-6
    radius, inertia = 1.5 * 0.0254, 0.0034917599869369823
    omega = math.sqrt(radius**2 * (ea / 1.0 + ea / 0.8) / inertia)
    assert idler["natural frequency [rad/s]"] == pytest.approx(omega, rel=1e-12)
    assert report["spans"][0]["time constant L/v [s]"] == pytest.approx(1.0 / (400 * 0.00508), rel=1e-12)
    stability = report["stability"]
    assert stability["max stable dt [s]"] > 1e-4 and stability["scenario dt ok"] is True


def test_check_prints_the_line_as_tables(runner):
    """check on a line file prints every element name and the stable step."""
    result = invoke(runner, "check", EXAMPLES / "ewl" / "line.toml")
    assert result.exit_code == 0, result.output
    for name in ("unwind 1", "dancer 4", "idler 9", "lead 10", "span 9", "largest stable RK4 step"):
        assert name in result.stdout


def test_draw_positions_to_scale_and_explicit_as_schematic(runner, tmp_path):
    """draw: a positioned line is drawn to scale, an explicit one as a schematic; both valid PNGs."""
    result = invoke(runner, "draw", EXAMPLES / "dancer-line" / "line.toml", "-o", tmp_path / "a.png")
    assert result.exit_code == 0 and "to scale" in result.stdout
    assert_valid_png(tmp_path / "a.png")
    result = invoke(runner, "draw", EXAMPLES / "ewl" / "startup.toml", "-o", tmp_path / "b.png")
    assert result.exit_code == 0 and "schematic" in result.stdout
    assert_valid_png(tmp_path / "b.png")


# -- bad input: one clear error, exit status 1, no traceback ------------------------------

BAD_LINES = {
    "unknown field": (edit(LINE, 'bearing = { coulomb = "0.01 N m" }', 'bearing = { coulom = "0.01 N m" }'),
                      "element[3] 'idler 2'.bearing: unknown field 'coulom'; did you mean 'coulomb'?"),
    "misspelt kind": (edit(LINE, 'kind = "idler"', 'kind = "idlr"'),
                      "unknown element kind 'idlr'; did you mean 'idler'?"),
    "negative length": (edit(LINE, 'name = "span 2"\nlength = "1 m"', 'name = "span 2"\nlength = "-3 in"'),
                        "element[4] 'span 2'.length: must be a positive finite number; got '-3 in'"),
    "missing web": (LINE.replace("[web]\n", "[webb]\n"), "missing the [web] table"),
    "wrap out of range": (edit(LINE, 'wrap = "90 deg"', 'wrap = "400 deg"'),
                          "element[3] 'idler 2'.wrap: must be an angle in (0, 2 pi) rad"),
    "malformed TOML": (LINE.replace('length = "1 m"', 'length = "1 m', 1), "not valid TOML: Illegal character"),
}

BAD_SCENARIOS = {
    "speed in lbf": (edit(SCENARIO, '"100 fpm"', '"100 lbf"'),
                     "profile.points[1][2]: '100 lbf' is a force, but this field is a speed"),
    "dt above the stability limit": (edit(SCENARIO, 'duration = "1 s"', 'duration = "1 s"\ndt = "0.5 s"'),
                                     "run.toml: dt: is above the estimated RK4 stability limit"),
    "missing line file": (edit(SCENARIO, 'line = "line.toml"', 'line = "nope.toml"'),
                          "line: the line file 'nope.toml' was not found"),
    "unknown controller type": (edit(SCENARIO, 'type = "ideal"\nspeed_ratio', 'type = "idael"\nspeed_ratio'),
                                "unknown controller type 'idael'; did you mean 'ideal'?"),
}


def assert_one_clear_error(result, fragment: str) -> None:
    """Exit status 1, nothing on stdout, one `error:` line on stderr containing ``fragment``."""
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    assert fragment in lines[0], lines[0]


@pytest.mark.parametrize("case", sorted(BAD_LINES))
@pytest.mark.parametrize("command", ["check", "draw"])
def test_bad_line_file(runner, tmp_path, case, command):
    """Each kind of bad line file gives one clear error through `check` and `draw`."""
    text, fragment = BAD_LINES[case]
    line_path, _ = write_case(tmp_path, text, None)
    result = invoke(runner, command, line_path, *(["-o", tmp_path / "x.png"] if command == "draw" else []))
    assert_one_clear_error(result, fragment)


@pytest.mark.parametrize("case", sorted(BAD_SCENARIOS))
def test_bad_scenario_file(runner, tmp_path, case):
    """Each kind of bad scenario file gives one clear error through `run`."""
    text, fragment = BAD_SCENARIOS[case]
    _, scenario_path = write_case(tmp_path, LINE, text)
    result = invoke(runner, "run", scenario_path, "-o", tmp_path / "out")
    assert_one_clear_error(result, fragment)


def test_bad_line_named_by_a_scenario(runner, tmp_path):
    """An error in the line file a scenario names is reported against the line file."""
    _, scenario_path = write_case(tmp_path, edit(LINE, 'radius = "1.5 in"', 'radius = "1.5 fpm"'), SCENARIO)
    result = invoke(runner, "run", scenario_path, "-o", tmp_path / "out")
    assert_one_clear_error(result, "line.toml: element[3] 'idler 2'.radius: '1.5 fpm' is a speed")


def test_missing_input_file(runner, tmp_path):
    """A file that does not exist: one error naming it."""
    result = invoke(runner, "check", tmp_path / "absent.toml")
    assert_one_clear_error(result, "absent.toml: no such file")


def test_bad_duration_option(runner, tmp_path):
    """--duration '2 lbf' is a unit error naming the option."""
    _, scenario_path = write_case(tmp_path)
    result = invoke(runner, "run", scenario_path, "-o", tmp_path / "out", "--duration", "2 lbf")
    assert_one_clear_error(result, "--duration: '2 lbf' is a force, but this field is a time")


def test_installed_command_reports_errors_without_traceback(tmp_path):
    """The console script itself (.venv/bin/webline): a bad file exits 1 with one error line."""
    line_path, _ = write_case(tmp_path, edit(LINE, 'kind = "idler"', 'kind = "idlr"'), None)
    script = Path(sys.executable).with_name("webline")
    command = [str(script)] if script.exists() else [sys.executable, "-c", "from webline.cli import app; app()"]
    done = subprocess.run(command + ["check", str(line_path)], capture_output=True, text=True,
                          env={**os.environ, "COLUMNS": "200"}, timeout=120)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith("error: ") and "did you mean 'idler'?" in done.stderr


def test_failed_run_writes_partial_results_and_one_error(runner, tmp_path):
    """A run that fails (the pull roll 50 % faster: span 2's strain runs past 5 %; a slower
    pull roll would slacken it, which runs on: physics-notes 10) exits 1 with one error naming
    the span and the time, and leaves the results up to the failure, marked failed, on disk."""
    _, scenario_path = write_case(tmp_path, LINE, edit(SCENARIO, "speed_ratio = 1.001", "speed_ratio = 1.5"))
    result = invoke(runner, "run", scenario_path, "-o", tmp_path / "out")
    assert_one_clear_error(result, "simulation stopped at t = ")
    assert "'span 2'" in result.stderr and "results up to the failure written to" in result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["statistics"]["status"] == "failed"
    ea = 4.8e9 * 0.1524 * 50.8e-6  # the file's web: E x 6 in x 2 mil
    span_2 = summary["spans"]["span 2"]["tension [N]"]
    assert span_2["final"] == span_2["max"] > 0.05 * ea > span_2["min"]  # the written rows reach the failure


def test_check_fails_on_a_step_above_the_stability_limit(runner, tmp_path):
    """check prints the report, then one error and exit status 1 when the scenario's dt is unstable."""
    _, scenario_path = write_case(tmp_path, LINE, edit(SCENARIO, 'duration = "1 s"', 'duration = "1 s"\ndt = "0.5 s"'))
    result = invoke(runner, "check", scenario_path)
    assert "largest stable RK4 step" in result.stdout
    assert_one_clear_error(result, "dt: 0.5 s is above the estimated RK4 stability limit")
