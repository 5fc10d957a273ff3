"""The nip roller (webline.kinds.nip, physics-notes 10): two rolls pressed by a force N with
the web between them. It holds a tension difference up to G_s + t_slack (e^{mu theta} - 1),
G_s = g mu N (g = 2 when both faces grip, 1 when the second roll rides free); beyond it the
web slips through in the stick/slip model with t_out = k t_in + G_k (tension rising) or
t_in = k t_out + G_k (falling). A nip isolates two tension zones; the audit reports its
capacity.

Expected values come from closed forms written here: the capacity formula, the steady
draw t_n = (EA (v_{n+1} - v_n) + v_n t_{n-1}) / v_{n+1} (physics-notes 7), the mass
balance of a steadily slipping nip, and a driven roller given the nip pair's reflected
inertia and bearing by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_roller
from webline import Bearing, DrivenRoller, DwivedulaPagilla, IdealSpeed, Line, LineDefinitionError, Motor, Scenario, Span
from webline import SpeedLoop, SpeedProfile, simulate
from webline.audit import audit
from webline.files import FileFormatError, read_line
from webline.kinds.nip import NipRoller
from webline.paths import get_parameter, set_parameter
from webline.sweep import read_sweep
from webline.sweep.plan import every_field
from webline.sweep.spec import declared_dimension
from webline.units import INCH, LBF

EA = WEB.modulus * WEB.width * WEB.thickness  # 37,161 N
V = 2.0  # m/s
RADIUS = 0.05  # m, first roll
MU_S, MU_K = 0.3, 0.25  # web on either roll face (chosen: rubber-covered nip rolls on film, 0.2-0.5)
THETA = 0.5  # rad: a short wrap on the first roll
T0 = 50.0  # N: initial tension, and the section boundary's upstream of roller A
LENGTH = 1.0  # m, each span: tau = L / v = 0.5 s
DT = 1e-4


def nip(force: float, **options) -> NipRoller:
    fields = dict(name="nip", radius=RADIUS, inertia=0.01, nip_force=force, cof=MU_S, kinetic_cof=MU_K, wrap=THETA)
    return NipRoller(**{**fields, **options})


def zone_line(roller) -> Line:
    """Speed-set roller A -> span a -> the nip -> span b -> speed-set roller C."""
    return Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=LENGTH), roller,
                                   Span(name="span b", length=LENGTH), ideal_roller("roller C")])


def scenario(control, *, duration, slip_model="stick_slip", profile=None, dt=DT, output_interval=None, **options):
    return Scenario(profile=profile or SpeedProfile([(0.0, V)]), duration=duration, control=control,
                    initial_tension=T0, exit_tension=T0, dt=dt, output_interval=output_interval or dt,
                    slip_model=slip_model, **options)


def ideal(ratio_nip: float, ratio_c: float) -> dict:
    return {"roller A": IdealSpeed(), "nip": IdealSpeed(speed_ratio=ratio_nip), "roller C": IdealSpeed(speed_ratio=ratio_c)}


def capacity(force: float, t_slack: float, grip_faces: int = 2) -> float:
    """physics-notes 10: G_s + t_slack (e^{mu theta} - 1), G_s = g mu N."""
    return grip_faces * MU_S * force + t_slack * math.expm1(MU_S * THETA)


# -- a nip that never slips is adhesion ------------------------------------------------------

def test_with_a_large_nip_force_the_nip_equals_adhesion_bit_for_bit():
    """N so large that the cone is never left: the stick/slip run of the nip is the
    adhesion run, every common series bit for bit (a speed-loop driven nip through a
    start-up ramp and a draw on roller C, so all states move)."""
    roller = nip(1e6, motor=Motor(torque_constant=0.5), bearing=Bearing(viscous=1e-4, coulomb=0.02),
                 second_inertia=0.004, second_radius=0.04, second_bearing=Bearing(viscous=2e-4, coulomb=0.01))
    control = {"roller A": IdealSpeed(), "nip": SpeedLoop(kp=200.0, ki=2e4), "roller C": IdealSpeed(speed_ratio=1.003)}
    profile = SpeedProfile([(0.0, 0.0), (0.3, V)])
    sticking = simulate(zone_line(roller), scenario(control, duration=0.6, profile=profile, output_interval=1e-3))
    adhering = simulate(zone_line(roller), scenario(control, duration=0.6, profile=profile, output_interval=1e-3,
                                                    slip_model="none"))
    assert sticking.slip_events() == []
    slipping_columns, adhesion_columns = sticking.columns(), adhering.columns()
    common = set(slipping_columns) & set(adhesion_columns)
    assert {"speed nip [m/s]", "tension span a [N]", "tension span b [N]", "current nip [A]"} <= common
    for name in common:
        assert np.array_equal(slipping_columns[name], adhesion_columns[name]), name


def test_the_nip_pair_turns_as_one_roller_with_the_second_roll_reflected():
    """Rolls turning together at one surface speed: the pair is a driven roller of inertia
    J1 + J2 (R1/R2)^2 and bearing M1 + M2 R1/R2, B1 + B2 (R1/R2)^2 (energy and power carried
    over to the first shaft), reflected here by hand: bit for bit under adhesion."""
    r2, j2, b2, m2 = 0.04, 0.004, 2e-4, 0.01
    ratio = RADIUS / r2
    roller = nip(1e6, motor=Motor(torque_constant=0.5), bearing=Bearing(viscous=1e-4, coulomb=0.02),
                 second_inertia=j2, second_radius=r2, second_bearing=Bearing(viscous=b2, coulomb=m2))
    one = DrivenRoller(name="nip", radius=RADIUS, inertia=0.01 + j2 * ratio**2, wrap=THETA,
                       bearing=Bearing(viscous=1e-4 + b2 * ratio**2, coulomb=0.02 + m2 * ratio),
                       motor=Motor(torque_constant=0.5))
    control = {"roller A": IdealSpeed(), "nip": SpeedLoop(kp=200.0, ki=2e4), "roller C": IdealSpeed(speed_ratio=1.003)}
    profile = SpeedProfile([(0.0, 0.0), (0.3, V)])
    pair = simulate(zone_line(roller), scenario(control, duration=0.6, profile=profile, slip_model="none",
                                                output_interval=1e-3))
    single = simulate(zone_line(one), scenario(control, duration=0.6, profile=profile, slip_model="none",
                                               output_interval=1e-3))
    assert np.array_equal(pair.states, single.states)


# -- the slip threshold is the capacity formula -----------------------------------------------

def threshold(result, tight, slack):
    """The slip onset: the first slip event at the nip, and the tension difference at the last
    sticking sample and the step's change of it there (the mode is decided at each step start)."""
    events = result.slip_events()
    assert events and events[0]["roller"] == "nip"
    before = int(np.searchsorted(result.time, events[0]["time [s]"])) - 1
    assert np.all(result.slip_mode("nip")[:before + 1] == 0)
    difference = result.tension(tight) - result.tension(slack)
    return events[0], difference[before], abs(difference[before] - difference[before - 1]), result.tension(slack)[before]


@pytest.mark.parametrize("second_roll, faces", [("together", 2), ("free", 1)])
def test_a_rising_tension_slips_at_the_nip_capacity(second_roll, faces):
    """Roller C draws 1 % faster than the speed-set nip: span b's tension rises until
    t_b - t_a reaches g mu_s N + t_a (e^{mu_s theta} - 1) (slack side upstream), then the
    web slips through, faster than the nip (mode +1). Onset within one step's change of
    the tension difference: the mode is decided at each step start."""
    force = 200.0
    result = simulate(zone_line(nip(force, second_roll=second_roll)), scenario(ideal(1.0, 1.01), duration=0.4))
    event, difference, one_step, t_slack = threshold(result, "span b", "span a")
    assert event["to"] == 1
    assert abs(difference - capacity(force, t_slack, faces)) <= one_step
    assert one_step < 1e-3 * difference  # the test resolves the threshold to 0.1 %


def test_a_falling_tension_slips_at_the_nip_capacity_of_its_downstream_slack_side():
    """Roller C 1 % slower: span b slackens until t_a - t_b reaches g mu_s N + t_b (e^{mu theta}
    - 1), the slack side now downstream (with t_a in the capstan term the threshold would be
    (t_a - t_b) (e^{mu theta} - 1) = 2.8 N higher, 40 steps' change)."""
    force = 20.0
    result = simulate(zone_line(nip(force)), scenario(ideal(1.0, 0.99), duration=0.08))  # slack by 0.13 s
    event, difference, one_step, t_slack = threshold(result, "span a", "span b")
    assert event["to"] == -1
    assert abs(difference - capacity(force, t_slack)) <= one_step
    wrong_side = capacity(force, result.tension("span a")[0])
    assert abs(difference - wrong_side) > 20 * one_step


# -- two zones -------------------------------------------------------------------------------

def steady_draw(t_upstream: float, v_from: float, v_to: float) -> float:
    """physics-notes 7: t_n = (EA (v_{n+1} - v_n) + v_n t_{n-1}) / v_{n+1}."""
    return (EA * (v_to - v_from) + v_from * t_upstream) / v_to


def test_two_zones_at_different_tensions_stay_isolated_by_the_nip():
    """Draws of 0.1 % (A to nip) and 0.3 % (nip to C): each zone takes the tension of its own
    draw, span a 87 N and span b 198 N, the nip holding the 111 N between them (capacity
    194 N, it never slips). Ten time constants L/v: the transient is below 1e-8 of it."""
    v_nip, v_c = 1.001 * V, 1.004 * V
    result = simulate(zone_line(nip(300.0)), scenario(ideal(1.001, 1.004), duration=10.0, output_interval=0.01))
    t_a = steady_draw(T0, V, v_nip)
    t_b = steady_draw(t_a, v_nip, v_c)
    assert result.slip_events() == []
    assert result.tension("span a")[-1] == pytest.approx(t_a, rel=1e-7)
    assert result.tension("span b")[-1] == pytest.approx(t_b, rel=1e-7)
    assert t_b - t_a < capacity(300.0, t_a)
    margin = result.columns()["traction margin nip [N m]"][-1]
    assert margin == pytest.approx(RADIUS * (capacity(300.0, t_a) - (t_b - t_a)), rel=1e-7)


def test_a_nip_too_weak_for_the_draw_slips_steadily_on_its_kinetic_limit():
    """The same draws with N = 50 N (capacity 38 N < 111 N): the web slides through the nip
    for good. Steady slip: span b holds the draw from A to C directly (the web's flux is the
    same in both spans), t_b = (EA (v_C - v_A) + v_A t_0) / v_C, and the nip holds
    t_b = e^{mu_k theta} t_a + G_k, G_k = 2 mu_k N, so t_a = (t_b - G_k) / e^{mu_k theta}.
    Held together by the nip, the two spans settle as one, with the time constant
    (L_a / k + L_b) / v_C = 0.94 s (k = e^{mu_k theta}): 20 s leave 1e-9 of the transient."""
    force = 50.0
    result = simulate(zone_line(nip(force)), scenario(ideal(1.001, 1.004), duration=20.0, output_interval=0.01))
    t_b = steady_draw(T0, V, 1.004 * V)
    t_a = (t_b - 2 * MU_K * force) / math.exp(MU_K * THETA)
    assert result.slip_mode("nip")[-1] == 1
    assert result.tension("span b")[-1] == pytest.approx(t_b, rel=1e-7)
    assert result.tension("span a")[-1] == pytest.approx(t_a, rel=1e-7)
    # the web through the nip at the speed the mass balance gives: v_A (1 - e_0) / (1 - e_a)
    web_speed = V * (1 - T0 / EA) / (1 - t_a / EA)
    assert result.slip_velocity("nip")[-1] == pytest.approx(web_speed - 1.001 * V, rel=1e-6)


def test_a_nip_ending_the_section_slips_against_the_exit_tension():
    """The nip as the section's last roller, 1 % faster than roller A, the exit tension T0
    beyond it: span a's tension rises until t_a = e^{mu_s theta} T0 + 2 mu_s N (slack side
    downstream: the boundary), then the web slides through the nip slower than its surface
    (mode -1) and span a holds t_a = e^{mu_k theta} T0 + 2 mu_k N for good (the boundary's
    infinitely long span fixes the far side, kernel/switching.py)."""
    force = 20.0
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=LENGTH), nip(force)])
    result = simulate(line, scenario({"roller A": IdealSpeed(), "nip": IdealSpeed(speed_ratio=1.01)}, duration=1.0,
                                     output_interval=1e-3))
    events = result.slip_events()
    assert len(events) == 1 and events[0]["to"] == -1
    assert result.tension("span a")[-1] == pytest.approx(math.exp(MU_K * THETA) * T0 + 2 * MU_K * force, rel=1e-9)


# -- a nip force that follows a profile --------------------------------------------------------

#: The two zones settle under N = 300 N (5 s, ten time constants), then N falls at 50 N/s.
FORCE_PROFILE = ((0.0, 300.0), (5.0, 300.0), (10.0, 50.0))


@pytest.fixture(scope="module")
def opening_nip():
    roller = nip(None, nip_force_points=FORCE_PROFILE)
    return simulate(zone_line(roller), scenario(ideal(1.001, 1.004), duration=9.0, output_interval=1e-3))


def test_a_falling_nip_force_lets_the_web_slip_at_the_capacity_formula(opening_nip):
    """The 111 N the nip holds between the zones meets its capacity g mu_s N(t) + t_a (e^{mu
    theta} - 1) as N falls: slip starts there, in the direction the tension rises (+1). The
    onset lies in the output interval (1 ms, ten steps) after the last sample before it, so
    that sample's excess of the difference over the capacity is below 0 by at most one
    interval's change of it (0.03 N: 3e-4 of the difference)."""
    result = opening_nip
    events = result.slip_events()
    assert events and events[0]["roller"] == "nip" and events[0]["to"] == 1
    force = np.interp(result.time, *zip(*FORCE_PROFILE))
    t_a, t_b = result.tension("span a"), result.tension("span b")
    excess = (t_b - t_a) - (2 * MU_S * force + t_a * math.expm1(MU_S * THETA))  # <= 0 while it holds
    assert result.columns()["nip force nip [N]"] == pytest.approx(force, rel=1e-12)
    last = int(np.searchsorted(result.time, events[0]["time [s]"])) - 1  # the last sample before the onset
    one_interval = abs(excess[last] - excess[last - 1])
    assert np.all(excess[:last + 1] <= 0.0)
    assert excess[last] >= -1.01 * one_interval
    assert one_interval < 1e-3 * (t_b[last] - t_a[last])


def test_a_slipping_nip_follows_its_falling_force_with_the_dn_dt_term(opening_nip):
    """In slip the flux holds t_b = e^{mu_k theta} t_a + 2 mu_k N(t) through the whole fall of
    N: the constraint's offset moves at 2 mu_k dN/dt, which the flux equation carries
    (physics-notes 4 with the nip's dN/dt term). Without it the constraint drifts by the
    change of the offset while the nip slips (measured with the term taken out: 31 N after
    1.2 s of slip); it holds to 1e-6 N."""
    result = opening_nip
    slipping = result.slip_mode("nip") == 1
    assert slipping.sum() > 1000 and np.all(slipping[np.argmax(slipping):])  # slips for good once it starts
    force = np.interp(result.time, *zip(*FORCE_PROFILE))
    t_a, t_b = result.tension("span a"), result.tension("span b")
    residual = t_b - (math.exp(MU_K * THETA) * t_a + 2 * MU_K * force)
    assert np.max(np.abs(residual[slipping])) < 1e-6
    assert np.ptp(force[slipping]) > 50.0  # N really moved while it slipped


def test_a_nip_force_profile_needs_spans_on_both_sides():
    line = Line(web=WEB, elements=[nip(None, nip_force_points=FORCE_PROFILE), Span(name="span a", length=LENGTH),
                                   ideal_roller("roller C")])
    with pytest.raises(LineDefinitionError, match="nip_force_points"):
        simulate(line, scenario({"nip": IdealSpeed(), "roller C": IdealSpeed()}, duration=0.01))


def test_the_generated_kernel_runs_a_slipping_nip_bit_for_bit(monkeypatch):
    """The per-topology kernel (its fast path a roller's adhesion, the nip's widened cone
    deciding when the general step takes over) against the general kernel."""
    runs = []
    for kernel in ("general", "specialised"):
        monkeypatch.setenv("WEBLINE_KERNEL", kernel)
        runs.append(simulate(zone_line(nip(200.0)), scenario(ideal(1.0, 1.01), duration=0.4, output_interval=1e-3)))
    general, specialised = runs
    assert general.slip_events() and general.slip_events() == specialised.slip_events()
    for name in ("time", "states", "roller_outputs", "span_outputs"):
        assert np.array_equal(getattr(general, name), getattr(specialised, name)), name


# -- the audit -------------------------------------------------------------------------------

def test_the_audit_reports_a_driven_nip_capacity_from_the_formula():
    """A driven nip isolates: span b at its own given tension, the nip audited on the step it
    holds, R (t_b - t_a), against R (2 mu_s N + t_a (e^{mu theta} - 1))."""
    line = zone_line(nip(300.0, motor=Motor(torque_constant=0.5)))
    point = audit(line, V, tension=T0, span_tensions={"span b": 150.0}).points[0]
    row = next(r for r in point.rollers if r.name == "nip")
    assert row.status == "ok" and row.nip_grip == pytest.approx(2 * MU_S * 300.0, rel=1e-15)
    assert row.traction_capacity == pytest.approx(RADIUS * capacity(300.0, T0), rel=1e-14)
    assert row.drag == pytest.approx(RADIUS * (150.0 - T0), rel=1e-14)
    assert row.safety_factor == pytest.approx(capacity(300.0, T0) / (150.0 - T0), rel=1e-14)


def test_the_audit_reads_the_section_boundary_beyond_a_driven_nip_ending_the_section():
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=LENGTH),
                                   nip(20.0, motor=Motor(torque_constant=0.5))])
    row = audit(line, V, tension=80.0, exit_tension=T0).points[0].rollers[-1]
    assert row.tension_out == T0 and row.status == "slips"  # 30 N step against 2 mu N + t_slack f = 20.1 N
    assert row.traction_capacity == pytest.approx(RADIUS * capacity(20.0, T0), rel=1e-14)


def test_the_audit_turns_an_undriven_nip_with_the_web():
    """No motor: the web turns the pair, audited like an idler; the torque the web supplies
    is the pair's bearing drag reflected onto the first roll, (B1 + B2 (R1/R2)^2) v / R1 +
    M1 + M2 R1/R2, and the capacity has the grip of both faces (rolls together, g = 2)."""
    r2, b2, m2 = 0.04, 2e-4, 0.01
    roller = nip(40.0, bearing=Bearing(viscous=1e-4, coulomb=0.02), second_radius=r2,
                 second_bearing=Bearing(viscous=b2, coulomb=m2))
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=LENGTH), roller,
                                   Span(name="span b", length=LENGTH), ideal_roller("roller C")])
    result = audit(line, V, tension=T0)
    row = next(r for r in result.points[0].rollers if r.name == "nip")
    ratio = RADIUS / r2
    drag = (1e-4 + b2 * ratio**2) * V / RADIUS + 0.02 + m2 * ratio
    assert row.drag == pytest.approx(drag, rel=1e-12)
    assert row.tension_out - row.tension_in == pytest.approx(drag / RADIUS, rel=1e-9)
    assert row.traction_capacity == pytest.approx(RADIUS * capacity(40.0, T0), rel=1e-14)
    # paper {18} generalised with the grip: R (G_s + t_a f) = (B_eq v / R + M_eq) at v_crit
    b_eq, m_eq = 1e-4 + b2 * ratio**2, 0.02 + m2 * ratio
    v_crit = RADIUS * (RADIUS * capacity(40.0, T0) - m_eq) / b_eq
    assert row.critical_speed_bearing == pytest.approx(v_crit, rel=1e-9)
    worst = {name: audited for name, _, audited, _ in result.worst_cases()}
    assert worst["nip"].safety_factor == pytest.approx(RADIUS * capacity(40.0, T0) / drag, rel=1e-12)


def test_an_undriven_nip_holds_the_step_its_reflected_bearings_need_as_the_audit_says():
    """Simulated, an undriven nip (no control) turned by the web settles with the tension step
    t_b - t_a = ((B1 + B2 (R1/R2)^2) v_N / R1 + M1 + M2 R1/R2) / R1 across it (paper {18} for
    the pair on the first roll's shaft), v_N its surface speed from the mass balance,
    v_N (1 - e_a) = v (1 - e_0); span b, between the line-speed rollers A and C, keeps T0.
    Through the free nip the two spans settle as one, time constant (L_a + L_b) / v = 1 s
    (measured: 1e-9 N left at 20 s): 25 s. The audit walks the same step with every roller
    at the line speed (its stated approximation): within 1e-4 here."""
    r2, b2, m2 = 0.04, 2e-4, 0.01
    roller = nip(40.0, bearing=Bearing(viscous=1e-4, coulomb=0.02), second_radius=r2, second_inertia=0.004,
                 second_bearing=Bearing(viscous=b2, coulomb=m2))
    ratio = RADIUS / r2
    result = simulate(zone_line(roller), scenario({"roller A": IdealSpeed(), "roller C": IdealSpeed()}, duration=25.0,
                                                  output_interval=0.01))
    t_a, t_b = result.tension("span a")[-1], result.tension("span b")[-1]
    v_nip = V * (1 - T0 / EA) / (1 - t_a / EA)
    step = ((1e-4 + b2 * ratio**2) * v_nip / RADIUS + 0.02 + m2 * ratio) / RADIUS
    assert result.speed("nip")[-1] == pytest.approx(v_nip, rel=1e-8)
    assert t_b == pytest.approx(T0, rel=1e-9)
    assert t_b - t_a == pytest.approx(step, rel=1e-8)
    assert result.slip_events() == []
    audited = next(r for r in audit(zone_line(roller), V, tension=t_a).points[0].rollers if r.name == "nip")
    assert audited.tension_out - audited.tension_in == pytest.approx(t_b - t_a, rel=1e-4)


# -- input, paths and errors ------------------------------------------------------------------

def test_paths_set_nip_fields_by_name():
    line = zone_line(nip(300.0))
    assert get_parameter(line, "nip.nip_force") == 300.0
    changed = set_parameter(line, "nip.nip_force", 500.0)
    assert changed.element("nip").grip_static == pytest.approx(2 * MU_S * 500.0, rel=1e-15)
    changed = set_parameter(changed, "nip.second_bearing.coulomb", 0.05)
    assert changed.element("nip").second_bearing.coulomb == 0.05
    # a sweep's resume fingerprint sees every nip field (every_field: the dataclass repr)
    assert every_field(set_parameter(line, "nip.nip_force", 500.0)) != every_field(line)
    assert every_field(set_parameter(line, "nip.second_inertia", 1e-3)) != every_field(line)


def test_a_sweep_varies_nip_fields_in_their_declared_units(tmp_path):
    """The nip's fields are declared once (kinds/nip.py): a sweep file names them by path and
    gives values in any unit of the declared dimension (lbf for the nip force, inches for
    the second roll's radius)."""
    (tmp_path / "line.toml").write_text(LINE)
    (tmp_path / "run.toml").write_text(SCENARIO)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    plan = read_sweep(tmp_path / "sweep.toml")
    assert plan.parameter_columns == ["nip.nip_force [N]", "nip.second_radius [m]"]
    line, _ = plan.build(plan.size - 1)
    assert line.element("nip").nip_force == pytest.approx(80 * LBF, rel=1e-12)
    assert line.element("nip").second_radius == pytest.approx(2 * INCH, rel=1e-12)
    assert declared_dimension(NipRoller, ("second_bearing", "viscous")) == "rotational damping"


def test_models_without_the_nip_grip_refuse_a_nip_by_name():
    for model in ("whitworth", "sfdr", "dwivedula_pagilla", "regularized"):
        with pytest.raises(LineDefinitionError, match=r"nip.*'stick_slip'"):
            simulate(zone_line(nip(100.0)), scenario(ideal(1.0, 1.0), duration=0.01, slip_model=model,
                                                     dwivedula_pagilla=DwivedulaPagilla(p=0.5, b=1e3)))


def test_bad_nip_fields_name_the_field():
    with pytest.raises(LineDefinitionError, match="nip_force"):
        nip(-1.0)
    with pytest.raises(LineDefinitionError, match="second_roll"):
        nip(10.0, second_roll="loose")
    with pytest.raises(LineDefinitionError, match="second_inertia"):
        nip(10.0, second_roll="free", second_inertia=0.01)
    with pytest.raises(LineDefinitionError, match="cof"):
        NipRoller(name="nip", radius=RADIUS, inertia=0.01, nip_force=10.0)
    with pytest.raises(LineDefinitionError, match="nip_force"):
        nip(None)
    with pytest.raises(LineDefinitionError, match="cannot be combined"):
        nip(10.0, nip_force_points=((0.0, 10.0),))
    with pytest.raises(LineDefinitionError, match=r"nip_force_points\[1\]"):
        nip(None, nip_force_points=((1.0, 10.0), (0.5, 20.0)))


LINE = """\
name = "nip test line"

[web]
modulus = "4.8 GPa"     # chosen: PET film
width = "6 in"          # chosen
thickness = "2 mil"     # chosen

[[element]]
kind = "driven"
name = "roller A"
radius = "2 in"          # chosen
inertia = "0.01 kg m^2"  # chosen

[[element]]
kind = "span"
name = "span a"
length = "1 m"           # chosen

[[element]]
kind = "nip"
name = "nip"
radius = "2 in"          # chosen: first (steel) roll
inertia = "0.01 kg m^2"  # chosen
cof = 0.3                # chosen: rubber on film, 0.2-0.5
nip_force = "40 lbf"     # chosen: a light nip
second_radius = "1.5 in" # chosen: rubber-covered pressure roll
second_inertia = "0.002 kg m^2"  # chosen
second_bearing = { coulomb = "0.01 N m" }  # chosen

[[element]]
kind = "span"
name = "span b"
length = "1 m"           # chosen

[[element]]
kind = "driven"
name = "roller C"
radius = "2 in"          # chosen
inertia = "0.01 kg m^2"  # chosen
"""


SCENARIO = """\
line = "line.toml"
name = "nip run"
duration = "0.1 s"
initial_tension = "10 lbf"   # chosen
exit_tension = "10 lbf"      # chosen

[profile]
points = [["0 s", "100 fpm"]]  # chosen

[control."roller A"]
type = "ideal"

[control."roller C"]
type = "ideal"
speed_ratio = 1.001          # chosen: a 0.1 % draw
"""

SWEEP = """\
name = "nip sweep"
scenario = "run.toml"

[[parameter]]
name = "nip.nip_force"
values = ["40 lbf", "80 lbf"]

[[parameter]]
name = "nip.second_radius"
values = ["1.5 in", "2 in"]
"""


def test_a_line_file_places_a_nip(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text(LINE)
    roller = read_line(path).line.element("nip")
    assert isinstance(roller, NipRoller) and roller.wrap == 0.0
    assert roller.nip_force == pytest.approx(40 * LBF, rel=1e-12)
    assert roller.second_radius == pytest.approx(1.5 * INCH, rel=1e-15)
    assert roller.second_bearing.coulomb == pytest.approx(0.01)


def test_a_bad_nip_field_in_a_file_names_the_file_and_the_field(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text(LINE.replace('nip_force = "40 lbf"', 'nip_force = "40 m"'))
    with pytest.raises(FileFormatError, match=r"(?s)line\.toml.*nip_force"):
        read_line(path)
    path.write_text(LINE.replace('second_radius = "1.5 in"', 'second_roll = "loose"'))
    with pytest.raises(FileFormatError, match=r"(?s)line\.toml.*second_roll"):
        read_line(path)
