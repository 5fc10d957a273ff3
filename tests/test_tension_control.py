"""Load-cell tension control (issue 15; webline/kernel/tension_control.py): a draw
control's step response against the closed-loop linear model derived here from the paper's
equations, its saturation and recovery without windup, the load cell's filter and
calibration, and the indirect winder torque against its closed form.

The line: roller A (speed set, the zone's entry) -> span a -> load-cell idler -> span b ->
pull roller (a motor, speed PI, trimmed by a tension PI on the cell) -> the section's exit
tension. The web is the shared 2 mil x 6 in PET (conftest.WEB, EA = 37,161 N).

The linear model (state x = [t_a, t_b, v_c, v_p, z_s, z_t, m]) is the linearisation about
the running state (all spans at T, all rollers at v0) of:

- spans, paper {5}: ``L_a t_a' = EA (v_c - v_A) + v_A t_A - v_c t_a``,
  ``L_b t_b' = EA (v_p - v_c) + v_c t_a - v_p t_b``;
- the frictionless idler, paper {6} in surface speed: ``v_c' = R_c^2 (t_b - t_a) / J_c``;
- the pull roller, paper {7}: ``v_p' = R_p (R_p (T_exit - t_b) + K_m u) / J_p``;
- the speed PI: ``u = kp (v_ref - v_p) + z_s``, ``z_s' = ki (v_ref - v_p)``;
- the tension trim: ``v_ref = v0 + kp_t e + z_t``, ``z_t' = ki_t e``, ``e = T_set - m``;
- the cell on the wrap bisector reads the mean of its spans' tensions (physics-notes 10),
  through its filter: ``tau m' = (t_a + t_b)/2 - m``.

It is written here independently of the kernel (no webline.linearize) and its step
response computed with the matrix exponential.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from conftest import WEB
from webline import (
    Bearing, DrivenRoller, IdealSpeed, Line, LoadCellIdler, Motor, Rewind, Scenario, SpeedProfile, Span,
    TensionTrim, WinderTension, simulate,
)
from webline.compile import compile_line
from webline.errors import LineDefinitionError
from webline.kernel import layout as K
from webline.kernel.rhs import line_rhs
from webline.stability import rhs_arguments

EA = WEB.modulus * WEB.width * WEB.thickness
V0 = 2.0  # m/s
T0 = 50.0  # N: initial, exit and first set-point tension
L_A, L_B = 1.0, 1.0  # m
R_CELL, J_CELL, WRAP = 0.0381, 3.5e-3, 1.5
R_PULL, J_PULL, K_M = 0.05, 0.02, 0.5
TAU_CELL = 0.02  # s: a load-cell amplifier's filter (a few tens of ms is usual)
# Gains: tension loop EA kp_t / (L_a + L_b) = 5 /s, natural frequency ~5 rad/s with zeta ~0.6 for
# the zone of time constant (L_a + L_b) / v0 = 1 s; the speed loop about 100 rad/s.
KP_T, KI_T = 2.7e-4, 1.35e-3  # m/s per N, m/s per N s
KP_S, KI_S = 80.0, 800.0  # A per m/s, A per m
STEP = 2.5  # N: a 5 % set-point step, small enough for the linear model
T_STEP = 0.5  # s
DT = 2e-4  # s: RK4 step, 1/25 of the fastest mode's period (the idler on its spans, ~175 rad/s)


def _draw_line(time_constant, current_limit) -> Line:
    return Line(web=WEB, elements=[
        DrivenRoller(name="roller A", radius=0.05, inertia=0.01, wrap=1.0), Span(name="span a", length=L_A),
        LoadCellIdler(name="cell", radius=R_CELL, inertia=J_CELL, wrap=WRAP, time_constant=time_constant),
        Span(name="span b", length=L_B),
        DrivenRoller(name="pull", radius=R_PULL, inertia=J_PULL, wrap=1.0,
                     motor=Motor(torque_constant=K_M, current_limit=current_limit)),
    ])


def draw_scenario(profile, duration, *, anti_windup=True, setpoint_points=None) -> Scenario:
    trim = TensionTrim(load_cell="cell", kp_tension=KP_T, ki_tension=KI_T, kp=KP_S, ki=KI_S,
                       setpoint_points=setpoint_points or [(0.0, T0)], inertia_feedforward=False,
                       anti_windup=anti_windup)
    return Scenario(profile=profile, duration=duration, dt=DT, output_interval=1e-3,
                    control={"roller A": IdealSpeed(), "pull": trim}, exit_tension=T0, initial_tension=T0)


def linear_step_response(times: np.ndarray, tau: float) -> np.ndarray:
    """The cell's tension (mean of the two spans) after a set-point step of STEP at t = 0,
    from the linear model of the module docstring."""
    a = np.zeros((7, 7))
    b = np.zeros(7)
    ta, tb, vc, vp, zs, zt, m = range(7)
    a[ta, vc] = (EA - T0) / L_A
    a[ta, ta] = -V0 / L_A
    a[tb, vp] = (EA - T0) / L_B
    a[tb, vc] = -(EA - T0) / L_B
    a[tb, ta] = V0 / L_B
    a[tb, tb] = -V0 / L_B
    a[vc, tb] = R_CELL**2 / J_CELL
    a[vc, ta] = -R_CELL**2 / J_CELL
    # v_ref - v_p = kp_t (T_set - m) + z_t - v_p ; u = kp (v_ref - v_p) + z_s
    ref_row = np.zeros(7)
    ref_row[m], ref_row[zt], ref_row[vp] = -KP_T, 1.0, -1.0
    ref_input = KP_T
    a[vp] = R_PULL * K_M / J_PULL * (KP_S * ref_row)
    a[vp, zs] += R_PULL * K_M / J_PULL
    a[vp, tb] += -R_PULL**2 / J_PULL
    b[vp] = R_PULL * K_M / J_PULL * KP_S * ref_input
    a[zs] = KI_S * ref_row
    b[zs] = KI_S * ref_input
    a[zt, m] = -KI_T
    b[zt] = KI_T
    a[m, ta] = a[m, tb] = 0.5 / tau
    a[m, m] = -1.0 / tau
    # x' = A x + b u with u = STEP constant: x(t) = int_0^t e^{A s} ds b STEP, by the augmented exponential
    aug = np.zeros((8, 8))
    aug[:7, :7] = a
    aug[:7, 7] = b * STEP
    out = []
    for t in times:
        x = expm(aug * t)[:7, 7]
        out.append(0.5 * (x[ta] + x[tb]))
    return np.array(out)


def rise_and_overshoot(times, response, final):
    """10-90 % rise time (crossings interpolated linearly) and overshoot (fraction of the step)."""
    def crossing(level):
        k = int(np.argmax(response >= level))
        return times[k - 1] + (level - response[k - 1]) * (times[k] - times[k - 1]) / (response[k] - response[k - 1])
    return crossing(0.9 * final) - crossing(0.1 * final), (response.max() - final) / final


@pytest.fixture(scope="module")
def step_run():
    profile = SpeedProfile(points=[(0.0, V0), (10.0, V0)])
    points = [(0.0, T0), (T_STEP, T0), (T_STEP, T0 + STEP)]
    return simulate(_draw_line(TAU_CELL, math.inf), draw_scenario(profile, 8.0, setpoint_points=points))


def test_step_response_matches_the_closed_loop_linear_model(step_run):
    """Rise time and overshoot of the zone tension (the cell's mean of its spans) within 5 %
    of the linear model's (issue 15): the tolerance the issue sets; the step is 5 % of the
    tension, so the terms the model drops (products of small changes) are at most ~5 % of
    the linear ones, and RK4 at DT is converged far below that."""
    result = step_run
    after = result.time >= T_STEP
    times = result.time[after] - T_STEP
    measured = 0.5 * (result.tension("span a") + result.tension("span b"))[after] - T0
    model = linear_step_response(times, TAU_CELL)
    rise_sim, over_sim = rise_and_overshoot(times, measured, STEP)
    rise_lin, over_lin = rise_and_overshoot(times, model, STEP)
    assert over_lin > 0.05  # an underdamped loop, so overshoot is a real check
    assert rise_sim == pytest.approx(rise_lin, rel=0.05)
    assert over_sim == pytest.approx(over_lin, rel=0.05)
    # Along the whole response too: the second-order terms the model drops scale as STEP / EA
    # and STEP / T0 times the linear ones (5 % at most); 1 % of the step bounds them.
    assert np.max(np.abs(measured - model)) < 0.01 * STEP
    # and the loop settles on the set point (integral action): within 0.1 % of T after 7.5 s
    assert measured[-1] == pytest.approx(STEP, abs=1e-3 * T0)


def test_the_filtered_reading_is_the_first_order_lag_of_the_cell_tension(step_run):
    """tau dm/dt = t_cell - m: the reading's rate agrees with the filter equation along the run
    (central differences of the saved series; 1e-3 s samples, so the check holds to the
    O(h^2) difference error, below 1 % of the rate's range)."""
    columns = step_run.columns()
    reading = columns["load cell reading cell [N]"]
    tension = columns["load cell tension cell [N]"]
    t = step_run.time
    rate = (reading[2:] - reading[:-2]) / (t[2:] - t[:-2])
    lag = (tension[1:-1] - reading[1:-1]) / TAU_CELL
    assert np.max(np.abs(rate - lag)) < 0.01 * np.ptp(lag)


RAMP_END = 2.5  # s


@pytest.fixture(scope="module")
def windup_runs():
    """A line-speed ramp 2 -> 4 m/s over 2 s that the pull roller's current limit cannot
    follow: it needs J a / (R K_m) = 0.8 A beyond the hold, the limit is 0.5 A. The tension
    dips while the drive is saturated; the tension trim's integrator winds up without
    anti-windup (the comparison run)."""
    profile = SpeedProfile(points=[(0.0, V0), (0.5, V0), (RAMP_END, 4.0), (10.0, 4.0)])
    return {aw: simulate(_draw_line(TAU_CELL, 0.5), draw_scenario(profile, 7.0, anti_windup=aw))
            for aw in (True, False)}


def test_the_drive_saturates_and_recovers_without_windup(windup_runs):
    time = windup_runs[True].time
    sample = time[1] - time[0]
    runs = {}
    for aw, result in windup_runs.items():
        current = result.columns()["current pull [A]"]
        tension = 0.5 * (result.tension("span a") + result.tension("span b"))
        saturated = current >= 0.5
        assert current.max() == pytest.approx(0.5)  # the drive saturates at its limit ...
        assert np.sum(saturated[time < RAMP_END]) * sample > 1.5  # ... for most of the ramp
        runs[aw] = dict(tension=tension, dip=T0 - tension.min(), over=tension[time > RAMP_END].max() - T0,
                        integrator=np.abs(result.state("pull", "tension trim integrator")).max(),
                        held_after=np.sum(saturated[time > RAMP_END]) * sample)
    aw, windup = runs[True], runs[False]
    assert aw["dip"] > 5.0  # a real saturation: the tension falls 10 % below the set point
    # With conditional integration the integrator stays bounded (a fraction of the wound-up one),
    # the drive leaves saturation as soon as the ramp ends, and the overshoot is no more than
    # the loop's own to a step the size of the dip (0.32 of it, the linear model's step
    # response above; 1.2 times that as margin for the dip not being a step).
    assert aw["integrator"] < 0.25 * windup["integrator"]
    assert aw["held_after"] < 0.2 < 1.0 < windup["held_after"]
    _, over_step = rise_and_overshoot(*_linear_reference())
    assert aw["over"] < 1.2 * over_step * aw["dip"]
    assert windup["over"] > 2.0 * aw["over"]
    # recovered: back within 0.2 % of the set point at the end
    assert abs(aw["tension"][-1] - T0) < 2e-3 * T0


def _linear_reference():
    times = np.linspace(0.0, 6.0, 6001)
    return times, linear_step_response(times, TAU_CELL), STEP


def test_a_tension_control_must_name_a_load_cell():
    profile = SpeedProfile(points=[(0.0, V0), (10.0, V0)])
    scenario = draw_scenario(profile, 1.0)
    bad = Scenario(profile=profile, duration=1.0, control={
        "roller A": IdealSpeed(),
        "pull": TensionTrim(load_cell="roller A", kp_tension=KP_T, ki_tension=KI_T, kp=KP_S, ki=KI_S, setpoint=T0)},
        exit_tension=T0, initial_tension=T0)
    with pytest.raises(LineDefinitionError, match="load_cell.*load-cell idler"):
        simulate(_draw_line(TAU_CELL, math.inf), bad)
    with pytest.raises(LineDefinitionError, match="setpoint"):
        TensionTrim(load_cell="cell", kp_tension=KP_T, ki_tension=KI_T, kp=KP_S, ki=KI_S)
    assert scenario.control["pull"].setpoint_at(3.0) == T0


# --- winder: the indirect torque at a known state ------------------------------------------

def test_indirect_winder_torque_is_the_closed_form():
    """M = T(R) R + J(R) domega_ref/dt + B omega + M_c (v_line > 0) at a chosen state: T(R)
    the hyperbolic taper, J(R) = J_core + J_m / GR^2 + (pi/2) rho w (R^4 - R_core^4)
    (physics-notes 2 and 10), domega_ref/dt = a / R - h v^2 / (2 pi R^3) the angular
    acceleration of omega_ref = v / R on the growing roll, a the profile's acceleration."""
    core, radius, taper, tension0 = 0.04, 0.11, 0.4, 80.0
    viscous, coulomb, motor_inertia, gear = 2e-3, 0.05, 1e-3, 2.0
    rewind = Rewind(name="rewind", radius=0.05, core_radius=core, core_inertia=0.02, wrap=1.0,
                    bearing=Bearing(viscous=viscous, coulomb=coulomb),
                    motor=Motor(torque_constant=0.7, gear_ratio=gear, inertia=motor_inertia))
    line = Line(web=WEB, elements=[DrivenRoller(name="feed", radius=0.05, inertia=0.01, wrap=1.0),
                                   Span(name="span", length=2.0), rewind])
    accel = 1.5  # m/s^2, on the ramp
    scenario = Scenario(profile=SpeedProfile(points=[(0.0, 0.0), (2.0, 2 * accel)]), duration=1.0,
                        control={"feed": IdealSpeed(), "rewind": WinderTension(tension=tension0, taper=taper)},
                        initial_tension=60.0)
    compiled = compile_line(line, scenario)
    y = compiled.y0.copy()
    omega = 13.0
    y[compiled.ri[1, K.RI_RADIUS]] = radius
    y[compiled.ri[1, K.RI_OMEGA]] = omega
    t = 1.0
    args = rhs_arguments(compiled, y, t)
    line_rhs(*args)
    ro = args[-2]
    inertia = 0.02 + motor_inertia / gear**2 + 0.5 * math.pi * WEB.density * WEB.width * (radius**4 - core**4)
    set_tension = tension0 * (1.0 - taper * (1.0 - core / radius))
    # the roll's angular acceleration at omega_ref = v/R: a / R minus its growth at constant
    # surface speed, v dR/dt / R^2 with dR/dt = h v / (2 pi R) (physics-notes 2)
    speed = accel * t
    alpha = accel / radius - WEB.thickness * speed**2 / (2.0 * math.pi * radius**3)
    expected = set_tension * radius + inertia * alpha + viscous * omega + coulomb
    motor_torque = ro[1, K.RO_CURRENT] * 0.7 / gear
    assert motor_torque == pytest.approx(expected, rel=1e-12)
    # each compensation switches off
    for field, removed in (("inertia_compensation", inertia * alpha),
                           ("friction_compensation", viscous * omega + coulomb)):
        control = WinderTension(tension=tension0, taper=taper, **{field: False})
        compiled = compile_line(line, Scenario(profile=scenario.profile, duration=1.0, initial_tension=60.0,
                                               control={"feed": IdealSpeed(), "rewind": control}))
        args = rhs_arguments(compiled, y, t)
        line_rhs(*args)
        assert args[-2][1, K.RO_CURRENT] * 0.7 / gear == pytest.approx(expected - removed, rel=1e-12)


def test_an_unfiltered_cell_reads_the_tension_the_web_carries_while_a_span_is_slack():
    """The cell measures the web's force on its roller: a slack span pulls with zero, not
    with its virtual tension z < 0 (physics-notes 10). On the wrap bisector the reading is
    the mean of the carried tensions, (0 + T0) / 2, so the trim's speed reference moves by
    kp_t (T0 - T0 / 2); reading z instead would move it by kp_t (T0 - (z + T0) / 2)."""
    from webline.stability import operating_state

    compiled = compile_line(_draw_line(time_constant=None, current_limit=1e6),
                            draw_scenario(SpeedProfile([(0.0, V0)]), 1.0))
    assert compiled.ri[1, K.RI_CELL_FILTER] < 0  # roller 1, the cell: unfiltered, no filter state
    y = operating_state(compiled, V0)
    slack = -30.0  # N: span a's virtual tension, the web slack there
    y[compiled.si[0, K.SI_TENSION]] = slack
    args = rhs_arguments(compiled, y, 0.0)
    line_rhs(*args)
    ro = args[-2]
    shift = abs(ro[2, K.RO_SPEED_REF] - V0)  # roller 2, the pull roller
    # rounding of V0 + kp_t e (a few ulps of V0) is the only difference allowed
    assert shift == pytest.approx(KP_T * (T0 - 0.5 * T0), rel=1e-9)
    assert shift != pytest.approx(KP_T * (T0 - 0.5 * (slack + T0)), rel=1e-3)


# --- files ------------------------------------------------------------------------------

def _files(tmp_path, control: str, cell: str = 'kind = "load_cell"\ntime_constant = "20 ms"\n'
           'sources = { time_constant = "assumed: a load-cell amplifier filter of a few tens of ms" }'):
    from file_cases import LINE, SCENARIO, edit, write_case

    line = edit(LINE, 'kind = "idler"', cell)
    scenario = edit(SCENARIO, '[control."pull 3"]\ntype = "ideal"\nspeed_ratio = 1.001\n', control)
    return write_case(tmp_path, line, scenario)


TRIM_TABLE = '''[control."pull 3"]
type = "tension_trim"
load_cell = "idler 2"
kp_tension = "2.7e-4 m/s/N"
ki_tension = "1.35e-3 m/s^2/N"
kp = "40 A/(m/s)"
ki = "400 A/m"
setpoint_points = [["0 s", "20 lbf"], ["0.5 s", "20 lbf"], ["0.5 s", "22 lbf"]]
sources = { kp_tension = "assumed: the gains of this module's draw loop", ki_tension = "assumed: as kp_tension", \
            kp = "assumed", ki = "assumed", setpoint_points = "assumed: a splice-like 10 % step" }
'''


def test_a_scenario_file_gives_a_tension_trim_and_a_filtered_cell(tmp_path):
    from webline.files import read_scenario

    line_path, scenario_path = _files(tmp_path, TRIM_TABLE)
    text = line_path.read_text().replace(
        'name = "pull 3"\n', 'name = "pull 3"\nmotor = { torque_constant = "0.5 N m/A", '
        'sources = { torque_constant = "assumed: a small servo" } }\n')
    line_path.write_text(text)
    loaded = read_scenario(scenario_path)
    line, scenario = loaded.line.line, loaded.scenario
    compile_line(line, scenario)
    cell = line.element("idler 2")
    assert isinstance(cell, LoadCellIdler) and cell.time_constant == pytest.approx(0.02)
    trim = scenario.control["pull 3"]
    assert isinstance(trim, TensionTrim) and trim.load_cell == "idler 2"
    assert trim.setpoint_at(0.49) == pytest.approx(20 * 4.4482216152605)
    assert trim.setpoint_at(0.5) == pytest.approx(22 * 4.4482216152605)
    assert trim.ki_tension == pytest.approx(1.35e-3)


@pytest.mark.parametrize("edit_from, edit_to, expected", [
    ('kp_tension = "2.7e-4 m/s/N"', 'kp_tension = "2.7e-4 m/s"', "kp_tension"),
    ('setpoint_points = [["0 s", "20 lbf"], ["0.5 s", "20 lbf"], ["0.5 s", "22 lbf"]]', "", "setpoint"),
    ('load_cell = "idler 2"', 'load_cell = "pull 1"', "load_cell"),
])
def test_bad_tension_control_tables_name_the_field(tmp_path, edit_from, edit_to, expected):
    from webline.files import FileFormatError, read_scenario

    line_path, scenario_path = _files(tmp_path, TRIM_TABLE.replace(edit_from, edit_to))
    text = line_path.read_text().replace(
        'name = "pull 3"\n', 'name = "pull 3"\nmotor = { torque_constant = "0.5 N m/A", '
        'sources = { torque_constant = "assumed: a small servo" } }\n')
    line_path.write_text(text)
    with pytest.raises(FileFormatError) as info:
        loaded = read_scenario(scenario_path)
        compile_line(loaded.line.line, loaded.scenario)
    message = str(info.value)
    assert 'control."pull 3"' in message and expected in message and "run.toml" in message


def test_the_generated_kernel_covers_tension_control():
    """The generator writes the tension controls and the filtered cells (kernel/specialise.py
    GENERATED_*; bit identity in test_specialised_kernel.py): a line with one, with a
    filtered cell, or with an unfiltered cell keeps the generated kernel."""
    from webline.kernel.specialise import specialisable

    profile = SpeedProfile(points=[(0.0, V0), (10.0, V0)])

    def covered(line, scenario):
        c = compile_line(line, scenario)
        return specialisable(c.ri, c.si, c.gp, c.di, c.y0.shape[0])

    speed_only = Scenario(profile=profile, duration=1.0, exit_tension=T0, initial_tension=T0,
                          control={"roller A": IdealSpeed(), "pull": IdealSpeed(speed_ratio=1.001)})
    assert covered(_draw_line(TAU_CELL, math.inf), draw_scenario(profile, 1.0))
    assert covered(_draw_line(TAU_CELL, math.inf), speed_only)  # the filter state
    assert covered(_draw_line(None, math.inf), speed_only)


def test_sweeps_address_the_tension_controls_and_the_cell_by_name():
    """A sweep varies a tension loop's gain and the cell's filter by name, in their declared
    dimensions (sweep/spec.py resolve)."""
    from webline.sweep.spec import resolve

    profile = SpeedProfile(points=[(0.0, V0), (10.0, V0)])
    line, scenario = _draw_line(TAU_CELL, math.inf), draw_scenario(profile, 1.0)
    assert resolve("pull.control.kp_tension", line, scenario, (), "sweep.toml", "parameter[1]").dimension \
        == "speed per tension"
    assert resolve("cell.time_constant", line, scenario, (), "sweep.toml", "parameter[1]").dimension == "time"


def test_a_roller_upstream_of_the_cell_trims_the_other_way():
    """s = -1 for a roller before the cell: running it faster slackens the zone (the steady
    draw of physics-notes 7). The upstream drive then holds a raised set point too: after a
    5 % step the zone settles on it (integral action), which the wrong sign would not."""
    line = Line(web=WEB, elements=[
        DrivenRoller(name="feed", radius=R_PULL, inertia=J_PULL, wrap=1.0, motor=Motor(torque_constant=K_M)),
        Span(name="span a", length=L_A),
        LoadCellIdler(name="cell", radius=R_CELL, inertia=J_CELL, wrap=WRAP, time_constant=TAU_CELL),
        Span(name="span b", length=L_B), DrivenRoller(name="roller C", radius=0.05, inertia=0.01, wrap=1.0)])
    trim = TensionTrim(load_cell="cell", kp_tension=KP_T, ki_tension=KI_T, kp=KP_S, ki=KI_S,
                       setpoint_points=[(0.0, T0), (T_STEP, T0), (T_STEP, T0 + STEP)], inertia_feedforward=False)
    scenario = Scenario(profile=SpeedProfile(points=[(0.0, V0), (20.0, V0)]), duration=8.0, dt=DT,
                        output_interval=1e-2, control={"feed": trim, "roller C": IdealSpeed()},
                        exit_tension=T0, initial_tension=T0)
    result = simulate(line, scenario)
    assert compile_line(line, scenario).rp[0, K.RP_TENSION_SENSE] == -1.0
    tension = 0.5 * (result.tension("span a") + result.tension("span b"))
    assert tension[-1] == pytest.approx(T0 + STEP, abs=2e-3 * T0)
    assert result.columns()["speed feed [m/s]"][-1] < V0  # slower than the line: the zone is tighter
