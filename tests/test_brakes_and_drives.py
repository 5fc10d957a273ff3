"""Brakes that hold (the friction brake, the band brake's weight profile), open-loop
drives (shaft torque, constant current, the tension-holding torque) and the warning
for a roller a disturbance drives backwards (issue 10)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import (
    BandBrake, Bearing, ConstantCurrent, DrivenRoller, FrictionBrake, Idler, Line, LineDefinitionError, Motor,
    Rewind, Scenario, ShaftTorque, Span, SpeedProfile, TorqueControl, TorqueDisturbance, Unwind, simulate,
)
from webline.compile import compile_line
from webline.kernel import layout as K
from webline.kernel.rhs import line_rhs
from webline.outputs import summary

R = 0.0381
T0 = 90.0
INERTIA = 3.5e-3
VISCOUS = 1e-5
#: A cloth over a quarter of the roller with mu_c = 0.3: e^{mu_c theta_c} = 1.602.
CLOTH = dict(wrap=math.pi / 2, cof=0.3)


def braked_line(friction_brake=None, band_brake=None, cof=0.24) -> Line:
    """Ideal roller A -> span 0 -> idler 9 (web cof 0.24 over 90 deg) -> span 1 -> ideal roller C."""
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 9", radius=R, inertia=INERTIA, wrap=math.pi / 2, cof=cof, bearing=Bearing(viscous=VISCOUS),
              friction_brake=friction_brake, band_brake=band_brake),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])


def run(line, duration, *, speed=2.0, slip_model="none", disturbances=(), control=None, dt=1e-4, interval=1e-3):
    scenario = Scenario(profile=SpeedProfile([(0.0, speed)]), duration=duration,
                        control=control or ideal_control(), initial_tension=T0, dt=dt, output_interval=interval,
                        slip_model=slip_model, disturbances=disturbances)
    return simulate(line, scenario)


def rhs_at(compiled, t, y, direction):
    """The kernel's dy/dt and per-roller outputs at (t, y), every roller turning in
    ``direction`` (a friction mode the stiction logic would give a turning roller)."""
    n_r = compiled.ri.shape[0]
    dy = np.zeros_like(y)
    ro = np.zeros((n_r, K.N_RO))
    so = np.zeros((compiled.si.shape[0], K.N_SO))
    stuck = np.zeros(n_r, dtype=np.int64)
    directions = np.full(n_r, float(direction))
    slip_mode = np.zeros(n_r, dtype=np.int64)
    line_rhs(t, y, dy, compiled.ri, compiled.rp, compiled.si, compiled.sp, compiled.gp, compiled.knot_t,
             compiled.knot_v, compiled.di, compiled.df, stuck, directions, slip_mode, ro, so)
    return dy, ro


def turning_state(compiled, omega, tensions):
    """The compiled initial state with roller speeds ``omega`` (by roller index) and the span tensions given."""
    y = compiled.y0.copy()
    for i, value in omega.items():
        y[compiled.ri[i, K.RI_OMEGA]] = value
    for k, tension in enumerate(tensions):
        y[compiled.si[k, K.SI_TENSION]] = tension
    return y


# -- A. brakes that hold ------------------------------------------------------------------

#: Brake torque rising from 0 at 0.5 s to 4 N m at 1.5 s, then held: it passes what the
#: sliding web can drive the idler with, R t_in (e^{mu theta} - 1) = 0.0381 * 90 * 0.458 = 1.57 N m.
RISING = FrictionBrake(points=((0.0, 0.0), (0.5, 0.0), (1.5, 4.0)))


def test_rising_friction_brake_stops_the_idler_and_holds_it_at_exactly_zero():
    """A braked idler under a rising friction-brake torque: once the torque passes what
    the web (sliding over it, stick/slip model) can drive it with, the idler decelerates,
    stops and stays at exactly zero speed while the web slides; it never turns backwards
    (a friction brake only opposes motion)."""
    result = run(braked_line(friction_brake=RISING), 2.5, slip_model="stick_slip")
    speed = result.speed("idler 9")
    stopped = np.nonzero(speed == 0.0)[0]
    assert stopped.size > 0 and result.time[stopped[0]] < 2.0
    assert np.all(speed[stopped[0]:] == 0.0)
    assert np.all(speed >= 0.0)
    assert np.all(result.slip_mode("idler 9")[stopped[0]:] == 1)  # the web slides over the held idler
    assert result.statistics.warnings == []
    level = result.to_pandas()["brake torque idler 9 [N m]"].to_numpy()
    np.testing.assert_allclose(level, [RISING.torque_at(t) for t in result.time], rtol=1e-12, atol=1e-12)


def test_friction_brake_drag_while_turning_is_its_profile_value():
    """J domega/dt = R (t_out - t_in) - T_brake(t) sgn(omega) - B omega on a turning idler,
    T_brake(t) the profile (piecewise linear through the points), both senses of rotation.
    Checked on the kernel's right-hand side against the closed form; 1e-12 relative:
    the two sides differ by rounding only."""
    compiled = compile_line(braked_line(friction_brake=RISING), Scenario(
        profile=SpeedProfile([(0.0, 2.0)]), duration=2.0, control=ideal_control(), initial_tension=T0))
    for t, brake in ((0.2, 0.0), (0.75, 1.0), (1.2, 2.8), (3.0, 4.0)):
        assert RISING.torque_at(t) == pytest.approx(brake, abs=1e-12)
        for omega in (40.0, -40.0):
            t_in, t_out = 80.0, 95.0
            y = turning_state(compiled, {1: omega}, [t_in, t_out])
            dy, ro = rhs_at(compiled, t, y, math.copysign(1.0, omega))
            expected = R * (t_out - t_in) - brake * math.copysign(1.0, omega) - VISCOUS * omega
            assert INERTIA * dy[compiled.ri[1, K.RI_OMEGA]] == pytest.approx(expected, rel=1e-12, abs=1e-15)
            assert ro[1, K.RO_BRAKE_TORQUE] == pytest.approx(brake, abs=1e-12)


def test_friction_brake_decelerates_a_sliding_idler_at_the_closed_form_rate():
    """Simulated: while the web slides over the idler (stick/slip, torque R (t_out - t_in)
    exact for a massless web) and the idler still turns, J domega/dt =
    R (t_out - t_in) - T_brake(t) - B omega along the run, domega/dt from a central
    difference of the saved speed (saved every step). Tolerance 2e-4 N m: the central
    difference over 2e-4 s errs by about (dt^2 / 6) J omega''' with omega''' from the
    span oscillations (~1e3 rad/s^3 here), far below that; the brake rises at 4 N m/s."""
    result = run(braked_line(friction_brake=RISING), 1.6, slip_model="stick_slip", dt=1e-4, interval=1e-4)
    time, omega = result.time, result.speed("idler 9") / R
    t_in, t_out = result.tension("span 0"), result.tension("span 1")
    mode = result.slip_mode("idler 9")
    checked = 0
    for k in range(1, len(time) - 1):
        if mode[k - 1] == mode[k] == mode[k + 1] == 1 and omega[k + 1] > 0 and not 0.49 < time[k] < 0.51:
            rate = (omega[k + 1] - omega[k - 1]) / (time[k + 1] - time[k - 1])
            expected = R * (t_out[k] - t_in[k]) - RISING.torque_at(time[k]) - VISCOUS * omega[k]
            assert INERTIA * rate == pytest.approx(expected, abs=2e-4)
            checked += 1
    assert checked > 100  # the idler slid and turned for a while


def test_band_brake_weight_profile_gives_drag_w_of_t_times_capstan_minus_one():
    """A band brake whose weight follows points: on a turning idler the drag at the surface
    is W(t) (e^{mu_c theta_c} - 1) forward and W(t) (1 - e^{-mu_c theta_c}) backward
    (kernel right-hand side vs closed form, rounding only: 1e-12); in a run the meter reads
    W(t) e^{mu_c theta_c} at every sample while the idler turns forward."""
    brake = BandBrake(points=((0.0, 0.0), (0.2, 0.0), (1.0, 12.0), (1.0, 6.0)), **CLOTH)
    capstan = math.exp(0.3 * math.pi / 2)
    compiled = compile_line(braked_line(band_brake=brake, cof=None), Scenario(
        profile=SpeedProfile([(0.0, 2.0)]), duration=2.0, control=ideal_control(), initial_tension=T0))
    for t, weight in ((0.1, 0.0), (0.6, 6.0), (0.999, 11.985), (1.5, 6.0)):
        assert brake.weight_at(t) == pytest.approx(weight, rel=1e-12, abs=1e-12)
        for omega, drag in ((40.0, weight * (capstan - 1.0)), (-40.0, -weight * (1.0 - 1.0 / capstan))):
            y = turning_state(compiled, {1: omega}, [80.0, 95.0])
            dy, _ = rhs_at(compiled, t, y, math.copysign(1.0, omega))
            expected = R * (95.0 - 80.0) - R * drag - VISCOUS * omega
            assert INERTIA * dy[compiled.ri[1, K.RI_OMEGA]] == pytest.approx(expected, rel=1e-12, abs=1e-15)
    result = run(braked_line(band_brake=brake, cof=None), 1.5)
    turning = result.speed("idler 9") > 0
    assert np.all(turning)
    expected = np.array([brake.weight_at(t) for t in result.time]) * capstan
    np.testing.assert_allclose(result.brake_meter("idler 9"), expected, rtol=1e-12, atol=1e-12)


def test_friction_brake_holds_a_stopped_roller_up_to_its_current_torque():
    """Line at rest, a constant 1 N m brake on the idler: an applied torque of 0.95 N m
    leaves it exactly at rest, 1.05 N m turns it, in the torque's sense (in either sense;
    the adhering web then winds up against it and it stops again)."""
    brake = FrictionBrake(torque=1.0)
    for torque, moves in ((0.95, False), (1.05, True), (-0.95, False), (-1.05, True)):
        result = run(braked_line(friction_brake=brake), 0.2, speed=0.0,
                     disturbances=[TorqueDisturbance(element="idler 9", torque=torque, start=0.05)])
        speed = result.speed("idler 9")
        assert np.any(speed != 0.0) == moves, torque
        assert np.all(speed * np.sign(torque) >= 0.0)  # only ever in the torque's sense


def test_friction_brake_holds_a_motorless_unwind_until_its_window_ends():
    """Not only idlers carry the brake: a shaft-torque unwind (no motor) pulled backwards
    by 0.5 N m is held at rest by a 1 N m brake (exactly zero speed), and turns once the
    brake's window ends at 0.1 s."""
    line = Line(web=WEB, elements=[
        Unwind(name="unwind", radius=0.1, core_radius=0.04, core_inertia=0.01,
               friction_brake=FrictionBrake(torque=1.0, end=0.1)),
        Span(name="span 0", length=1.0), ideal_roller("roller C")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=0.2, initial_tension=0.0, exit_tension=0.0,
                        control={"unwind": ShaftTorque(torque=-0.5), "roller C": ideal_control()["roller C"]},
                        dt=1e-4, output_interval=1e-3)
    result = simulate(line, scenario)
    speed = result.speed("unwind")
    assert np.all(speed[result.time < 0.1] == 0.0)
    assert speed[-1] < 0.0  # the shaft torque turns it once the brake is off


def test_profiles_are_checked():
    """A brake level is never negative, the forms do not mix, and times do not decrease:
    each error names the field."""
    with pytest.raises(LineDefinitionError, match="rate"):
        FrictionBrake(torque=1.0, rate=-0.5)  # negative after 2 s, with no end
    with pytest.raises(LineDefinitionError, match="torque"):
        FrictionBrake()
    with pytest.raises(LineDefinitionError, match="points"):
        FrictionBrake(torque=1.0, points=((0.0, 1.0),))
    with pytest.raises(LineDefinitionError, match=r"points\[1\]"):
        FrictionBrake(points=((1.0, 1.0), (0.5, 2.0)))
    with pytest.raises(LineDefinitionError, match=r"points\[0\]"):
        BandBrake(points=((0.0, -1.0),), **CLOTH)


def test_disturbance_that_reverses_a_roller_is_a_warning_in_the_statistics_and_summary():
    """A braking disturbance (an applied torque) larger than what the sliding web can turn
    the idler with stops it and drives it backwards: the run says so. The same level as a
    friction brake holds the idler at zero and gives no warning."""
    pull = [TorqueDisturbance(element="idler 9", torque=-3.0, start=0.2)]
    result = run(braked_line(), 1.0, slip_model="stick_slip", disturbances=pull)
    assert result.speed("idler 9").min() < 0.0
    assert len(result.statistics.warnings) == 1
    warning = result.statistics.warnings[0]
    assert "'idler 9'" in warning and "backwards" in warning
    assert summary(result)["statistics"]["warnings"] == [warning]
    held = run(braked_line(friction_brake=FrictionBrake(torque=3.0, start=0.2)), 1.0, slip_model="stick_slip")
    assert held.speed("idler 9").min() == 0.0
    assert held.statistics.warnings == []


# -- B. open-loop drives ------------------------------------------------------------------

def driven_line(motor) -> Line:
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        DrivenRoller(name="pull roll", radius=R, inertia=INERTIA, wrap=1.0, motor=motor,
                     bearing=Bearing(viscous=VISCOUS)),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])


def drive_scenario(controller) -> Scenario:
    return Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=1.0, initial_tension=T0,
                    control={**ideal_control(), "pull roll": controller})


MOTOR = Motor(torque_constant=0.6, gear_ratio=0.25, current_limit=5.0, damping=2e-5, inertia=1e-4)


@pytest.mark.parametrize("motor", [None, MOTOR])
def test_shaft_torque_accelerates_at_the_closed_form_rate(motor):
    """Constant shaft torque T with the web tensions known: J domega/dt =
    T + R (t_out - t_in) - B omega, with J and B including the motor's reflected inertia
    J_m / GR^2 and damping when there is one; no motor at all is needed (1e-12: rounding)."""
    T = 0.8
    compiled = compile_line(driven_line(motor), drive_scenario(ShaftTorque(torque=T)))
    inertia = INERTIA + (MOTOR.inertia / MOTOR.gear_ratio ** 2 if motor else 0.0)
    viscous = VISCOUS + (MOTOR.damping if motor else 0.0)
    y = turning_state(compiled, {1: 50.0}, [70.0, 88.0])
    dy, ro = rhs_at(compiled, 0.3, y, 0.0)
    expected = (T + R * (88.0 - 70.0) - viscous * 50.0) / inertia
    assert dy[compiled.ri[1, K.RI_OMEGA]] == pytest.approx(expected, rel=1e-12)


def test_shaft_torque_steady_state_tension_step_in_a_run():
    """Simulated: a pull roll under shaft torque T between two rollers at the same speed
    settles with the web adhering at line speed, where torque balance gives
    t_in - t_out = (T - B omega - J domega/dt) / R, the last term what is left of the spans'
    ringing after 3 s (a 2 ms central difference; 1e-6 N: what that difference blurs)."""
    T = 0.8
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=3.0, initial_tension=T0, dt=1e-4,
                        output_interval=1e-3, control={**ideal_control(), "pull roll": ShaftTorque(torque=T)})
    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        DrivenRoller(name="pull roll", radius=R, inertia=INERTIA, wrap=1.0, bearing=Bearing(viscous=0.02)),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])
    result = simulate(line, scenario)
    omega = result.speed("pull roll") / R
    rate = (omega[-1] - omega[-3]) / (result.time[-1] - result.time[-3])
    step = result.tension("span 0")[-2] - result.tension("span 1")[-2]
    assert step == pytest.approx((T - 0.02 * omega[-2] - INERTIA * rate) / R, abs=1e-6)


@pytest.mark.parametrize("current, delivered", [(3.0, 3.0), (8.0, 5.0), (-9.0, -5.0)])
def test_constant_current_torque_is_km_u_over_gr_clipped_at_the_limit(current, delivered):
    """Constant current u: shaft torque K_m u / GR (paper {7}, GR = shaft turns per motor
    turn), u clipped at the current limit (5 A); the recorded current is the delivered one."""
    compiled = compile_line(driven_line(MOTOR), drive_scenario(ConstantCurrent(current=current)))
    inertia = INERTIA + MOTOR.inertia / MOTOR.gear_ratio ** 2
    viscous = VISCOUS + MOTOR.damping
    y = turning_state(compiled, {1: 50.0}, [70.0, 88.0])
    dy, ro = rhs_at(compiled, 0.3, y, 0.0)
    motor_torque = MOTOR.torque_constant * delivered / MOTOR.gear_ratio
    assert ro[1, K.RO_CURRENT] == delivered
    expected = (motor_torque + R * (88.0 - 70.0) - viscous * 50.0) / inertia
    assert dy[compiled.ri[1, K.RI_OMEGA]] == pytest.approx(expected, rel=1e-12)


def wound_line(motor) -> Line:
    return Line(web=WEB, elements=[
        Unwind(name="unwind", radius=0.2, core_radius=0.05, core_inertia=0.02, motor=motor),
        Span(name="span 0", length=1.0), ideal_roller("roller B"), Span(name="span 1", length=1.0),
        Rewind(name="rewind", radius=0.1, core_radius=0.05, core_inertia=0.02, motor=motor)])


def test_tension_holding_torque_control_is_tension_times_radius():
    """TorqueControl (CTRL_TORQUE): |motor torque| = tension x R(t), braking at the unwind
    and pulling at the rewind, with the current through K_m / GR; the roll inertia is
    J(R) = J_core + J_m / GR^2 + (pi/2) rho w (R^4 - R_core^4) (physics-notes 2). Radii
    taken off the roll-start values to check R is the state's. 1e-12: rounding."""
    motor = Motor(torque_constant=0.6, gear_ratio=0.25, current_limit=1e6)
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=1.0, initial_tension=T0,
                        control={"unwind": TorqueControl(tension=60.0), "rewind": TorqueControl(tension=50.0),
                                 "roller B": ideal_control()["roller A"]})
    compiled = compile_line(wound_line(motor), scenario)
    y = turning_state(compiled, {0: 12.0, 2: 25.0}, [70.0, 88.0])
    radii = {0: 0.18, 2: 0.12}
    for i, radius in radii.items():
        y[compiled.ri[i, K.RI_RADIUS]] = radius
    dy, ro = rhs_at(compiled, 0.3, y, 0.0)
    for i, tension, t_in, t_out, omega, sense in ((0, 60.0, 0.0, 70.0, 12.0, -1.0), (2, 50.0, 88.0, 0.0, 25.0, 1.0)):
        radius = radii[i]
        inertia = 0.02 + 0.5 * math.pi * WEB.density * WEB.width * (radius ** 4 - 0.05 ** 4)
        motor_torque = sense * tension * radius
        assert ro[i, K.RO_CURRENT] * motor.torque_constant / motor.gear_ratio == pytest.approx(motor_torque, rel=1e-12)
        expected = (motor_torque + radius * (t_out - t_in)) / inertia
        assert dy[compiled.ri[i, K.RI_OMEGA]] == pytest.approx(expected, rel=1e-12)


def test_motor_fields_a_control_does_not_use_are_optional():
    """A shaft-torque drive needs no motor (nor a torque constant); a current-commanding
    control without the torque constant is an error naming the roller and motor.torque_constant;
    without a motor at all, one naming the motor."""
    compile_line(driven_line(None), drive_scenario(ShaftTorque(torque=0.1)))
    compile_line(driven_line(Motor(inertia=1e-4)), drive_scenario(ShaftTorque(torque=0.1)))
    with pytest.raises(LineDefinitionError) as error:
        compile_line(driven_line(Motor(inertia=1e-4)), drive_scenario(ConstantCurrent(current=1.0)))
    assert error.value.element == "pull roll" and error.value.field == "motor.torque_constant"
    with pytest.raises(LineDefinitionError) as error:
        compile_line(wound_line(None), Scenario(
            profile=SpeedProfile([(0.0, 2.0)]), duration=1.0, initial_tension=T0,
            control={"unwind": TorqueControl(tension=60.0), "rewind": ShaftTorque(torque=1.0),
                     "roller B": ideal_control()["roller A"]}))
    assert error.value.element == "unwind" and error.value.field == "motor"


# -- C. roughness: absent = not given, 0 = perfectly smooth ---------------------------------

def test_smooth_roller_loses_traction_to_the_film_while_one_without_roughness_stays_dry():
    """Air entrainment on two stick/slip idlers: one with roughness 0 (perfectly smooth)
    has mu_eff = 0 as soon as a film exists (h0 > 0 for any speed: the OSU rule with
    sigma = 0), the one with no roughness given keeps its dry mu (its capstan limit
    stays e^{mu theta}, no film is computed for it)."""
    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="smooth", radius=R, inertia=INERTIA, wrap=math.pi / 2, cof=0.24, roughness=0.0),
        Span(name="span 1", length=1.0),
        Idler(name="dry", radius=R, inertia=INERTIA, wrap=math.pi / 2, cof=0.24),
        Span(name="span 2", length=1.0), ideal_roller("roller C")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0), (0.2, 2.0)]), duration=0.4, initial_tension=T0,
                        control={"roller A": ideal_control()["roller A"], "roller C": ideal_control()["roller C"]},
                        slip_model="stick_slip", air_entrainment=True, dt=1e-4, output_interval=1e-3)
    compiled = compile_line(line, scenario)
    assert compiled.rp[1, K.RP_AIR_FILM_COEF] > 0 and compiled.rp[1, K.RP_ROUGHNESS] == 0.0  # smooth
    assert compiled.rp[2, K.RP_AIR_FILM_COEF] == 0.0  # dry: no roughness given
    result = simulate(line, scenario)
    film = result.film_height("smooth")
    moving = (result.time > 0.05) & (film > 0)
    assert np.count_nonzero(moving) > 100
    assert np.all(result.effective_cof("smooth")[moving] == 0.0)
    static, _ = result.capstan_limits("dry")
    assert np.all(static == math.exp(0.24 * math.pi / 2))
    assert "film height dry [m]" not in result.to_pandas().columns
