"""Wound rolls (physics-notes 2): the rewind {4}, the open-loop torque control, the inertia
law J(R) and the wound-in tension t_0, each against a closed form or an independent
formulation.

The test lines are one span long: a wound roll and a speed-set roller. The span is short
(0.25 m) on purpose: the roll and the span form a lightly damped oscillator whose
transient decays at about v / (2 L) = 4 /s, so a 5 s run ends about 1e-7 N from its
steady state. 5 s at dt = 1e-4 s is 50,000 steps, on the general kernel."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import quad

from conftest import WEB, ideal_roller
from webline import (
    Bearing, IdealSpeed, Line, Motor, Rewind, Scenario, Span, SpeedProfile, TorqueControl, Unwind, simulate,
)

V = 2.0  # line speed [m/s]
HOLD = 90.0  # tension the open-loop torque holds [N]
B = 1e-3  # roll bearing, viscous [N m s/rad]: B omega / R = 0.2 N at 2 m/s on a 0.1 m roll
L = 0.25  # span [m]
DT = 1e-4
#: a geared motor, so that J(R) includes the reflected J_m / GR^2; shaft torque K_m u / GR
MOTOR = Motor(torque_constant=1.0, inertia=2e-3, gear_ratio=2.0)
ROLL = dict(radius=0.1, core_radius=0.04, core_inertia=0.01, motor=MOTOR, bearing=Bearing(viscous=B))


def inertia_from_geometry(roll, radius: float) -> float:
    """J(R) computed independently of the code: core and spindle, the motor reflected
    through its gear, and the wound web as rings of radius r and mass rho w 2 pi r dr,
    each contributing r^2 dm: the integral of rho w 2 pi r^3 dr from the core to R."""
    wound, _ = quad(lambda r: WEB.density * WEB.width * 2.0 * math.pi * r**3, roll.core_radius, radius,
                    epsabs=0.0, epsrel=1e-13)
    return roll.core_inertia + roll.motor.inertia / roll.motor.gear_ratio**2 + wound


def shaft_torque_per_amp(motor: Motor) -> float:
    return motor.torque_constant / motor.gear_ratio


def rewind_line() -> Line:
    """Speed-set roller A -> span -> rewind."""
    return Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span", length=L),
                                   Rewind(name="rewind", **ROLL)])


def unwind_line(wound_in_tension=None) -> Line:
    """Unwind -> span -> speed-set pull roll C."""
    return Line(web=WEB, elements=[Unwind(name="unwind", wound_in_tension=wound_in_tension, **ROLL),
                                   Span(name="span", length=L), ideal_roller("roller C")])


@lru_cache(maxsize=None)
def rewind_run(initial_tension=HOLD, profile=SpeedProfile([(0.0, V)]), duration=5.0, interval=1e-3):
    """The rewind pulling with the open-loop torque HOLD x R(t), roller A at the line speed."""
    sc = Scenario(profile=profile, duration=duration, dt=DT, output_interval=interval,
                  control={"roller A": IdealSpeed(), "rewind": TorqueControl(tension=HOLD)},
                  initial_tension=initial_tension)
    return simulate(rewind_line(), sc)


@lru_cache(maxsize=None)
def unwind_run(wound_in_tension=None):
    """The unwind braking with the open-loop torque HOLD x R(t) against the pull roll at V,
    from a span at 60 N (the control has to bring it to HOLD)."""
    sc = Scenario(profile=SpeedProfile([(0.0, V)]), duration=5.0, dt=DT, output_interval=1e-3,
                  control={"roller C": IdealSpeed(), "unwind": TorqueControl(tension=HOLD)}, initial_tension=60.0)
    return simulate(unwind_line(wound_in_tension), sc)


def test_rewind_radius_grows_one_web_thickness_per_turn():
    """dR/dt = h v / (2 pi R) (physics-notes 2) is one thickness h per turn: R - R_0 =
    h theta / (2 pi), theta the angle the roll turned (the integral of omega, by the
    trapezoid rule on the samples). And at a steady surface speed v its closed form is
    R(t) = sqrt(R_1^2 + h v (t - t_1) / pi) (the roll's cross-section grows by h per metre
    wound on).

    Tolerances: per turn, the trapezoid rule on 1 ms samples of a smooth omega (measured
    6e-13 m against a growth of 0.81 mm over 16 turns): 1e-10 m. The closed form takes v
    constant; the run's v departs from its mean by dv, which moves R by at most
    h max|dv| (t - t_1) / (2 pi R_1): that bound, computed from the run."""
    result = rewind_run()
    radius, speed, t = result.radius("rewind"), result.speed("rewind"), result.time
    omega = speed / radius
    turned = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    h = WEB.thickness
    assert radius[-1] - radius[0] > 10 * h  # many turns wound on: the law is exercised
    assert np.max(np.abs((radius - radius[0]) - h * turned / (2.0 * math.pi))) < 1e-10

    steady = t >= 1.0  # the start-up transient (from the initial tension) has decayed
    v = speed[steady].mean()
    t1, r1 = t[steady][0], radius[steady][0]
    closed_form = np.sqrt(r1**2 + h * v * (t[steady] - t1) / math.pi)
    bound = h * np.max(np.abs(speed[steady] - v)) * (t[-1] - t1) / (2.0 * math.pi * r1)
    assert np.max(np.abs(radius[steady] - closed_form)) <= bound + 1e-15


@pytest.mark.parametrize("roll", ["unwind", "rewind"])
def test_open_loop_torque_holds_its_tension_less_drag_and_inertia(roll):
    """Open-loop torque control (CTRL_TORQUE) applies |torque| = HOLD x R(t), braking at
    the unwind ({3}) and pulling at the rewind ({4}); the current follows R(t). At a steady
    surface speed v the roll's balance J(R) domega/dt = +-(R t - HOLD R) - B omega gives
    the span tension in closed form:

    - unwind (the web pulls the roll against the brake): t = HOLD + (B omega + J(R) domega/dt) / R,
      the roll shrinking, domega/dt = + h v^2 / (2 pi R^3);
    - rewind (the motor pulls the web): t = HOLD - (B omega + J(R) domega/dt) / R,
      the roll growing, domega/dt = - h v^2 / (2 pi R^3);

    with J(R) from the geometry (:func:`inertia_from_geometry`). The unwind starts from a
    60 N span, so the control itself has to bring the tension there.

    Tolerance 1e-5 N: the transient decays at about v / (2 L) = 4 /s, leaving ~1e-7 N after
    5 s (measured 2e-7 N); the bearing term is 0.2 N and the inertia term 0.014 N, so 1e-5 N
    resolves both."""
    if roll == "unwind":
        result, sense = unwind_run(), -1.0
    else:
        result, sense = rewind_run(initial_tension=60.0), 1.0
    roller = Unwind(name="u", **ROLL) if roll == "unwind" else Rewind(name="r", **ROLL)
    radius, speed = result.radius(roll)[-1], result.speed(roll)[-1]
    omega = speed / radius
    angular_accel = -sense * WEB.thickness * speed**2 / (2.0 * math.pi * radius**3)
    expected = HOLD - sense * (B * omega + inertia_from_geometry(roller, radius) * angular_accel) / radius
    assert result.tension("span")[-1] == pytest.approx(expected, abs=1e-5)
    # the command: shaft torque sense * HOLD * R(t), at every sample (round-off only)
    current = sense * HOLD * result.radius(roll) / shaft_torque_per_amp(MOTOR)
    assert np.allclose(result.current(roll), current, rtol=1e-12, atol=0.0)


def test_accelerating_rewind_needs_the_torque_of_its_inertia_J_of_R():
    """While the line accelerates (2 to 4 m/s in 2 s, rounded corners), the rewind's net
    torque HOLD R - R t - B omega equals J(R) domega/dt at every instant, with J(R) the
    inertia of core, reflected motor and wound web computed from the geometry
    (:func:`inertia_from_geometry`), not J_const + (pi/2) rho w (R^4 - R_core^4) of the code.
    The roll accelerates at about 10 rad/s^2 and the web tension drops by J(R) domega/dt / R
    = 4.3 N. domega/dt is the central difference of omega sampled at every step.

    Tolerance 1e-6 relative: the central difference's error, dt^2 / 6 omega''' / omega'
    (measured 4e-8). It fails for a law off by more: the momentum-incorrect d(J omega)/dt
    (an extra dJ/dt omega, 2 % here), or any error in the wound-material coefficient."""
    profile = SpeedProfile([(0.0, V), (0.5, V), (2.5, 2.0 * V)], rounding=0.2)
    result = rewind_run(profile=profile, duration=2.0, interval=DT)
    radius, tension = result.radius("rewind"), result.tension("span")
    omega = result.speed("rewind") / radius
    angular_accel = (omega[2:] - omega[:-2]) / (2.0 * DT)
    net_torque = (HOLD - tension[1:-1]) * radius[1:-1] - B * omega[1:-1]
    t = result.time[1:-1]
    ramp = (t > 1.2) & (t < 1.9)  # on the ramp, clear of the corner's rounding and its ringing
    assert np.all(angular_accel[ramp] > 9.0)
    inertia = np.array([inertia_from_geometry(Rewind(name="r", **ROLL), r) for r in radius[1:-1][ramp]])
    assert np.max(np.abs(net_torque[ramp] / angular_accel[ramp] / inertia - 1.0)) < 1e-6


@pytest.mark.parametrize("wound_in", [50.0, None], ids=["given", "default"])
def test_web_leaves_the_unwind_with_its_wound_in_strain(wound_in):
    """The web leaves the unwind roll with the strain it was wound with (physics-notes 2):
    in the span's equation {5} the upstream tension is the wound-in tension t_0 (default:
    the initial tension of the span, 60 N here). At steady state the span obeys the steady
    draw formula (physics-notes 7) with t_{n-1} = t_0:
    t_1 = (EA (v_2 - v_1) + v_1 t_0) / v_2, v_1 the unwind's and v_2 the pull roll's surface
    speed. The open-loop torque holds t_1 near 90 N, so the unwind turns at the speed the
    draw needs (v_1 / v_2 = (EA - t_1) / (EA - t_0): 0.1 % slower than the pull roll for
    t_0 = 50 N). The state is quasi-steady only: as the roll shrinks the tension the torque
    holds rises (B omega / R grows), by 6.5e-4 N/s, which {5} carries as a further
    - L dt_1/dt / v_2 (8e-5 N); dt_1/dt is the slope of the last 0.5 s of tension.

    Tolerance 1e-5 N: what is left of the transient (~1e-7 N at the span's 30 Hz mode, whose
    rate enters as L / v_2 times 190 /s times that: 3e-6 N; measured 1.5e-6 N). A t_0 taken
    from anywhere else (the span's own tension, or the other case's value) is off by 10 to
    40 N."""
    result = unwind_run(wound_in)
    t0 = 60.0 if wound_in is None else wound_in
    v1, v2 = result.speed("unwind")[-1], result.speed("roller C")[-1]
    tension = result.tension("span")
    last = result.time >= result.time[-1] - 0.5
    drift = np.polyfit(result.time[last], tension[last], 1)[0]
    assert 5e-4 < drift < 8e-4  # B h v^2 / (pi R^4) = 6.5e-4 N/s, plus the inertia term's 2e-5
    assert tension[-1] == pytest.approx((WEB.EA * (v2 - v1) + v1 * t0 - L * drift) / v2, abs=1e-5)
