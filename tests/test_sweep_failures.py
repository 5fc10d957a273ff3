"""A scenario that fails is recorded as failed, with the message its single run gives;
the other scenarios of its batch finish."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from sweep_cases import SWEEP, edit, write_sweep
from webline import SimulationError, simulate
from webline.cli import app
from webline.sweep import load_results

# A braking torque on idler 9 under adhesion: -200 N m needs 5000 N more in span 9 than
# in span 8: span 8 goes slack at once (the run stops with the engine's message).
FAILING = edit(SWEEP, '"idler 9.band_brake" = { weight = "0 lbf", wrap = "180 deg", cof = 0.3 }',
               '"scenario.slip_model" = "none"')
FAILING = edit(FAILING, '"scenario.slip_model" = "stick_slip"\n', '')
FAILING = edit(FAILING, 'name = "idler 9.band_brake.weight"\nvalues = ["0 lbf", "3.4 lbf"]',
               'name = "disturbance[1].torque"\nvalues = ["0 N m", "-200 N m"]')
FAILING = FAILING.replace("[keep]", '[[disturbance]]\nelement = "idler 9"\ntorque = "0 N m"\nstart = "1.5 s"\n\n[keep]')


@pytest.mark.parametrize("workers", ["0", "1"])
def test_a_diverging_scenario_is_recorded_failed_with_its_message(tmp_path, workers):
    sweep = write_sweep(tmp_path, FAILING)
    folder = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(sweep), "-o", str(folder), "--workers", workers])
    assert result.exit_code == 0, result.output
    assert "4 failed scenarios" in result.output
    frame = load_results(folder)
    assert sorted(frame["scenario"]) == list(range(8))
    failed = frame[frame["status"] == "failed"]
    assert set(failed["disturbance[1].torque [N m]"]) == {-200.0}
    assert (frame.loc[frame["status"] == "finished", "disturbance[1].torque [N m]"] == 0.0).all()
    from webline.sweep.spec import read_sweep

    plan = read_sweep(sweep)
    for _, row in failed.iterrows():
        with pytest.raises(SimulationError) as error:
            simulate(*plan.build(int(row["scenario"])))
        assert row["message"] == str(error.value)
        assert row["message"].startswith("simulation stopped at t = 1.5")  # right after the torque starts
        assert row["end time [s]"] == pytest.approx(error.value.time)


def test_an_invalid_sampled_scenario_is_recorded_failed(tmp_path):
    """Random draws are not checked in advance: a negative COF fails that scenario only."""
    text = edit(SWEEP, 'values = [0.10, 0.30]', 'normal = { mean = 0.05, std = 0.1 }')
    text = edit(text, "chunk_size = 3", "chunk_size = 3\nsamples = 6\nseed = 3")
    sweep = write_sweep(tmp_path, text)
    folder = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(sweep), "-o", str(folder), "--workers", "0"])
    assert result.exit_code == 0, result.output
    frame = load_results(folder)
    bad = frame["idler 9.cof [-]"] < 0
    assert bad.any() and (~bad).any()
    assert (frame.loc[bad, "status"] == "failed").all()
    assert frame.loc[bad, "message"].str.contains("invalid scenario").all()
    assert frame.loc[bad, "message"].str.contains("cof").all()
    assert (frame.loc[~bad, "status"] == "finished").all()
