"""The Kelvin-Voigt web (physics-notes 10): each span's tension is ``EA (e + d_r de/dt)``,
d_r the web's ``retardation_time``. The span's strain is kinematic (its flux equation,
paper {5} in flux form, does not involve the tension), so between two speed-set rollers
it stays the first-order lag of physics-notes 7 and the tension adds the damper's
``d_r EA de/dt``.

Closed form of the step: roller A at V, roller C at r V from t = 0, the web entering the
span at the upstream boundary's strain e_u = t0 / EA (strain transport through the
adhering roller A) and the span at z(0) = t0 (z = EA e). ``L z' = EA (v_C - v_A (1 - e_u))
- v_C z``, so ``z = z_ss + (t0 - z_ss) exp(-t / tau)``, ``z_ss = (EA (v_C - v_A) + v_A t0) /
v_C``, ``tau = L / v_C``, and the tension
``t = z + d_r z' = z_ss + (t0 - z_ss) (1 - d_r / tau) exp(-t / tau)``; from zero strain
(t0 = 0) this is ``EA [e_ss (1 - exp(-t/tau)) + d_r (e_ss / tau) exp(-t/tau)]``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import Line, LineDefinitionError, Scenario, Span, SpeedProfile, simulate
from webline.kernel import layout as K

V = 2.0  # m/s, about 400 FPM (the EWL's top speed)
L = 1.0  # m
DAMPING = 0.05  # s: assumed, a tenth of the span's time constant L / v (0.5 s), so the damper shows
DAMPED_WEB = dataclasses.replace(WEB, retardation_time=DAMPING)


def draw_line(web=DAMPED_WEB) -> Line:
    return Line(web=web, elements=[ideal_roller("roller A"), Span(name="span a", length=L), ideal_roller("roller C")])


def draw_scenario(t0: float, ratio: float = 1.001) -> Scenario:
    return Scenario(profile=SpeedProfile([(0.0, V)]), duration=1.5, control=ideal_control(1.0, ratio),
                    initial_tension=t0, dt=2e-4, output_interval=2e-4)


def closed_form(t, t0, ratio, damping):
    ea, v_a, v_c = WEB.EA, V, ratio * V
    steady = (ea * (v_c - v_a) + v_a * t0) / v_c
    tau = L / v_c
    return steady + (t0 - steady) * (1 - damping / tau) * np.exp(-t / tau)


@pytest.mark.parametrize("t0", [0.0, 80.0])
def test_a_damped_span_step_response_is_the_closed_form(t0):
    """From zero strain and from 80 N (with the entering strain t0 / EA). RK4 on this
    linear ODE at dt / tau = 4e-4 is exact to ~1e-15 relative; 1e-9 of the step is safe."""
    result = simulate(draw_line(), draw_scenario(t0))
    expected = closed_form(result.time, t0, 1.001, DAMPING)
    step = abs(expected[-1] - t0)
    assert np.max(np.abs(result.tension("span a") - expected)) < 1e-9 * step
    # the damper's share shows: at t = 0 the tension jumps by d_r z'(0) = (d_r / tau) (z_ss - t0)
    assert result.tension("span a")[0] - t0 == pytest.approx(expected[0] - t0, rel=1e-9)
    assert result.tension("span a")[0] - t0 > 0.05 * step


def test_the_undamped_web_is_the_elastic_one_exactly():
    """retardation_time = 0: the span runs the elastic code path (no damper term), the
    same numbers as a web that never names it; and both are the elastic closed form."""
    zero = simulate(draw_line(dataclasses.replace(WEB, retardation_time=0.0)), draw_scenario(80.0))
    plain = simulate(draw_line(WEB), draw_scenario(80.0))
    for name in ("states", "roller_outputs", "span_outputs"):
        assert np.array_equal(getattr(zero, name), getattr(plain, name)), name
    expected = closed_form(plain.time, 80.0, 1.001, 0.0)
    assert np.max(np.abs(plain.tension("span a") - expected)) < 1e-9 * abs(expected[-1] - 80.0)


def test_rollers_feel_the_damped_tension():
    """An idler between two damped spans is driven by R (t_b - t_a) of the tensions with
    their dampers (its viscous bearing adds -B omega: 0 here): its torque output equals
    that of the reported tensions, and differs from the elastic parts' while they move."""
    line = dataclasses.replace(idler_section(), web=DAMPED_WEB)
    result = simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.3, control=ideal_control(1.0, 1.002),
                                     initial_tension=80.0, dt=1e-4, output_interval=1e-3))
    radius = line.element("idler").radius
    felt = radius * (result.tension("span b") - result.tension("span a"))
    torque = result.roller_outputs[:, line.roller_index("idler"), K.RO_TORQUE]
    assert np.allclose(torque, felt, rtol=1e-12, atol=1e-12)
    elastic = radius * (result.state("span b", "tension") - result.state("span a", "tension"))
    assert np.max(np.abs(torque - elastic)) > 1e-3


def test_a_damped_span_goes_slack_with_zero_tension_and_an_exact_inventory():
    """Roller C stops dead: the span goes slack; its tension (damper included) is clamped
    at 0, never negative, and the inventory with the slack stays exact (1e-10 of the
    0.05 m moved)."""
    from test_slack import inventory_error

    line = Line(web=DAMPED_WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=L),
                                          ideal_roller("roller C")])
    result = simulate(line, Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.05, control=ideal_control(1.0, 0.0),
                                     initial_tension=80.0, dt=1e-5, output_interval=1e-4))
    assert result.statistics.status == "finished"
    assert result.tension("span a").min() == 0.0
    assert result.slack_events()[0]["taut at [s]"] is None
    moved = float(result.state("roller A", "web paid out")[-1])
    assert inventory_error(result, elastic=True) < 1e-10 * moved


def test_a_damped_web_with_a_slip_model_is_refused_by_name():
    line = dataclasses.replace(idler_section(), web=DAMPED_WEB)
    scenario = Scenario(profile=SpeedProfile([(0.0, V)]), duration=0.1, control=ideal_control(),
                        initial_tension=80.0, slip_model="stick_slip")
    line = dataclasses.replace(line, elements=[dataclasses.replace(e, cof=0.24) if e.name == "idler" else e
                                               for e in line.elements])
    with pytest.raises(LineDefinitionError) as error:
        simulate(line, scenario)
    message = str(error.value)
    assert "retardation_time" in message and "idler" in message and "slip" in message


def test_a_negative_retardation_time_is_refused():
    with pytest.raises(LineDefinitionError, match="retardation_time"):
        dataclasses.replace(WEB, retardation_time=-1.0)


def test_a_line_file_gives_the_retardation_time(tmp_path):
    """``[web] retardation_time`` in a line file, in any time unit."""
    from pathlib import Path

    from webline.files import FileFormatError, load_line

    source = (Path(__file__).resolve().parents[1] / "examples" / "ewl" / "line.toml").read_text()
    text = source.replace('density = "1390 kg/m^3"', 'density = "1390 kg/m^3"\nretardation_time = "50 ms"  # assumed: a test value')
    assert text != source
    path = tmp_path / "line.toml"
    path.write_text(text)
    assert load_line(path).web.retardation_time == pytest.approx(0.05)
    for value, expected in (('"2 m"', "is a length, but this field is a time"), ('"-1 s"', ">= 0")):
        path.write_text(source.replace('density = "1390 kg/m^3"', f'density = "1390 kg/m^3"\nretardation_time = {value}'))
        with pytest.raises(FileFormatError) as error:
            load_line(path)
        assert str(error.value).startswith(f"{path}: web.retardation_time: ") and expected in str(error.value)

# The generated kernel on a damped web: tests/test_specialised_kernel.py
# (test_kelvin_voigt_spans_are_bit_identical).


def test_sweeps_and_calibration_reach_the_retardation_time_by_its_path():
    """``web.retardation_time`` is a parameter path (sweeps, calibration, the command line),
    read in the dimension its declaration gives (time)."""
    from webline.files.schema import WebTable
    from webline.paths import get_parameter, set_parameter
    from webline.files.errors import field_dimension  # what webline.sweep.spec reads a web field in

    line = set_parameter(draw_line(WEB), "web.retardation_time", 0.02)
    assert get_parameter(line, "web.retardation_time") == 0.02
    assert field_dimension(WebTable, ("retardation_time",)) == "time"


def test_the_stability_estimate_sees_the_damper():
    """The dashpot makes the idler mode stiff: at rest, with the ends held, the idler's
    surface speed obeys ``v'' + d_r omega^2 v' + omega^2 v = 0`` (the spans' rates
    ``EA (1 - e) v / L`` into ``(J / R^2) v' = t_b - t_a``), ``omega^2 = R^2 (EA - t)
    (1/L_a + 1/L_b) / J``. The largest RK4 step for its two roots, found here by a scan
    of ``|1 + z + z^2/2 + z^3/6 + z^4/24| <= 1`` along them, is what the estimate (a
    finite-difference Jacobian of the compiled right-hand side) finds, to the 1 % the
    undamped test allows; and it is well below the undamped limit."""
    from webline.compile import compile_line
    from webline.stability import estimate_stable_step

    radius, inertia, tension = 0.0381, 3.5e-3, 90.0
    line = dataclasses.replace(idler_section(radius=radius, inertia=inertia), web=DAMPED_WEB)
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=1.0, control=ideal_control(),
                        initial_tension=tension)
    omega2 = radius ** 2 * (WEB.EA - tension) * (1 / 1.0 + 1 / 1.5) / inertia
    roots = np.roots([1.0, DAMPING * omega2, omega2])
    steps = np.linspace(0.0, 4.0 / np.max(np.abs(roots)), 400_001)[1:]
    z = steps[:, None] * roots[None, :]
    unstable = np.any(np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24) > 1.0, axis=1)
    expected = steps[np.argmax(unstable)] if unstable.any() else steps[-1]
    estimate = estimate_stable_step(compile_line(line, scenario)).max_dt
    assert estimate == pytest.approx(expected, rel=0.01)
    assert estimate < 0.2 * 2 * np.sqrt(2) / np.sqrt(omega2)
