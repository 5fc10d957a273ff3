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
from webline import BandBrake, Bearing, Idler, Line, Scenario, SimulationError, Span, SpeedProfile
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
    for name in ("time", "states", "roller_outputs", "span_outputs"):
        assert np.array_equal(getattr(general, name), getattr(specialised, name)), name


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


def test_file_line_with_positions_is_bit_identical(monkeypatch):
    """Unwind, idler, pendulum dancer, idler, driven pull roll (examples/dancer-line)."""
    from webline.files import load_scenario
    line, scenario = load_scenario(EXAMPLES / "dancer-line" / "run.toml", duration=1.0)
    assert_identical(*both(monkeypatch, line, scenario))


def test_a_failure_is_reported_identically(monkeypatch):
    """Above the stability limit the run diverges: same step, element and message."""
    base = dict(profile=SpeedProfile([(0.0, 0.0)]), duration=1.0, control=ideal_control(),
                initial_tension=90.0, disturbances=[TorqueDisturbance(element="idler", torque=0.05)])
    line = idler_section(Bearing())
    limit = estimate_stable_step(compile_line(line, Scenario(**base))).max_dt
    general, specialised = both(monkeypatch, line, Scenario(**base, dt=1.1 * limit), check_stability=False)
    assert isinstance(general, SimulationError)
    assert_identical(general, specialised)


def test_slip_models_use_the_general_kernel():
    compiled = compile_line(ewl_line(idler9_cof=0.12), ewl_startup_scenario(slip_model="stick_slip"))
    assert not specialisable(compiled.ri, compiled.si, compiled.gp, compiled.di, compiled.y0.shape[0])
    plain = compile_line(ewl_line(), ewl_startup_scenario())
    source = generate_source(plain.ri, plain.si, plain.gp, plain.di, plain.y0.shape[0])
    loop = source.split("for n in range")[1].split("def run_batch_specialised")[0]  # no parameter loads in it
    assert "def integrate_rk4_specialised(" in source and "rp[" not in loop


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
