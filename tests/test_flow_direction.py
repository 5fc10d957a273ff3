"""Flow direction (physics-notes 9): every span takes the strain of the span the web
actually comes from, so a line runs backwards, and through zero speed, with damped
transport and an exact web inventory."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import Bearing, Line, Scenario, Span, SpeedProfile, simulate
from webline.kernel import layout as K

V = 2.0  # m/s


def two_rollers() -> Line:
    return Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=1.0),
                                   ideal_roller("roller C")])


@pytest.mark.parametrize("ratio_a, ratio_c, exit_tension", [
    (1.002, 1.0, 80.0),   # 0.2 % draw in the direction of travel (C -> A): tension rises
    (1.0, 1.002, 100.0),  # the forward draw run backwards: A slower than C, the tension falls
])
def test_reverse_steady_draw_matches_the_mirrored_closed_form(ratio_a, ratio_c, exit_tension):
    """Physics-notes 7's steady draw, mirrored for reverse travel. Running backwards the web
    enters span a at roller C from beyond the section's exit, at the exit strain
    e_x = t_x / EA, and leaves it at roller A; steady flux q_C = q_A reads
    v_C (1 - e_x) = v_A (1 - t / EA), so t = EA - (EA - t_x) v_C / v_A
    (= (EA (|v_A| - |v_C|) + |v_C| t_x) / |v_A|: the forward formula with the two rollers'
    roles swapped). Before upwinding this case "ran away" within 2 s.

    15 s is 30 time constants L / |v| = 0.5 s: the transient is below 1e-13 relative, and
    RK4 keeps the ODE's equilibria exactly, so 1e-9 relative is ample."""
    result = simulate(two_rollers(), Scenario(
        profile=SpeedProfile([(0.0, -V)]), duration=15.0, control=ideal_control(ratio_a, ratio_c),
        initial_tension=80.0, exit_tension=exit_tension, dt=1e-3, output_interval=0.1))
    v_a, v_c = -V * ratio_a, -V * ratio_c
    expected = WEB.EA - (WEB.EA - exit_tension) * v_c / v_a
    assert result.tension("span a")[-1] == pytest.approx(expected, rel=1e-9)
    assert result.speed("roller A")[-1] == pytest.approx(v_a, rel=1e-12)


def reversing_run(duration: float = 30.0):
    """Forward at 2 m/s, reversed through zero speed in 1 s (rounded corners), then held
    at -2 m/s; a viscous idler between two speed-set rollers."""
    bearing = Bearing(viscous=2e-3)
    line = idler_section(bearing)
    profile = SpeedProfile([(0.5, V), (1.5, -V)], rounding=0.2)
    scenario = Scenario(profile=profile, duration=duration, control=ideal_control(), initial_tension=90.0,
                        exit_tension=90.0, dt=1e-3, output_interval=0.01)
    return line, simulate(line, scenario)


@pytest.fixture(scope="module")
def reversed_result():
    return reversing_run()


def test_web_inventory_is_exact_through_a_reversal(reversed_result):
    """Physics-notes 7's invariant: the unstretched web held in the spans changes by the web
    paid out at roller A minus the web taken up at roller C, through zero speed and backwards
    (both quadratures then run negative), to 1e-10 of the length moved (integral of |v| dt).
    The invariant is linear in the states, which RK4 keeps to round-off."""
    line, result = reversed_result
    stored = sum(result.span_length(s.name) * (1 - result.tension(s.name) / WEB.EA) for s in line.spans)
    paid = result.state("roller A", "web paid out")
    taken = result.state("roller C", "web taken up")
    speed = np.abs(result.speed("roller A"))
    moved = float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(result.time)))
    assert moved > 50.0  # the run did move: 1 s forward, 28.5 s backwards at 2 m/s
    assert paid[-1] < 0 and taken[-1] < 0  # the web went back: net flow upstream at both ends
    assert np.max(np.abs((stored - stored[0]) - (paid - taken))) < 1e-10 * moved


def test_reversed_idler_drags_the_span_it_feeds(reversed_result):
    """Paper {18} backwards: running at v < 0 the viscous idler's steady balance
    R^2 (t_b - t_a) = B v makes t_b - t_a = B v / R^2 < 0: the span the web now leaves the
    idler into (span a) carries the higher tension. After 28.5 s at -2 m/s the transient
    (its slowest mode decays by e in about 1.3 s, measured) is below 1e-10 of it: 1e-7
    relative."""
    _, result = reversed_result
    step = result.tension("span b")[-1] - result.tension("span a")[-1]
    v_idler = result.speed("idler")[-1]
    assert v_idler < 0
    assert step == pytest.approx(2e-3 * v_idler / 0.0381**2, rel=1e-7)


def test_reverse_running_span_settles_on_the_exit_tension_side(reversed_result):
    """Backwards, span b is fed from beyond roller C at the exit tension: with the idler
    turning at v_b, steady flux v_C (1 - e_x) = v_b (1 - e_b) (physics-notes 9), so
    t_b = EA - (EA - t_x) v_C / v_b. The slowest mode (span b's level, set through the
    exit) decays by e in about 1.3 s (measured): after 28.5 s at -2 m/s it is below 1e-12
    relative, so 1e-9 relative is ample."""
    _, result = reversed_result
    v_c = result.speed("roller C")[-1]
    v_b = result.speed("idler")[-1]
    expected = WEB.EA - (WEB.EA - 90.0) * v_c / v_b
    assert result.tension("span b")[-1] == pytest.approx(expected, rel=1e-9)


def test_a_scenario_file_may_run_the_line_backwards(tmp_path):
    """Negative speeds in a file's profile are accepted (the model runs backwards): the
    points load as given, in SI (100 FPM = 0.508 m/s exactly)."""
    from file_cases import LINE, SCENARIO, edit, write_case
    from webline.files import load_scenario

    scenario = edit(SCENARIO, 'points = [["0 s", "100 fpm"]]', 'points = [["0 s", "100 fpm"], ["1 s", "-100 fpm"]]')
    _, path = write_case(tmp_path, LINE, scenario)
    _, loaded = load_scenario(path)
    assert loaded.profile.points == ((0.0, 0.508), (1.0, -0.508))


def test_a_braked_idler_slips_backwards_on_the_mirrored_capstan():
    """Running backwards (-2 m/s) a brake on the idler (torque +2 N m against its negative
    rotation, beyond its capacity R t (e^{mu_s theta} - 1) = 1.57 N m) makes it slower than
    the web in magnitude, i.e. faster in the forward sense:
    slip- (Ind = -1), and the span the web runs into (span 0, downstream in travel) is the
    tight one, t_1 = t_0 e^{-mu_k theta}, held to 1e-9 as forward. The web arrives over the
    idler from span 1, at q / (1 - e_1) (physics-notes 4 and 9): to 1e-12 relative (the
    saved flux and strain reproduce it to round-off). The inventory balance holds, 1e-10 m."""
    import math

    from test_slip import braked_idler_line
    from webline import TorqueDisturbance

    mu_s, mu_k, theta = 0.24, 0.2, math.pi / 2
    line = braked_idler_line(mu_s, theta, kinetic=mu_k)
    result = simulate(line, Scenario(
        profile=SpeedProfile([(0.0, -V)]), duration=0.15, initial_tension=90.0, exit_tension=90.0,
        control=ideal_control(), dt=1e-4, output_interval=1e-4, slip_model="stick_slip",
        disturbances=[TorqueDisturbance(element="idler 1", torque=2.0)]))
    slipping = result.slip_mode("idler 1") == -1
    assert slipping.sum() > 1000
    ratio = result.tension("span 1") / result.tension("span 0")
    assert np.max(np.abs(ratio[slipping] / math.exp(-mu_k * theta) - 1)) < 1e-9
    assert np.all(result.slip_velocity("idler 1")[slipping] < 0)
    flux = result.roller_outputs[:, 1, K.RO_FLUX]  # the idler is roller 1 (0-based)
    e1 = result.tension("span 1") / WEB.EA
    assert np.allclose(result.web_speed("idler 1")[slipping], (flux / (1 - e1))[slipping], rtol=1e-12, atol=0)
    stored = sum(result.span_length(s.name) * (1 - result.tension(s.name) / WEB.EA) for s in line.spans)
    flow = result.state("roller A", "web paid out") - result.state("roller C", "web taken up")
    assert np.max(np.abs((stored - stored[0]) - flow)) < 1e-10
