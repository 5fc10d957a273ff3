"""The engine against the closed forms of physics-notes section 7."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import (
    Bearing, Dancer, Line, Scenario, Span, SpeedProfile, TorqueDisturbance, simulate,
)

V = 2.0  # m/s, about 400 FPM


def constant_speed(speed: float = V) -> SpeedProfile:
    return SpeedProfile([(0.0, speed)])


def run_idler(bearing: Bearing, duration: float = 20.0, **scenario):
    line = idler_section(bearing)
    settings = dict(profile=constant_speed(), duration=duration, control=ideal_control(),
                    initial_tension=90.0, dt=2e-4, output_interval=0.01)
    settings.update(scenario)
    return line, simulate(line, Scenario(**settings))


def test_viscous_idler_steady_tension_step():
    """Paper {18}: a viscous bearing needs t_b - t_a = B v / R^2 in steady running.

    After 20 s the transient (time constants L/v <= 0.75 s) has decayed below 1e-11,
    and RK4 keeps the ODE's equilibria exactly, so 1e-7 relative is ample.
    """
    B = 2e-3
    line, result = run_idler(Bearing(viscous=B))
    step = result.tension("span b")[-1] - result.tension("span a")[-1]
    R = 0.0381
    v_idler = result.speed("idler")[-1]  # not exactly V: the spans' strains differ
    assert step == pytest.approx(B * v_idler / R**2, rel=1e-7)


def test_coulomb_idler_steady_tension_step():
    """Physics-notes 7: a Coulomb bearing needs t_b - t_a = M_c / R, whatever the speed."""
    Mc = 0.02
    _, result = run_idler(Bearing(coulomb=Mc))
    step = result.tension("span b")[-1] - result.tension("span a")[-1]
    assert step == pytest.approx(Mc / 0.0381, rel=1e-7)


def test_accelerating_idler_adds_inertia_term():
    """Accelerating at a, the idler's tension step gains (J / R^2) a (physics-notes 7).

    Along a long straight ramp the step approaches B v / R^2 + J a / R^2; the spans'
    strain transport adds a correction of relative order (L/v) / ramp time, so the
    comparison is made late in a 60 s ramp, to 2 %.
    """
    B, J, R = 1e-3, 0.035, 0.0381
    a = 0.1  # m/s^2
    profile = SpeedProfile([(0.0, 0.5), (60.0, 0.5 + a * 60.0)])
    line = idler_section(Bearing(viscous=B), inertia=J)
    result = simulate(line, Scenario(profile=profile, duration=35.0, control=ideal_control(),
                                     initial_tension=90.0, dt=2e-4, output_interval=0.01))
    step = result.tension("span b")[-1] - result.tension("span a")[-1]
    v = result.speed("idler")[-1]
    assert step == pytest.approx(B * v / R**2 + J * a / R**2, rel=0.02)
    # and the inertia term is a real part of it (not lost in the tolerance)
    assert J * a / R**2 > 0.3 * step


def test_steady_draw_relation():
    """Physics-notes 7: t_1 = (EA (v_2 - v_1) + v_1 t_0) / v_2 between two speed-set rollers."""
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=1.0),
                                   ideal_roller("roller C")])
    t0 = 80.0
    result = simulate(line, Scenario(profile=constant_speed(), duration=15.0,
                                     control=ideal_control(1.0, 1.002), initial_tension=t0,
                                     dt=1e-3, output_interval=0.1))
    v1, v2 = V, 1.002 * V
    expected = (WEB.EA * (v2 - v1) + v1 * t0) / v2
    assert result.tension("span a")[-1] == pytest.approx(expected, rel=1e-9)


def test_span_tension_is_a_first_order_lag_with_time_constant_L_over_v():
    """{5} is linear in t_1 at fixed speeds: t_1 relaxes to its steady value as exp(-t v_2 / L).

    RK4 on a linear ODE with dt / tau = 4e-4 has a relative error near 1e-15; 1e-9 is safe.
    """
    L = 1.2
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=L),
                                   ideal_roller("roller C")])
    t0 = 80.0
    result = simulate(line, Scenario(profile=constant_speed(), duration=3.0,
                                     control=ideal_control(1.0, 1.001), initial_tension=t0,
                                     dt=2e-4, output_interval=2e-4))
    v1, v2 = V, 1.001 * V
    steady = (WEB.EA * (v2 - v1) + v1 * t0) / v2
    tau = L / v2
    t = result.time
    expected = steady + (t0 - steady) * np.exp(-t / tau)
    assert np.max(np.abs(result.tension("span a") - expected)) < 1e-9 * steady


def test_idler_span_natural_frequency():
    """Physics-notes 7: an idler rocks on its spans at omega_n^2 = R^2 (EA/L_a + EA/L_b) / J.

    At rest the spans are springs; a torque step starts an undamped oscillation. The
    strain-transport terms of {5} make each span's stiffness (EA - t)/L exactly, so the
    notes' formula is the small-strain limit (t/EA = 0.24 % here, a 0.12 % shift in
    frequency): the test checks the exact linearisation, and the notes' form to 0.2 %.
    The period is measured from 40 upward zero crossings of the idler speed
    (interpolated); RK4's phase error at omega dt = 0.02 is below 1e-8, the
    crossing interpolation error about 1e-6: 1e-5 relative.
    """
    R, J, La, Lb = 0.0381, 3.5e-3, 1.0, 1.5
    line = idler_section(Bearing(), length_in=La, length_out=Lb, radius=R, inertia=J)
    omega_n = math.sqrt(R**2 * (WEB.EA / La + WEB.EA / Lb) / J)
    dt = 0.02 / omega_n
    result = simulate(line, Scenario(
        profile=constant_speed(0.0), duration=45 * 2 * math.pi / omega_n, control=ideal_control(),
        initial_tension=90.0, dt=dt, output_interval=dt,
        disturbances=[TorqueDisturbance(element="idler", torque=0.05)]))
    speed, t = result.speed("idler"), result.time
    up = np.nonzero((speed[:-1] < 0) & (speed[1:] >= 0))[0]
    crossings = t[up] - speed[up] * (t[up + 1] - t[up]) / (speed[up + 1] - speed[up])
    period = np.mean(np.diff(crossings[:41]))
    t_a = float(np.mean(result.tension("span a")))  # both spans' stiffness carries e_a
    exact = math.sqrt(R**2 * (WEB.EA - t_a) * (1 / La + 1 / Lb) / J)
    assert 2 * math.pi / period == pytest.approx(exact, rel=1e-5)
    assert 2 * math.pi / period == pytest.approx(omega_n, rel=2e-3)


def dancer_line(**dancer_fields) -> Line:
    fields = dict(name="dancer", radius=0.0381, inertia=3.5e-3, wrap=math.pi, arm_length=0.3,
                  arm_inertia=0.3, pivot_damping=40.0, loading_torque=54.0)
    fields.update(dancer_fields)
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span a", length=0.8), Dancer(**fields),
        Span(name="span b", length=0.8), ideal_roller("roller C")])


def test_dancer_static_tension_is_loading_torque_over_twice_the_arm():
    """Physics-notes 7: at gamma = 0 with equal tensions t = f_q / (2 L_arm) is an equilibrium.

    Started exactly there, the line at rest must not move at all (to round-off).
    """
    line = dancer_line()
    tension = 54.0 / (2 * 0.3)
    result = simulate(line, Scenario(profile=constant_speed(0.0), duration=2.0,
                                     control=ideal_control(), initial_tension=tension, dt=1e-4))
    assert np.max(np.abs(result.dancer_angle("dancer"))) < 1e-12
    assert result.tension("span b")[-1] == pytest.approx(tension, rel=1e-12)


def test_dancer_settles_where_arm_torques_balance():
    """Off its equilibrium, the damped dancer settles where
    f_q - K_p gamma + m g l_cg sin(gamma) = (t_a a_in + t_b a_out) cos(gamma)   ({8} at rest).

    The arm's slowest mode decays within a few seconds; after 20 s the residual torque
    is below 1e-9 of f_q.
    """
    line = dancer_line(spring=50.0, mass=4.0, cg_distance=0.15)
    result = simulate(line, Scenario(profile=constant_speed(0.0), duration=20.0,
                                     control=ideal_control(), initial_tension=100.0, dt=1e-4))
    gamma = result.dancer_angle("dancer")[-1]
    ta, tb = result.tension("span a")[-1], result.tension("span b")[-1]
    dancer = line.element("dancer")
    assert abs(gamma) > 1e-4  # it did move
    lhs = 54.0 - 50.0 * gamma + 4.0 * 9.80665 * 0.15 * math.sin(gamma)
    rhs = (ta * dancer.moment_arm_in + tb * dancer.moment_arm_out) * math.cos(gamma)
    assert lhs == pytest.approx(rhs, rel=1e-9)


def test_dancer_span_lengths_follow_the_arm():
    """{9}, {10}: the dancer lengthens its incoming span by (L_arm + R) sin(gamma) and its
    outgoing span by (L_arm - R) sin(gamma)."""
    line = dancer_line()
    result = simulate(line, Scenario(profile=constant_speed(0.0), duration=2.0,
                                     control=ideal_control(), initial_tension=120.0, dt=1e-4))
    gamma = result.dancer_angle("dancer")
    assert np.allclose(result.span_length("span a"), 0.8 + (0.3 + 0.0381) * np.sin(gamma), rtol=0, atol=1e-14)
    assert np.allclose(result.span_length("span b"), 0.8 + (0.3 - 0.0381) * np.sin(gamma), rtol=0, atol=1e-14)
