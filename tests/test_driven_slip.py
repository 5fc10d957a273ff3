"""Slip on driven rollers in the stick/slip model (physics-notes 4 and 7): a driven roller
sticks inside its static capstan cone, slips with t_out = e^{Ind mu_k theta} t_in and the
web flux as the algebraic variable, its motor driving it against R (t_out - t_in). End
rollers slip against the section boundary's fixed tension (an infinitely long span)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_roller
from webline import (
    DrivenRoller, IdealSpeed, Idler, Bearing, Line, LineDefinitionError, Motor, Scenario, Span, SpeedLoop,
    SpeedProfile, simulate,
)
from webline.audit import audit

V = 2.0  # m/s
MU_S, MU_K, THETA = 0.24, 0.2, math.pi / 2
T0 = 90.0  # N: initial tension, the upstream boundary's, and the exit tension
RADIUS = 0.05
INERTIA = 0.01
TORQUE_CONSTANT = 0.5  # N m/A
VISCOUS = 1e-4  # N m s/rad
DRAW = 0.999  # the far roller 0.1 % slower: the span's tension falls until the driven roller slips


def gripping(name: str) -> DrivenRoller:
    return DrivenRoller(name=name, radius=RADIUS, inertia=INERTIA, wrap=THETA, cof=MU_S, kinetic_cof=MU_K,
                        bearing=Bearing(viscous=VISCOUS), motor=Motor(torque_constant=TORQUE_CONSTANT))


def lead_line() -> Line:
    """A driven lead roller at the section entry (upstream: the boundary at T0), one span,
    a speed-set roller without friction data (it adheres)."""
    return Line(web=WEB, elements=[gripping("lead"), Span(name="span 1", length=1.0), ideal_roller("roller C")])


def pull_line() -> Line:
    """A speed-set roller, one span, a driven pull roll ending the section (exit tension T0)."""
    return Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span 1", length=1.0), gripping("pull")])


def run(line, control, duration=3.0, dt=1e-4):
    return simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=duration, control=control,
                                   initial_tension=T0, exit_tension=T0, dt=dt, output_interval=dt,
                                   slip_model="stick_slip"))


@pytest.fixture(scope="module")
def lead():
    # A stiff speed loop, as a lead drive holding speed against the web: s^2 + (R K_m / J)(kp s + ki)
    # has poles at -104 and -2396 1/s. (A soft loop is dragged to roller C's speed by the span's
    # stiffness, EA / L: its integrator then ramps the torque at ki e K_m / R only.)
    control = {"lead": SpeedLoop(kp=1000.0, ki=1e5, inertia_feedforward=False),
               "roller C": IdealSpeed(speed_ratio=DRAW)}
    return run(lead_line(), control)


@pytest.fixture(scope="module")
def pull():
    return run(pull_line(), {"roller A": IdealSpeed(), "pull": IdealSpeed(speed_ratio=DRAW)})


def threshold_check(result, roller, ratio, limit, mode):
    """Stick until the ratio leaves the static cone; the last sticking sample lies within one
    step's change of the closed-form limit e^{mu_s theta} (the mode is decided at each step
    start), and the slip is in the direction the cone is left."""
    events = result.slip_events()
    assert events and events[0]["roller"] == roller and events[0]["to"] == mode
    before = np.searchsorted(result.time, events[0]["time [s]"]) - 1
    assert np.all(result.slip_mode(roller)[:before + 1] == 0)
    one_step = abs(ratio[before] - ratio[before - 1])
    assert abs(ratio[before] - limit) <= one_step
    return events


def test_driven_lead_roller_slips_at_its_static_capstan_limit(lead):
    """The span after the lead slackens (roller C slower): the lead holds the web until
    t_out / t_in falls to e^{-mu_s theta}, against the upstream boundary's T0, then slips-
    (web slower than the roller), the whole rest of the run."""
    ratio = lead.tension("span 1") / T0
    events = threshold_check(lead, "lead", ratio, math.exp(-MU_S * THETA), -1)
    assert len(events) == 1 and np.all(lead.slip_mode("lead")[-100:] == -1)


def test_slipping_lead_holds_the_kinetic_ratio_and_its_motor_drives_against_friction(lead):
    """While slipping, t_out = e^{-mu_k theta} t_in to 1e-9 (RK4 keeps the linear constraint
    the flux enforces). At the end (over 2 s of slip, the speed loop's slowest pole 10 ms) the
    speed loop's current supplies the friction torque R (t_in - t_out) and the bearing's
    B omega: K_m i = R (t_in - t_out) + B v / R, to 1e-6 (the loop's residual transient)."""
    slipping = lead.slip_mode("lead") == -1
    ratio = lead.tension("span 1") / T0
    assert np.max(np.abs(ratio[slipping] / math.exp(-MU_K * THETA) - 1)) < 1e-9
    speed = lead.speed("lead")[-1]
    friction = RADIUS * (T0 - lead.tension("span 1")[-1])
    assert TORQUE_CONSTANT * lead.current("lead")[-1] == pytest.approx(friction + VISCOUS * speed / RADIUS, rel=1e-6)
    assert speed == pytest.approx(V, rel=1e-6)  # the motor holds its speed while the web slides


def test_slipping_lead_passes_the_web_its_span_passes(lead):
    """Physics-notes 7 at a boundary: span 1 is held at k T0, so the lead's flux equals roller
    C's, q = v_C (1 - e_1); the web arrives from the boundary at q / (1 - T0 / EA), slower than
    the lead (slip-). Closed form, to 1e-9 (round-off of the strains)."""
    e1 = lead.tension("span 1")[-1] / WEB.EA
    arriving = DRAW * V * (1 - e1) / (1 - T0 / WEB.EA)
    assert lead.web_speed("lead")[-1] == pytest.approx(arriving, rel=1e-9)
    assert lead.slip_velocity("lead")[-1] == pytest.approx(arriving - lead.speed("lead")[-1], abs=1e-9)
    assert lead.slip_velocity("lead")[-1] < 0


@pytest.mark.parametrize("fixture", ["lead", "pull"])
def test_web_inventory_kept_through_end_roller_slip(fixture, request):
    """Physics-notes 7's invariant with an end roller slipping: what the spans hold changes by
    the web paid out minus the web taken up, 1e-10 m over 6 m of web. At slip entry the
    tensions are put on the kinetic limit against the boundary; the web that releases crosses
    the boundary and is booked there."""
    result = request.getfixturevalue(fixture)
    first, last = result.compiled.roller_names[0], result.compiled.roller_names[-1]
    stored = result.span_length("span 1") * (1 - result.tension("span 1") / WEB.EA)
    flow = result.state(first, "web paid out") - result.state(last, "web taken up")
    assert np.any(result.slip_mode(first if fixture == "lead" else last) != 0)
    assert np.max(np.abs((stored - stored[0]) - flow)) < 1e-10


def test_last_roller_slips_against_the_exit_tension(pull):
    """The pull roll ends the section (exit tension T0 beyond it). Its incoming span falls until
    T0 / t_in exceeds e^{mu_s theta}: slip+ (the exit pulls the web faster than the roll), then
    t_in = T0 e^{-mu_k theta} to 1e-9, the flux equal to roller A's, q = v_A (1 - T0 / EA)
    (span 1 held constant), the web arriving at q / (1 - e_1): closed forms."""
    ratio = T0 / pull.tension("span 1")
    threshold_check(pull, "pull", ratio, math.exp(MU_S * THETA), 1)
    slipping = pull.slip_mode("pull") == 1
    assert slipping.sum() > 1000
    assert np.max(np.abs(ratio[slipping] / math.exp(MU_K * THETA) - 1)) < 1e-9
    e1 = pull.tension("span 1")[-1] / WEB.EA
    arriving = V * (1 - T0 / WEB.EA) / (1 - e1)
    assert pull.web_speed("pull")[-1] == pytest.approx(arriving, rel=1e-9)
    assert pull.speed("pull")[-1] == pytest.approx(DRAW * V, rel=1e-12)  # speed-set: prescribed while slipping


def test_wound_rolls_cannot_slip():
    """An unwind's web is wound on it: asking for a slip model there is an error naming the
    roller and the field."""
    from webline import Unwind
    line = Line(web=WEB, elements=[
        Unwind(name="unwind", radius=0.2, core_radius=0.05, core_inertia=0.05, wrap=THETA, cof=MU_S,
               motor=Motor(torque_constant=TORQUE_CONSTANT)),
        Span(name="span 1", length=1.0), ideal_roller("roller C")])
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.01, initial_tension=T0, dt=1e-4,
                        control={"unwind": SpeedLoop(kp=4.0, ki=10.0), "roller C": IdealSpeed()},
                        slip_models={"unwind": "stick_slip"})
    with pytest.raises(LineDefinitionError, match="unwind: field 'slip model'.*cannot slip: the web is wound on it"):
        simulate(line, scenario)


def test_audit_capacity_of_a_driven_roller_is_the_capstan_closed_form():
    """A pull roll between two sections: the walk puts the reference tension after it and the
    idler's viscous step B v / R^2 before it, so t_low is the reference, the capacity
    R t_low (e^{mu_s theta} - 1) and the transmitted torque R |t_out - t_in| = B v / R_idler^2 R
    (closed forms; linear arithmetic, 1e-12)."""
    B, v, t_ref, r_idler = 2e-3, 3.0, 50.0, 0.0381
    elements = [ideal_roller("roller A"), Span(name="span 1", length=1.0),
                Idler(name="idler", radius=r_idler, inertia=3.5e-3, wrap=THETA, cof=MU_S, bearing=Bearing(viscous=B)),
                Span(name="span 2", length=1.0), gripping("pull"), Span(name="span 3", length=1.0),
                ideal_roller("roller C")]
    result = audit(Line(web=WEB, elements=elements), speed=v, tension=t_ref, air=False)
    pull = next(r for r in result.points[0].rollers if r.name == "pull")
    step = B * v / r_idler**2
    assert pull.tension_in == pytest.approx(t_ref + step, rel=1e-12)
    assert pull.tension_out == pytest.approx(t_ref, rel=1e-12)
    capacity = RADIUS * t_ref * math.expm1(MU_S * THETA)
    assert pull.traction_capacity == pytest.approx(capacity, rel=1e-12)
    assert pull.safety_factor == pytest.approx(capacity / (RADIUS * step), rel=1e-12)
    assert pull.status == "ok" and pull.audited


def test_audit_end_driven_roller_against_the_boundary_tension():
    """The last roller with the exit tension beyond it: t_low = min(t_in, t_exit) and the
    transmitted torque R (t_exit - t_in), closed forms (1e-12); without the boundary tension
    its far side is unknown and it is not audited."""
    elements = [ideal_roller("roller A"), Span(name="span 1", length=1.0), gripping("pull")]
    line = Line(web=WEB, elements=elements)
    result = audit(line, speed=2.0, tension=60.0, air=False, exit_tension=T0)
    pull = result.points[0].rollers[-1]
    assert pull.traction_capacity == pytest.approx(RADIUS * 60.0 * math.expm1(MU_S * THETA), rel=1e-12)
    assert pull.drag == pytest.approx(RADIUS * (T0 - 60.0), rel=1e-12)
    # a 30 N step against a capacity of 60 N (e^{0.377} - 1) = 27.5 N: the pull roll would slip
    assert pull.status == "slips" and pull.safety_factor == pytest.approx(27.49 / 30.0, rel=1e-3)
    unknown = audit(line, speed=2.0, tension=60.0, air=False).points[0].rollers[-1]
    assert unknown.status == "driven" and unknown.safety_factor is None


def test_adaptive_integrator_locates_the_end_roller_slip(pull):
    """simulate_adaptive treats the end roller's cone against the exit tension as an event:
    its located onset lies within one fixed step (1e-4 s) of the fixed-step one, and it then
    holds the same kinetic ratio (1e-9, both keep the constraint to solver accuracy)."""
    from webline.solvers import Adaptive
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=1.5,
                        control={"roller A": IdealSpeed(), "pull": IdealSpeed(speed_ratio=DRAW)},
                        initial_tension=T0, exit_tension=T0, output_interval=1e-2, slip_model="stick_slip")
    adaptive = simulate(pull_line(), scenario, Adaptive())
    (event,) = adaptive.slip_events()
    assert event["roller"] == "pull" and event["to"] == 1
    assert abs(event["time [s]"] - pull.slip_events()[0]["time [s]"]) < 1e-4
    assert T0 / adaptive.tension("span 1")[-1] == pytest.approx(math.exp(MU_K * THETA), rel=1e-9)


def test_a_section_where_every_roller_could_slip_is_refused():
    """With the tensions fixed at both boundaries and every roller slipping, the span tensions
    would be fixed from both sides (no flux solves both constraints): compile_line refuses the
    line, naming the field, rather than run into a singular solve."""
    from webline.compile import compile_line
    line = Line(web=WEB, elements=[gripping("lead"), Span(name="span 1", length=1.0), gripping("pull")])
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.1, initial_tension=T0, exit_tension=T0,
                        control={"lead": IdealSpeed(), "pull": IdealSpeed()}, slip_model="stick_slip")
    with pytest.raises(LineDefinitionError, match="pull: field 'slip model': every roller of this section"):
        compile_line(line, scenario)


def test_projected_models_are_refused_at_an_end_roller():
    """Whitworth's projection and SFDR are formulated between two spans: asked for by name at
    the last roller they are an error; as the line's model they leave it adhering."""
    from webline.compile import compile_line
    from webline.kernel import layout as K
    control = {"roller A": IdealSpeed(), "pull": IdealSpeed()}
    base = dict(profile=SpeedProfile([(0.0, V)]), duration=0.1, initial_tension=T0, control=control)
    with pytest.raises(LineDefinitionError, match="pull: field 'slip model': 'whitworth' needs spans on both sides"):
        compile_line(pull_line(), Scenario(**base, slip_models={"pull": "whitworth"}))
    compiled = compile_line(pull_line(), Scenario(**base, slip_model="whitworth"))
    assert compiled.ri[-1, K.RI_SLIP_MODEL] == K.SLIP_NONE
