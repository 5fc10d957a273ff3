"""The kernel generated for a line's topology (webline.kernel.specialise) gives the
general kernel's numbers bit for bit: the same expressions in the same order, only
the indexing resolved when the source is generated. Each case runs both kernels
(``WEBLINE_KERNEL=general`` / ``=specialised``) and compares every saved array
exactly, and failures (status, step, message) too."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from test_slip import braked_idler_line
from webline import BandBrake, Bearing, DwivedulaPagilla, Idler, Line, Scenario, SimulationError, Span, SpeedProfile
from webline import TorqueDisturbance, simulate
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.compile import compile_line
from webline.kernel.specialise import generate_source, specialisable
from webline.stability import estimate_stable_step

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def both(monkeypatch, line, scenario, **options):
    results = []
    for kernel in ("general", "specialised"):
        monkeypatch.setenv("WEBLINE_KERNEL", kernel)
        try:
            results.append(simulate(line, scenario, **options))
        except SimulationError as error:
            results.append(error)
    return results


def assert_identical(general, specialised):
    if isinstance(general, SimulationError):
        assert isinstance(specialised, SimulationError)
        assert str(general) == str(specialised)
        general, specialised = general.partial, specialised.partial
    assert general.statistics.steps == specialised.statistics.steps
    for name in ("time", "states", "roller_outputs", "span_outputs", "events"):
        assert np.array_equal(getattr(general, name), getattr(specialised, name)), name
    assert general.statistics.slip_events == specialised.statistics.slip_events


def test_ewl_start_up_is_bit_identical(monkeypatch):
    """Stiction breakaway at the start, the dancer, the unwind's dancer trim and wound
    radius, the lead roller's PI loop with feed-forward, the ramp's rounded corner."""
    assert_identical(*both(monkeypatch, ewl_line(), ewl_startup_scenario(duration=1.5, output_interval=1e-3)))


def test_band_brake_stribeck_and_disturbances_are_bit_identical(monkeypatch):
    bearing = Bearing(viscous=1e-5, coulomb=0.01, static=0.03, stribeck_speed=50.0)
    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 9", radius=0.0381, inertia=3.5e-3, wrap=math.pi / 2, bearing=bearing,
              band_brake=BandBrake(weight=10.0, start=0.05, wrap=math.pi / 2, cof=0.3)),
        Span(name="span 1", length=1.2), ideal_roller("roller C")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0), (0.1, 1.0)]), duration=0.3, control=ideal_control(),
                        initial_tension=90.0, dt=1e-4, output_interval=1e-3,
                        disturbances=[TorqueDisturbance(element="idler 9", torque=0.035, start=0.02, rate=0.1)])
    assert_identical(*both(monkeypatch, line, scenario))


def test_brake_profiles_and_open_loop_drives_are_bit_identical(monkeypatch):
    """A friction brake whose torque rises through points and a band brake whose weight
    follows points on a stick/slip idler that the brake stops while the web slides, with a
    disturbance on it too; a shaft-torque pull roll without a motor and a constant-current
    roll saturated at its current limit (issue 10)."""
    from webline import ConstantCurrent, DrivenRoller, FrictionBrake, Motor, ShaftTorque

    bearing = Bearing(viscous=1e-5, coulomb=0.01, static=0.03, stribeck_speed=50.0)
    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span 0", length=1.0),
        Idler(name="idler 9", radius=0.0381, inertia=3.5e-3, wrap=math.pi / 2, bearing=bearing, cof=0.24,
              friction_brake=FrictionBrake(points=((0.0, 0.0), (0.05, 0.0), (0.2, 4.0))),
              band_brake=BandBrake(points=((0.0, 2.0), (0.1, 2.0), (0.1, 5.0)), wrap=math.pi / 2, cof=0.3)),
        Span(name="span 1", length=1.2),
        DrivenRoller(name="pull B", radius=0.05, inertia=0.01, wrap=1.0, bearing=Bearing(viscous=0.01)),
        Span(name="span 2", length=1.0),
        DrivenRoller(name="pull C", radius=0.05, inertia=0.01, wrap=1.0,
                     motor=Motor(torque_constant=0.5, gear_ratio=0.5, current_limit=0.2)),
        Span(name="span 3", length=1.0), ideal_roller("roller D")])
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=0.4, initial_tension=90.0,
                        control={"roller A": ideal_control()["roller A"], "roller D": ideal_control()["roller C"],
                                 "pull B": ShaftTorque(torque=0.05), "pull C": ConstantCurrent(current=0.5)},
                        slip_model="stick_slip", dt=1e-4, output_interval=1e-3,
                        disturbances=[TorqueDisturbance(element="idler 9", torque=-0.2, start=0.1, end=0.15)])
    general, specialised = both(monkeypatch, line, scenario)
    assert_identical(general, specialised)
    assert np.any(general.speed("idler 9") == 0.0)  # the brakes stopped the idler: the held path ran


def test_file_line_with_positions_is_bit_identical(monkeypatch):
    """Unwind, idler, pendulum dancer, idler, driven pull roll (examples/dancer-line)."""
    from webline.files import load_scenario
    line, scenario = load_scenario(EXAMPLES / "dancer-line" / "run.toml", duration=1.0)
    assert_identical(*both(monkeypatch, line, scenario))


def test_a_failure_is_reported_identically(monkeypatch):
    """Above the stability limit the run diverges: same step, element and message."""
    # 1000 N: it runs away before a span goes slack (test_core_engine's stability test says why)
    base = dict(profile=SpeedProfile([(0.0, 0.0)]), duration=1.0, control=ideal_control(),
                initial_tension=1000.0, disturbances=[TorqueDisturbance(element="idler", torque=0.05)])
    line = idler_section(Bearing())
    limit = estimate_stable_step(compile_line(line, Scenario(**base))).max_dt
    general, specialised = both(monkeypatch, line, Scenario(**base, dt=1.1 * limit), check_stability=False)
    assert isinstance(general, SimulationError)
    assert_identical(general, specialised)


def test_slack_spans_are_bit_identical(monkeypatch):
    """An e-stop: a span goes slack and taut again (physics-notes 10, tests/test_slack.py)."""
    from test_slack import estop_line, estop_scenario

    assert_identical(*both(monkeypatch, estop_line(), estop_scenario(duration=0.22)))


def test_kelvin_voigt_spans_are_bit_identical(monkeypatch):
    """A damped web (physics-notes 10, tests/test_kelvin_voigt.py) through a start-up ramp."""
    import dataclasses

    line = dataclasses.replace(idler_section(), web=dataclasses.replace(WEB, retardation_time=0.05))
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0), (0.1, 2.0)]), duration=0.3,
                        control=ideal_control(1.0, 1.002), initial_tension=80.0, dt=1e-4, output_interval=1e-3)
    assert_identical(*both(monkeypatch, line, scenario))


def test_which_slip_models_use_the_generated_kernel():
    """stick_slip and dwivedula_pagilla with constant capstan limits are generated (a
    fast adhesion path, the general step while slipping); Whitworth, SFDR, regularized
    and variable-COF rollers keep the general kernel."""
    def covered(line, scenario=None, **options):
        c = compile_line(line, scenario or ewl_startup_scenario(**options))
        return specialisable(c.ri, c.si, c.gp, c.di, c.y0.shape[0])

    line = ewl_line(idler9_cof=0.12)
    assert covered(line, slip_model="stick_slip")
    assert covered(braked_idler_line(0.24, n_idlers=2), slip_scenario(
        "dwivedula_pagilla", [], 0.1, dwivedula_pagilla=DwivedulaPagilla(p=0.5, b=2000.0)))
    for model in ("whitworth", "sfdr", "regularized"):
        assert not covered(line, slip_model=model), model
    plain = compile_line(ewl_line(), ewl_startup_scenario())
    source = generate_source(plain.ri, plain.si, plain.gp, plain.di, plain.y0.shape[0])
    loop = source.split("for n in range")[1].split("def run_batch_specialised")[0]  # no parameter loads in it
    assert "def integrate_states(" in source and "rp[" not in loop and "general_step" not in loop
    slip = compile_line(line, ewl_startup_scenario(slip_model="stick_slip"))
    source = generate_source(slip.ri, slip.si, slip.gp, slip.di, slip.y0.shape[0])
    loop = source.split("for n in range")[1].split("def run_batch_specialised")[0]
    assert "general_step(" in loop and "rp[" not in loop


def test_ewl_parasitic_slip_is_bit_identical(monkeypatch):
    """examples/ewl/parasitic.toml: idler 9 slips under its braking torque and re-sticks
    (stick_slip on every idler and the dancer); every saved array and the event table."""
    from webline.files import load_scenario
    line, scenario = load_scenario(EXAMPLES / "ewl" / "parasitic.toml", duration=16.0)
    general, specialised = both(monkeypatch, line, scenario)
    assert general.statistics.slip_events >= 2
    assert_identical(general, specialised)


def slip_scenario(model, disturbances, duration, **extra):
    return Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=duration, control=ideal_control(),
                    initial_tension=90.0, dt=1e-4, output_interval=1e-3, disturbances=disturbances,
                    slip_model=model, **extra)


def test_two_adjacent_slipping_rollers_are_bit_identical(monkeypatch):
    """Two neighbouring braked idlers slip together (the joint flux solve, the joint
    projection at onset)."""
    line = braked_idler_line(0.24, n_idlers=2)
    scenario = slip_scenario("stick_slip", [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.05),
                                            TorqueDisturbance(element="idler 2", torque=-1.2, start=0.05)], 0.4)
    general, specialised = both(monkeypatch, line, scenario)
    assert np.any((general.slip_mode("idler 1") != 0) & (general.slip_mode("idler 2") != 0))
    assert_identical(general, specialised)


@pytest.mark.parametrize("model", ["stick_slip", "dwivedula_pagilla"])
def test_short_overload_with_re_stick_is_bit_identical(monkeypatch, model):
    """A 0.1 s overload: stick, slip, re-stick, stick again (the fast path resumes)."""
    line = braked_idler_line(0.24, kinetic=0.2)
    extra = {"dwivedula_pagilla": DwivedulaPagilla(p=0.5, b=2000.0)} if model == "dwivedula_pagilla" else {}
    scenario = slip_scenario(model, [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.2, end=0.3)],
                             1.0, **extra)
    general, specialised = both(monkeypatch, line, scenario)
    modes = [(e["from"], e["to"]) for e in general.slip_events()]
    assert modes[0] == (0, 1) and modes[-1] == (1, 0)
    assert_identical(general, specialised)


def test_reverse_running_through_zero_speed_is_bit_identical(monkeypatch):
    """The upwinded fluxes (physics-notes 9): forward, through zero, backwards, with a
    Coulomb idler that stops and breaks away the other way and the exit strain entering
    the last span."""
    line = idler_section(Bearing(viscous=1e-4, coulomb=0.01, static=0.02))
    scenario = Scenario(profile=SpeedProfile([(0.1, 2.0), (0.5, -2.0)], rounding=0.1), duration=1.0,
                        control=ideal_control(1.0, 1.001), initial_tension=90.0, exit_tension=80.0,
                        dt=1e-4, output_interval=1e-3)
    general, specialised = both(monkeypatch, line, scenario)
    assert general.speed("idler")[-1] < 0
    assert_identical(general, specialised)


@pytest.mark.parametrize("end", ["lead", "pull"])
def test_slipping_driven_end_roller_is_bit_identical(monkeypatch, end):
    """A driven first roller (against the entry tension, speed loop) or last roller (against
    the exit tension, speed-set) that sticks, then slips: the fast path's cone test with the
    boundary tensions, the boundary-held projection and flux solve in the general step."""
    from test_driven_slip import DRAW, lead_line, pull_line
    from webline import IdealSpeed, SpeedLoop
    if end == "lead":
        line = lead_line()
        control = {"lead": SpeedLoop(kp=1000.0, ki=1e5, inertia_feedforward=False),
                   "roller C": IdealSpeed(speed_ratio=DRAW)}
    else:
        line = pull_line()
        control = {"roller A": IdealSpeed(), "pull": IdealSpeed(speed_ratio=DRAW)}
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=1.0, control=control, initial_tension=90.0,
                        exit_tension=90.0, dt=1e-4, output_interval=1e-3, slip_model="stick_slip")
    general, specialised = both(monkeypatch, line, scenario)
    assert np.any(general.slip_mode(end) != 0)
    assert_identical(general, specialised)


def test_batched_sweep_with_the_generated_kernel_is_bit_identical(monkeypatch):
    """The sweep's batch loop over the generated kernel (one shared topology: the EWL
    at three top speeds) equals the general batch and the
    single runs, figure for figure."""
    from webline.examples.ewl import ewl_startup_profile
    from webline.sweep.batch import figures_from_result
    from webline.sweep.engine import prepare, run_prepared

    scenarios = [ewl_startup_scenario(duration=0.8, profile=ewl_startup_profile(top_speed=speed))
                 for speed in (1.0, 1.5, 2.0)]
    runs = {}
    for kernel in ("general", "specialised"):
        monkeypatch.setenv("WEBLINE_KERNEL", kernel)
        runs[kernel] = run_prepared([prepare(ewl_line(), s) for s in scenarios], threads=2)
    monkeypatch.setenv("WEBLINE_KERNEL", "general")
    singles = [figures_from_result(simulate(ewl_line(), s)) for s in scenarios]
    for general, specialised, single in zip(runs["general"], runs["specialised"], singles):
        for a, b, c in zip(general[:2], specialised[:2], single[:2]):
            assert np.array_equal(a, b, equal_nan=True) and np.array_equal(b, c, equal_nan=True)
        assert np.array_equal(general[2], specialised[2])


def test_the_generator_refuses_what_it_does_not_write():
    """A kind, controller, slip model or load code the generator has no equations for
    (one added to the layout later), or a roller column it does not know in use, makes
    the line run the general kernel: it must never run as the nearest generated branch.
    Checked by giving the EWL line's arrays one code past every known one."""
    from webline.kernel import layout as K
    from webline.kernel import specialise as S

    c = compile_line(ewl_line(), ewl_startup_scenario())
    ri, si, gp, n_y = c.ri, c.si, c.gp, c.y0.shape[0]
    di = np.array([[1, K.LOAD_TORQUE]], dtype=np.int64)
    assert specialisable(ri, si, gp, di, n_y)
    for column, known in ((K.RI_KIND, S.GENERATED_KINDS), (K.RI_CONTROL, S.GENERATED_CONTROLS),
                          (K.RI_SLIP_MODEL, S.GENERATED_SLIP_MODELS)):
        unknown = ri.copy()
        unknown[1, column] = max(known) + 1
        assert not specialisable(unknown, si, gp, di, n_y), column
    new_load = di.copy()
    new_load[0, K.DI_KIND] = max(S.GENERATED_LOADS) + 1
    assert not specialisable(ri, si, gp, new_load, n_y)
    new_column = np.hstack([ri, np.zeros((ri.shape[0], 1), dtype=ri.dtype)])
    assert specialisable(new_column, si, gp, di, n_y)  # a new column at its absent value: nothing changes
    new_column[1, -1] = 1
    assert not specialisable(new_column, si, gp, di, n_y)


# --- tension control (issue 15): the generated kernel writes it too -------------------------

@pytest.mark.parametrize("time_constant", [0.02, None], ids=["filtered cell", "unfiltered cell"])
def test_a_draw_control_step_is_bit_identical(monkeypatch, time_constant):
    """A tension trim (draw control) whose set point steps by 5 % at 0.5 s: the load cell's
    filter state (or its unfiltered reading of the spans' tension states), the table of set
    points at t, the trim's integrator and the speed loop under it."""
    from test_tension_control import T0, STEP, T_STEP, _draw_line, draw_scenario

    points = [(0.0, T0), (T_STEP, T0), (T_STEP, T0 + STEP)]
    scenario = draw_scenario(SpeedProfile(points=[(0.0, 2.0), (10.0, 2.0)]), 1.5, setpoint_points=points)
    line = _draw_line(time_constant, math.inf)
    c = compile_line(line, scenario)
    assert specialisable(c.ri, c.si, c.gp, c.di, c.y0.shape[0])
    assert_identical(*both(monkeypatch, line, scenario))


@pytest.mark.parametrize("anti_windup", [True, False], ids=["anti-windup", "winding up"])
def test_a_saturated_draw_control_is_bit_identical(monkeypatch, anti_windup):
    """A line-speed ramp the pull roller's current limit cannot follow (test_tension_control's
    windup case, cut after the ramp): the speed loop at its limit, the tension trim's
    conditional integration held (or not) while saturated, the inertia feed-forward off."""
    from test_tension_control import RAMP_END, V0, _draw_line, draw_scenario

    profile = SpeedProfile(points=[(0.0, V0), (0.5, V0), (RAMP_END, 4.0), (10.0, 4.0)])
    general, specialised = both(monkeypatch, _draw_line(0.02, 0.5), draw_scenario(profile, RAMP_END + 0.5,
                                                                                   anti_windup=anti_windup))
    assert np.max(general.columns()["current pull [A]"]) == 0.5  # the run does saturate the drive
    assert_identical(general, specialised)


def test_a_taper_wind_with_the_computed_diameter_is_bit_identical(monkeypatch):
    """A rewind's winder tension control through the ramp to speed: hyperbolic taper and a
    (diameter, tension) table on the drive's computed radius (its filter state), inertia and
    friction compensation, and the direct trim on a filtered load cell; then the indirect
    control on the true radius (no cell)."""
    from test_taper import CORE, FULL, T0, TAPER, rewind_line, wind_scenario
    from webline import WinderTension

    table = [(2 * CORE, T0), (2 * 0.08, 170.0), (2 * FULL, 120.0)]
    cases = [(rewind_line(cell=True), WinderTension(tension=T0, taper=TAPER, diameter="computed",
                                                    diameter_time_constant=0.2, load_cell="cell", ki=0.04)),
             (rewind_line(cell=True), WinderTension(taper_diameter_points=table, diameter="computed",
                                                    diameter_time_constant=0.2, load_cell="cell", ki=0.04)),
             (rewind_line(), WinderTension(tension=T0, taper=TAPER))]
    for line, control in cases:
        scenario = wind_scenario(control, 3.5)
        c = compile_line(line, scenario)
        assert specialisable(c.ri, c.si, c.gp, c.di, c.y0.shape[0])
        assert_identical(*both(monkeypatch, line, scenario))
