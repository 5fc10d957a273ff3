"""The Dwivedula-Pagilla and regularized slip models, and capstan limits that change
along a run (a COF falling with slip speed, air entrainment): physics-notes 3 and 4."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control
from test_slip import R, T0, V, braked_idler_line, ratio, run
from webline import DwivedulaPagilla, LineDefinitionError, Scenario, SpeedProfile, TorqueDisturbance, simulate
from webline import air
from webline.elements import Idler

#: Illustrative Dwivedula-Pagilla constants (not the authors': none are published):
#: b = 2000 N s/m makes a 20 N tension imbalance slip at 1 cm/s.
DP = DwivedulaPagilla(p=0.5, b=2000.0)


def test_dwivedula_pagilla_slip_speed_is_paper_equation_2():
    """While slipping, the web speed over the roller satisfies paper {2} exactly,
    v_r = v + (t_in / b) [1 - p (1 - e^{-mu theta}) - t_out / t_in], to round-off (1e-12 m/s)."""
    mu, theta = 0.24, math.pi / 2
    line = braked_idler_line(mu, theta)
    result = run(line, "dwivedula_pagilla", [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.1)],
                 duration=0.3, dwivedula_pagilla=DP)
    slipping = result.slip_mode("idler 1") != 0
    assert slipping.sum() > 100
    t_in, t_out = result.tension("span 0"), result.tension("span 1")
    web = result.speed("idler 1") + result.slip_velocity("idler 1")
    predicted_roller = web + t_in / DP.b * (1 - DP.p * (1 - math.exp(-mu * theta)) - t_out / t_in)
    assert np.max(np.abs(predicted_roller - result.speed("idler 1"))[slipping]) < 1e-12


def test_dwivedula_pagilla_keeps_the_web_inventory():
    """With the web speed of {2} over a slipping roller, the spans' inventory balance
    still holds (physics-notes 7): 1e-10 m, round-off and RK4 error over about 2.2 m."""
    line = braked_idler_line(0.24)
    result = run(line, "dwivedula_pagilla", [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.1)],
                 duration=0.6, dwivedula_pagilla=DP)
    assert np.any(result.slip_mode("idler 1") != 0)
    stored = sum(result.span_length(s.name) * (1 - result.tension(s.name) / WEB.EA) for s in line.spans)
    flow = result.state("roller A", "web paid out") - result.state("roller C", "web taken up")
    assert np.max(np.abs((stored - stored[0]) - flow)) < 1e-10


def test_dwivedula_pagilla_needs_p_and_b():
    """No default p, b may stand in for the authors' values: omitting them is an error naming the field."""
    with pytest.raises(LineDefinitionError, match="dwivedula_pagilla"):
        Scenario(profile=SpeedProfile([(0.0, V)]), duration=1.0, slip_model="dwivedula_pagilla")
    with pytest.raises(LineDefinitionError, match="p"):
        DwivedulaPagilla(p=1.5, b=100.0)


@pytest.mark.parametrize("model", ["dwivedula_pagilla"])
def test_large_cof_equals_adhesion_dp(model):
    """With a very large COF the Dwivedula-Pagilla roller never slips: identical to 'none'."""
    line = braked_idler_line(50.0)
    disturbances = [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.1, end=0.4)]
    adhesion = run(line, "none", disturbances, duration=0.6, output_interval=0.01)
    slipping = run(line, model, disturbances, duration=0.6, output_interval=0.01, dwivedula_pagilla=DP)
    assert not slipping.slip_events()
    names = list(slipping.compiled.state_names)
    shared = [names.index(name) for name in adhesion.compiled.state_names]
    assert np.array_equal(adhesion.states, slipping.states[:, shared])


def _regularized(line, disturbances, duration, scale):
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=duration, control=ideal_control(),
                        initial_tension=T0, output_interval=1e-3, disturbances=disturbances,
                        slip_model="regularized", regularized_speed=scale)
    return simulate(line, scenario)


def test_regularized_approaches_stick_slip_as_its_velocity_scale_shrinks():
    """A 0.1 s overload slows the idler; the regularized model's lowest idler speed
    approaches the stick/slip model's as v_s shrinks, about in proportion to v_s (the
    error at least 1.6x smaller per halving), and is within 0.2 % of V at v_s = 1 cm/s.
    (The default step follows the stiff tanh: about 2e-7 s at v_s = 1 cm/s.)"""
    line = braked_idler_line(0.24)
    disturbances = [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.2, end=0.3)]
    reference = run(line, "stick_slip", disturbances, duration=0.45, output_interval=1e-3)
    lowest = reference.speed("idler 1").min()
    assert lowest < 0.7 * V
    errors = [abs(_regularized(line, disturbances, 0.45, scale).speed("idler 1").min() - lowest)
              for scale in (0.04, 0.02, 0.01)]
    assert errors[0] > 1.6 * errors[1] > 1.6 ** 2 * errors[2]
    assert errors[2] < 2e-3 * V


def test_regularized_never_truly_sticks():
    """Why it is a cross-check only: under a torque well inside the capstan capacity the
    regularized idler creeps, v_s artanh(ln(t_out/t_in) / (mu theta)) (to 2 %, the
    steady state being approached), where the stick/slip model has exactly zero."""
    mu, theta, scale = 0.24, math.pi / 2, 0.04
    line = braked_idler_line(mu, theta)
    result = _regularized(line, [TorqueDisturbance(element="idler 1", torque=-0.5)], 0.3, scale)
    creep = result.slip_velocity("idler 1")[-1]
    expected = scale * math.atanh(math.log(ratio(result)[-1]) / (mu * theta))
    assert creep > 0 and creep == pytest.approx(expected, rel=2e-2)


def test_slip_speed_dependent_cof_sets_the_slipping_ratio():
    """With cof_decay_speed the COF in slip is mu_k + (mu_s - mu_k) e^{-|s| / v_d}; the
    slipping tension ratio follows e^{mu(s) theta} at the slip velocity s (the limit is
    refreshed every step: to 2e-4 relative, the change of mu(s) theta over one step), and
    the inventory stays exact (the refresh keeps the spans' combined elongation, 1e-10 m)."""
    mu_s, mu_k, theta, decay = 0.24, 0.15, math.pi / 2, 0.2
    base = braked_idler_line(mu_s, theta, kinetic=mu_k)
    idler = next(e for e in base.elements if e.name == "idler 1")
    elements = [Idler(name="idler 1", radius=R, inertia=idler.inertia, wrap=theta, cof=mu_s,
                      kinetic_cof=mu_k, cof_decay_speed=decay, bearing=idler.bearing)
                if e.name == "idler 1" else e for e in base.elements]
    line = type(base)(web=base.web, elements=elements)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.1)], duration=0.4)
    slipping = np.nonzero(result.slip_mode("idler 1") == 1)[0][5:]
    s = result.slip_velocity("idler 1")[slipping]
    assert s.max() > 3 * decay  # the COF has fallen most of the way to mu_k
    mu = mu_k + (mu_s - mu_k) * np.exp(-np.abs(s) / decay)
    assert np.max(np.abs(ratio(result)[slipping] / np.exp(mu * theta) - 1)) < 2e-4
    stored = sum(result.span_length(sp.name) * (1 - result.tension(sp.name) / WEB.EA) for sp in line.spans)
    flow = result.state("roller A", "web paid out") - result.state("roller C", "web taken up")
    assert np.max(np.abs((stored - stored[0]) - flow)) < 1e-10


def test_air_entrainment_cof_matches_the_air_module_and_lowers_the_slip_threshold():
    """With air entrainment the kernel's effective COF equals webline.air's film height
    and OSU traction rule evaluated independently on the recorded speeds and tensions
    (1e-12 in stick: the same formula, two codes; 1e-6 in slip, where the limit is
    refreshed at the step start and the tensions are then projected onto it, one step's
    change), and a torque the dry contact carries makes the air-lubricated idler slip."""
    mu, theta = 0.24, math.pi / 2
    base = braked_idler_line(mu, theta)
    speed = 5.0  # m/s, about 1000 FPM: a film of a few microns at 90 N
    sigma = 1.85e-6  # m: the film (about 3.7 um here) is twice the roughness, so mu_eff = mu / 2
    elements = [Idler(name="idler 1", radius=R, inertia=3.5e-3, wrap=theta, cof=mu, roughness=sigma,
                      bearing=e.bearing) if e.name == "idler 1" else e for e in base.elements]
    line = type(base)(web=base.web, elements=elements)
    # a slowly rising brake up to 0.75 N m: the dry capacity is 1.57 N m, the wet about 0.71 N m
    torque = [TorqueDisturbance(element="idler 1", torque=0.0, rate=-5.0, start=0.05)]

    def go(air_on):
        scenario = Scenario(profile=SpeedProfile([(0.0, speed)]), duration=0.2, control=ideal_control(),
                            initial_tension=T0, dt=1e-4, output_interval=1e-3, disturbances=torque,
                            slip_model="stick_slip", air_entrainment=air_on)
        return simulate(line, scenario)

    dry, wet = go(False), go(True)
    assert not dry.slip_events()
    assert wet.slip_events()
    film = air.film_height(R, wet.slip_velocity("idler 1") + wet.speed("idler 1"),
                           0.5 * (wet.tension("span 0") + wet.tension("span 1")) / WEB.width,
                           roller_speed=wet.speed("idler 1"))
    expected_mu = air.effective_friction(mu, film, sigma)
    stick = wet.slip_mode("idler 1") == 0
    stick[0] = False  # the initial row is saved before the first refresh
    assert np.allclose(wet.film_height("idler 1")[stick], film[stick], rtol=1e-12, atol=0)
    assert np.allclose(wet.effective_cof("idler 1")[stick], expected_mu[stick], rtol=1e-12, atol=0)
    assert np.allclose(wet.film_height("idler 1")[~stick][1:], film[~stick][1:], rtol=1e-6, atol=0)
    assert wet.effective_cof("idler 1")[1] == pytest.approx(mu / 2, rel=0.1)


def test_air_entrainment_leaves_rollers_without_roughness_dry_and_rejects_a_line_with_none():
    """Air entrainment acts only where a roughness is given (the OSU rule needs sigma);
    asking for it on a line where it reaches no roller is an error naming the field."""
    line = braked_idler_line(0.24)  # no roughness anywhere
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.1, control=ideal_control(),
                        initial_tension=T0, slip_model="stick_slip", air_entrainment=True)
    with pytest.raises(LineDefinitionError, match="air_entrainment"):
        simulate(line, scenario)
    two = braked_idler_line(0.24, n_idlers=2)
    elements = [Idler(name="idler 1", radius=R, inertia=3.5e-3, wrap=math.pi / 2, cof=0.24, roughness=1e-6,
                      bearing=e.bearing) if e.name == "idler 1" else e for e in two.elements]
    result = simulate(type(two)(web=two.web, elements=elements), scenario)
    assert result.film_height("idler 1")[-1] > 0 and result.film_height("idler 2")[-1] == 0
    assert result.effective_cof("idler 1")[-1] < 0.24


def test_regularized_tends_to_adhesion_as_the_cof_grows():
    """Below its capacity the regularized contact acts as a damper between web and roller,
    c = t mu theta / v_s, not as a rigid stick: the idler's speed differs from the
    adhesion run by an amount that falls as 1/mu (at least 1.6x per doubling of mu:
    c doubles). (Its stiffness grows with mu too: the default step is 5e-8 s at mu = 5.)"""
    disturbances = [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.05, end=0.15)]
    gaps = []
    for mu in (1.25, 2.5, 5.0):
        line = braked_idler_line(mu)
        adhesion = run(line, "none", disturbances, duration=0.2, output_interval=1e-3)
        regularized = _regularized(line, disturbances, 0.2, 0.04)
        assert np.all(regularized.slip_mode("idler 1") == 0)  # |slip velocity| stays below 3 v_s
        gaps.append(np.max(np.abs(regularized.speed("idler 1") - adhesion.speed("idler 1"))))
    assert gaps[0] > 1.6 * gaps[1] > 1.6 ** 2 * gaps[2]


def test_an_absurdly_stiff_regularized_run_is_refused_with_the_reason():
    """A regularized model with a tiny velocity scale would need billions of fixed steps:
    the run is refused with an error naming dt and the cause, not an overflow."""
    line = braked_idler_line(50.0)
    with pytest.raises(LineDefinitionError, match="regularized"):
        _regularized(line, [], 10.0, 1e-4)
