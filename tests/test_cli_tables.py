"""The terminal tables of ``check``, ``audit`` and ``experiment parasitic`` (issue 14): a
unit in every header, in the units the input was written in, and every header whole at
80 columns (wrapped, or abbreviated and explained in a legend; never cut to "capa...")."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
from rich.console import Console

from webline.cli.display import DisplayUnits
from webline.units import FPM, INCH, LBF

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: Characters rich draws table borders with (heavy head, light body).
BORDERS = set("┏┳┓┃┡╇┩│└┴┘━─")


def webline_at_80_columns(*args: str) -> str:
    """The command's stdout in a terminal 80 columns wide (a subprocess: the console reads COLUMNS once)."""
    env = {**os.environ, "COLUMNS": "80"}
    done = subprocess.run([sys.executable, "-c", "from webline.cli import app; app()", *args], env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def table_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line and line[0] in BORDERS]


def header_cells(text: str) -> list[list[str]]:
    """Each table's header cells, the wrapped lines of a cell joined with a space."""
    tables, rows = [], []
    for line in text.splitlines():
        if line.startswith("┏"):
            rows = []
        elif line.startswith("┃"):
            rows.append([cell.strip() for cell in line.strip("┃").split("┃")])
        elif line.startswith("┡"):
            tables.append([" ".join(part for part in column if part) for column in zip(*rows)])
    return tables


def prose(text: str) -> str:
    """The lines outside the tables (titles, legends), joined as the terminal wrapped them."""
    return " ".join(line.strip() for line in text.splitlines() if line and line[0] not in BORDERS)


def assert_whole_at_80(text: str) -> None:
    """Every table line fits 80 columns and no cell was cut short with an ellipsis."""
    lines = table_lines(text)
    assert lines, "no table printed"
    assert max(len(line) for line in lines) <= 80
    assert "…" not in text and "..." not in "".join(lines)


# -- the units of the input ------------------------------------------------------------------

def test_each_role_takes_the_unit_its_fields_were_written_in():
    """radius in inches beside span lengths in metres, tensions in lbf: each shown as written;
    a role the input never gives a unit for is SI, and a bare number is SI."""
    line = {"defaults": {"idler": {"radius": "1.5 in", "inertia": 0.0035}},
            "element": [{"length": "1.0 m"}, {"length": "0.8 m"}, {"loading_tension": "20 lbf"}]}
    units = DisplayUnits.of([line])
    assert units.labels["radius"] == "in" and units.labels["length"] == "m"
    assert units.labels["tension"] == "lbf" and units.labels["inertia"] == "kg m^2"
    assert units.labels["speed"] == "m/s" and units.labels["torque"] == "N m"
    # the factors are the exact definitions (webline.units): 1.5 in and 20 lbf come back as written
    assert units.show(1.5 * INCH, "radius") == pytest.approx(1.5, rel=1e-15)
    assert units.show(20 * LBF, "tension") == pytest.approx(20.0, rel=1e-15)


def test_a_speed_given_on_the_command_line_sets_the_speed_unit():
    """A line file in SI audited at '400 fpm' shows its speeds in FPM (the user's unit now)."""
    units = DisplayUnits.of([{"element": [{"radius": "0.05 m"}]}], ["400 fpm"])
    assert units.labels["speed"] == "FPM"
    assert units.show(400 * FPM, "speed") == pytest.approx(400.0, rel=1e-15)


# -- the commands at 80 columns ----------------------------------------------------------------

@pytest.fixture(scope="module")
def check_output() -> str:
    return webline_at_80_columns("check", str(EXAMPLES / "ewl" / "startup.toml"))


def test_check_tables_carry_the_line_files_units(check_output):
    """The EWL file gives radii in inches, span lengths in metres and tensions in lbf."""
    assert_whole_at_80(check_output)
    rollers, spans = header_cells(check_output)
    assert rollers == ["#", "kind", "name", "radius [in]", "wrap [deg]", "J [kg m^2]", "f_n [Hz]"]
    assert spans == ["name", "from", "to", "L [m]", "EA [lbf]", "L/v [s]"]
    # 1.5 in idlers, not 0.0381 m; the 1.0 m first span
    assert re.search(r"│ idler 2 +│ +1\.5 │", check_output)


def test_check_explains_radius_inertia_wrap_time_constant_and_frequency(check_output):
    legend = prose(check_output)
    for explained in ("radius: roller radius", "wrap: angle the web wraps", "J: rotational inertia",
                      "f_n: natural frequency of an idler rocking on its two spans", "L/v: the span's time constant"):
        assert explained in legend


def test_audit_tables_carry_units_and_fit_80_columns():
    """The audit's three tables: tensions in lbf (the line file's), speeds in FPM (the
    --speed given), torques in N m (the file's bearing torques); abbreviations explained."""
    text = webline_at_80_columns("audit", str(EXAMPLES / "ewl" / "line.toml"), "--speed", "400 fpm")
    assert_whole_at_80(text)
    traction, limits, drags = header_cells(text)
    assert traction == ["roller", "status", "t in [lbf]", "t out [lbf]", "wrap [deg]", "mu [-]", "cap [N m]",
                        "drag [N m]", "SF [-]"]
    assert limits == ["roller", "h0 [um]", "h0/sigma [-]", "v bearing [FPM]", "v air [FPM]", "max accel [m/s^2]",
                      "max decel [m/s^2]"]
    assert all(cell == "roller" or cell.endswith("[N m]") for cell in drags)
    assert "cap: traction capacity" in prose(text) and "SF: safety factor" in prose(text)


def test_parasitic_table_carries_units_and_fits_80_columns(monkeypatch):
    """The parasitic sweep's table (rendered from a sweep's runs; the sweep itself is
    tested in test_parasitic.py): weights and meter in lbf, speeds in FPM."""
    from webline.cli import experiments

    out = io.StringIO()
    monkeypatch.setattr(experiments, "console", Console(file=out, width=80, soft_wrap=True))
    run = SimpleNamespace(model="stick_slip", weight=2.245 * LBF, slipped=True, first_slip=40.123, stopped=False,
                          quasi_steady_speed=250.0 * FPM, meter=3.1 * LBF)
    sweep = SimpleNamespace(runs=[run], thresholds=lambda: {"stick_slip": {"slip": (1.745 * LBF, 2.245 * LBF)}},
                            steady={})
    units = DisplayUnits.of([{"element": [{"weight": "1 lbf"}]}, {"top_speed": "400 fpm"}])
    experiments.print_parasitic_sweep(sweep, "parasitic torque on idler 9: examples/ewl/parasitic.toml", units)
    text = out.getvalue()
    assert_whole_at_80(text)
    assert header_cells(text) == [["model", "weight [lbf]", "slips", "first slip [s]", "stops", "v steady [FPM]",
                                   "meter [lbf]"]]
    assert "2.245" in text and "250.0" in text and "3.100" in text
    assert "slip between 1.745 and 2.245 lbf" in prose(text)
