"""The linear dancer (kinds/linear_dancer.py): a roller on a carriage along a straight
guide, loaded by a pneumatic cylinder. Each test checks a physical fact against a closed
form or a conservation law written here, independently of the kernel:

- at rest the carriage holds ``t = F / 2`` on parallel spans, and with a spring and its
  weight along the guide ``2 t = F + m g - k x``, x fixed by the web held between the
  two still rollers (its unstretched length, physics-notes 7);
- it oscillates on the two spans at ``omega^2 = (K_a + K_b + k) / m``, ``K = dt/dx`` of
  each span (``EA (1 - e) / (L + x)`` for the model's span law);
- the web inventory identity of physics-notes 7 holds while the spans move;
- a pressure step gives the tension step ``n A dp / 2`` once the unwind's dancer trim has
  brought the carriage back to its set point (and holds it there);
- a carriage at a stop ends the run, saying so; the generated kernel is the general
  one's bit for bit.

The numbers: the shared 2 mil x 6 in PET web of conftest (EA = 37,161 N); a 5 kg
carriage, a 32 mm bore cylinder at 2 to 2.5 bar (assumed: the smallest ISO 15552 bore, at
regulated shop air; 80 to 100 N of tension, the EWL's 20 lbf); the EWL's unwind and its speed-loop gains (src/webline/examples/ewl.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import WEB, ideal_roller
from webline import (
    Bearing, DancerTrim, IdealSpeed, Line, LineDefinitionError, Motor, RK4, Scenario, SimulationError, Span,
    SpeedProfile, Unwind, simulate,
)
from webline.elements import STANDARD_GRAVITY, LinearDancer

EA = WEB.modulus * WEB.width * WEB.thickness  # 37,161 N
BORE = 0.032  # m, assumed: an ISO 15552 32 mm cylinder
PISTON = math.pi * BORE**2 / 4.0  # m^2
BAR = 1e5  # Pa


def carriage(**changes) -> LinearDancer:
    """A linear dancer roller on a 5 kg carriage (assumed), 180 deg wrap, parallel spans."""
    settings = dict(name="dancer", radius=0.0381, inertia=3.5e-3, wrap=math.pi, carriage_mass=5.0,
                    damping=850.0, force=200.0, travel_min=-0.05, travel_max=0.05)
    settings.update(changes)
    return LinearDancer(**settings)


def held_section(dancer: LinearDancer, length_a: float = 1.0, length_b: float = 1.0) -> Line:
    """Still roller A -> span a -> the dancer -> span b -> still roller C."""
    return Line(web=WEB, elements=[ideal_roller("A"), Span(name="a", length=length_a), dancer,
                                   Span(name="b", length=length_b), ideal_roller("C")])


def at_rest(duration: float, initial_tension: float, **settings) -> Scenario:
    """The line held still (speed 0), both ends prescribed."""
    return Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=duration,
                    control={"A": IdealSpeed(), "C": IdealSpeed()}, initial_tension=initial_tension,
                    exit_tension=initial_tension, **settings)


def test_the_carriage_holds_half_its_force_on_parallel_spans():
    """F = 200 N on two parallel spans (180 deg wrap): both spans settle at t = F / 2 = 100 N,
    from 80 N. Tolerance 1e-9 of the tension: after 2 s the slowest mode (K / c = 87 /s)
    has decayed by e^-170; what is left is rounding and RK4's error, far below it."""
    result = simulate(held_section(carriage()), at_rest(2.0, 80.0))
    assert result.tension("a")[-1] == pytest.approx(100.0, rel=1e-9)
    assert result.tension("b")[-1] == pytest.approx(100.0, rel=1e-9)


def test_static_balance_with_spring_and_weight_on_a_vertical_guide():
    """A guide pointing down (guide_angle -90 deg) adds the weight m g to the actuator's pull,
    a spring takes k x off it: 2 t = F + m g - k x. With both end rollers still and the
    dancer roller free (it ends at rest: t_a = t_b), the web between them keeps its
    unstretched length U = (L_a + L_b)(1 - t0 / EA), so (L_a + L_b + 2 x)(1 - t / EA) = U
    closes the balance: one equation in x, solved here by bisection. Unequal spans make
    the roller turn on the way (its viscous bearing damps that). Tolerance: 1e-9 of t
    and 1e-10 m of x. The invariant is bilinear in the states (length times strain), so
    RK4 keeps it only to its truncation error: at the default step (omega dt = 0.65
    on the carriage mode) U drifts by 8e-9 m in the transient, which moves x by half
    that; at dt = 0.5 ms, 1e4 times less."""
    force, spring, mass, t0 = 150.0, 2000.0, 5.0, 60.0
    dancer = carriage(force=force, spring=spring, carriage_mass=mass, guide_angle=math.radians(-90.0),
                      bearing=Bearing(viscous=0.2))
    length_a, length_b = 1.0, 1.5
    result = simulate(held_section(dancer, length_a, length_b), at_rest(3.0, t0), solver=RK4(dt=5e-4))

    weight = mass * STANDARD_GRAVITY
    held = (length_a + length_b) * (1.0 - t0 / EA)

    def imbalance(x):
        tension = (force + weight - spring * x) / 2.0
        return (length_a + length_b + 2.0 * x) * (1.0 - tension / EA) - held

    x_expected = brentq(imbalance, -0.04, 0.04, xtol=1e-15)
    t_expected = (force + weight - spring * x_expected) / 2.0
    assert result.state("dancer", "carriage position")[-1] == pytest.approx(x_expected, abs=1e-10)
    assert result.tension("a")[-1] == pytest.approx(t_expected, rel=1e-9)
    assert result.tension("b")[-1] == pytest.approx(t_expected, rel=1e-9)


def test_small_oscillation_frequency_on_the_two_spans():
    """Undamped carriage (c = 0) with a spring k = 5000 N/m on two equal spans, released
    2 N below its balance: it oscillates at omega^2 = (2 K + k) / m with K = dt/dx of
    one span. The model's span keeps L (1 - e) at rest, so t(x) = EA (1 - L (1 - e0) /
    (L + x)) and K = EA L (1 - e0) / (L + x_e)^2 at the balance x_e; with EA / L alone
    the frequency is 0.13 % higher. By symmetry the roller never turns. The frequency
    is measured from the upward zero crossings of x - x_e over 20 periods. Tolerance
    1e-7 (measured: 1e-10): the amplitude (5e-5 m, 5e-5 of L) shifts the frequency at
    second order only (~1e-9), RK4's phase error at omega dt = 0.0105 is ~(omega dt)^4 / 120
    = 1e-10, and the crossing times are interpolated linearly between samples 1/600 of
    a period apart."""
    mass, spring, force, t0, length = 5.0, 5000.0, 200.0, 99.0, 1.0
    dancer = carriage(damping=0.0, spring=spring, carriage_mass=mass, force=force)
    x_e = brentq(lambda x: 2.0 * EA * (1.0 - length * (1.0 - t0 / EA) / (length + x)) + spring * x - force,
                 -0.01, 0.01, xtol=1e-16)
    stiffness = EA * length * (1.0 - t0 / EA) / (length + x_e) ** 2
    omega = math.sqrt((2.0 * stiffness + spring) / mass)
    period = 2.0 * math.pi / omega
    result = simulate(held_section(dancer, length, length), at_rest(20.5 * period, t0, output_interval=period / 600),
                      solver=RK4(dt=period / 600))
    x = result.state("dancer", "carriage position") - x_e
    time = result.time
    up = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    crossings = time[up] - x[up] * (time[up + 1] - time[up]) / (x[up + 1] - x[up])
    measured = 2.0 * math.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
    assert len(crossings) >= 20
    assert np.max(np.abs(result.speed("dancer"))) == 0.0  # the symmetric case: the roller stays still
    assert measured == pytest.approx(omega, rel=1e-7)


def test_web_inventory_holds_while_the_carriage_moves():
    """Physics-notes 7: sum over spans of L_k (1 - t_k / EA), with the moving lengths
    L_k = L_k0 + x, changes exactly by the web paid out at A minus the web taken up at C.
    The line runs at 1 m/s while the cylinder's pressure ramps from 2 to 2.5 bar (a
    scenario profile), so the carriage moves and both spans change length. Tolerance
    1e-12 of the length moved (0.5 m): the identity is exact for the equations; RK4
    keeps it to its truncation error (the lengths are bilinear in the states)."""
    dancer = carriage(force=None, bore=BORE, pressure=2 * BAR, damping=850.0)
    line = held_section(dancer, 1.0, 1.5)
    scenario = Scenario(profile=SpeedProfile([(0.0, 1.0)]), duration=0.5,
                        control={"A": IdealSpeed(), "C": IdealSpeed(speed_ratio=1.002)},
                        initial_tension=PISTON * 2 * BAR / 2.0, exit_tension=PISTON * 2 * BAR / 2.0,
                        pressures={"dancer": [(0.1, 2 * BAR), (0.3, 2.5 * BAR)]}, output_interval=1e-3)
    result = simulate(line, scenario, solver=RK4(dt=2.5e-4))
    held = sum(result.span_length(s) * (1.0 - result.tension(s) / EA) for s in ("a", "b"))
    moved = result.state("A", "web paid out") - result.state("C", "web taken up")
    position = result.state("dancer", "carriage position")
    assert np.ptp(position) > 1e-4  # the spans did move (by the pressure ramp and the draw)
    np.testing.assert_allclose(result.span_length("a"), 1.0 + position, rtol=0, atol=1e-15)
    np.testing.assert_allclose(held - held[0], moved, rtol=0, atol=1e-12 * 0.5)
    force = result.columns()["actuator force dancer [N]"]
    assert force[0] == pytest.approx(PISTON * 2 * BAR, rel=1e-14)
    assert force[-1] == pytest.approx(PISTON * 2.5 * BAR, rel=1e-14)


def trimmed_unwind_line(dancer: LinearDancer) -> Line:
    """The EWL's unwind (src/webline/examples/ewl.py) -> span -> linear dancer -> span -> a
    speed-prescribed lead roller."""
    unwind = Unwind(name="unwind", radius=0.127, core_radius=0.0381, core_inertia=0.02,
                    bearing=Bearing(viscous=1e-3),
                    motor=Motor(torque_constant=0.5, inertia=5e-4, gear_ratio=0.25, damping=1e-3, current_limit=30.0))
    return Line(web=WEB, elements=[unwind, Span(name="a", length=1.0), dancer, Span(name="b", length=1.0),
                                   ideal_roller("lead")])


def trim_scenario(duration: float, **settings) -> Scenario:
    """Line at 1 m/s; the unwind's speed loop (EWL gains) trimmed by the carriage position:
    kp_trim 4 (m/s)/m, ki_trim 2 (m/s)/(m s). Two spans store 2 dx of web, so the
    position error e obeys 2 e' = -(kp_trim e + ki_trim integral e): a double pole at
    -1 /s, a 1 s position loop (assumed, as the EWL's dancer trim)."""
    control = {"unwind": DancerTrim(dancer="dancer", kp_trim=4.0, ki_trim=2.0, kp=9.0, ki=36.0, setpoint=0.01),
               "lead": IdealSpeed()}
    return Scenario(profile=SpeedProfile([(0.0, 1.0)]), duration=duration, control=control, exit_tension=100.0,
                    **settings)


@pytest.fixture(scope="module")
def pressure_step():
    """2 bar, then 2.5 bar from t = 15 s, over 35 s."""
    dancer = carriage(force=None, bore=BORE, pressure=2 * BAR, initial_position=0.01)
    scenario = trim_scenario(35.0, pressures={"dancer": [(15.0, 2 * BAR), (15.0, 2.5 * BAR)]}, output_interval=0.01)
    return simulate(trimmed_unwind_line(dancer), scenario)


def test_a_pressure_step_gives_the_tension_step_half_the_force_step(pressure_step):
    """In steady running the carriage is at rest, so its force balance is 2 t = p A:
    2 -> 2.5 bar on a 32 mm bore is 160.8 -> 201.1 N of force, 80.4 -> 100.5 N of tension.
    Read just before the step and 20 s after it (the 1 s position loop, slower than every
    other mode, has decayed to (1 + 20) e^-20 = 4e-8 of its excursion): tolerance 1e-6
    of the tension."""
    result = pressure_step
    before = np.searchsorted(result.time, 14.99)
    for span in ("a", "b"):
        assert result.tension(span)[before] == pytest.approx(PISTON * 2 * BAR / 2.0, rel=1e-6)
        assert result.tension(span)[-1] == pytest.approx(PISTON * 2.5 * BAR / 2.0, rel=1e-6)
    step = result.tension("a")[-1] - result.tension("a")[before]
    assert step == pytest.approx(PISTON * 0.5 * BAR / 2.0, rel=1e-5)


def test_the_trim_holds_the_carriage_at_its_set_point(pressure_step):
    """The unwind's dancer trim (integral action on the carriage position, in m) brings
    the carriage back to x_set = 10 mm after the pressure step pushed it out. Tolerance
    1e-7 m at 20 s after the step (4e-8 of the excursion is left, see above); while the
    step moves it, it leaves the set point by more than 1 mm (so the check can fail)."""
    result = pressure_step
    position = result.state("dancer", "carriage position")
    assert np.max(np.abs(position - 0.01)) > 1e-3
    assert position[-1] == pytest.approx(0.01, abs=1e-7)
    assert result.columns()["position dancer [m]"][-1] == position[-1]


def test_a_carriage_at_its_stop_ends_the_run():
    """2000 N on the carriage needs t = 1000 N, a stretch of 27 mm per span at rest: more
    than the 10 mm the guide allows. The run stops there and says so."""
    dancer = carriage(force=2000.0, travel_max=0.01)
    with pytest.raises(SimulationError, match=r"'dancer'.*carriage reached a stop of its guide \(travel_min or travel_max\)"):
        simulate(held_section(dancer), at_rest(1.0, 100.0))


def test_bad_input_names_the_field():
    with pytest.raises(LineDefinitionError, match="field 'force'"):
        carriage(bore=BORE, pressure=3 * BAR)
    with pytest.raises(LineDefinitionError, match="field 'pressure'"):
        carriage(force=None, bore=BORE)
    with pytest.raises(LineDefinitionError, match="field 'initial_position'"):
        carriage(initial_position=0.06)
    with pytest.raises(LineDefinitionError, match="field 'rod'"):
        carriage(force=None, bore=BORE, pressure=BAR, rod=BORE)
    with pytest.raises(LineDefinitionError, match="field 'length'.*too short for linear dancer"):
        simulate(held_section(carriage(travel_min=-1.2, initial_position=0.0), 1.0, 1.0), at_rest(0.1, 100.0))
    with pytest.raises(LineDefinitionError, match="scenario pressure 'dancer'.*points"):
        at_rest(0.1, 100.0, pressures={"dancer": [(1.0, -2.0)]})
    with pytest.raises(LineDefinitionError, match="field 'bore'"):
        simulate(held_section(carriage()), at_rest(0.1, 100.0, pressures={"dancer": [(0.0, BAR)]}))


@pytest.mark.slow
def test_the_generated_kernel_is_bit_identical(monkeypatch):
    """The trimmed unwind with a pressure profile (load rows) on both kernels
    (tests/test_specialised_kernel.py's comparison)."""
    from test_specialised_kernel import assert_identical, both
    from webline.compile import compile_line
    from webline.kernel.specialise import specialisable

    dancer = carriage(force=None, bore=BORE, pressure=2 * BAR, initial_position=0.01)
    scenario = trim_scenario(1.0, pressures={"dancer": [(0.2, 2 * BAR), (0.5, 2.5 * BAR)]}, output_interval=1e-3)
    compiled = compile_line(trimmed_unwind_line(dancer), scenario)
    assert specialisable(compiled.ri, compiled.si, compiled.gp, compiled.di, len(compiled.y0))  # not refused
    assert_identical(*both(monkeypatch, trimmed_unwind_line(dancer), scenario))


# --- files: the line table, geometry from positions, the scenario's pressure profile ---------

LINE_FILE = """
name = "linear dancer between two still rollers"
[web]  # the shared test web of conftest (2 mil x 6 in PET)
modulus = "4.8 GPa"
width = "6 in"
thickness = "2 mil"
density = "1390 kg/m^3"

[[element]]
kind = "driven"
name = "A"
radius = "50 mm"            # assumed, as conftest's ideal rollers
inertia = "0.01 kg m^2"     # assumed
position = [0.0, 0.0]
wrap_side = "cw"

[[element]]
kind = "linear_dancer"
name = "dancer"
radius = "38.1 mm"          # assumed: a 3 in roller, as the EWL's idlers
inertia = "0.0035 kg m^2"   # assumed: as the EWL's idlers
carriage_mass = "5 kg"      # assumed: carriage, roller, piston and rod
damping = "850 N s/m"       # assumed: damping ratio about 0.7 on the two spans
bore = "32 mm"              # assumed: the smallest ISO 15552 cylinder
rod = "12 mm"               # ISO 15552: the 32 mm bore's rod
pressure = "2 bar"          # assumed: regulated shop air, 80 N of tension
guide_angle = "{guide_angle}"   # +x pointing down (or tilted)
travel_min = "-40 mm"       # assumed: an 80 mm stroke about mid-travel
travel_max = "40 mm"
position = [{dancer_x}, -1.0]   # 1 m below A and C (the test's layout)
wrap_side = "under"

[[element]]
kind = "driven"
name = "C"
radius = "50 mm"            # assumed, as A
inertia = "0.01 kg m^2"     # assumed, as A
position = [{c_x}, 0.0]     # both spans vertical (the test's layout)
wrap_side = "cw"
"""

SCENARIO_FILE = """
duration = "0.1 s"
[profile]
points = [["0 s", "0 m/s"]]
[control.A]
type = "ideal"
[control.C]
type = "ideal"
[pressure."dancer"]
points = [["0 s", "2 bar"], ["0.05 s", "2.5 bar"]]   # assumed: a regulator step to 2.5 bar
"""


def _line_data(guide_angle="-90 deg", dancer_x=0.1038, c_x=0.2076):
    import tomllib
    return tomllib.loads(LINE_FILE.format(guide_angle=guide_angle, dancer_x=dancer_x, c_x=c_x))


def test_positions_give_the_spans_and_the_guide_projections():
    """Rollers placed so that both spans run vertically, 1 m long (the dancer's centre
    R_A + R_dancer to the right of A's, C's as far again): a guide pointing down gives
    dL/dx = g . d_in = -g . d_out = 1 on both spans, a guide tilted 30 deg cos(30 deg)."""
    from webline.files.load import line_from_data

    radius_a, radius_d = 0.05, 0.0381
    dancer_x, c_x = radius_a + radius_d, 2 * (radius_a + radius_d)
    line = line_from_data(_line_data("-90 deg", dancer_x, c_x), "line.toml").line
    dancer = line.element("dancer")
    assert dancer.guide_in_rate == pytest.approx(1.0, abs=1e-12)
    assert dancer.guide_out_rate == pytest.approx(1.0, abs=1e-12)
    assert dancer.wrap == pytest.approx(math.pi, abs=1e-12)
    assert [s.length for s in line.spans] == pytest.approx([1.0, 1.0], abs=1e-12)
    assert dancer.actuator_force() == pytest.approx(2e5 * math.pi * 0.032**2 / 4, rel=1e-12)
    tilted = line_from_data(_line_data("-60 deg", dancer_x, c_x), "line.toml").line.element("dancer")
    assert tilted.guide_in_rate == pytest.approx(math.cos(math.radians(30.0)), abs=1e-12)
    assert tilted.guide_out_rate == pytest.approx(math.cos(math.radians(30.0)), abs=1e-12)
    # the weight along a guide tilted 30 deg off the vertical: m g cos(30 deg)
    assert tilted.gravity_force(STANDARD_GRAVITY) == pytest.approx(5.0 * STANDARD_GRAVITY * math.cos(math.radians(30)))


def test_a_scenario_file_gives_the_pressure_profile(tmp_path):
    import tomllib
    from webline.files.load import scenario_from_data

    line_path = tmp_path / "line.toml"
    line_path.write_text(LINE_FILE.format(guide_angle="-90 deg", dancer_x=0.0881, c_x=0.1762))
    data = tomllib.loads(SCENARIO_FILE)
    data["line"] = "line.toml"
    scenario = scenario_from_data(data, tmp_path / "scenario.toml", tmp_path).scenario
    profile = scenario.pressures["dancer"]
    assert profile.pressure_at(0.0) == 2e5
    assert profile.pressure_at(0.025) == pytest.approx(2.25e5, rel=1e-15)
    assert profile.pressure_at(1.0) == 2.5e5


def test_file_errors_name_the_file_and_the_field(tmp_path):
    import tomllib
    from webline.files.errors import FileFormatError
    from webline.files.load import line_from_data, scenario_from_data

    data = _line_data("-90 deg", 0.0881, 0.1762)
    del data["element"][1]["guide_angle"]
    with pytest.raises(FileFormatError, match=r"line.toml.*missing 'guide_angle'"):
        line_from_data(data, "line.toml")
    data = _line_data("-90 deg", 0.0881, 0.1762)
    data["element"][1]["pressure"] = "2 m"
    with pytest.raises(FileFormatError, match=r"line.toml.*pressure"):
        line_from_data(data, "line.toml")
    (tmp_path / "line.toml").write_text(LINE_FILE.format(guide_angle="-90 deg", dancer_x=0.0881, c_x=0.1762))
    scenario = tomllib.loads(SCENARIO_FILE.replace('"2 bar"], ["0.05 s"', '"-2 bar"], ["0.05 s"'))
    scenario["line"] = "line.toml"
    with pytest.raises(FileFormatError, match=r"scenario.toml.*pressure.*points"):
        scenario_from_data(scenario, tmp_path / "scenario.toml", tmp_path)
    scenario = tomllib.loads(SCENARIO_FILE.replace('[pressure."dancer"]', '[pressure."dancr"]'))
    scenario["line"] = "line.toml"
    with pytest.raises(FileFormatError, match=r"scenario.toml.*dancr"):
        scenario_from_data(scenario, tmp_path / "scenario.toml", tmp_path)


def test_every_field_is_reachable_from_files():
    """Each field of LinearDancer and of PressureProfile (but the Schedule window fields a
    pressure profile does not take) has a file field (as tests/test_files_slip.py for the others)."""
    import dataclasses

    from webline.files.schema import LinearDancerTable, PressureTable
    from webline.kinds.linear_dancer import PressureProfile

    assert {f.name for f in dataclasses.fields(LinearDancer)} <= set(LinearDancerTable.model_fields)
    assert {f.name for f in dataclasses.fields(PressureProfile)} - {"rate", "start", "end"} <= set(
        PressureTable.model_fields)


def test_sweep_paths_reach_the_carriage_and_its_cylinder():
    """A sweep or a calibration varies the dancer by path: 'dancer.pressure' (its declared
    dimension is a pressure) changes the force F = p A, so the static tension F / 2."""
    from webline.kinds import field_dimension
    from webline.paths import get_parameter, set_parameter

    line = held_section(carriage(force=None, bore=BORE, pressure=2 * BAR))
    assert get_parameter(line, "dancer.pressure") == 2 * BAR
    changed = set_parameter(line, "dancer.pressure", 2.5 * BAR).element("dancer")
    assert changed.static_tension(STANDARD_GRAVITY) == pytest.approx(PISTON * 2.5 * BAR / 2.0, rel=1e-15)
    assert field_dimension(LinearDancer, ("pressure",)) == "pressure"
    assert field_dimension(LinearDancer, ("spring",)) == "stiffness"


def test_the_adaptive_integrator_finds_the_same_balance_and_stops():
    """The event-located adaptive driver (docs/integrators.md) runs the same equations: the
    carriage settles at t = F / 2 (tolerance 1e-8 of the tension: the driver's rtol is 1e-10,
    and 2 s of decay leave far less), and a carriage driven past its stop ends the run with
    the same message."""
    from webline import Adaptive

    result = simulate(held_section(carriage()), at_rest(2.0, 80.0), Adaptive(rtol=1e-10, atol=1e-12))
    assert result.tension("a")[-1] == pytest.approx(100.0, rel=1e-8)
    with pytest.raises(SimulationError, match=r"carriage reached a stop of its guide"):
        simulate(held_section(carriage(force=2000.0, travel_max=0.01)), at_rest(1.0, 100.0), Adaptive())
