"""Engine behaviour: conservation, convergence, stiction, the EWL start-up, failures."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import (
    Bearing, LineDefinitionError, Line, Motor, Scenario, SimulationError, Span, SpeedLoop,
    SpeedProfile, TorqueDisturbance, Unwind, simulate,
)
from webline.compile import compile_line
from webline.examples.ewl import FPM, LBF, ewl_line, ewl_startup_scenario
from webline.stability import estimate_stable_step


def stored_web(result) -> np.ndarray:
    """Unstretched web held in the spans, sum of L_k (1 - t_k / EA_k) [m]."""
    line = result.compiled.line
    return sum(result.span_length(s.name) * (1 - result.tension(s.name) / line.span_EA(s))
               for s in line.spans)


@pytest.fixture(scope="module")
def ewl_startup():
    return simulate(ewl_line(), ewl_startup_scenario())


def test_ewl_startup_reaches_400_fpm_and_holds(ewl_startup):
    """The EWL runs from rest to 400 FPM and holds it; the dancer settles near its set
    point and the tensions stay near the 20 lbf set point.

    Bounds: the lead's PI loop holds speed to 0.05 % in the hold; the dancer trim keeps
    the arm within 0.5 deg; span tensions stay within 5 % of the set point (bearing
    drag adds about 0.26 N per idler).
    """
    r = ewl_startup
    t = r.time
    hold = (t > 30) & (t < 100)
    lead = r.speed("lead 10")
    assert r.time[-1] == pytest.approx(120.0)
    assert np.max(np.abs(lead[hold] / (400 * FPM) - 1)) < 5e-4
    assert abs(lead[-1]) < 0.01 * 400 * FPM  # stopped again
    late = (t > 80) & (t < 100)
    assert np.max(np.abs(np.degrees(r.dancer_angle("dancer 4")[late]))) < 0.5
    for n in range(1, 10):
        tension = r.tension(f"span {n}")[hold]
        assert np.max(np.abs(tension / (20 * LBF) - 1)) < 0.05, f"span {n}"
    # every idler turns with the web (adhesion model): within 0.1 % of the lead in the hold
    for n in (2, 3, 5, 6, 7, 8, 9):
        assert np.max(np.abs(r.speed(f"idler {n}")[hold] / lead[hold] - 1)) < 1e-3


def test_web_inventory_is_conserved(ewl_startup):
    """Physics-notes 7: web paid out by the unwind = web taken up by the lead + change of
    the (unstretched) web stored in the spans, dancer spans included.

    Each side is integrated by the same RK4 steps. The residual is the round-off of
    quadratures summed over 1.2 million steps plus the integration error of a nonlinear
    invariant (the dancer's sin(gamma)): below 1e-10 of the web paid out.
    """
    r = ewl_startup
    paid_out = r.state("unwind 1", "web paid out")
    taken_up = r.state("lead 10", "web taken up")
    stored = stored_web(r)
    residual = (stored - stored[0]) - (paid_out - taken_up)
    assert paid_out[-1] > 190.0
    assert np.max(np.abs(residual)) < 1e-10 * paid_out[-1]
    # and the invariant is not trivially satisfied: the spans' store does change
    assert np.ptp(stored) > 1e-4


def test_unwind_radius_falls_one_thickness_per_turn():
    """dR/dt = -h v / (2 pi R): the roll loses one web thickness per turn, i.e. its end
    area falls by h times the web length paid out: pi (R0^2 - R^2) = h * integral(v dt).

    Both sides come from one RK4 run; 1e-9 relative is round-off plus integration error.
    """
    unwind = Unwind(name="unwind", radius=0.12, core_radius=0.04, core_inertia=0.02,
                    motor=Motor(torque_constant=0.5, gear_ratio=0.25))
    line = Line(web=WEB, elements=[unwind, Span(name="span 1", length=1.0), ideal_roller("pull")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=60.0,
                        control={"unwind": SpeedLoop(kp=9.0, ki=36.0), "pull": ideal_control()["roller A"]},
                        initial_tension=90.0, dt=2e-4, output_interval=0.1)
    r = simulate(line, scenario)
    e0 = 90.0 / WEB.EA  # the web leaves the roll at its wound-in strain
    length = r.state("unwind", "web paid out") / (1 - e0)
    radius = r.radius("unwind")
    assert length[-1] > 100
    assert math.pi * (0.12**2 - radius[-1] ** 2) == pytest.approx(WEB.thickness * length[-1], rel=1e-9)
    turns = np.trapezoid(r.speed("unwind") / radius, r.time) / (2 * math.pi)
    assert (0.12 - radius[-1]) / turns == pytest.approx(WEB.thickness, rel=1e-3)  # trapezoid on 0.1 s samples


def test_rk4_converges_at_order_four():
    """RK4 on a smooth case (idler section, viscous bearing, constant torque) has global
    error O(dt^4): the slope of log error against log dt lies within 4 +/- 0.3."""
    line = idler_section(Bearing(viscous=1e-3))
    finals = {}
    for dt in (2e-3, 1e-3, 5e-4, 6.25e-5):
        scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=0.4, control=ideal_control(),
                            initial_tension=90.0, dt=dt, output_interval=0.4,
                            disturbances=[TorqueDisturbance(element="idler", torque=0.05)])
        r = simulate(line, scenario)
        assert r.time[-1] == pytest.approx(0.4)
        finals[dt] = np.array([r.speed("idler")[-1], r.tension("span a")[-1], r.tension("span b")[-1]])
    reference = finals[6.25e-5]
    steps = (2e-3, 1e-3, 5e-4)
    errors = [np.max(np.abs(finals[dt] - reference) / np.abs(reference)) for dt in steps]
    slopes = np.diff(np.log(errors)) / np.diff(np.log(steps))
    assert np.all(np.abs(slopes - 4) < 0.3), slopes


def test_stopped_coulomb_idler_stays_exactly_at_rest():
    """A stopped idler with a Coulomb bearing and a driving torque below breakaway stays
    exactly at rest (true stiction, no creep); above breakaway it turns."""
    bearing = Bearing(coulomb=0.02, static=0.03)
    line = idler_section(bearing)

    def idler_speed(torque: float) -> np.ndarray:
        scenario = Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=2.0, control=ideal_control(),
                            initial_tension=90.0, dt=1e-4,
                            disturbances=[TorqueDisturbance(element="idler", torque=torque)])
        return simulate(line, scenario).speed("idler")

    assert np.all(idler_speed(0.0) == 0.0)
    assert np.all(idler_speed(0.029) == 0.0)
    assert np.max(np.abs(idler_speed(0.035))) > 0  # the test can fail: above breakaway it moves


def test_compiled_kernel_matches_plain_python():
    """With NUMBA_DISABLE_JIT=1 the same code runs as Python and gives the same numbers
    (to round-off, 1e-12 relative: libm and LLVM may differ in a last bit of sin/cos)."""
    script = (
        "import json, numpy as np\n"
        "from webline import simulate\n"
        "from webline.examples.ewl import ewl_line, ewl_startup_scenario\n"
        "r = simulate(ewl_line(), ewl_startup_scenario(duration=0.05, output_interval=0.01))\n"
        "print(json.dumps(r.states[-1].tolist()))\n"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    python_state = np.array(json.loads(out.stdout))
    compiled = simulate(ewl_line(), ewl_startup_scenario(duration=0.05, output_interval=0.01)).states[-1]
    assert np.allclose(python_state, compiled, rtol=1e-12, atol=1e-15)


def test_stability_estimate_matches_rk4_limit_of_the_idler_mode():
    """For an idler rocking on its spans at rest (eigenvalues +/- i omega), RK4 is stable
    for dt <= 2 sqrt(2) / omega; the estimate recovers that to 1 %. A run at 1.1 times
    the limit diverges and stops with a message naming the time and element; at 0.9
    times it does not."""
    R, J = 0.0381, 3.5e-3
    line = idler_section(Bearing(), radius=R, inertia=J)
    # 1000 N: the growing RK4 oscillation runs away (5 % strain) before a span goes slack;
    # from 90 N a slack span would soften the mode back into RK4's stable region and
    # bound the oscillation (physics-notes 10: slack is modelled, not a failure)
    tension = 1000.0
    base = dict(profile=SpeedProfile([(0.0, 0.0)]), duration=5.0, control=ideal_control(),
                initial_tension=tension, disturbances=[TorqueDisturbance(element="idler", torque=0.05)])
    estimate = estimate_stable_step(compile_line(line, Scenario(**base)))
    omega = math.sqrt(R**2 * (WEB.EA - tension) * (1 / 1.0 + 1 / 1.5) / J)
    assert estimate.max_dt == pytest.approx(2 * math.sqrt(2) / omega, rel=0.01)
    simulate(line, Scenario(**base, dt=0.9 * estimate.max_dt), check_stability=False)
    with pytest.raises(SimulationError) as failure:
        simulate(line, Scenario(**base, dt=1.1 * estimate.max_dt), check_stability=False)
    message = str(failure.value)
    assert "t = " in message and "dt = " in message
    assert failure.value.element in ("idler", "span a", "span b")
    with pytest.raises(LineDefinitionError, match="stability limit"):
        simulate(line, Scenario(**base, dt=1.1 * estimate.max_dt))


def test_unwind_reaching_its_core_stops_the_run():
    """A roll that runs out stops the run with an error naming the unwind, not a wrong result."""
    unwind = Unwind(name="unwind", radius=0.0402, core_radius=0.04, core_inertia=0.02,
                    motor=Motor(torque_constant=0.5, gear_ratio=0.25))
    line = Line(web=WEB, elements=[unwind, Span(name="span 1", length=1.0), ideal_roller("pull")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=20.0,
                        control={"unwind": SpeedLoop(kp=9.0, ki=36.0), "pull": ideal_control()["roller A"]},
                        initial_tension=90.0, dt=2e-4)
    with pytest.raises(SimulationError, match="core") as failure:
        simulate(line, scenario)
    assert failure.value.element == "unwind"
    assert 0 < failure.value.time < 20.0
