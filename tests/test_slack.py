"""Slack spans (physics-notes 10): a span whose web would be compressed holds zero tension
and a slack length S, and takes up tension again when S is gone; the run goes on.

The main case is an e-stop with a closed form. Roller C stops dead (an ideal drive at
speed ratio 0) while roller A, a free idler of inertia J and radius R held back by the
upstream web at T0 (the section boundary's tension), still turns at V. With v_C = 0 the
span's equation is linear: ``L z' = -EA (1 - e0) v_A`` (e0 = T0 / EA, the strain of the
web A brings in) and ``(J / R^2) v_A' = z - T0``, a harmonic oscillator of
``omega^2 = EA (1 - e0) R^2 / (J L)`` about (z, v_A) = (T0, 0): ``z = T0 - Z sin(omega t)``,
``v_A = V cos(omega t)``, ``Z = EA (1 - e0) V / (L omega)``. The span goes slack at
``sin(omega t_s) = T0 / Z``; then A feels no pull, decelerates at ``b = R^2 T0 / J``,
stops and turns back (no bearing friction), and the slack
``S = int (1 - e0) v_A dt`` (forward: web from upstream at strain e0) then ``int v_A dt``
(backward: A takes back unstretched slack web) is gone at
``t_t = t_s + (v_s / b) (1 + sqrt(1 - e0))``, v_s = v_A(t_s); the largest slack is
``(1 - e0) v_s^2 / (2 b)``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import (
    Adaptive, Dancer, IdealSpeed, Idler, Line, Scenario, Span, SpeedProfile, simulate,
)
from webline.kernel import layout as K

V = 2.0  # m/s, about 400 FPM (the EWL's top speed)
L = 1.0  # m
R = 0.05  # m, roller A (the test fixtures' ideal-roller radius)
J = 0.01  # kg m^2, roller A (the test fixtures' ideal-roller inertia)
T0 = 80.0  # N, about 18 lbf: the EWL's running tension range
SAMPLE = 1e-4  # s


def estop_line() -> Line:
    return Line(web=WEB, elements=[Idler(name="roller A", radius=R, inertia=J, wrap=1.0),
                                   Span(name="span a", length=L), ideal_roller("roller C")])


def estop_scenario(duration: float = 0.22, dt: float = 1e-5) -> Scenario:
    return Scenario(profile=SpeedProfile([(0.0, V)]), duration=duration,
                    control={"roller C": IdealSpeed(speed_ratio=0.0)}, initial_tension=T0, dt=dt,
                    output_interval=SAMPLE)


class EStop:
    """The closed form of the module docstring."""

    e0 = T0 / WEB.EA
    omega = math.sqrt(WEB.EA * (1 - e0) * R * R / (J * L))
    amplitude = WEB.EA * (1 - e0) * V / (L * omega)
    slack_at = math.asin(T0 / amplitude) / omega
    speed_at_slack = V * math.cos(omega * slack_at)
    deceleration = R * R * T0 / J
    taut_at = slack_at + speed_at_slack / deceleration * (1 + math.sqrt(1 - e0))
    max_slack = (1 - e0) * speed_at_slack ** 2 / (2 * deceleration)


@pytest.fixture(scope="module")
def estop():
    return simulate(estop_line(), estop_scenario())


def inventory_error(result, elastic: bool = False) -> float:
    """Largest violation of the web inventory (physics-notes 7, counting the slack of
    physics-notes 10): the unstretched web in the spans, ``sum L (1 - t / EA) + S``, from
    the result's own columns, changes by what the first roller paid out minus what the
    last took up. ``elastic``: a Kelvin-Voigt web's strain is its elastic part (its
    reported tension adds the damper's), so ``L (1 - e) + S`` with the span's strain."""
    c = result.compiled
    held = 0.0
    for k, (s, span) in enumerate(zip(c.span_names, c.line.spans)):
        strain = result.span_outputs[:, k, K.SO_STRAIN] if elastic else result.tension(s) / c.line.span_EA(span)
        held = held + result.span_length(s) * (1 - strain) + result.slack_length(s)
    moved = (result.state(c.roller_names[0], "web paid out") - result.state(c.roller_names[-1], "web taken up"))
    return float(np.max(np.abs(held - held[0] - moved)))


def interpolation_bound(curvature_over_slope: float) -> float:
    """Error of a zero located by linear interpolation between samples SAMPLE apart:
    at most SAMPLE^2 / 8 |z'' / z'| (the chord of a parabola); twice that, for the RK4
    error of the samples themselves (1e-13 s here) and the sample-to-sample change of
    z'' / z'."""
    return 2 * SAMPLE ** 2 / 8 * curvature_over_slope


def test_estop_goes_slack_and_taut_again_at_the_closed_form_times(estop):
    assert estop.statistics.status == "finished"
    events = estop.slack_events()
    assert [e["span"] for e in events] == ["span a"]
    event = events[0]
    # at t_s, z' = -Z omega cos, z'' = Z omega^2 sin: |z''/z'| = omega tan(omega t_s)
    assert event["slack at [s]"] == pytest.approx(
        EStop.slack_at, abs=interpolation_bound(EStop.omega * math.tan(EStop.omega * EStop.slack_at)))
    # while slack z = -EA S / L, S'' = -b, S' = v_A = -v_s sqrt(1 - e0) at t_t (backward):
    # |z''/z'| = b / (v_s sqrt(1 - e0))
    bound = interpolation_bound(EStop.deceleration / (EStop.speed_at_slack * math.sqrt(1 - EStop.e0)))
    assert event["taut at [s]"] == pytest.approx(EStop.taut_at, abs=bound)
    # the sampled maximum of a parabola S_max - b (t - t_m)^2 / 2 misses its top by at most
    # b (SAMPLE / 2)^2 / 2
    assert EStop.max_slack - EStop.deceleration * SAMPLE ** 2 / 8 - 1e-12 <= event["max slack [m]"] <= EStop.max_slack


def test_estop_tension_follows_the_closed_form_and_is_never_negative(estop):
    """Taut: the oscillator's z (RK4 at omega dt = 1e-3: error ~ 1e-13 relative, 1e-9 N
    allows for the located onset); slack: exactly 0, and roller A decelerates at b, the
    torque R (0 - T0): the roller reads the clamped tension, not the virtual one."""
    t, tension = estop.time, estop.tension("span a")
    assert tension.min() >= 0.0
    taut = t < EStop.slack_at
    assert np.max(np.abs(tension[taut] - (T0 - EStop.amplitude * np.sin(EStop.omega * t[taut])))) < 1e-9
    slack = (t > EStop.slack_at + 2 * SAMPLE) & (t < EStop.taut_at - 2 * SAMPLE)
    assert np.all(tension[slack] == 0.0)
    speed = estop.speed("roller A")[slack]
    # a constant deceleration b: RK4 integrates it exactly (rounding: 1e-12 relative)
    assert np.diff(speed) / SAMPLE == pytest.approx(-EStop.deceleration, rel=1e-9)
    # the RK4 step across the onset integrates a kink (the torque's slope jumps by
    # (R^2 / J) |z'|): an error of that jump times dt^2 at most, carried on unchanged
    kink = R * R / J * EStop.amplitude * EStop.omega * math.cos(EStop.omega * EStop.slack_at) * 1e-5 ** 2
    expected_speed = EStop.speed_at_slack - EStop.deceleration * (t[slack] - EStop.slack_at)
    assert np.max(np.abs(speed - expected_speed)) < kink
    assert np.max(np.abs(estop.slack_length("span a")[~slack & (t < EStop.slack_at)])) == 0.0
    torque = estop.roller_outputs[:, 0, K.RO_TORQUE]
    assert np.allclose(torque[slack], -R * T0, rtol=1e-12)


def test_estop_conserves_the_web_inventory_with_the_slack(estop):
    """To 1e-10 of the length moved (0.1 m paid out and taken back; rounding ~1e-16)."""
    moved = float(np.max(np.abs(estop.state("roller A", "web paid out"))))
    assert moved > 0.09
    assert inventory_error(estop) < 1e-10 * moved


def test_a_slack_span_beside_a_moving_dancer_keeps_the_inventory():
    """The variable-length case (paper {9}, {10}): dS/dt = q_in - q_out - dL/dt, so the
    inventory, which counts the dancer's changing span lengths, stays exact while span b
    is slack and the dancer swings (pulled one way by span a only) after roller C stops dead."""
    fields = dict(name="dancer", radius=0.03, inertia=1e-3, wrap=math.pi, arm_length=0.3, arm_inertia=0.05,
                  loading_torque=60.0)  # 60 N m / (2 x 0.3 m) = 100 N static tension (physics-notes 2)
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=0.8), Dancer(**fields),
                                   Span(name="span b", length=0.8), ideal_roller("roller C")])
    result = simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.12, control=ideal_control(1.0, 0.0),
                                     initial_tension=100.0, dt=2e-5, output_interval=1e-4))
    assert result.statistics.status == "finished"
    assert any(e["span"] == "span b" for e in result.slack_events())
    angle = result.dancer_angle("dancer")
    assert np.ptp(angle) > 1e-3  # the dancer does move while the span is slack
    moved = float(np.max(np.abs(result.state("roller A", "web paid out"))))
    assert inventory_error(result) < 1e-10 * moved
    assert min(result.tension(s).min() for s in ("span a", "span b")) >= 0.0


def test_a_draw_deficit_goes_slack_at_the_lag_crossing_and_the_slack_grows_at_the_speed_deficit():
    """Between two speed-set rollers, roller C at 0.99 V: the taut span relaxes towards
    ``z_ss = EA (v_C - v_A (1 - e0)) / v_C < 0`` as ``exp(-v_C t / L)`` (physics-notes 7), so
    it is slack at ``t_s = (L / v_C) ln((z0 - z_ss) / -z_ss)``, after which
    ``S' = v_A (1 - e0) - v_C`` exactly (a constant)."""
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=L), ideal_roller("roller C")])
    result = simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.3, control=ideal_control(1.0, 0.99),
                                     initial_tension=T0, dt=1e-5, output_interval=SAMPLE))
    e0, v_a, v_c = T0 / WEB.EA, V, 0.99 * V
    steady = WEB.EA * (v_c - v_a * (1 - e0)) / v_c
    slack_at = L / v_c * math.log((T0 - steady) / -steady)
    event = result.slack_events()[0]
    # |z''/z'| = v_C / L on the exponential
    assert event["slack at [s]"] == pytest.approx(slack_at, abs=interpolation_bound(v_c / L))
    assert event["taut at [s]"] is None
    late = result.time > slack_at + 2 * SAMPLE
    rate = v_a * (1 - e0) - v_c
    # linear after the onset; the step that crosses it carries an RK4 error far below 1e-12 m
    assert np.max(np.abs(result.slack_length("span a")[late] - rate * (result.time[late] - slack_at))) < 1e-9


def test_the_summary_lists_the_slack_events(estop, tmp_path):
    """summary.json "slack": the events (span, slack at, taut at, max slack) and per span."""
    from webline.outputs import write_outputs

    write_outputs(estop, tmp_path / "out", plots=False)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["statistics"]["status"] == "finished"
    (event,) = summary["slack"]["events"]
    assert event["span"] == "span a"
    assert event["slack at [s]"] == pytest.approx(EStop.slack_at, abs=1e-7)
    assert event["taut at [s]"] == pytest.approx(EStop.taut_at, abs=1e-7)
    span = summary["slack"]["spans"]["span a"]
    assert span["events"] == 1
    assert span["time slack [s]"] == pytest.approx(EStop.taut_at - EStop.slack_at, abs=1e-7)
    assert summary["spans"]["span a"]["tension [N]"]["min"] == 0.0
    assert "slack span a [m]" in estop.columns()



def test_the_slack_plot_is_written_only_when_a_span_went_slack(estop, tmp_path):
    """slack.png beside the other plots when a span went slack; none for a taut run."""
    from webline.plots import plot_result

    from test_cli import assert_valid_png

    written = plot_result(estop, tmp_path)
    assert_valid_png(written["slack plot"])
    taut = simulate(estop_line(), estop_scenario(duration=5e-4))  # before the onset at 1.08 ms
    assert not taut.slack_events()
    assert "slack plot" not in plot_result(taut, tmp_path) and not (tmp_path / "slack.png").exists()


# The generated kernel on this e-stop: tests/test_specialised_kernel.py
# (test_slack_spans_are_bit_identical).


def test_the_adaptive_driver_locates_slack_and_taut_like_the_closed_form():
    """The adaptive driver (DOP853, rtol 1e-10) steps through the kink at the onset under
    its error control (the crossing is a kink in the rate, not a mode: nothing to locate);
    its samples are accurate enough that the located times meet the same interpolation
    bounds as the fixed step's (measured: 8e-9 s and 4e-9 s), and the inventory is exact."""
    result = simulate(estop_line(), estop_scenario(), solver=Adaptive(rtol=1e-10, atol=1e-10))
    event = result.slack_events()[0]
    assert event["slack at [s]"] == pytest.approx(
        EStop.slack_at, abs=interpolation_bound(EStop.omega * math.tan(EStop.omega * EStop.slack_at)))
    bound = interpolation_bound(EStop.deceleration / (EStop.speed_at_slack * math.sqrt(1 - EStop.e0)))
    assert event["taut at [s]"] == pytest.approx(EStop.taut_at, abs=bound)
    moved = float(np.max(np.abs(result.state("roller A", "web paid out"))))
    assert inventory_error(result) < 1e-10 * moved


def test_a_stick_slip_idler_beside_a_slack_span_runs_on():
    """Roller C stops dead: span b goes slack; the stick/slip idler between the spans then
    has t_out = 0 beside t_in > 0 (the cone test multiplies, never divides): the run
    finishes, every state finite, every tension >= 0."""
    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span a", length=1.0),
        Idler(name="idler", radius=0.0381, inertia=3.5e-3, wrap=1.5, cof=0.24),
        Span(name="span b", length=1.0), ideal_roller("roller C")])
    result = simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.2,
                                     control=ideal_control(1.0, 0.0), initial_tension=T0, dt=1e-5,
                                     output_interval=SAMPLE, slip_model="stick_slip"))
    assert result.statistics.status == "finished"
    assert np.all(np.isfinite(result.states))
    assert any(e["span"] == "span b" for e in result.slack_events())
    assert min(result.tension(s).min() for s in ("span a", "span b")) >= 0.0


def test_an_ewl_estop_runs_to_the_end_with_slack_spans_and_an_exact_inventory():
    """The EWL (unwind with dancer trim, idlers, lead S-wrap on its PI loop) stopped from
    400 FPM in 50 ms, an e-stop: the rolls coast into their spans, several spans go slack
    and take up again (before slack was modelled this run stopped at the first one); it
    runs to the end, no tension is negative, the inventory holds to 1e-10 of the web moved."""
    from webline.examples.ewl import ewl_line, ewl_startup_scenario

    profile = SpeedProfile([(0.0, 0.0), (2.0, V), (3.0, V), (3.05, 0.0)])
    result = simulate(ewl_line(), ewl_startup_scenario(duration=6.0, profile=profile, output_interval=1e-3))
    assert result.statistics.status == "finished"
    events = result.slack_events()
    assert len({e["span"] for e in events}) >= 2
    assert all(e["slack at [s]"] > 3.0 for e in events)  # only once the stop has begun
    assert min(result.tension(s).min() for s in result.compiled.span_names) == 0.0
    moved = float(np.max(np.abs(result.state(result.compiled.roller_names[0], "web paid out"))))
    assert inventory_error(result) < 1e-10 * moved


def test_webline_run_prints_the_slack_intervals_and_finishes(tmp_path):
    """The command's summary: a pull roll 5 % slower slackens span 2 of the file case (the
    run that used to fail); it finishes (exit 0) and prints each slack interval, the same
    ones summary.json lists."""
    from typer.testing import CliRunner

    from file_cases import LINE, SCENARIO, edit, write_case
    from webline.cli import app

    _, scenario_path = write_case(tmp_path, LINE, edit(SCENARIO, "speed_ratio = 1.001", "speed_ratio = 0.95"))
    done = CliRunner().invoke(app, ["run", str(scenario_path), "-o", str(tmp_path / "out"), "--no-plots"],
                              catch_exceptions=False)
    assert done.exit_code == 0, done.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    events = summary["slack"]["events"]
    assert events and summary["statistics"]["status"] == "finished"
    assert f"slack: {len(events)} slack interval(s)" in done.output
    for event in events:
        assert f"{event['span']} slack from {event['slack at [s]']:.4g} s" in done.output
