"""Slip models: Whitworth, SFDR and stick/slip (physics-notes 3, 4 and 7)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from webline import Bearing, DwivedulaPagilla, Idler, Line, Scenario, Span, SpeedProfile, TorqueDisturbance, simulate
from webline.compile import compile_line
from webline.kernel import layout as K
from webline.kernel.slip import web_force_on_roller, whitworth_redistribute

R = 0.0381
T0 = 90.0
V = 2.0


def braked_idler_line(cof: float, wrap: float = math.pi / 2, kinetic: float | None = None,
                      n_idlers: int = 1) -> Line:
    elements = [ideal_roller("roller A"), Span(name="span 0", length=1.0)]
    for n in range(1, n_idlers + 1):
        elements += [Idler(name=f"idler {n}", radius=R, inertia=3.5e-3, wrap=wrap, cof=cof,
                           kinetic_cof=kinetic, bearing=Bearing(viscous=1e-5)),
                     Span(name=f"span {n}", length=1.2)]
    elements.append(ideal_roller("roller C"))
    return Line(web=WEB, elements=elements)


def run(line, model, disturbances, duration, dt=1e-4, output_interval=None, **extra):
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=duration, control=ideal_control(),
                        initial_tension=T0, dt=dt, output_interval=output_interval or dt,
                        disturbances=disturbances, slip_model=model, **extra)
    return simulate(line, scenario)


def ratio(result, n=1):
    return result.tension(f"span {n}") / result.tension(f"span {n - 1}")


@pytest.mark.parametrize("model", ["stick_slip", "whitworth", "sfdr", "dwivedula_pagilla"])
@pytest.mark.parametrize("mu", [0.12, 0.24])
@pytest.mark.parametrize("sense", [-1.0, 1.0])
def test_capstan_threshold_starts_slip(model, mu, sense):
    """A slowly rising torque on an idler starts slip when the tension ratio reaches
    e^{+/- mu theta} (physics-notes 3): braking (sense -1) gives slip+ (web faster than
    the roller), driving gives slip-.

    The torque rises 0.02 N m/s: the ratio moves by about 6e-7 per step of 1e-4 s, so
    the last stick sample lies within 1e-5 of the capstan limit.
    """
    theta = math.pi / 2
    limit = math.exp(mu * theta)
    line = braked_idler_line(mu, theta)
    rate = 0.02
    expected = limit if sense < 0 else 1 / limit
    ramp = [TorqueDisturbance(element="idler 1", torque=0.0, rate=sense * rate)]
    # When would the adhesion tensions cross the capstan limit? (short of the crossing,
    # every slip model is adhesion)
    adhesion = run(line, "none", ramp, duration=80.0, output_interval=0.01)
    beyond = np.nonzero(ratio(adhesion) > expected)[0] if sense < 0 else \
        np.nonzero(ratio(adhesion) < expected)[0]
    crossing = adhesion.time[beyond[0]]
    # then remove the torque shortly after, or a driven roller would run away
    window_end = crossing + 0.2
    # (Dwivedula-Pagilla constants illustrative: none are published)
    extra = {"dwivedula_pagilla": DwivedulaPagilla(p=0.5, b=2000.0)} if model == "dwivedula_pagilla" else {}
    result = run(line, model, [TorqueDisturbance(element="idler 1", torque=0.0, rate=sense * rate,
                                                 end=window_end)], duration=window_end + 0.05, **extra)
    events = result.slip_events()
    assert events, "no slip"
    first = events[0]
    assert first["to"] == (1 if sense < 0 else -1)
    before = np.searchsorted(result.time, first["time [s]"]) - 1
    assert abs(first["time [s]"] - crossing) < 0.02  # the adhesion crossing, to its 0.01 s sampling
    assert ratio(result)[before] == pytest.approx(expected, rel=1e-5)
    assert np.all(result.slip_mode("idler 1")[:before + 1] == 0)


def test_stick_slip_holds_the_kinetic_capstan_ratio_while_slipping():
    """In the stick/slip model a slipping roller's tension ratio equals e^{Ind mu_k theta}
    to solver accuracy (1e-9: RK4 keeps the linear constraint the flux enforces)."""
    mu_s, mu_k, theta = 0.24, 0.2, math.pi / 2
    line = braked_idler_line(mu_s, theta, kinetic=mu_k)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-0.8)], duration=0.5)
    slipping = result.slip_mode("idler 1") == 1
    assert slipping.sum() > 100
    assert np.max(np.abs(ratio(result)[slipping] / math.exp(mu_k * theta) - 1)) < 1e-9


def test_steady_stick_has_exactly_zero_slip_velocity():
    """No creep: a sticking roller carrying torque has web speed = roller speed exactly."""
    line = braked_idler_line(0.24)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-0.3)], duration=1.0)
    assert np.all(result.slip_mode("idler 1") == 0)
    assert np.all(result.slip_velocity("idler 1") == 0.0)
    assert np.min(result.traction_margin("idler 1")) > 0


def test_short_overload_resticks_without_chattering():
    """After a 0.1 s overload the idler slips, friction spins it back up to web speed, and it
    re-sticks: exactly two mode switches, then zero slip velocity."""
    line = braked_idler_line(0.24, kinetic=0.2)
    result = run(line, "stick_slip",
                 [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.2, end=0.3)], duration=1.5)
    events = result.slip_events()
    assert [(e["from"], e["to"]) for e in events] == [(0, 1), (1, 0)]
    after = result.time > events[-1]["time [s]"]
    assert np.all(result.slip_velocity("idler 1")[after] == 0.0)
    # the slip was real: the idler lost speed while slipping
    assert np.min(result.speed("idler 1")) < 0.9 * V


def test_web_inventory_holds_through_slip():
    """Physics-notes 7: the web inventory balance holds with rollers slipping (stick/slip
    model), to round-off and integration error: 1e-10 m over about 3 m of web."""
    line = braked_idler_line(0.24, n_idlers=2)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.1),
                                      TorqueDisturbance(element="idler 2", torque=-1.2, start=0.1)],
                 duration=1.5)
    stored = sum(result.span_length(s.name) * (1 - result.tension(s.name) / WEB.EA) for s in line.spans)
    paid = result.state("roller A", "web paid out")
    taken = result.state("roller C", "web taken up")
    assert np.any(result.slip_mode("idler 1") != 0)
    assert np.max(np.abs((stored - stored[0]) - (paid - taken))) < 1e-10


def test_two_adjacent_rollers_slip_together():
    """Two neighbouring idlers braked beyond capacity slip at once; each holds its own
    kinetic capstan ratio (the tridiagonal flux solve), to 1e-9."""
    mu, theta = 0.24, math.pi / 2
    line = braked_idler_line(mu, theta, n_idlers=2)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-1.0),
                                      TorqueDisturbance(element="idler 2", torque=-1.0)], duration=0.4)
    both = (result.slip_mode("idler 1") == 1) & (result.slip_mode("idler 2") == 1)
    assert both.sum() > 100
    k = math.exp(mu * theta)
    assert np.max(np.abs(ratio(result, 1)[both] / k - 1)) < 1e-9
    assert np.max(np.abs(ratio(result, 2)[both] / k - 1)) < 1e-9


def test_whitworth_redistribution_conserves_elongation_and_equal_span_closed_form():
    """{14}, {15} keep t_in L_in / EA_in + t_out L_out / EA_out and put the pair on the
    capstan limit; for equal spans and phi = 1 the tension difference is 2 tbar tanh(mu theta / 2)."""
    t_in, t_out, l_in, l_out, ea_in, ea_out = 80.0, 140.0, 0.8, 1.3, 3.7e4, 4.1e4
    k = math.exp(0.24 * math.pi / 2)
    s_in, s_out = whitworth_redistribute(t_in, t_out, l_in, l_out, ea_in, ea_out, k)
    assert s_out / s_in == pytest.approx(k, rel=1e-15)
    before = t_in * l_in / ea_in + t_out * l_out / ea_out
    assert s_in * l_in / ea_in + s_out * l_out / ea_out == pytest.approx(before, rel=1e-15)
    s_in, s_out = whitworth_redistribute(80.0, 140.0, 1.0, 1.0, 3.7e4, 3.7e4, k)
    assert s_out - s_in == pytest.approx(2 * 110.0 * math.tanh(0.24 * math.pi / 4), rel=1e-14)


@pytest.mark.parametrize("wrap", [0.3, math.pi / 2, math.pi, 4.0])
def test_sfdr_normal_force_symmetric_wrap(wrap):
    """Appendix {20}-{22}: for a symmetric wrap with equal tensions F_n = 2 t sin(theta / 2)."""
    line = braked_idler_line(0.24, wrap)
    compiled = compile_line(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=1.0,
                                           control=ideal_control(), slip_model="sfdr"))
    normal, fx, fy = web_force_on_roller(1, 100.0, 100.0, compiled.rp)
    assert normal == pytest.approx(2 * 100.0 * math.sin(wrap / 2), rel=1e-12)
    assert math.hypot(fx, fy) == pytest.approx(normal, rel=1e-12)


def test_sfdr_force_balance_for_asymmetric_angles():
    """With asymmetric span directions the resultant web force balances the two tension
    vectors component by component ({21} horizontally, and vertically), and with equal
    tensions it lies on the wrap bisector, where {22} gives F_n = F_x / cos(delta)."""
    angle_in, angle_out = math.radians(-20.0), math.radians(75.0)
    idler = Idler(name="idler 1", radius=R, inertia=3.5e-3, wrap=angle_out - angle_in, cof=0.24,
                  angle_in=angle_in, angle_out=angle_out)
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span 0", length=1.0), idler,
                                   Span(name="span 1", length=1.0), ideal_roller("roller C")])
    compiled = compile_line(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=1.0,
                                           control=ideal_control(), slip_model="sfdr"))
    t_in, t_out = 90.0, 120.0
    normal, fx, fy = web_force_on_roller(1, t_in, t_out, compiled.rp)
    assert fx == pytest.approx(t_out * math.cos(angle_out) - t_in * math.cos(angle_in), rel=1e-12)
    assert fy == pytest.approx(t_out * math.sin(angle_out) - t_in * math.sin(angle_in), rel=1e-12)
    normal_eq, fx_eq, _ = web_force_on_roller(1, 100.0, 100.0, compiled.rp)
    delta = 0.5 * (angle_in + angle_out) + math.pi / 2  # bisector direction in this frame
    assert normal_eq == pytest.approx(fx_eq / math.cos(delta), rel=1e-12)
    assert normal_eq == pytest.approx(2 * 100.0 * math.sin((angle_out - angle_in) / 2), rel=1e-12)


@pytest.mark.parametrize("model", ["whitworth", "sfdr", "stick_slip"])
def test_large_cof_equals_adhesion(model):
    """With a very large COF no criterion is ever met: every slip model equals 'none'."""
    line = braked_idler_line(50.0)
    disturbances = [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.1, end=0.4)]
    adhesion = run(line, "none", disturbances, duration=0.6, output_interval=0.01)
    slipping = run(line, model, disturbances, duration=0.6, output_interval=0.01)
    assert not slipping.slip_events()
    # the slip models add states (sliding distance, friction energy); compare the shared ones
    names = list(slipping.compiled.state_names)
    shared = [names.index(name) for name in adhesion.compiled.state_names]
    assert np.array_equal(adhesion.states, slipping.states[:, shared])


def test_small_wrap_sliding_torques_agree_to_first_order():
    """For a small wrap, the stick/slip torque R t_in (e^{mu_k theta} - 1) and the SFDR
    torque mu_k F_n R = mu_k R 2 t sin(theta/2) agree to first order in mu theta: their
    relative difference is below mu theta (here 0.012)."""
    mu, theta = 0.24, 0.05
    line = braked_idler_line(mu, theta)
    disturbances = [TorqueDisturbance(element="idler 1", torque=-0.05)]
    forces = {}
    for torque in ("tension", "sfdr"):
        result = run(line, "stick_slip", disturbances, duration=0.05, stick_slip_torque=torque)
        slipping = result.slip_mode("idler 1") == 1
        assert slipping.sum() > 10
        frame = result.to_pandas()
        forces[torque] = frame["friction force idler 1 [N]"].to_numpy()[slipping][-1]
    assert abs(forces["sfdr"] / forces["tension"] - 1) < mu * theta


def test_sustained_overload_order_of_speed_loss_and_stick_slip_closed_form():
    """A braking torque (1.7 N m) beyond the capstan capacity (about 1.57 N m at 90 N).

    - stick/slip: the idler obeys J dw/dt = R (t_out - t_in) - T_brake - B w exactly, the
      tensions held on the kinetic capstan ratio (checked to 1e-6 of the net torque:
      the central difference of 1 ms samples of an RK4 solution);
    - SFDR (at its converged default step: physics-notes 8) drives the idler by
      mu F_n R = mu R 2 t sin(theta/2), less than the capstan torque R t (e^{mu theta} - 1)
      for this wrap, so it loses more speed than stick/slip.

    Whitworth is left out on purpose: at a fixed step it lost the least speed only as a
    step artefact; converged it is the stick/slip model (tests/test_projected_slip.py).
    """
    line = braked_idler_line(0.24)
    brake = 1.7
    disturbances = [TorqueDisturbance(element="idler 1", torque=-brake, start=0.1)]
    results = {"sfdr": run(line, "sfdr", disturbances, duration=1.0, dt=None, output_interval=1e-3),
               "stick_slip": run(line, "stick_slip", disturbances, duration=1.0, output_interval=1e-3)}
    final = {m: r.speed("idler 1")[-1] for m, r in results.items()}
    assert final["sfdr"] < final["stick_slip"] < V
    r = results["stick_slip"]
    omega = r.speed("idler 1") / R
    inertia, viscous = 3.5e-3, 1e-5
    net = R * (r.tension("span 1") - r.tension("span 0")) - brake - viscous * omega
    slipping = np.nonzero(r.slip_mode("idler 1") == 1)[0]
    inner = slipping[(slipping > slipping[0] + 1) & (slipping < len(omega) - 1)]
    rate = (omega[inner + 1] - omega[inner - 1]) / (r.time[inner + 1] - r.time[inner - 1])
    assert np.max(np.abs(inertia * rate - net[inner])) < 1e-6 * brake


def test_whitworth_tends_to_stick_slip_as_the_step_shrinks():
    """Whitworth's fixed-step model lets the adhesion tensions act within each step and
    then projects them, so in gross slip its roller speed depends on dt; as dt -> 0 it
    tends to the stick/slip model with mu_k = mu_s, at first order (the gap at least
    1.6x smaller per halving of dt), while the stick/slip result itself moves by less
    than 3e-4 m/s over the same steps, a thousandth of the Whitworth gap (its own first
    order error: the slip onset is found to within one step) (docs/models.md)."""
    line = braked_idler_line(0.24)
    disturbances = [TorqueDisturbance(element="idler 1", torque=-1.7, start=0.1)]
    final = {}
    for model in ("whitworth", "stick_slip"):
        final[model] = [run(line, model, disturbances, duration=0.6, dt=dt, output_interval=0.05)
                        .speed("idler 1")[-1] for dt in (2e-4, 1e-4, 5e-5)]
    gaps = [abs(w - s) for w, s in zip(final["whitworth"], final["stick_slip"])]
    assert gaps[0] > 1.6 * gaps[1] > 1.6 ** 2 * gaps[2]
    assert max(final["stick_slip"]) - min(final["stick_slip"]) < 3e-4
