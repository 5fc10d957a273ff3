"""Calibration (webline.experiments.calibrate): fitting line parameters to interval-censored
slip thresholds and to speed traces, and the EWL's rusty-roller fit (physics-notes 6)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import WEB, ideal_control, ideal_roller
from webline import BandBrake, Bearing, Idler, Line, LineDefinitionError, Scenario, Span, SpeedProfile
from webline.cli import app
from webline.examples.ewl import ewl_startup_scenario
from webline.experiments import calibrate as C
from webline.experiments import parasitic as P
from webline.units import FPM, LBF


def test_recovers_known_cloth_and_roughness_from_synthetic_thresholds():
    """Thresholds computed with known mu_c = 0.45 and Rq = 1.6 um, given as narrow
    intervals (+/- 0.2 % around each), are fitted back from other start values: within
    1 % (the intervals' width maps to about that much parameter freedom), the truth lies
    inside the feasible brackets, and the Jacobian scale is of the brackets' size
    (within a factor of 10: a scale, not a confidence level)."""
    scenario = ewl_startup_scenario()
    truth = {"idler 9.band_brake.cof": 0.45, "idler 9.roughness": 1.6e-6}
    line = C.ewl_calibration_line()
    steady = P.steady_thresholds(C.apply(line, truth), "idler 9", 400 * FPM, scenario=scenario)
    observations = [C.ThresholdObservation("slip", "idler 9", 0.998 * steady.slip_weight, 1.002 * steady.slip_weight),
                    C.ThresholdObservation("stop", "idler 9", 0.998 * steady.stop_weight, 1.002 * steady.stop_weight)]
    result = C.calibrate(line, scenario, C.EWL_FIT, observations)
    for path, value in truth.items():
        assert result.parameters[path] == pytest.approx(value, rel=1e-2)
        low, high = result.brackets[path]
        assert low <= value <= high
        assert 0.1 < result.stderr[path] / (high - low) < 10
    assert all(t["inside"] for t in result.thresholds)


def _coasting_line(cloth_cof):
    """Ideal rollers at 2 m/s, an idler under a heavy cloth: it slips and slows (stick/slip)."""
    brake = BandBrake(weight=20.0, wrap=math.pi / 2, cof=cloth_cof, start=0.05)
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 9", radius=0.0381, inertia=3.5e-3, wrap=math.pi / 2, cof=0.24,
              bearing=Bearing(viscous=1e-5, coulomb=0.01), band_brake=brake),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])


def test_recovers_the_cloth_cof_from_a_noisy_speed_trace():
    """A synthetic idler speed trace (true mu_c = 0.9, Gaussian noise 0.01 m/s, seed 1),
    fitted from mu_c = 0.6 by full simulations: the fit lies within 4 standard errors of
    the truth and the standard error is that of least squares (chi2 / dof near 1, within
    0.6 to 1.5 for 60 samples).

    Why these bounds: with 59 degrees of freedom chi2 / dof has a standard deviation of
    sqrt(2 / 59) = 0.18, so 0.6 to 1.5 is about -2.2 to +2.7 of them; 4 standard errors
    leave room for the finite-difference Jacobian (step 2 % of the bound range) of a
    fixed-step simulation. The noise has a fixed seed, so the test is deterministic."""
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0), (1.0, 2.0)]), duration=0.6, control=ideal_control(),
                        initial_tension=90.0, dt=1e-4, output_interval=1e-3)
    from webline import simulate

    truth = _coasting_line(0.9)
    run = simulate(truth, P.experiment_scenario(scenario, "idler 9", "stick_slip", line=truth, dt=1e-4))
    times = np.linspace(0.06, 0.6, 60)
    clean = np.interp(times, run.time, run.speed("idler 9"))
    assert clean.min() < 1.5  # it slips and slows: the trace carries the cloth's drag
    noisy = clean + np.random.default_rng(1).normal(0.0, 0.01, times.size)
    trace = C.TraceObservation("idler 9", times, noisy, sigma=0.01)
    result = C.calibrate(_coasting_line(0.6), scenario, [C.FitParameter("idler 9.band_brake.cof", 0.6, 0.3, 1.5)],
                         [trace], method="simulate", dt=1e-4)
    fitted, stderr = result.parameters["idler 9.band_brake.cof"], result.stderr["idler 9.band_brake.cof"]
    assert abs(fitted - 0.9) < 4 * stderr
    assert 0.6 < result.chi2 / result.dof < 1.5


def test_ewl_rusty_fit_is_exact_and_the_cleaned_prediction_falls_short():
    """Two interval thresholds, two parameters: an exact fit (chi2 ~ 0). The cleaned roller
    (COF 0.12) is then predicted with the cloth unchanged: a capstan model makes the
    rusty/cleaned slip-onset ratio at least (e^{0.24 theta} - 1)/(e^{0.12 theta} - 1) > 2,
    so the prediction falls below the paper's 1.419 lbf (the paper's ratio is 1.58); the
    errors are what docs/validation.md reports (to 0.005 lbf, half a unit in the last
    digit of the reported 0.860 and 1.082 lbf).

    The experiment's defaults (:data:`CLOTH_DEFAULTS`) are this fit rounded for the docs
    (0.5016, 1.39 um: up to 0.4 % from rounding alone), hence 0.5 %."""
    calibration, predictions = C.calibrate_ewl(brackets=False)
    assert calibration.chi2 < 1e-12
    slip, stop = predictions
    rusty_slip = calibration.thresholds[0]["predicted"]
    assert rusty_slip / slip["value"] > 2.0
    assert slip["value"] < 1.419 * LBF and stop["value"] < 1.568 * LBF
    assert slip["value"] / LBF == pytest.approx(0.860, abs=5e-3)
    assert stop["value"] / LBF == pytest.approx(1.082, abs=5e-3)
    # the experiment's defaults are this calibration (to 0.5 %)
    assert calibration.parameters["idler 9.band_brake.cof"] == pytest.approx(P.default("cloth cof"), rel=5e-3)
    assert calibration.parameters["idler 9.roughness"] == pytest.approx(P.default("roller roughness"), rel=5e-3)


def test_parameter_paths_set_nested_fields_and_explain_mistakes():
    """A path sets a nested field on a copy; an unknown field names the close match."""
    line = C.ewl_calibration_line()
    changed = C.set_parameter(line, "idler 9.bearing.coulomb", 0.05)
    assert changed.element("idler 9").bearing.coulomb == 0.05 and line.element("idler 9").bearing.coulomb == 0.01
    assert C.get_parameter(changed, "idler 9.band_brake.wrap") == pytest.approx(math.pi)
    with pytest.raises(LineDefinitionError, match="did you mean 'roughness'"):
        C.set_parameter(line, "idler 9.roughnes", 1e-6)
    with pytest.raises(LineDefinitionError):
        C.ThresholdObservation("slip", "idler 9", 2.0, 1.0)


def test_calibrate_command_json_with_prediction():
    """`webline calibrate ... --json` prints only JSON: the fitted parameters with brackets,
    the thresholds inside their intervals, and the prediction with its error (tolerances
    as in the EWL fit above: the defaults and the documented 0.860 lbf are rounded)."""
    result = CliRunner().invoke(app, [
        "calibrate", "examples/ewl/startup.toml", "--cof", "0.24",
        "--fit", "idler 9.band_brake.cof=0.4:0.05:1.5", "--fit", "idler 9.roughness=1 um:0.3 um:6 um",
        "--slip-between", "1.745 lbf:2.245 lbf", "--stop-between", "2.245 lbf:2.569 lbf",
        "--predict", "idler 9.cof=0.12", "--observed-slip", "1.419 lbf", "--observed-stop", "1.568 lbf", "--json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["parameters"]["idler 9.band_brake.cof"] == pytest.approx(P.default("cloth cof"), rel=5e-3)
    assert all(t["inside"] for t in document["thresholds"])
    slip = document["prediction"]["thresholds"][0]
    assert slip["relative error"] == pytest.approx(0.860 / 1.419 - 1, abs=5e-3)


def test_calibrate_command_needs_observations_and_valid_fit_syntax():
    """No observation, or a --fit without bounds: one error line, exit status 1."""
    runner = CliRunner()
    none = runner.invoke(app, ["calibrate", "examples/ewl/startup.toml", "--fit", "idler 9.roughness=1 um:0.3 um:6 um"])
    assert none.exit_code == 1 and "--slip-between" in none.output
    bad = runner.invoke(app, ["calibrate", "examples/ewl/startup.toml", "--fit", "idler 9.roughness=1 um",
                              "--slip-between", "1 lbf:2 lbf"])
    assert bad.exit_code == 1 and "INITIAL:LOWER:UPPER" in bad.output
