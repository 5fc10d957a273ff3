"""Spin-down analysis: bearing friction recovered from synthetic coast-down traces.

The synthetic roller is the EWL idler (physics-notes 6 and the core tests): radius
1.5 in = 0.0381 m, inertia J = 3.5e-3 kg m^2, four runs released at 300, 350, 400 and
450 FPM (the paper's Figure 12 used four runs per case at different initial speeds),
sampled at 20 Hz like a wheel encoder, with Gaussian speed noise of 0.2 rad/s (about
0.4 % of the initial speed). The traces are generated here from the closed forms of
physics-notes 5, independently of the module's own model code.

Tolerances: least squares on N ~ 1000 samples with white noise gives an unbiased
estimate whose scatter is the reported standard error (SE), so each parameter is
asserted within 4 SE (a 4-sigma event has probability 6e-5), and also within a few
per cent, so that a wrong SE cannot hide a wrong estimate.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from webline.errors import LineDefinitionError
from webline.experiments import (
    SpinDownTrace,
    fit_spindown,
    fit_spindown_table,
    plot_spindown,
    read_spindown_traces,
)

RADIUS = 0.0381  # m, 1.5 in
INERTIA = 3.5e-3  # kg m^2
FPM = 0.00508  # m/s, exact
START_SPEEDS_FPM = (300.0, 350.0, 400.0, 450.0)
SAMPLE_RATE = 20.0  # Hz
NOISE = 0.2  # rad/s

# True bearing friction of each synthetic case (B [N m s/rad], M_c [N m]).
COULOMB_ONLY = (0.0, 0.015)  # M_c/J = 4.29 rad/s^2: stops after 9 to 14 s
VISCOUS_ONLY = (3.5e-4, 0.0)  # B/J = 0.1 1/s: time constant 10 s
BOTH = (2.1e-4, 8.75e-3)  # B/J = 0.06 1/s, M_c/J = 2.5 rad/s^2


def coast_down(t, omega0, viscous, coulomb):
    """Closed-form coast-down speed [rad/s] (physics-notes 5), zero after the stop."""
    rate, deceleration = viscous / INERTIA, coulomb / INERTIA
    if rate == 0:
        omega = omega0 - deceleration * t
    elif deceleration == 0:
        omega = omega0 * np.exp(-rate * t)
    else:
        offset = deceleration / rate  # M_c / B
        omega = (omega0 + offset) * np.exp(-rate * t) - offset
    return np.maximum(omega, 0.0)


def synthetic_runs(friction, seed, duration=16.0, noise=NOISE):
    """Four noisy runs in rad/s; an encoder at rest reads 0, so the noise is cut at 0."""
    rng = np.random.default_rng(seed)
    traces = []
    for k, start_fpm in enumerate(START_SPEEDS_FPM):
        t = np.arange(0.0, duration, 1.0 / SAMPLE_RATE)
        omega = coast_down(t, start_fpm * FPM / RADIUS, *friction)
        measured = np.maximum(omega + rng.normal(0.0, noise, t.size), 0.0)
        traces.append(SpinDownTrace.from_arrays(t, measured, speed_unit="rad/s", label=f"run {k + 1}"))
    return traces


def assert_recovered(estimate, error, truth, rel):
    assert abs(estimate - truth) <= 4 * error, (estimate, error, truth)
    assert abs(estimate - truth) <= rel * truth, (estimate, truth)


# -- recovery and model choice ----------------------------------------------------------
@pytest.mark.parametrize("seed", range(5))
def test_coulomb_bearing_is_recovered_and_chosen(seed):
    """Constant friction torque gives a straight coast-down line stopping at J omega0/M_c.

    M_c is recovered within 4 SE and 1 % (expected SE about 0.05 %: ~1000 samples
    with 0.2 rad/s noise over 10 s lines), each stop time within 1 %, and BIC picks
    Coulomb: the combined model's extra B/J gains less than ln N by chance.
    """
    result = fit_spindown(synthetic_runs(COULOMB_ONLY, seed), inertia=INERTIA)
    fit = result.models["coulomb"]
    assert result.best_model == "coulomb"
    assert_recovered(fit.parameters["M_c [N m]"], fit.stderr["M_c [N m]"], COULOMB_ONLY[1], 0.01)
    for omega0, stop in zip(fit.initial_speeds, fit.stop_times):
        assert stop == pytest.approx(INERTIA * omega0 / COULOMB_ONLY[1], rel=0.01)
    combined = result.models["combined"]
    assert combined.parameters["B/J [1/s]"] <= 4 * combined.stderr["B/J [1/s]"] + 1e-12


@pytest.mark.parametrize("seed", range(5))
def test_viscous_bearing_is_recovered_and_chosen(seed):
    """Friction torque proportional to speed gives an exponential decay, omega0 e^{-(B/J) t} (paper {19}).

    B is recovered within 4 SE and 1 % (expected SE about 0.05 %), and BIC picks viscous.
    """
    result = fit_spindown(synthetic_runs(VISCOUS_ONLY, seed, duration=12.0), inertia=INERTIA)
    fit = result.models["viscous"]
    assert result.best_model == "viscous"
    assert_recovered(fit.parameters["B [N m s/rad]"], fit.stderr["B [N m s/rad]"], VISCOUS_ONLY[0], 0.01)
    assert all(math.isinf(t) for t in fit.stop_times)  # an exponential never reaches zero


@pytest.mark.parametrize("seed", range(5))
def test_combined_bearing_is_recovered_and_chosen(seed):
    """Coulomb plus viscous friction: omega = (omega0 + M_c/B) e^{-Bt/J} - M_c/B (physics-notes 5).

    The two terms are correlated (both slow the roller), so their SEs are larger
    (about 0.3 % for B, 0.3 % for M_c here); asserted within 4 SE and 3 %. Both
    single-term models leave curvature in the residuals, so BIC picks combined, and
    the stop time matches t_s = (J/B) ln(1 + B omega0 / M_c) within 1 %.
    """
    result = fit_spindown(synthetic_runs(BOTH, seed), inertia=INERTIA)
    fit = result.models["combined"]
    assert result.best_model == "combined"
    assert_recovered(fit.parameters["B [N m s/rad]"], fit.stderr["B [N m s/rad]"], BOTH[0], 0.03)
    assert_recovered(fit.parameters["M_c [N m]"], fit.stderr["M_c [N m]"], BOTH[1], 0.03)
    viscous, coulomb = BOTH
    for omega0, stop in zip(fit.initial_speeds, fit.stop_times):
        expected = INERTIA / viscous * math.log1p(viscous * omega0 / coulomb)
        assert stop == pytest.approx(expected, rel=0.01)


def test_reported_standard_error_matches_least_squares_theory():
    """For straight lines with their own intercepts and one shared slope, Var(slope) = sigma^2 / sum (t - tbar)^2.

    The reported SE of M_c/J must match that formula with the true noise 0.2 rad/s
    to within 10 %: the fitted residual rms estimates sigma with relative scatter
    1/sqrt(2N) ~ 2 %, and the truncation at the stop drops a few samples per run.
    """
    result = fit_spindown(synthetic_runs(COULOMB_ONLY, seed=11), inertia=INERTIA)
    spread = sum(float(np.sum((run.time - run.time.mean()) ** 2)) for run in result.runs)
    expected = NOISE / math.sqrt(spread)
    assert result.models["coulomb"].stderr["M_c/J [rad/s^2]"] == pytest.approx(expected, rel=0.10)
    assert result.models["coulomb"].residual_rms == pytest.approx(NOISE, rel=0.10)


def test_each_run_keeps_its_own_initial_speed():
    """Runs released at different speeds share the bearing but not omega0.

    Each fitted omega0 is within 4 SE of its release speed (SE ~0.01 rad/s, i.e.
    the noise over the square root of a run's samples, inflated by the shared slope).
    """
    fit = fit_spindown(synthetic_runs(COULOMB_ONLY, seed=3), inertia=INERTIA).models["coulomb"]
    for start_fpm, omega0, error in zip(START_SPEEDS_FPM, fit.initial_speeds, fit.initial_speed_stderr):
        assert abs(omega0 - start_fpm * FPM / RADIUS) <= 4 * error


def test_without_inertia_only_ratios_are_reported():
    """A spin-down test measures friction per unit inertia: without J only B/J and M_c/J exist.

    Exact equality with the fit given J (J only rescales the reported values).
    """
    runs = synthetic_runs(BOTH, seed=0)
    ratios = fit_spindown(runs).models["combined"]
    physical = fit_spindown(runs, inertia=INERTIA).models["combined"]
    assert set(ratios.parameters) == {"B/J [1/s]", "M_c/J [rad/s^2]"}
    assert ratios.viscous_coefficient is None and ratios.coulomb_torque is None
    assert physical.parameters["M_c [N m]"] == pytest.approx(ratios.parameters["M_c/J [rad/s^2]"] * INERTIA,
                                                             rel=1e-12)
    assert physical.coulomb_torque == pytest.approx(physical.parameters["M_c [N m]"], rel=1e-12)


def test_aic_can_be_chosen_and_is_named():
    """The criterion is stated in the result; on clear combined data AIC agrees with BIC."""
    result = fit_spindown(synthetic_runs(BOTH, seed=1), criterion="AIC")
    assert result.criterion == "AIC" and result.best_model == "combined"
    fit = result.best
    assert fit.aic - fit.bic == pytest.approx(fit.n_parameters * (2 - math.log(fit.n_points)))


# -- stop truncation -----------------------------------------------------------------------
def test_samples_after_the_stop_are_dropped():
    """A stopped roller carries no friction information: the rest samples are cut.

    Exact data (no noise) of a Coulomb run stopping at J omega0 / M_c = 12.4 s,
    recorded for 16 s: every sample at 0 is dropped, none before the stop, and the
    fit is then exact (1e-9 relative).
    """
    t = np.arange(0.0, 16.0, 0.05)
    omega = coast_down(t, 400 * FPM / RADIUS, *COULOMB_ONLY)
    result = fit_spindown(SpinDownTrace.from_arrays(t, omega, speed_unit="rad/s"), inertia=INERTIA)
    assert result.dropped_points[0] == int(np.sum(omega <= 0.01 * omega.max()))
    assert result.runs[0].angular_speed.min() > 0.01 * omega.max()
    assert result.best_model == "coulomb"
    assert result.best.parameters["M_c [N m]"] == pytest.approx(COULOMB_ONLY[1], rel=1e-9)


def test_stop_threshold_is_in_the_data_unit():
    """The stop threshold is read in the unit the speeds were given in (here FPM)."""
    t = np.arange(0.0, 16.0, 0.05)
    surface_fpm = coast_down(t, 400 * FPM / RADIUS, *COULOMB_ONLY) * RADIUS / FPM
    trace = SpinDownTrace.from_arrays(t, surface_fpm, speed_unit="FPM", radius=RADIUS)
    result = fit_spindown(trace, stop_threshold=100.0)  # cut below 100 FPM
    assert result.runs[0].angular_speed.min() * RADIUS / FPM > 100.0


# -- units and tables ---------------------------------------------------------------------
def test_unit_conversions_are_exact():
    """400 FPM on a 1.5 in roller is 2.032 m / 0.0381 m = 53.33 rad/s; 60 rpm is 2 pi rad/s.

    The conversions use the exact definitions (1 ft = 0.3048 m, 1 in = 0.0254 m), so
    they agree to round-off (1e-12).
    """
    t = [0.0, 1.0, 2.0]
    surface = SpinDownTrace.from_arrays(t, [400, 390, 380], speed_unit="FPM", radius=1.5, radius_unit="in")
    assert surface.angular_speed[0] == pytest.approx(2.032 / 0.0381, rel=1e-12)
    rpm = SpinDownTrace.from_arrays([0, 500, 1000], [60, 59, 58], speed_unit="rpm", time_unit="ms")
    assert rpm.angular_speed[0] == pytest.approx(2 * math.pi, rel=1e-12)
    assert rpm.time[-1] == pytest.approx(1.0, rel=1e-12)
    metric = SpinDownTrace.from_arrays(t, [2.032, 2.0, 1.9], speed_unit="m/s", radius=38.1, radius_unit="mm")
    assert metric.angular_speed[0] == pytest.approx(surface.angular_speed[0], rel=1e-12)


def test_fit_does_not_depend_on_the_speed_unit():
    """Friction is a property of the bearing: the same data in FPM or rad/s give the same fit (1e-7)."""
    runs = synthetic_runs(BOTH, seed=5)
    as_fpm = [SpinDownTrace.from_arrays(r.time, r.angular_speed * RADIUS / FPM, speed_unit="FPM",
                                        radius=RADIUS, label=r.label) for r in runs]
    in_rad = fit_spindown(runs).models["combined"]
    in_fpm = fit_spindown(as_fpm).models["combined"]
    for key in in_rad.parameters:
        assert in_fpm.parameters[key] == pytest.approx(in_rad.parameters[key], rel=1e-7)


def wide_table(runs):
    """The runs as a table: one time column, one speed column per run in FPM."""
    longest = max(runs, key=lambda r: r.time.size)
    table = pd.DataFrame({"time [s]": longest.time})
    for run in runs:
        column = np.full(longest.time.size, np.nan)
        column[: run.time.size] = run.angular_speed * RADIUS / FPM
        table[f"{run.label} [FPM]"] = column
    return table


def test_wide_table_with_units_in_column_names():
    """A DataFrame with units in its column names ('run 1 [FPM]') gives the same fit as the arrays (1e-7).

    Runs of unequal length are padded with blanks, which end each run.
    """
    runs = [SpinDownTrace.from_arrays(r.time[: 200 + 20 * k], r.angular_speed[: 200 + 20 * k],
                                      speed_unit="rad/s", label=r.label)
            for k, r in enumerate(synthetic_runs(VISCOUS_ONLY, seed=2))]
    table = wide_table(runs)
    result = fit_spindown_table(table, time_column="time [s]", speed_column=[c for c in table if "run" in c],
                                radius=RADIUS, inertia=INERTIA)
    direct = fit_spindown(runs, inertia=INERTIA)
    assert [r.label for r in result.runs] == ["run 1", "run 2", "run 3", "run 4"]
    assert [r.time.size for r in result.runs] == [200, 220, 240, 260]
    assert result.best.parameters["B [N m s/rad]"] == pytest.approx(direct.best.parameters["B [N m s/rad]"],
                                                                    rel=1e-7)


def test_long_csv_with_run_column(tmp_path):
    """A CSV in long layout (a run column) read from disk gives the same fit as the arrays (1e-7)."""
    runs = synthetic_runs(COULOMB_ONLY, seed=4)
    rows = [pd.DataFrame({"trial": k + 1, "t": r.time * 1000.0, "speed": r.angular_speed * 60 / (2 * math.pi)})
            for k, r in enumerate(runs)]
    path = tmp_path / "spindown.csv"
    pd.concat(rows).to_csv(path, index=False)
    result = fit_spindown_table(path, time_column="t", time_unit="ms", speed_column="speed", speed_unit="RPM",
                                run_column="trial", inertia=INERTIA)
    direct = fit_spindown(runs, inertia=INERTIA)
    assert len(result.runs) == 4 and result.runs[0].label == "trial 1"
    assert result.best_model == "coulomb"
    assert result.best.parameters["M_c [N m]"] == pytest.approx(direct.best.parameters["M_c [N m]"], rel=1e-7)
    assert len(read_spindown_traces(path, time_column="t", time_unit="ms", speed_column="speed",
                                    speed_unit="rpm", run_column="trial")) == 4


def test_result_is_json_ready():
    """to_dict() is plain JSON (no NaN or inf: the viscous model's infinite stop time becomes null)."""
    result = fit_spindown(synthetic_runs(BOTH, seed=0), inertia=INERTIA)
    data = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    assert data["best model"] == "combined" and data["criterion"] == "BIC"
    assert set(data["models"]) == {"viscous", "coulomb", "combined"}
    assert data["models"]["viscous"]["stop times [s]"] == [None] * 4
    assert "M_c [N m]" in data["models"]["combined"]["parameters"]
    assert "best model by BIC: combined" in result.summary()


def test_plot_writes_a_png_like_figure_12(tmp_path):
    """Figure 12 shows cold and warm runs against the fits: two panels, written as PNG."""
    cold = fit_spindown(synthetic_runs(COULOMB_ONLY, seed=0))
    warm = fit_spindown(synthetic_runs(BOTH, seed=0))
    path = tmp_path / "figure12.png"
    figure = plot_spindown({"cold": cold, "warm": warm}, path)
    assert len(figure.axes) == 2
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# -- bad input -----------------------------------------------------------------------------
def test_unknown_unit_suggests_the_right_one():
    """A misspelt unit is an error that names the close match."""
    with pytest.raises(LineDefinitionError, match="rpm"):
        SpinDownTrace.from_arrays([0, 1, 2], [3, 2, 1], speed_unit="rmp")
    with pytest.raises(LineDefinitionError, match="time unit"):
        SpinDownTrace.from_arrays([0, 1, 2], [3, 2, 1], speed_unit="rpm", time_unit="hours")


def test_surface_speed_needs_the_radius():
    """omega = v / R: a surface speed without a radius cannot be converted."""
    with pytest.raises(LineDefinitionError, match="radius"):
        SpinDownTrace.from_arrays([0, 1, 2], [400, 390, 380], speed_unit="FPM")


@pytest.mark.parametrize("time, speed, message", [
    ([0, 1], [3, 2], "at least 3"),
    ([0, 2, 1, 3], [4, 3, 2, 1], "increase strictly"),
    ([0, 1, 1, 2], [4, 3, 2, 1], "increase strictly"),
    ([0, 1, 2], [4, 3], "as many samples"),
    ([0, 1, 2], [4, float("nan"), 2], "finite"),
])
def test_malformed_trace_is_rejected(time, speed, message):
    """Too few samples, time not strictly increasing, mismatched lengths and NaN are errors."""
    with pytest.raises(LineDefinitionError, match=message):
        SpinDownTrace.from_arrays(time, speed, speed_unit="rad/s")


def test_negative_speeds_are_rejected():
    """A coasting roller does not reverse: a negative trace (wrong sign convention) is an error."""
    trace = SpinDownTrace.from_arrays([0, 1, 2, 3], [-40, -36, -32, -28], speed_unit="rad/s")
    with pytest.raises(LineDefinitionError, match=">= 0"):
        fit_spindown(trace)


def test_trace_already_stopped_is_rejected():
    """Fewer than three samples above the stop threshold carry no deceleration information."""
    trace = SpinDownTrace.from_arrays([0, 1, 2, 3, 4], [40, 20, 0, 0, 0], speed_unit="rad/s")
    with pytest.raises(LineDefinitionError, match="above the stop threshold"):
        fit_spindown(trace)


def test_bad_fit_options_are_rejected():
    """Unknown criterion, non-positive inertia and a missing column are errors naming the fix."""
    runs = synthetic_runs(COULOMB_ONLY, seed=0)
    with pytest.raises(LineDefinitionError, match="bic"):
        fit_spindown(runs, criterion="r2")
    with pytest.raises(LineDefinitionError, match="inertia"):
        fit_spindown(runs, inertia=-1.0)
    with pytest.raises(LineDefinitionError, match="did you mean 'run 1 \\[FPM\\]'"):
        fit_spindown_table(wide_table(runs), time_column="time [s]", speed_column="run1 [FPM]", radius=RADIUS)
    with pytest.raises(LineDefinitionError, match="unit"):
        fit_spindown_table(pd.DataFrame({"t": [0, 1, 2], "w": [3, 2, 1]}), time_column="t", speed_column="w")
