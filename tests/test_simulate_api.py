"""The run call (webline.simulate, webline.solvers): the solver as an argument, a failure
returned as data with ``throw=False``, the statistics apart, the model options apart from
the run protocol, provenance kept on the loaded objects, and the progress callback."""

from __future__ import annotations

import dataclasses
import json
import threading
import time
import warnings

import numpy as np
import pytest

from conftest import ideal_control, idler_section
from file_cases import SCENARIO as SCENARIO_FILE
from file_cases import edit, write_case
from webline import (
    Adaptive, DwivedulaPagilla, LineDefinitionError, ModelOptions, RK4, Scenario, SimulationError, SpeedProfile,
    simulate,
)
from webline import signals
from webline.files import read_scenario
from webline.outputs import summary
from webline.simulate import simulated_time
from webline.stability import estimate_stable_step
from webline.compile import compile_line

T0 = 50.0
BASE = dict(profile=SpeedProfile([(0.0, 1.0)]), control=ideal_control(), duration=0.05, initial_tension=T0)


def test_default_solver_is_the_scenario_dt_and_rk4_dt_is_the_same_run():
    """``simulate(line, sc)`` is RK4 with the scenario's step; ``RK4(dt=h)`` on a scenario
    without dt is the same run as the scenario with ``dt = h``: bit for bit (one engine,
    one step)."""
    line = idler_section()
    with_dt = Scenario(**BASE, dt=1e-4)
    default = simulate(line, with_dt)
    explicit = simulate(line, Scenario(**BASE), RK4(dt=1e-4))
    assert np.array_equal(default.states, explicit.states)
    assert np.array_equal(default.time, explicit.time)
    assert default.statistics.solver == explicit.statistics.solver == "RK4"
    assert explicit.statistics.dt == 1e-4 and explicit.statistics.step_limit == "given"


def test_a_failure_is_raised_or_returned_as_data():
    """A step above the RK4 stability limit, forced past the check, makes the run diverge.
    throw=True raises SimulationError; throw=False returns the same partial result with
    status "failed" and the same message, so a caller (a sweep, a notebook) can go on."""
    line = idler_section()
    limit = estimate_stable_step(compile_line(line, Scenario(**BASE))).max_dt
    solver = RK4(dt=4.0 * limit, check_stability=False)
    sc = dataclasses.replace(Scenario(**BASE), duration=2000 * limit)
    with pytest.raises(SimulationError) as raised:
        simulate(line, sc, solver)
    returned = simulate(line, sc, solver, throw=False)
    assert returned.statistics.status == "failed"
    assert returned.statistics.message == str(raised.value) == raised.value.partial.statistics.message
    assert np.array_equal(returned.states, raised.value.partial.states)
    assert returned.time[-1] < sc.duration


def test_wrong_inputs_still_raise_with_throw_false():
    """throw=False is about failed integrations; a wrong input is an error either way."""
    with pytest.raises(LineDefinitionError, match="solver"):
        simulate(idler_section(), Scenario(**BASE), "rk4", throw=False)
    with pytest.raises(LineDefinitionError, match="rtol"):
        Adaptive(rtol=-1.0)
    with pytest.raises(LineDefinitionError, match="method"):
        Adaptive(method="Euler")
    with pytest.raises(LineDefinitionError, match="dt"):
        RK4(dt=0.0)


def test_adaptive_solver_is_the_adaptive_driver_and_its_alias_is_deprecated():
    """``simulate(line, sc, Adaptive(...))`` runs webline.adaptive's driver: the deprecated
    ``simulate_adaptive`` gives the same states bit for bit and warns."""
    line = idler_section()
    sc = Scenario(**BASE, output_interval=1e-3)
    started = time.perf_counter()
    new = simulate(line, sc, Adaptive(rtol=1e-9, atol=1e-10))
    elapsed = time.perf_counter() - started
    from webline import simulate_adaptive

    with pytest.warns(DeprecationWarning, match="Adaptive"):
        old = simulate_adaptive(line, sc, rtol=1e-9, atol=1e-10)
    assert np.array_equal(new.states, old.states)
    stats = new.statistics
    assert stats.solver == "adaptive DOP853" and stats.rhs_calls > 0
    # the times are apart: together they cannot exceed the call's own duration (a compile
    # counted both as compile and as engine time would, by the compile's length)
    assert stats.wall_time + stats.compile_time + stats.load_time <= elapsed


def test_adaptive_compile_is_not_engine_time(monkeypatch):
    """A compile inside the adaptive driver (numba's ``numba:compile`` event, which numba
    raises around every compile) is moved from its wall time to compile_time: a driver
    made to 'compile' for 0.3 s inside its clock reports that 0.3 s as compile time and
    none of it as engine time."""
    from numba.core import event

    from webline import adaptive

    real = adaptive.simulate_adaptive
    engine = {}

    def compiling(*args, **kwargs):
        with event.trigger_event("numba:compile", data={}):
            time.sleep(0.3)
        result = real(*args, **kwargs)
        engine["wall"] = result.statistics.wall_time
        result.statistics.wall_time += 0.3  # the driver's own clock ran through the 'compile'
        return result

    monkeypatch.setattr(adaptive, "simulate_adaptive", compiling)
    stats = simulate(idler_section(), Scenario(**BASE, output_interval=1e-3), Adaptive()).statistics
    assert stats.compile_time >= 0.3
    assert stats.wall_time <= engine["wall"] + 1e-9


def test_model_options_are_the_scenario_fields():
    """``Scenario(model_options=ModelOptions(...))`` and the flat fields are one scenario:
    equal, and reading the same; ``dataclasses.replace`` of a flat field changes the model
    options with it; one field given both ways with two values is an error."""
    options = ModelOptions(slip_model="dwivedula_pagilla", dwivedula_pagilla=DwivedulaPagilla(p=0.5, b=100.0),
                           regularized_speed=0.02)
    grouped = Scenario(**BASE, model_options=options)
    flat = Scenario(**BASE, slip_model="dwivedula_pagilla", dwivedula_pagilla=DwivedulaPagilla(p=0.5, b=100.0),
                    regularized_speed=0.02)
    assert grouped == flat
    assert flat.model == options and grouped.slip_model == "dwivedula_pagilla"
    assert dataclasses.replace(grouped, dt=1e-4).model == options
    assert dataclasses.replace(grouped, slip_model="stick_slip").model.slip_model == "stick_slip"
    with pytest.raises(LineDefinitionError, match="given twice"):
        Scenario(**BASE, model_options=options, slip_model="stick_slip")
    with pytest.raises(LineDefinitionError, match="slip_model"):
        ModelOptions(slip_model="stik_slip")
    assert Scenario(**BASE, air_viscosity=2e-5).constants.air_viscosity == 2e-5


def test_sources_are_kept_on_the_objects_and_in_summary(tmp_path):
    """The ``sources`` tables of the line and the scenario file stay on Line and Scenario
    and reach summary.json: the provenance of a value goes with the run."""
    from file_cases import LINE

    line_text = edit(LINE, 'kind = "idler"\nname = "idler 2"\n',
                     'kind = "idler"\nname = "idler 2"\nsources = { wrap = "assumed: 90 deg" }\n')
    scenario_text = edit(SCENARIO_FILE, 'name = "test run"\n',
                         'name = "test run"\nsources = { exit_tension = "operator log, 2024" }\n')
    _, run = write_case(tmp_path, line_text, scenario_text)
    loaded = read_scenario(run)
    line, scenario = loaded.line.line, loaded.scenario
    assert line.sources == {"element[3] 'idler 2'.wrap": "assumed: 90 deg"} == loaded.line.sources
    assert scenario.sources == {"exit_tension": "operator log, 2024"} == loaded.sources
    result = simulate(line, dataclasses.replace(scenario, duration=0.01))
    written = json.loads(json.dumps(summary(result)))["sources"]
    assert written == {"line": dict(line.sources), "scenario": dict(scenario.sources)}


def test_simulated_time_reads_the_rows_written():
    """The engine fills the zero-initialised sample times in order; the latest written one
    is found by its position, whatever the row count."""
    out_t = np.zeros(10)
    assert simulated_time(out_t) == 0.0
    out_t[:4] = [0.0, 0.1, 0.2, 0.3]
    assert simulated_time(out_t) == 0.3
    out_t[:] = np.arange(10) * 0.1
    assert simulated_time(out_t) == pytest.approx(0.9, rel=1e-15)


def test_polled_calls_poll_while_the_work_runs():
    """``signals.polled`` runs the work in a helper thread and polls from the caller while
    it runs: here the work waits until the poll has been called, so the test can only pass
    if polling happens during the work; its value and its exception are passed on."""
    called = threading.Event()

    def work(x):
        assert called.wait(10.0), "poll was never called while the work ran"
        return 2 * x

    assert signals.polled(work, (21,), called.set) == 42

    def failing():
        raise ValueError("inside")

    with pytest.raises(ValueError, match="inside"):
        signals.polled(failing, (), None)


def test_progress_is_monotonic_and_ends_at_the_last_sample():
    """The progress callback sees simulated times that only grow, within the run, and its
    last call is the last sample's time."""
    seen = []
    result = simulate(idler_section(), Scenario(**BASE, dt=1e-4), progress=lambda t, total: seen.append((t, total)))
    times = [t for t, _ in seen]
    assert times == sorted(times) and all(0.0 <= t <= BASE["duration"] for t in times)
    assert seen[-1] == (result.time[-1], BASE["duration"])


def test_a_model_table_in_a_file_is_the_flat_fields(tmp_path):
    """A scenario file may group its model options in ``[model]`` (and the constants in
    ``[constants]``): it loads as the same scenario as the top-level fields; one field
    given both ways is a file error naming it."""
    from webline.files import FileFormatError

    flat = edit(SCENARIO_FILE, 'name = "test run"\n',
                'name = "test run"\nregularized_speed = "2 fpm"\nair_viscosity = "2e-5 Pa s"\n')
    grouped = (SCENARIO_FILE + '\n[model]\nregularized_speed = "2 fpm"\n\n[constants]\n'
               'air_viscosity = "2e-5 Pa s"\n')
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    _, flat_path = write_case(tmp_path / "a", scenario=flat)
    _, grouped_path = write_case(tmp_path / "b", scenario=grouped)
    a, b = read_scenario(flat_path).scenario, read_scenario(grouped_path).scenario
    assert a == b and b.model.regularized_speed == pytest.approx(2 * 0.00508, rel=1e-15)
    both = edit(grouped, 'name = "test run"\n', 'name = "test run"\nregularized_speed = "3 fpm"\n')
    (tmp_path / "c").mkdir()
    _, both_path = write_case(tmp_path / "c", scenario=both)
    with pytest.raises(FileFormatError, match="model.regularized_speed"):
        read_scenario(both_path)
