"""Slip audit: steady tensions, traction capacity, critical speeds and acceleration limits.

Every check is a closed form of the steady idler equation (paper {18}, physics-notes 7)
or the capstan limit t_high / t_low <= e^{mu theta} (paper {12}, {13}). The audit's
answers are linear walks and root finds on those formulas, so most tolerances are
round-off (1e-12 relative); a root found by bracketing is held to its own tolerance.

The audit against simulations with the stick/slip model (bearing drag, inertia during a
ramp, air entrainment) is in tests/test_audit_simulation.py.
"""

from __future__ import annotations

import dataclasses
import json
import math

import pytest
from typer.testing import CliRunner

from webline import Bearing, Dancer, DrivenRoller, Idler, Line, Span, Web
from webline.audit import (
    audit, audit_speed_range, critical_speed_from_bearing, viscous_coefficient_for_critical_speed,
)
from webline.cli import app
from webline.errors import LineDefinitionError
from webline.examples.ewl import ewl_line, p as ewl_parameter

WEB = Web(modulus=4.8e9, width=0.1524, thickness=50.8e-6, density=1390.0)
RADIUS = 0.0381
INERTIA = 3.5e-3
FPM = 0.00508
LBF = 4.4482216152605
DEG = math.pi / 180
EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"


def driven(name: str) -> DrivenRoller:
    return DrivenRoller(name=name, radius=0.05, inertia=0.01, wrap=math.pi)


def idler(name: str, *, wrap=90 * DEG, cof=0.24, viscous=0.0, coulomb=0.0, inertia=INERTIA, roughness=None):
    return Idler(name=name, radius=RADIUS, inertia=inertia, wrap=wrap, cof=cof, roughness=roughness,
                 bearing=Bearing(viscous=viscous, coulomb=coulomb))


def line_of(*rollers, web=WEB) -> Line:
    """Driven roller A, the given rollers, driven roller C, with 1 m spans between."""
    path = [driven("roller A"), *rollers, driven("roller C")]
    elements = []
    for k, roller in enumerate(path):
        elements.append(roller)
        if k < len(path) - 1:
            elements.append(Span(name=f"span {k + 1}", length=1.0))
    return Line(web=web, elements=elements, name="test line")


def roller(result, name, point=0):
    return next(r for r in result.points[point].rollers if r.name == name)


# -- tensions -------------------------------------------------------------------------

def test_tension_steps_are_the_steady_idler_closed_form():
    """t_n - t_{n-1} = B v / R^2 + M_c / R + J a / R^2 (paper {18}, physics-notes 7), walked along the line.

    The reference tension sits in the first span (downstream of driven roller A); each
    idler adds its own step. Linear arithmetic: round-off, 1e-12.
    """
    B, Mc, v, a, t_ref = 2e-3, 0.05, 3.0, 0.4, 100.0
    line = line_of(idler("idler 1", viscous=B, coulomb=Mc), idler("idler 2", viscous=2 * B, coulomb=Mc))
    result = audit(line, speed=v, tension=t_ref, accel=a)
    step_1 = B * v / RADIUS**2 + Mc / RADIUS + INERTIA * a / RADIUS**2
    step_2 = 2 * B * v / RADIUS**2 + Mc / RADIUS + INERTIA * a / RADIUS**2
    spans = result.points[0].span_tensions
    assert spans[0] == t_ref
    assert spans[1] == pytest.approx(t_ref + step_1, rel=1e-12)
    assert spans[2] == pytest.approx(t_ref + step_1 + step_2, rel=1e-12)
    first = roller(result, "idler 1")
    assert first.drag == pytest.approx(B * v / RADIUS + Mc + INERTIA * a / RADIUS, rel=1e-12)
    assert (first.tension_out - first.tension_in) * RADIUS == pytest.approx(first.drag, rel=1e-12)


def test_applied_torque_lowers_the_step_and_span_tensions_override_the_reference():
    """A torque tau driving the roller (positive) takes tau / R off its step; a given span tension anchors its section."""
    line = line_of(idler("idler 1", coulomb=0.05), idler("idler 2", coulomb=0.05))
    result = audit(line, speed=2.0, tension=100.0, applied_torques={"idler 2": 0.2},
                   span_tensions={"span 3": 80.0})
    spans = result.points[0].span_tensions
    assert spans[2] == 80.0
    assert spans[2] - spans[1] == pytest.approx((0.05 - 0.2) / RADIUS, rel=1e-12)
    assert spans[1] - spans[0] == pytest.approx(0.05 / RADIUS, rel=1e-12)


def test_dancer_holds_its_moment_balance():
    """At gamma = 0 the arm balances f_q = arm_in t_in + arm_out t_out (paper {8}); the walk starts there.

    With no tension given, the dancer's own loading is used; with a tension, the dancer is
    loaded for it. Round-off: 1e-12.
    """
    dancer = Dancer(name="dancer 3", radius=RADIUS, inertia=INERTIA, wrap=math.pi, cof=0.24,
                    bearing=Bearing(coulomb=0.02, viscous=1e-3), arm_length=0.3, arm_inertia=0.3,
                    loading_torque=0.6 * 90.0)
    line = line_of(idler("idler 2", coulomb=0.01), dancer, idler("idler 4", coulomb=0.01))
    for tension, static in ((None, 90.0), (120.0, 120.0)):
        result = audit(line, speed=2.0, tension=tension)
        d = roller(result, "dancer 3")
        moment = dancer.moment_arm_in * d.tension_in + dancer.moment_arm_out * d.tension_out
        assert moment == pytest.approx((dancer.moment_arm_in + dancer.moment_arm_out) * static, rel=1e-12)
        assert d.tension_out - d.tension_in == pytest.approx(d.drag / RADIUS, rel=1e-12)
        spans = result.points[0].span_tensions
        assert spans[1] - spans[0] == pytest.approx(0.01 / RADIUS, rel=1e-12)  # idler 2 upstream
        assert spans[3] - spans[2] == pytest.approx(0.01 / RADIUS, rel=1e-12)  # idler 4 downstream


# -- capacity -------------------------------------------------------------------------

@pytest.mark.parametrize("wrap_deg, cof, factor", [(90, 0.12, 0.207), (90, 0.24, 0.458),
                                                    (180, 0.12, 0.458), (180, 0.24, 1.125)])
def test_capacity_factors_of_physics_notes(wrap_deg, cof, factor):
    """e^{mu theta} - 1 = 0.207, 0.458 (90 deg), 0.458, 1.125 (180 deg) (physics-notes 7; to their 3 decimals).

    The capacity is R t_low times that factor (exact to round-off, 1e-12).
    """
    line = line_of(idler("idler", wrap=wrap_deg * DEG, cof=cof, coulomb=0.05))
    r = roller(audit(line, speed=2.0, tension=100.0), "idler")
    assert r.capacity_factor == pytest.approx(factor, abs=5e-4)
    assert r.traction_capacity == pytest.approx(RADIUS * 100.0 * math.expm1(cof * wrap_deg * DEG), rel=1e-12)
    assert r.safety_factor == pytest.approx(r.traction_capacity / 0.05, rel=1e-12)


def test_braking_roller_capacity_uses_the_lower_outgoing_tension():
    """A roller the web must brake (driving torque > drag) has its slack side downstream: capacity R t_out f.

    The capstan limit is on t_high / t_low, so t_low = t_out < t_in here. Round-off: 1e-12.
    """
    line = line_of(idler("idler", coulomb=0.05))
    r = roller(audit(line, speed=2.0, tension=100.0, applied_torques={"idler": 0.5}), "idler")
    assert r.drag == pytest.approx(-0.45, rel=1e-12)
    assert r.tension_out < r.tension_in
    assert r.traction_capacity == pytest.approx(RADIUS * r.tension_out * math.expm1(0.24 * math.pi / 2), rel=1e-12)


def test_driven_rollers_are_reported_not_audited():
    """Driven end rollers without a cof (and with the section boundary's tension not given)
    isolate and are not audited: status 'driven', no drag, no safety factor. Driven rollers
    with a cof and both tensions known are audited: tests/test_driven_slip.py."""
    result = audit(line_of(idler("idler")), speed=1.0, tension=50.0)
    for name in ("roller A", "roller C"):
        r = roller(result, name)
        assert r.status == "driven" and r.drag is None and r.safety_factor is None and not r.audited


# -- critical speeds and acceleration limits ----------------------------------------

def test_critical_speed_bearing_is_paper_18_and_capacity_equals_drag_there():
    """v_crit = R (R t (e^{mu theta} - 1) - M_c) / B (paper {18} with Coulomb); at v_crit capacity = drag.

    The idler sits right after the reference span, so its incoming tension does not
    depend on speed, as {18} assumes. Exact solve of an affine equation: 1e-12 (1e-9 on
    the safety factor re-evaluated at that speed).
    """
    B, Mc, t = 1e-3, 0.05, 100.0
    line = line_of(idler("idler", viscous=B, coulomb=Mc))
    r = roller(audit(line, speed=2.0, tension=t), "idler")
    expected = RADIUS * (RADIUS * t * math.expm1(0.24 * math.pi / 2) - Mc) / B
    assert r.critical_speed_bearing == pytest.approx(expected, rel=1e-12)
    assert critical_speed_from_bearing(RADIUS, t, 0.24, math.pi / 2, B, Mc) == pytest.approx(expected, rel=1e-12)
    at_critical = roller(audit(line, speed=r.critical_speed_bearing, tension=t, air=False), "idler")
    assert at_critical.safety_factor == pytest.approx(1.0, rel=1e-9)


def test_critical_speed_with_tensions_that_change_with_speed():
    """Upstream of a fixed tension, t_in falls with speed (downstream idlers' drag): still capacity = drag at v_crit.

    The second idler's reference is downstream of the first only through the walk; the
    root of the affine margin is exact (safety factor 1 to 1e-9 when re-audited there).
    """
    line = line_of(idler("idler 1", viscous=2e-3, coulomb=0.02), idler("idler 2", viscous=2e-3, coulomb=0.02))
    result = audit(line, speed=1.0, tension=60.0, span_tensions={"span 3": 60.0})
    for name in ("idler 1", "idler 2"):
        v_crit = roller(result, name).critical_speed_bearing
        assert 0 < v_crit < math.inf
        again = audit(line, speed=v_crit, tension=60.0, span_tensions={"span 3": 60.0})
        assert roller(again, name).safety_factor == pytest.approx(1.0, rel=1e-9)


def test_coulomb_drag_gives_no_critical_speed():
    """A Coulomb bearing's drag does not grow with speed: the safety factor is the same at every speed, v_crit = inf."""
    line = line_of(idler("idler", coulomb=0.05))
    result = audit(line, speed=[0.5, 5.0, 50.0], tension=100.0)
    factors = [roller(result, "idler", k).safety_factor for k in range(3)]
    assert factors[0] == pytest.approx(factors[1], rel=1e-12) == pytest.approx(factors[2], rel=1e-12)
    assert roller(result, "idler").critical_speed_bearing == math.inf
    assert critical_speed_from_bearing(RADIUS, 100.0, 0.24, math.pi / 2, 0.0, 0.05) == math.inf


def test_critical_speed_with_air_entrainment():
    """With roughness the film thins traction with speed; at v_crit air capacity = drag (brentq to 1e-12, asserted 1e-7).

    Here sigma = 1 um (web 0.1 um, roller about 0.995 um): traction falls above the speed
    where h0 = sigma and is gone at 3 sigma, so v_crit air lies between those speeds,
    far below the bearing's own v_crit.
    """
    web = dataclasses.replace(WEB, roughness=0.1e-6)
    line = line_of(idler("idler", coulomb=0.02, viscous=1e-4, roughness=math.sqrt(1e-12 - 1e-14)), web=web)
    r = roller(audit(line, speed=2.0, tension=90.0), "idler")
    assert r.air_assessed and r.roughness == pytest.approx(1e-6, rel=1e-12)
    assert r.traction_fall_speed < r.critical_speed_air < r.traction_lost_speed < r.critical_speed_bearing
    again = roller(audit(line, speed=r.critical_speed_air, tension=90.0), "idler")
    assert again.safety_factor == pytest.approx(1.0, rel=1e-7)
    assert again.film_ratio > 1
    without_air = roller(audit(line, speed=r.critical_speed_air, tension=90.0, air=False), "idler")
    assert not without_air.air_assessed and without_air.safety_factor > 10


def test_acceleration_limits_put_capacity_at_drag():
    """At the largest acceleration and deceleration the web just carries the roller: safety factor 1 (1e-9).

    Deceleration is limited on the braking side (slack side downstream): both branches of
    the capstan limit are exercised. Without coupling the limit is (capacity - drag) R / J.
    """
    line = line_of(idler("idler 1", viscous=1e-3, coulomb=0.03), idler("idler 2", viscous=1e-3, coulomb=0.03))
    result = audit(line, speed=3.0, tension=80.0)
    for name in ("idler 1", "idler 2"):
        r = roller(result, name)
        for a in (r.max_acceleration, -r.max_deceleration):
            assert roller(audit(line, speed=3.0, tension=80.0, accel=a), name).safety_factor == pytest.approx(1.0, rel=1e-9)
    first = roller(result, "idler 1")  # its incoming tension is the reference: no coupling
    bearing_drag = 1e-3 * 3.0 / RADIUS + 0.03
    assert first.max_acceleration == pytest.approx((first.traction_capacity - bearing_drag) * RADIUS / INERTIA,
                                                   rel=1e-12)


# -- the Euclid Web Line --------------------------------------------------------------

def test_ewl_bearing_critical_speed_is_far_above_1200_fpm():
    """Paper: slip from bearing drag alone needs more than 1200 FPM on the EWL. With the example's bearings:

    {18} with t = 20 lbf, mu 0.24, B 1e-5 N m s/rad, M_c 0.01 N m gives v_crit = R (R t f - M_c) / B:
    1.16e6 FPM at 90 deg, 7.19e5 FPM at the 60 deg idler 8 (3 figures, as docs/audit.md quotes).
    The B that would put it at 1200 FPM is 9.64e-3 (90 deg) and 5.99e-3 N m s/rad (60 deg).
    """
    line = ewl_line()
    tension = ewl_parameter("set tension")
    idlers = {r.name: r for r in line.rollers if r.kind == "idler"}
    speeds = {name: critical_speed_from_bearing(r.radius, tension, r.cof, r.wrap, r.bearing.viscous,
                                                r.bearing.coulomb) / FPM for name, r in idlers.items()}
    assert speeds["idler 2"] == pytest.approx(1.157e6, rel=1e-3)
    assert speeds["idler 8"] == pytest.approx(7.19e5, rel=1e-3)
    assert min(speeds.values()) > 1200
    needed = {name: viscous_coefficient_for_critical_speed(1200 * FPM, r.radius, tension, r.cof, r.wrap,
                                                           r.bearing.coulomb) for name, r in idlers.items()}
    assert needed["idler 2"] == pytest.approx(9.64e-3, rel=1e-3)
    assert needed["idler 8"] == pytest.approx(5.99e-3, rel=1e-3)
    # the whole-line audit agrees that nothing slips at the EWL's 500 FPM top speed
    result = audit(line, speed=500 * FPM)
    assert all(r.status == "ok" for r in result.points[0].rollers if r.audited)
    assert min(r.critical_speed_bearing for r in result.points[0].rollers if r.audited) / FPM > 1e5


# -- results and errors ---------------------------------------------------------------

def test_results_table_and_json():
    """to_pandas has one row per point and roller; to_dict is strict JSON (no inf/NaN). (Plots: the command test.)"""
    result = audit_speed_range(ewl_line(), 100 * FPM, 500 * FPM, 100 * FPM, accel=[0.0, 0.1])
    assert len(result.points) == 10
    table = result.to_pandas()
    assert len(table) == 10 * 10 and "safety factor" in table and "critical speed bearing [FPM]" in table
    json.dumps(result.to_dict(), allow_nan=False)


@pytest.mark.parametrize("kwargs, fragment", [
    ({"speed": -1.0, "tension": 10.0}, "must be >= 0 m/s"),
    ({"speed": 1.0}, "give the reference tension"),
    ({"speed": 1.0, "tension": 10.0, "applied_torques": {"idlr": 0.1}}, "did you mean 'idler'"),
    ({"speed": 1.0, "tension": -5.0}, "must be a tension >= 0"),
])
def test_bad_input_is_refused_with_the_fix(kwargs, fragment):
    """Each bad input raises LineDefinitionError saying what to give instead."""
    with pytest.raises(LineDefinitionError, match=fragment):
        audit(line_of(idler("idler")), **kwargs)


# -- the command ----------------------------------------------------------------------

def test_audit_command_json_csv_and_plots(tmp_path):
    """`webline audit` on the EWL line file: strict JSON on stdout, the CSV and both PNGs written."""
    runner = CliRunner()
    done = runner.invoke(app, ["audit", str(EXAMPLES / "ewl" / "line.toml"), "--speed", "400 fpm", "--json",
                               "--csv", str(tmp_path / "audit.csv"), "--plot", str(tmp_path / "plots")])
    assert done.exit_code == 0, done.stderr
    document = json.loads(done.stdout)
    assert document["points"][0]["speed [FPM]"] == pytest.approx(400)
    assert (tmp_path / "audit.csv").is_file()
    for name in ("safety_along_line.png", "safety_against_speed.png"):
        assert (tmp_path / "plots" / name).read_bytes()[:4] == b"\x89PNG"


def test_audit_command_terminal_tables_show_every_drag_part():
    """One operating point in the terminal: the traction table, the limits, and the drag in
    its parts (bearing viscous and Coulomb, inertia J a / R at the given acceleration, the
    applied torque): idler 9 braked by 0.2 N m at 0.1 m/s^2 drags 0.22 N m."""
    done = CliRunner().invoke(app, ["audit", str(EXAMPLES / "ewl" / "line.toml"), "--speed", "400 fpm",
                                    "--accel", "0.1 m/s^2", "--torque", "idler 9=-0.2 N m"])
    assert done.exit_code == 0, done.stderr
    assert "limits: critical line speeds" in done.stdout and "drag the web must supply" in done.stdout
    row = next(line for line in done.stdout.splitlines() if "idler 9" in line and "-0.2" in line)
    inertia = ewl_parameter("idler inertia") * 0.1 / ewl_parameter("idler radius")
    assert f"{inertia:.3g}" in row and "0.22" in row


def test_audit_command_speed_range_table():
    """A speed range with a bare step takes the unit of the other parts; the summary table lists the idlers."""
    done = CliRunner().invoke(app, ["audit", str(EXAMPLES / "ewl" / "startup.toml"), "--speed-range",
                                    "100 fpm:1500 fpm:100", "--tension", "20 lbf"])
    assert done.exit_code == 0, done.stderr
    assert "15 operating points" in done.stdout and "idler 8" in done.stdout


@pytest.mark.parametrize("args, fragment", [
    ([], "give the line speed with --speed"),
    (["--speed", "400 lbf"], "is a force, but this field is a speed"),
    (["--speed-range", "100 fpm:200 fpm"], "must be START:STOP:STEP"),
    (["--speed", "1 m/s", "--torque", "idler 99=1 N m"], "no element called 'idler 99'"),
])
def test_audit_command_bad_input(args, fragment):
    """Bad input: exit 1, nothing on stdout, one red error line on stderr, no traceback."""
    done = CliRunner().invoke(app, ["audit", str(EXAMPLES / "ewl" / "line.toml"), *args])
    assert done.exit_code == 1
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and fragment in lines[0], done.stderr
    assert done.stdout == "" and "Traceback" not in done.stderr


# -- the linear dancer (kinds/linear_dancer.py) ---------------------------------------------
# Audited as a pendulum dancer's roller: its carriage at rest at its initial position
# holds guide_in t_in + guide_out t_out = F + m g_x - k x (its carriage equation with
# x' = x'' = 0), which with its own step t_out - t_in = drag / R fixes both spans.

def linear_dancer(**changes):
    from webline.elements import LinearDancer

    settings = dict(name="dancer 3", radius=RADIUS, inertia=INERTIA, wrap=math.pi, cof=0.24,
                    bearing=Bearing(coulomb=0.02, viscous=1e-3), carriage_mass=5.0, force=200.0, spring=1000.0,
                    initial_position=0.01, guide_in=1.2, guide_out=0.8, guide_angle=30 * DEG,
                    travel_min=-0.05, travel_max=0.05)
    return LinearDancer(**{**settings, **changes})


def test_linear_dancer_holds_its_carriage_balance_and_is_audited_like_a_dancer():
    """The load F + m g_x - k x = 200 - 5 g sin 30 deg - 1000 (0.01) = 165.48 N [N] over the
    guide rates (1.2, 0.8) is what the spans hold at rest; the roller's drag B v / R + M_c
    its step; its capacity R t_low (e^{mu pi} - 1), t_low = t_in (a dragging roller), and
    the safety factor capacity / drag, all by hand. With a tension given the carriage is
    taken as loaded for it (as a pendulum dancer). Linear arithmetic: round-off, 1e-12."""
    dancer = linear_dancer()
    line = line_of(idler("idler 2", coulomb=0.01), dancer, idler("idler 4", coulomb=0.01))
    load = 200.0 - 5.0 * 9.80665 * math.sin(30 * DEG) - 1000.0 * 0.01
    v, B, Mc = 2.0, 1e-3, 0.02
    drag = B * v / RADIUS + Mc
    for tension, held in ((None, load), (120.0, 2.0 * 120.0)):
        r = roller(audit(line, speed=v, tension=tension, air=False), "dancer 3")
        assert r.kind == "linear_dancer" and r.status == "ok"
        assert 1.2 * r.tension_in + 0.8 * r.tension_out == pytest.approx(held, rel=1e-12)
        assert r.drag == pytest.approx(drag, rel=1e-12)
        assert r.tension_out - r.tension_in == pytest.approx(drag / RADIUS, rel=1e-12)
        t_in = (held - 0.8 * drag / RADIUS) / 2.0
        assert r.tension_in == pytest.approx(t_in, rel=1e-12)
        capacity = RADIUS * t_in * math.expm1(0.24 * math.pi)
        assert r.traction_capacity == pytest.approx(capacity, rel=1e-12)
        assert r.safety_factor == pytest.approx(capacity / drag, rel=1e-12)


def test_linear_dancer_critical_speed_puts_capacity_at_drag_with_its_tension_falling_with_speed():
    """Its incoming tension falls as its drag D rises, t_in = (L - w_out D / R) / (w_in + w_out)
    (L the load): R f t_in = D at D = R f L / (W + f w_out), W = w_in + w_out, f = e^{mu pi}
    - 1, so v_crit = R (D - M_c) / B. Exact solve of an affine equation: 1e-12; 1e-9 on the
    safety factor re-evaluated there."""
    dancer = linear_dancer()
    line = line_of(dancer)
    load = 200.0 - 5.0 * 9.80665 * math.sin(30 * DEG) - 1000.0 * 0.01
    f = math.expm1(0.24 * math.pi)
    drag = RADIUS * f * load / (2.0 + f * 0.8)
    expected = RADIUS * (drag - 0.02) / 1e-3
    r = roller(audit(line, speed=2.0, air=False), "dancer 3")
    assert r.critical_speed_bearing == pytest.approx(expected, rel=1e-12)
    at_critical = roller(audit(line, speed=expected, air=False), "dancer 3")
    assert at_critical.safety_factor == pytest.approx(1.0, rel=1e-9)


def test_a_linear_dancer_section_refuses_a_second_dancer_and_a_span_tension():
    from webline.audit import AUDITED_KINDS

    assert "linear_dancer" in AUDITED_KINDS
    pendulum = Dancer(name="pendulum", radius=RADIUS, inertia=INERTIA, wrap=math.pi, cof=0.24, arm_length=0.3,
                      arm_inertia=0.3, loading_torque=54.0)
    with pytest.raises(LineDefinitionError, match="share one section"):
        audit(line_of(linear_dancer(), pendulum), speed=2.0)
    with pytest.raises(LineDefinitionError, match="held by the dancer 'dancer 3'"):
        audit(line_of(linear_dancer()), speed=2.0, span_tensions={"span 1": 80.0})
