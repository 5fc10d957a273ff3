"""The band brake (physics-notes 6) and the Stribeck bearing (physics-notes 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import BandBrake, Bearing, Idler, Line, LineDefinitionError, Scenario, Span, SpeedProfile
from webline import TorqueDisturbance, simulate

R = 0.0381
T0 = 90.0
INERTIA = 3.5e-3
#: A cloth over a quarter of the roller with mu_c = 0.3: e^{mu_c theta_c} = 1.602.
CLOTH = dict(wrap=math.pi / 2, cof=0.3)


def brake_line(brake: BandBrake | None, cof: float | None = None, bearing: Bearing = Bearing(viscous=1e-5)) -> Line:
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 9", radius=R, inertia=INERTIA, wrap=math.pi / 2, cof=cof, bearing=bearing,
              band_brake=brake),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])


def run(line, speed, duration, slip_model="none", disturbances=(), dt=1e-4):
    scenario = Scenario(profile=SpeedProfile([(0.0, speed)]), duration=duration, control=ideal_control(),
                        initial_tension=T0, dt=dt, output_interval=1e-3, slip_model=slip_model,
                        disturbances=disturbances)
    return simulate(line, scenario)


def test_turning_roller_drag_and_meter_match_the_capstan_closed_forms():
    """While the roller turns: meter = W e^{mu_c theta_c}, and at steady state the
    tension difference the web supplies is the drag W (e^{mu_c theta_c} - 1) plus the
    bearing's B omega / R and what is left of the idler's deceleration J domega/dt / R
    (physics-notes 6 and 7; 1e-6 N: the rate is a 2 ms central difference, which the
    idler's residual rocking on its spans blurs at the 1e-7 N level)."""
    brake = BandBrake(weight=10.0, start=0.5, **CLOTH)
    result = run(brake_line(brake), 2.0, 9.0)
    meter = result.brake_meter("idler 9")
    assert np.all(meter[result.time < 0.5] == 0.0)
    assert meter[-1] == pytest.approx(10.0 * math.exp(0.3 * math.pi / 2), rel=1e-12)
    omega = result.speed("idler 9") / R
    rate = (omega[-1] - omega[-3]) / (result.time[-1] - result.time[-3])
    balance = brake.drag_force + (1e-5 * omega[-2] + INERTIA * rate) / R
    difference = result.tension("span 1")[-2] - result.tension("span 0")[-2]
    assert difference == pytest.approx(balance, abs=1e-6)


def test_stopped_roller_under_the_cloth_stays_stopped_while_the_web_slides():
    """A heavy weight stops the idler; the web then slides over it (stick/slip model)
    and the cloth holds it at exactly zero speed, never driving it backwards: the
    friction torque of the sliding web, R t_in (e^{mu theta} - 1), is below what the
    cloth holds, R W (e^{mu_c theta_c} - 1). The meter then reads W plus the holding force."""
    brake = BandBrake(weight=80.0, **CLOTH)  # holds up to 48 N at the surface; the web gives about 40 N
    result = run(brake_line(brake, cof=0.24), 2.0, 1.0, slip_model="stick_slip")
    speed = result.speed("idler 9")
    stopped = np.nonzero(speed == 0.0)[0]
    assert stopped.size > 0
    assert np.all(speed[stopped[0]:] == 0.0)
    assert np.all(speed >= 0.0)
    assert np.all(result.slip_mode("idler 9")[stopped[0]:] == 1)
    t_in, t_out = result.tension("span 0")[-1], result.tension("span 1")[-1]
    assert result.brake_meter("idler 9")[-1] == pytest.approx(80.0 + (t_out - t_in), rel=1e-9)


def test_cloth_holds_a_roller_at_rest_below_breakaway_and_releases_above():
    """Static holding: a stopped line (profile at 0) with the weight on; a torque that
    the cloth can hold leaves the idler exactly at rest; one just above the holding
    limit R W (e^{mu_c theta_c} - 1) turns it; backwards the limit is R W (1 - e^{-mu_c theta_c})."""
    brake = BandBrake(weight=10.0, **CLOTH)
    forward_limit = R * brake.drag_force
    backward_limit = R * 10.0 * (1 - 1 / brake.capstan)
    for torque, moves in ((0.95 * forward_limit, False), (1.05 * forward_limit, True),
                          (-0.95 * backward_limit, False), (-1.05 * backward_limit, True)):
        result = run(brake_line(brake), 0.0, 0.3,
                     disturbances=[TorqueDisturbance(element="idler 9", torque=torque, start=0.1)])
        moved = np.any(result.speed("idler 9") != 0.0)
        assert moved == moves, torque


def test_band_brake_inputs_are_checked():
    """A negative weight or a cloth wrap out of range is an error naming the field."""
    with pytest.raises(LineDefinitionError, match="weight"):
        BandBrake(weight=-1.0, **CLOTH)
    with pytest.raises(LineDefinitionError, match="wrap"):
        BandBrake(weight=1.0, wrap=7.0, cof=0.3)


def test_stribeck_bearing_breakaway_and_running_torque():
    """Stribeck bearing M(omega) = M_c + (M_s - M_c) exp(-(omega/omega_s)^2): a stopped
    idler holds a torque below M_s (here above M_c: the Stribeck peak is what holds it),
    and turning, the tension difference balances (M(omega) + B omega + J domega/dt) / R
    (1e-6 N: the rate is a 2 ms central difference, blurred by residual rocking)."""
    bearing = Bearing(viscous=1e-5, coulomb=0.01, static=0.03, stribeck_speed=50.0)
    line = brake_line(None, bearing=bearing)
    held = run(line, 0.0, 0.3, disturbances=[TorqueDisturbance(element="idler 9", torque=0.025, start=0.1)])
    assert np.all(held.speed("idler 9") == 0.0)
    freed = run(line, 0.0, 0.3, disturbances=[TorqueDisturbance(element="idler 9", torque=0.035, start=0.1)])
    assert np.any(freed.speed("idler 9") > 0.0)
    turning = run(line, 2.0, 9.0)  # omega = 52 rad/s, on the Stribeck slope
    omega = turning.speed("idler 9") / R
    rate = (omega[-1] - omega[-3]) / (turning.time[-1] - turning.time[-3])
    difference = turning.tension("span 1")[-2] - turning.tension("span 0")[-2]
    torque = bearing.running_torque(omega[-2]) + 1e-5 * omega[-2] + INERTIA * rate
    assert difference == pytest.approx(torque / R, abs=1e-6)
    assert bearing.running_torque(omega[-2]) > bearing.coulomb * 1.1
