"""The FMU export (webline fmu) run by fmpy against simulate on the same scenario
(docs/fmu.md), and the stepping engine under it."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pythonfmu", reason="pythonfmu is the optional extra webline[tools]")
fmpy = pytest.importorskip("fmpy", reason="fmpy is the optional extra webline[tools]")

from conftest import ideal_control, idler_section  # noqa: E402

from webline import Bearing, Scenario, SpeedProfile, TorqueDisturbance, simulate  # noqa: E402
from webline.fmu import build_fmu  # noqa: E402
from webline.fmu.stepper import LineStepper  # noqa: E402
from webline.kernel import layout as K  # noqa: E402


def idler_scenario(**settings) -> Scenario:
    """The idler section ramping to 1 m/s, a torque step on the idler at 0.3 s."""
    return Scenario(profile=SpeedProfile([(0.05, 0.0), (0.25, 1.0)], rounding=0.1), duration=0.5,
                    control=ideal_control(), exit_tension=10.0, initial_tension=10.0, dt=1e-4,
                    disturbances=[TorqueDisturbance(element="idler", torque=0.05, start=0.3)], **settings)


def test_stepper_reproduces_simulate_at_the_communication_points():
    """Stepping 20 engine steps at a time takes the engine's own steps at the same times
    (t = n dt) with the modes kept, so it reproduces simulate: equal to 1e-12 relative
    (rounding; in practice bit for bit)."""
    line = idler_section(Bearing(coulomb=0.005, viscous=1e-5))
    scenario = idler_scenario(output_interval=2e-3)
    result = simulate(line, scenario)
    stepper = LineStepper(line, scenario)
    assert stepper.dt == pytest.approx(1e-4)
    tensions = [[stepper.tension(0), stepper.tension(1)]]
    for _ in range(len(result.time) - 1):
        stepper.advance(2e-3)
        tensions.append([stepper.tension(0), stepper.tension(1)])
    table = result.to_pandas()
    expected = np.column_stack([table["tension span a [N]"], table["tension span b [N]"]])
    np.testing.assert_allclose(np.array(tensions), expected, rtol=1e-12, atol=0.0)


def test_communication_step_must_be_whole_engine_steps():
    from webline import LineDefinitionError

    stepper = LineStepper(idler_section(), idler_scenario())
    with pytest.raises(LineDefinitionError, match="whole multiple"):
        stepper.advance(1.5e-4)


@pytest.fixture(scope="module")
def ewl_fmu(tmp_path_factory):
    """The EWL start-up, its first 24 s (rest, the 20 s industrial ramp, the start of the hold)."""
    from webline.examples.ewl import ewl_line, ewl_startup_scenario

    line, scenario = ewl_line(), ewl_startup_scenario(duration=24.0)
    path = build_fmu(line, scenario, tmp_path_factory.mktemp("fmu") / "ewl.fmu")
    return line, scenario, path


OUTPUTS = ["span_1.tension", "span_8.tension", "idler_9.speed", "lead_10.speed", "dancer_4.angle"]
COLUMNS = ["tension span 1 [N]", "tension span 8 [N]", "speed idler 9 [m/s]", "speed lead 10 [m/s]",
           "angle dancer 4 [rad]"]


def _simulated(line, scenario, monkeypatch):
    monkeypatch.setenv("WEBLINE_KERNEL", "general")  # the generated kernel gives the same numbers; skip its compile
    table = simulate(line, scenario).to_pandas()
    return table


def test_ewl_startup_fmu_matches_simulate(ewl_fmu, monkeypatch):
    """fmpy steps the FMU at its communication step 0.01 s (100 engine steps) with the
    line speed from the scenario's profile: the FMU takes simulate's steps, so it
    matches simulate at every communication point to rounding (1e-9 of each output's
    range)."""
    line, scenario, path = ewl_fmu
    table = _simulated(line, scenario, monkeypatch)
    run = fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=scenario.duration, step_size=0.01,
                            output=OUTPUTS, fmi_type="CoSimulation")
    assert np.allclose(run["time"], table["time [s]"].to_numpy(), atol=1e-9)
    for name, column in zip(OUTPUTS, COLUMNS):
        expected = table[column].to_numpy()
        span = np.ptp(expected) + 1e-12
        assert np.abs(run[name] - expected).max() <= 1e-9 * span, name


def test_ewl_fmu_following_a_line_speed_input_matches_to_the_hold_error(ewl_fmu, monkeypatch):
    """With follow_profile false the line speed is fmpy's input, sampled at the
    communication points and extrapolated linearly over each step (first-order hold):
    exact on the ramp's straight part, off by at most jerk h^2 = 0.056 m/s^3 (0.01 s)^2
    = 6e-6 m/s in speed inside its rounded corners. The speeds agree to 1e-5 m/s and
    the tensions to 0.1 % of their range (measured: docs/fmu.md)."""
    line, scenario, path = ewl_fmu
    table = _simulated(line, scenario, monkeypatch)
    times = np.arange(0.0, scenario.duration + 0.005, 0.01)
    signal = np.array(list(zip(times, scenario.profile(times))), dtype=[("time", float), ("line_speed_command", float)])
    run = fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=scenario.duration, step_size=0.01,
                            start_values={"follow_profile": False}, input=signal, output=OUTPUTS,
                            fmi_type="CoSimulation")
    for name, column in zip(OUTPUTS, COLUMNS):
        expected = table[column].to_numpy()
        difference = np.abs(run[name] - expected).max()
        if "speed" in name:
            assert difference < 1e-5, name
        elif "tension" in name:
            assert difference < 1e-3 * np.ptp(expected), name


def test_fmu_declares_the_inputs_outputs_and_parameters(ewl_fmu):
    line, scenario, path = ewl_fmu
    description = fmpy.read_model_description(str(path))
    causality = {v.name: v.causality for v in description.modelVariables}
    assert description.fmiVersion == "2.0" and description.coSimulation is not None
    for name in ("lead_10.speed_ratio", "unwind_1.speed_ratio", "idler_9.disturbance_torque", "line_speed_command"):
        assert causality[name] == "input", name
    for name in ("span_8.tension", "idler_9.speed", "dancer_4.angle", "idler_9.slip_mode"):
        assert causality[name] == "output", name
    for name in ("web.modulus", "span_8.length", "idler_9.inertia", "lead_10.control.kp", "scenario.exit_tension"):
        assert causality[name] == "parameter", name
