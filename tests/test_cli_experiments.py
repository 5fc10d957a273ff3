"""`webline spindown` and `webline cof`: the experiments' analyses from the command line.

Synthetic CSVs are written to tmp_path from the closed forms (physics-notes 5; the
capstan equation T2 = T1 e^{mu theta}), so the commands' answers can be checked
against the values the data were made with. The analyses themselves are tested in
tests/test_spindown.py and tests/test_cof.py; here: options, units, outputs, errors.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from webline.cli import app

INERTIA = 3.5e-3  # kg m^2, an EWL idler
COULOMB = 0.01  # N m
NOISE = 0.2  # rad/s, encoder noise of the synthetic runs
RADIUS = 0.0381  # m, 1.5 in
FPM = 0.00508  # m/s


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def coulomb_runs(seed: int = 3) -> pd.DataFrame:
    """Two coast-downs at constant deceleration M_c / J from 60 and 40 rad/s, sampled at 10 Hz, noisy."""
    rng = np.random.default_rng(seed)
    time = np.arange(0.0, 12.0, 0.1)
    deceleration = COULOMB / INERTIA
    runs = {}
    for label, start in (("run 1", 60.0), ("run 2", 40.0)):
        speed = start - deceleration * time
        speed = np.where(speed > 0, speed + NOISE * rng.standard_normal(time.size), 0.0)
        runs[f"{label} [rad/s]"] = speed
    return pd.DataFrame({"time [s]": time, **runs})


def assert_one_error_line(done, fragment: str) -> None:
    """Exit status 1, nothing on stdout, one `error:` line on stderr with ``fragment``, no traceback."""
    assert done.exit_code == 1, done.stdout
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), done.stderr
    assert fragment in lines[0], lines[0]
    assert done.stdout == "" and "Traceback" not in done.stderr


# -- spindown -------------------------------------------------------------------------

def test_spindown_json_recovers_the_coulomb_torque(tmp_path):
    """JSON only on stdout; Coulomb data: BIC picks "coulomb", and M_c comes back within 4 standard errors and 2 %.

    4 SE: a miss by chance has probability 6e-5; 2 %: noise 0.2 rad/s on speeds of tens
    of rad/s over 2 x 120 samples gives a standard error of about 0.1 %.
    """
    csv = tmp_path / "spin.csv"
    coulomb_runs().to_csv(csv, index=False)
    done = invoke("spindown", csv, "--time-column", "time [s]", "--speed-column", "run 1 [rad/s]",
                  "--speed-column", "run 2 [rad/s]", "--inertia", "3.5e-3 kg m^2", "--json")
    assert done.exit_code == 0, done.stderr
    document = json.loads(done.stdout)
    assert document["best model"] == "coulomb" and document["criterion"] == "BIC"
    fit = document["models"]["coulomb"]
    estimate, error = fit["parameters"]["M_c [N m]"], fit["stderr"]["M_c [N m]"]
    assert abs(estimate - COULOMB) < 4 * error and estimate == pytest.approx(COULOMB, rel=0.02)


def test_spindown_table_surface_speed_long_layout_and_plot(tmp_path):
    """FPM speeds need --radius; a long table names runs by --run-column; the text names the better model; --plot writes a PNG.

    M_c/J is the same as from rad/s data (the unit conversion omega = v / R is exact): 2 %.
    """
    wide = coulomb_runs()
    rows = []
    for label in ("run 1", "run 2"):
        surface = wide[f"{label} [rad/s]"] * RADIUS / FPM
        rows.append(pd.DataFrame({"t [s]": wide["time [s]"], "speed": surface, "run": label}))
    csv = tmp_path / "long.csv"
    pd.concat(rows).to_csv(csv, index=False)
    figure = tmp_path / "figures" / "spindown.png"
    done = invoke("spindown", csv, "--time-column", "t [s]", "--speed-column", "speed", "--speed-unit", "fpm",
                  "--radius", "1.5 in", "--run-column", "run", "--plot", figure)
    assert done.exit_code == 0, done.stderr
    assert "better model by BIC" in done.stdout and "coulomb" in done.stdout
    assert "M_c/J [rad/s^2]" in done.stdout  # units survive the terminal markup
    assert figure.read_bytes()[:4] == b"\x89PNG"
    as_json = invoke("spindown", csv, "--time-column", "t [s]", "--speed-column", "speed", "--speed-unit", "fpm",
                     "--radius", "1.5 in", "--run-column", "run", "--json")
    ratio = json.loads(as_json.stdout)["models"]["coulomb"]["parameters"]["M_c/J [rad/s^2]"]
    assert ratio == pytest.approx(COULOMB / INERTIA, rel=0.02)


def test_spindown_bad_input(tmp_path):
    """Each bad input ends in one red error line: surface speed without radius, a text cell, an empty or missing file."""
    csv = tmp_path / "spin.csv"
    table = coulomb_runs()
    table.to_csv(csv, index=False)
    assert_one_error_line(invoke("spindown", csv, "--time-column", "time [s]", "--speed-column", "run 1 [rad/s]",
                                 "--speed-unit", "fpm"), "radius")
    assert_one_error_line(invoke("spindown", csv, "--time-column", "time", "--speed-column", "run 1 [rad/s]"),
                          "did you mean 'time [s]'")
    assert_one_error_line(invoke("spindown", csv, "--time-column", "time [s]", "--speed-column", "run 1 [rad/s]",
                                 "--inertia", "2 kg"), "--inertia")
    text = table.astype(object)
    text.loc[4, "run 1 [rad/s]"] = "n/a?"
    text.to_csv(tmp_path / "text.csv", index=False)
    assert_one_error_line(invoke("spindown", tmp_path / "text.csv", "--time-column", "time [s]",
                                 "--speed-column", "run 1 [rad/s]"), "row 5")
    (tmp_path / "empty.csv").write_text("")
    assert_one_error_line(invoke("spindown", tmp_path / "empty.csv", "--time-column", "t", "--speed-column", "v"),
                          "empty")
    assert_one_error_line(invoke("spindown", tmp_path / "none.csv", "--time-column", "t", "--speed-column", "v"),
                          "no such file")


# -- cof ------------------------------------------------------------------------------

def capstan_table(mu: float = 0.24) -> pd.DataFrame:
    """Exact readings T2 = T1 e^{mu theta} at 90, 180 and 270 deg with a 1 lbf hanging weight."""
    wraps = np.array([90.0, 180.0, 270.0])
    return pd.DataFrame({"T2 [lbf]": np.exp(mu * np.radians(wraps)), "T1 [lbf]": 1.0, "wrap [deg]": wraps})


def test_cof_json_from_a_wrap_column(tmp_path):
    """Exact capstan readings give mu = ln(T2/T1)/theta exactly (round-off, 1e-12); unit from the column name."""
    csv = tmp_path / "cof.csv"
    capstan_table().to_csv(csv, index=False, float_format="%.17g")
    done = invoke("cof", csv, "--tight-column", "T2 [lbf]", "--slack-column", "T1 [lbf]",
                  "--wrap-column", "wrap [deg]", "--json")
    assert done.exit_code == 0, done.stderr
    document = json.loads(done.stdout)
    assert document["mean mu"] == pytest.approx(0.24, rel=1e-12)
    assert document["fitted mu"] == pytest.approx(0.24, rel=1e-12)
    assert [r["wrap [rad]"] for r in document["readings"]] == pytest.approx(np.radians([90, 180, 270]), rel=1e-15)


def test_cof_one_wrap_for_all_readings(tmp_path):
    """--wrap '180 deg' applies to every reading: 0.12 from T2/T1 = e^{0.12 pi} (1e-12); the text shows mu."""
    csv = tmp_path / "cleaned.csv"
    pd.DataFrame({"tight": [math.exp(0.12 * math.pi)] * 2, "slack": [1.0, 1.0]}).to_csv(
        csv, index=False, float_format="%.17g")
    done = invoke("cof", csv, "--tight-column", "tight", "--slack-column", "slack", "--wrap", "180 deg")
    assert done.exit_code == 0, done.stderr
    assert "mean mu = 0.12" in done.stdout and "wrap [deg]" in done.stdout
    as_json = json.loads(invoke("cof", csv, "--tight-column", "tight", "--slack-column", "slack", "--wrap",
                                "180 deg", "--json").stdout)
    assert as_json["mean mu"] == pytest.approx(0.12, rel=1e-12)


def test_cof_bad_input(tmp_path):
    """No wrap, both wraps, swapped sides and a wrong unit: one red error line each."""
    csv = tmp_path / "cof.csv"
    capstan_table().to_csv(csv, index=False)
    base = ("cof", csv, "--tight-column", "T2 [lbf]", "--slack-column", "T1 [lbf]")
    assert_one_error_line(invoke(*base), "give the wrap angle")
    assert_one_error_line(invoke(*base, "--wrap", "90 deg", "--wrap-column", "wrap [deg]"), "exactly one")
    assert_one_error_line(invoke("cof", csv, "--tight-column", "T1 [lbf]", "--slack-column", "T2 [lbf]",
                                 "--wrap-column", "wrap [deg]"), "swapped")
    assert_one_error_line(invoke(*base, "--wrap", "3 lbf"), "--wrap")


# -- two-column files need no column flags ---------------------------------------------

def test_spindown_two_column_file_without_column_flags(tmp_path):
    """A two-column file with unit headers is time then speed: the fit equals the one with
    the columns named (same numbers exactly: the same data reach the same fit)."""
    csv = tmp_path / "spin.csv"
    coulomb_runs()[["time [s]", "run 1 [rad/s]"]].to_csv(csv, index=False)
    bare = invoke("spindown", csv, "--inertia", "3.5e-3 kg m^2", "--json")
    named = invoke("spindown", csv, "--time-column", "time [s]", "--speed-column", "run 1 [rad/s]",
                   "--inertia", "3.5e-3 kg m^2", "--json")
    assert bare.exit_code == 0, bare.stderr
    assert json.loads(bare.stdout)["models"] == json.loads(named.stdout)["models"]
    three = tmp_path / "three.csv"
    coulomb_runs().to_csv(three, index=False)
    assert_one_error_line(invoke("spindown", three), "has 3 columns")


def test_cof_two_tension_columns_without_column_flags(tmp_path):
    """The tight side is the column larger in every reading (T2 = T1 e^{mu theta} > T1):
    mu = 0.24 back to round-off whichever order the columns come in."""
    for order in (["T2 [lbf]", "T1 [lbf]", "wrap [deg]"], ["T1 [lbf]", "wrap [deg]", "T2 [lbf]"]):
        csv = tmp_path / "cof.csv"
        capstan_table()[order].to_csv(csv, index=False, float_format="%.17g")
        done = invoke("cof", csv, "--wrap-column", "wrap [deg]", "--json")
        assert done.exit_code == 0, done.stderr
        assert json.loads(done.stdout)["mean mu"] == pytest.approx(0.24, rel=1e-12)
    mixed = tmp_path / "mixed.csv"
    pd.DataFrame({"a": [2.0, 1.0], "b": [1.0, 2.0]}).to_csv(mixed, index=False)
    assert_one_error_line(invoke("cof", mixed, "--wrap", "180 deg"), "tight side is not clear")
    assert_one_error_line(invoke("cof", mixed, "--tight-column", "a", "--wrap", "180 deg"), "or neither")
