"""The paper's parasitic-torque experiment on the EWL (physics-notes 6; paper Figures 9 to 15).

One sweep of the paper's hanging weights (0, 1.745, 2.245, 2.569, 3.379 lbf) through the
full 0 to 400 FPM start-up for the stick/slip model is shared by the tests (5 runs at
the engine's default 2 ms step, about 1 s), with the cloth and idler 9's roughness at
their calibrated defaults. Whitworth and SFDR runs that slip take the accuracy-limited
step (physics-notes 8, about 1.3e6 sub-steps for the EWL's 120 s): their test is slow.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from webline.cli import app
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.experiments import parasitic as P
from webline.units import FPM, LBF


@pytest.fixture(scope="module")
def sweep():
    return P.parasitic_sweep(ewl_line(), ewl_startup_scenario(), models=("stick_slip",))


def runs_of(sweep, model):
    return {round(r.weight / LBF, 3): r for r in sweep.runs if r.model == model}


def test_stick_slip_no_slip_at_low_weights_quasi_steady_slip_then_stop(sweep):
    """Paper Figure 9: no slip up to 1.745 lbf; slip at 2.245 lbf with a quasi-steady speed
    below the line's (the idler slows until the thinner air film at the lower mean speed
    restores traction, physics-notes 4); at 2.569 and 3.379 lbf the idler stops.

    The slipping run's window, 100 to 390 FPM: at least 10 FPM below the line (a real
    speed loss, 25 times the 0.4 FPM the adhering runs are held to) and well clear of a stop; the paper
    reports a quasi-steady speed below the line's, not its value."""
    runs = runs_of(sweep, "stick_slip")
    for weight in (0.0, 1.745):
        assert not runs[weight].slipped and not runs[weight].stopped
        # adhering: within 0.1 % of 400 FPM (the span strains differ by a few 1e-4)
        assert runs[weight].quasi_steady_speed == pytest.approx(400 * FPM, rel=1e-3)
    slipping = runs[2.245]
    assert slipping.slipped and not slipping.stopped
    assert 100 * FPM < slipping.quasi_steady_speed < 390 * FPM
    for weight in (2.569, 3.379):
        assert runs[weight].stopped
        assert runs[weight].quasi_steady_speed == 0.0  # the cloth holds a stopped idler exactly


@pytest.mark.slow
@pytest.mark.parametrize("model", ["whitworth", "sfdr"])
def test_whitworth_and_sfdr_converge_and_stop_idler_9_at_the_heaviest_weight(model, monkeypatch):
    """At 3.379 lbf the cloth's drag exceeds the dry capacity R t_8 (e^{mu theta} - 1) (the
    models' slip onset, :func:`steady_thresholds`, lies below it), and in slip neither
    model's torque can exceed that capacity (Whitworth's dt -> 0 limit is the stick/slip
    torque R (t_out - t_in) at mu_k = mu_s, physics-notes 8; SFDR's mu F_n R is smaller
    still): converged, idler 9 must run down and stop, as the real one did.

    Convergence (the issue's criterion): idler 9's final speed at the engine's step and at
    half of it (the accuracy fractions halved) agree within 1 % of the line speed (both
    are 0 here: the cloth holds the stopped idler exactly). At fixed steps of 2 and 1 ms
    (the step the paper's kind of run takes) these runs ended at 371 and 342 FPM
    (Whitworth) and 192 FPM (SFDR): the step artefact this test guards against."""
    from webline import stability

    line, scenario = ewl_line(), ewl_startup_scenario()
    braked = P.with_band_brake(line, "idler 9", 0.0)
    onset = P.steady_thresholds(braked, "idler 9", 400 * FPM, model=model, scenario=scenario).slip_weight
    assert onset < 3.379 * LBF
    finals = []
    for halve in (False, True):
        if halve:
            monkeypatch.setattr(stability, "ACCURACY_TENSION_FRACTION", stability.ACCURACY_TENSION_FRACTION / 2)
            monkeypatch.setattr(stability, "HELD_TENSION_FRACTION", stability.HELD_TENSION_FRACTION / 2)
        result, run, _ = P.run_once(line, scenario, "idler 9", model, 3.379 * LBF)
        assert result.statistics.step_limit == "accuracy"
        assert run.slipped and run.stopped
        finals.append(result.speed("idler 9")[-1])
    assert abs(finals[0] - finals[1]) <= 0.01 * 400 * FPM
    assert finals[0] <= P.STOPPED_SPEED


def test_meter_reads_weight_times_cloth_capstan_while_turning(sweep):
    """While idler 9 turns the meter reads W e^{mu_c theta_c} (band brake, physics-notes 6):
    1e-12 relative (the same product, the hold's mean of a constant)."""
    capstan = math.exp(P.default("cloth cof") * P.default("cloth wrap"))
    for run in sweep.runs:
        if not run.stopped and run.weight > 0:
            assert run.meter == pytest.approx(run.weight * capstan, rel=1e-12)


def test_steady_balance_matches_the_full_simulation():
    """The steady capstan balance (what the calibration iterates on) against bisection on
    full start-ups, with air entrainment at the calibrated roughness (slip then starts
    near top speed, where the balance is taken): the slip and stop weights agree within
    0.3 % (the balance ignores the small tension and speed transients of the run), and
    the quasi-steady speed at 2.245 lbf within 2 FPM.

    Measured: 0.08 % (slip), 0.005 % (stop), 0.4 FPM. The 0.3 % covers that plus the
    bisection's bracket, 0.004 lbf wide (its midpoint within 0.1 % of the threshold at
    2 lbf); 2 FPM covers a step-size change of the quasi-steady mean."""
    line = ewl_line()
    scenario = ewl_startup_scenario()
    braked = P.with_band_brake(line, "idler 9", 0.0, roughness=P.default("roller roughness"))
    steady = P.steady_thresholds(braked, "idler 9", 400 * FPM, scenario=scenario)
    for event, predicted in (("slip", steady.slip_weight), ("stop", steady.stop_weight)):
        low, high = P.simulated_threshold(braked, scenario, "idler 9", event, low=1.5 * LBF, high=3.0 * LBF,
                                          tolerance=0.004 * LBF)
        assert predicted == pytest.approx(0.5 * (low + high), rel=3e-3), event
    _, run, _ = P.run_once(braked, scenario, "idler 9", "stick_slip", 2.245 * LBF)
    speed = P.steady_slip_speed(braked, "idler 9", 400 * FPM, 2.245 * LBF, scenario=scenario)
    assert run.quasi_steady_speed == pytest.approx(speed, abs=2 * FPM)


def test_whitworth_onset_is_the_dry_capstan_limit():
    """Whitworth and SFDR slip (criterion {13}, dry mu) when the cloth's drag plus the
    bearing reaches R t_8 (e^{mu theta} - 1): W = (R t_8 (e^{mu theta} - 1) - M_c - B omega)
    / (R (e^{mu_c theta_c} - 1)), computed here by hand (1e-9: one root solve)."""
    braked = P.with_band_brake(ewl_line(), "idler 9", 0.0)
    idler = braked.element("idler 9")
    scenario = ewl_startup_scenario()
    t8 = P.slack_side_tension(braked, "idler 9", 400 * FPM, scenario)
    omega = 400 * FPM / idler.radius
    torque = idler.radius * t8 * (math.exp(idler.cof * idler.wrap) - 1) - idler.bearing.coulomb - idler.bearing.viscous * omega
    expected = torque / (idler.radius * (idler.band_brake.capstan - 1))
    found = P.steady_thresholds(braked, "idler 9", 400 * FPM, model="whitworth", scenario=scenario)
    assert found.slip_weight == pytest.approx(expected, rel=1e-9)
    assert found.stop_weight is None


def test_experiment_parasitic_command_json_and_files(tmp_path):
    """`webline experiment parasitic FILE --json -o DIR` prints only JSON (runs and
    thresholds) and writes one plot per model, the table and the traces. A fixed
    --dt keeps the slipping SFDR run short (its converged step is the slow test above);
    it is above SFDR's accuracy limit, so the command warns, on stderr only."""
    result = CliRunner().invoke(app, ["experiment", "parasitic", "examples/ewl/startup.toml", "--weights",
                                      "0, 2.245, 2.569 lbf", "--models", "sfdr,stick_slip", "--json",
                                      "--dt", "2 ms", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert [r["weight [lbf]"] for r in document["runs"]] == pytest.approx([0, 2.245, 2.569] * 2)
    assert document["thresholds"]["stick_slip"]["stop between [lbf]"] == pytest.approx([2.245, 2.569])
    for name in ("parasitic_sfdr.png", "parasitic_stick_slip.png", "parasitic_table.csv", "parasitic_traces.csv"):
        assert (tmp_path / name).stat().st_size > 0
    # one readable line per distinct warning, not Python's "file:line: StepAccuracyWarning:" form
    warned = [line for line in result.stderr.splitlines() if line.startswith("warning: scenario dt = 0.002 s")]
    assert len(warned) == 1 and "StepAccuracyWarning" not in result.stderr, result.stderr


def test_experiment_parasitic_command_rejects_bad_input():
    """Mixed units in --weights and an unknown slip model each end in one error line."""
    runner = CliRunner()
    mixed = runner.invoke(app, ["experiment", "parasitic", "examples/ewl/startup.toml", "--weights", "1 lbf, 2 N"])
    assert mixed.exit_code == 1 and "one unit" in mixed.output
    unknown = runner.invoke(app, ["experiment", "parasitic", "examples/ewl/startup.toml", "--weights", "1 lbf",
                                  "--models", "whitwort"])
    assert unknown.exit_code == 1 and "whitworth" in unknown.output
