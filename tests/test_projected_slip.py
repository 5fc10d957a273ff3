"""Whitworth and SFDR at their accuracy-limited step (physics-notes 8): the step chosen,
the slip their projection stands for (slip velocity, sliding distance, friction energy),
and the convergence to the stick/slip model.

Case: a braked idler (R 38.1 mm, J 3.5e-3 kg m^2, 90 deg wrap, mu 0.24) between two
speed-set rollers at 2 m/s and 90 N; from 0.1 s a brake of 1.7 N m, beyond the capstan
capacity R t_in (e^{mu theta} - 1) (about 1.57 N m), makes it slip for good.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import Bearing, Idler, Line, Scenario, Span, SpeedProfile, TorqueDisturbance, simulate
from webline import stability
from webline.stability import StepAccuracyWarning

R = 0.0381
T0 = 90.0
V = 2.0
BRAKE = 1.7  # N m
SAMPLE = 1e-3  # s (asked; the samples fall on the step grid, 5 ms here)


def braked_idler_line() -> Line:
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 1", radius=R, inertia=3.5e-3, wrap=math.pi / 2, cof=0.24, bearing=Bearing(viscous=1e-5)),
        Span(name="span 1", length=1.2), ideal_roller("roller C"),
    ])


def overload(model: str, dt: float | None = None, duration: float = 0.4) -> Scenario:
    return Scenario(profile=SpeedProfile([(0.0, V)]), duration=duration, control=ideal_control(),
                    initial_tension=T0, dt=dt, output_interval=SAMPLE, slip_model=model,
                    disturbances=[TorqueDisturbance(element="idler 1", torque=-BRAKE, start=0.1)])


@pytest.fixture(scope="module")
def runs():
    """Whitworth, SFDR and stick/slip (mu_k = mu_s, torque R (t_out - t_in)) at the default step."""
    line = braked_idler_line()
    return {model: simulate(line, overload(model)) for model in ("whitworth", "sfdr", "stick_slip")}


def test_default_step_is_accuracy_limited_and_says_so(runs):
    """With a Whitworth or SFDR roller the run steps at most at the accuracy limit
    f T L / (EA |s|_max) while it slips, f = 1e-3, T = 90 N, L = 1 m (the stiffer span),
    |s|_max = 2 m/s (the web speed: a stopped roller's slip), and says so; stick/slip
    keeps the stability-limited step."""
    expected = stability.ACCURACY_TENSION_FRACTION * T0 * 1.0 / (WEB.EA * V)
    for model in ("whitworth", "sfdr"):
        stats = runs[model].statistics
        assert stats.step_limit == "accuracy"
        assert stats.accuracy_dt == pytest.approx(expected, rel=1e-12)  # the same formula, by hand
        assert stats.slip_dt <= stats.accuracy_dt < stats.dt <= stats.max_stable_dt
        assert stats.slip_steps > 0
    plain = runs["stick_slip"].statistics
    assert plain.step_limit == "stability" and plain.accuracy_dt is None and plain.slip_steps == 0


def test_a_given_step_above_the_accuracy_limit_warns_and_is_used():
    """A user's dt above the accuracy limit is kept (they may study it) with a warning."""
    with pytest.warns(StepAccuracyWarning, match="accuracy limit"):
        result = simulate(braked_idler_line(), overload("whitworth", dt=1e-4, duration=0.05))
    assert result.statistics.dt == 1e-4 and result.statistics.step_limit == "given"
    with warnings.catch_warnings():
        warnings.simplefilter("error", StepAccuracyWarning)
        simulate(braked_idler_line(), overload("stick_slip", dt=1e-4, duration=0.05))  # no limit to exceed


@pytest.mark.parametrize("model", ["whitworth", "sfdr"])
def test_reported_slip_velocity_is_the_web_the_spans_let_through(runs, model):
    """The web arriving at the idler, from span 0's inventory alone: with roller A
    adhering at V, d/dt[L_0 (1 - e_0)] = V (1 - e_up) - q_1, so the web arrives at
    q_1 / (1 - e_0) = (V (1 - e_up) + L_0 de_0/dt) / (1 - e_0) (e_up: the wound-in strain,
    the initial tension's here). The slip velocity minus the roller speed agrees with the
    reported one within 0.5 % of the mean slip speed during gross slip (the central
    difference of the samples against the per-step projection, whose slip velocity
    changes little over a sample there)."""
    result = runs[model]
    e0 = result.tension("span 0") / WEB.EA
    e_up = T0 / WEB.EA
    rate = np.gradient(e0, result.time)
    web_speed = (V * (1 - e_up) + 1.0 * rate) / (1 - e0)
    independent = web_speed - result.speed("idler 1")
    reported = result.slip_velocity("idler 1")
    gross = (result.time > 0.15) & (result.time < result.time[-1] - 2 * SAMPLE)
    assert np.all(result.slip_mode("idler 1")[gross] == 1)
    scale = np.mean(np.abs(reported[gross]))
    assert scale > 0.1  # m/s: the idler really slides
    assert np.max(np.abs(reported[gross] - independent[gross])) < 5e-3 * scale
    assert np.array_equal(result.web_speed("idler 1"), result.speed("idler 1") + reported)
    sticking = result.time < 0.1
    assert np.all(reported[sticking] == 0.0)  # adhering: the projection moved nothing


@pytest.mark.parametrize("model", ["whitworth", "sfdr"])
def test_sliding_distance_and_friction_energy_integrate_the_slip(runs, model):
    """Sliding distance = integral of |s| dt, friction energy = integral of |F s| dt, F the
    model's friction force (t_out - t_in; SFDR's mu F_n): what the states gained during
    gross slip (from 0.15 s) against the trapezoid rule on the saved samples, 1e-4
    relative (the trapezoid's error on the smooth slip trace; the states are summed
    at every step). Before the onset both stay exactly 0."""
    result = runs[model]
    frame = result.to_pandas()
    slip = np.abs(result.slip_velocity("idler 1"))
    force = frame["friction force idler 1 [N]"].to_numpy()
    distance = frame["sliding distance idler 1 [m]"].to_numpy()
    energy = frame["friction energy idler 1 [J]"].to_numpy()
    before = result.time < 0.1
    assert np.all(distance[before] == 0.0) and np.all(energy[before] == 0.0)
    gross = result.time >= 0.15
    time = result.time[gross]
    assert distance[-1] - distance[gross][0] > 0.05  # m: a real slide
    assert distance[-1] - distance[gross][0] == pytest.approx(np.trapezoid(slip[gross], time), rel=1e-4)
    assert energy[-1] - energy[gross][0] == pytest.approx(np.trapezoid(np.abs(force * slip)[gross], time), rel=1e-4)
    if model == "whitworth":
        tensions = result.tension("span 1") - result.tension("span 0")
        assert np.allclose(force, tensions, rtol=0, atol=1e-9 * T0)


def test_whitworth_at_its_default_step_is_the_stick_slip_model(runs):
    """Physics-notes 8: the dt -> 0 limit of Whitworth is stick/slip with torque
    R (t_out - t_in) (and mu_k = mu_s). At the default step the idler speeds agree
    within 1 % of the speed lost and the slip velocities within 1 % of the largest
    (Whitworth's first-order error at the accuracy limit; at 2e-4 s, the old test's
    largest step, the gap is 32 % of the speed lost, benchmarks/convergence_projected.py)."""
    whitworth, stick = runs["whitworth"], runs["stick_slip"]
    lost = V - stick.speed("idler 1")[-1]
    assert lost > 0.3  # m/s: a real slide
    assert np.max(np.abs(whitworth.speed("idler 1") - stick.speed("idler 1"))) < 1e-2 * lost
    gross = whitworth.time > 0.15
    s_w, s_s = whitworth.slip_velocity("idler 1")[gross], stick.slip_velocity("idler 1")[gross]
    assert np.max(np.abs(s_w - s_s)) < 1e-2 * np.max(np.abs(s_s))


@pytest.mark.parametrize("model", ["whitworth", "sfdr"])
def test_default_step_is_converged(model, monkeypatch, runs):
    """The chosen step and half of it (the accuracy fraction halved): the idler's speed
    agrees within 1 % of the speed lost (the issue's convergence criterion)."""
    monkeypatch.setattr(stability, "ACCURACY_TENSION_FRACTION", stability.ACCURACY_TENSION_FRACTION / 2)
    halved = simulate(braked_idler_line(), overload(model))
    assert halved.statistics.slip_dt == pytest.approx(runs[model].statistics.slip_dt / 2, rel=1e-2)
    lost = V - runs[model].speed("idler 1")[-1]
    assert lost > 0.3
    assert abs(halved.speed("idler 1")[-1] - runs[model].speed("idler 1")[-1]) < 1e-2 * lost
