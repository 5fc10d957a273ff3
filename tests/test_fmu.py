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


#: fmpy in a child process: pythonfmu's binary runs the FMU in the loading Python, and
#: one instance per process is what works (a second instantiation fails in pythonfmu's
#: module lookup, and the process aborts in its teardown at exit), so the child saves the
#: result and leaves with os._exit (docs/fmu.md).
_CHILD = """
import os, pickle, sys
import fmpy
arguments = pickle.load(open(sys.argv[1], "rb"))
run = fmpy.simulate_fmu(**arguments)
pickle.dump({name: run[name] for name in run.dtype.names}, open(sys.argv[2], "wb"))
sys.stdout.flush()
os._exit(0)
"""


def run_fmu(tmp_path, **arguments) -> dict:
    import pickle
    import subprocess
    import sys

    request, answer = tmp_path / "request.pickle", tmp_path / "answer.pickle"
    request.write_bytes(pickle.dumps(arguments))
    done = subprocess.run([sys.executable, "-c", _CHILD, str(request), str(answer)], capture_output=True, text=True,
                          timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    return pickle.loads(answer.read_bytes())


OUTPUTS = ["span_1.tension", "span_8.tension", "idler_9.speed", "lead_10.speed", "dancer_4.angle"]
COLUMNS = ["tension span 1 [N]", "tension span 8 [N]", "speed idler 9 [m/s]", "speed lead 10 [m/s]",
           "angle dancer 4 [rad]"]


def _simulated(line, scenario, monkeypatch):
    monkeypatch.setenv("WEBLINE_KERNEL", "general")  # the generated kernel gives the same numbers; skip its compile
    table = simulate(line, scenario).to_pandas()
    return table


def test_ewl_startup_fmu_matches_simulate(ewl_fmu, monkeypatch, tmp_path):
    """fmpy steps the FMU at its communication step 0.01 s (100 engine steps) with the
    line speed from the scenario's profile: the FMU takes simulate's steps, so it
    matches simulate at every communication point to rounding (1e-9 of each output's
    range)."""
    line, scenario, path = ewl_fmu
    table = _simulated(line, scenario, monkeypatch)
    run = run_fmu(tmp_path, filename=str(path), start_time=0.0, stop_time=scenario.duration, step_size=0.01,
                  output_interval=0.01, output=OUTPUTS, fmi_type="CoSimulation")
    np.testing.assert_allclose(run["time"], table["time [s]"].to_numpy(), rtol=0, atol=1e-9)
    for name, column in zip(OUTPUTS, COLUMNS):
        expected = table[column].to_numpy()
        span = np.ptp(expected) + 1e-12
        print(f"follow_profile: {name}: largest difference {np.abs(run[name] - expected).max():.3g} (range {span:.3g})")
        assert np.abs(run[name] - expected).max() <= 1e-9 * span, name


def test_ewl_fmu_following_a_line_speed_input_matches_to_the_hold_error(ewl_fmu, monkeypatch, tmp_path):
    """With follow_profile false the line speed is fmpy's input, sampled at the
    communication points and extrapolated linearly over each step from the last two
    samples (first-order hold). On the ramp's straight part that is exact; inside its
    rounded corners (jerk j = 0.1016 m/s^2 / 2 s = 0.0508 m/s^3) the speed is off by at
    most j h^2 (5e-6 m/s at h = 0.01 s), and the acceleration that the speed loops'
    inertia feed-forward sees lags by about h (off by j h): that torque error, first
    order in h, dominates. So every output's largest difference from simulate halves
    with h (ratio 1.6 to 2.4; measured 2.1 to 2.25, docs/fmu.md)."""
    line, scenario, path = ewl_fmu
    table = _simulated(line, scenario, monkeypatch)
    output_errors = []
    for h in (0.01, 0.005):
        times = np.arange(0.0, scenario.duration + 0.5 * h, h)
        signal = np.array(list(zip(times, scenario.profile(times))), dtype=[("time", float), ("line_speed_command", float)])
        # fmpy's communication step in co-simulation is its output_interval
        run = run_fmu(tmp_path, filename=str(path), start_time=0.0, stop_time=scenario.duration, step_size=h,
                      output_interval=h, start_values={"follow_profile": False}, input=signal, output=OUTPUTS,
                      fmi_type="CoSimulation")
        every = int(round(0.01 / h))  # simulate's samples are 0.01 s apart
        errors = {}
        for name, column in zip(OUTPUTS, COLUMNS):
            errors[name] = float(np.abs(run[name][::every] - table[column].to_numpy()).max())
            print(f"line speed input, h = {h} s: {name}: largest difference {errors[name]:.3g} "
                  f"(range {np.ptp(table[column].to_numpy()):.3g})")
        output_errors.append([errors[name] for name in OUTPUTS])
    ratios = np.array(output_errors[0]) / np.array(output_errors[1])
    print("error ratios h = 0.01 s / 0.005 s:", dict(zip(OUTPUTS, np.round(ratios, 3))))
    assert np.all((1.6 < ratios) & (ratios < 2.4)), ratios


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


def test_fmu_parameters_and_a_torque_input_act_as_in_simulate(tmp_path):
    """The FMU's parameters rebuild the line (idler inertia, span b's length) and its
    disturbance-torque input adds a torque on the idler: stepped by fmpy with the torque
    held from t = 0, the run equals simulate of the changed line with the same torque as
    a TorqueDisturbance, to 1e-12 relative (the same engine steps). (An input changed at
    a communication point acts from that step's first RK4 stage; a scheduled
    disturbance starting at the same time already acts in the last stage of the step
    before, a difference of order dt: docs/fmu.md.)"""
    import dataclasses

    line = idler_section(Bearing(coulomb=0.005, viscous=1e-5))
    scenario = dataclasses.replace(idler_scenario(output_interval=0.01), disturbances=())
    path = build_fmu(line, scenario, tmp_path / "idler.fmu")
    signal = np.array([(0.0, 0.05), (0.5, 0.05)],
                      dtype=[("time", float), ("idler.disturbance_torque", float)])
    run = run_fmu(tmp_path, filename=str(path), start_time=0.0, stop_time=0.5, output_interval=0.01,
                  start_values={"idler.inertia": 3e-3, "span_b.length": 1.2}, input=signal,
                  output=["span_a.tension", "span_b.tension", "idler.speed"], fmi_type="CoSimulation")
    changes = {"idler": {"inertia": 3e-3}, "span b": {"length": 1.2}}
    changed_line = dataclasses.replace(line, elements=[
        dataclasses.replace(e, **changes[e.name]) if e.name in changes else e for e in line.elements])
    changed = dataclasses.replace(scenario, disturbances=[TorqueDisturbance(element="idler", torque=0.05, start=0.0)])
    table = simulate(changed_line, changed).to_pandas()
    for name, column in (("span_a.tension", "tension span a [N]"), ("span_b.tension", "tension span b [N]"),
                         ("idler.speed", "speed idler [m/s]")):
        np.testing.assert_allclose(run[name], table[column].to_numpy(), rtol=1e-12, atol=1e-12, err_msg=name)
    unchanged = simulate(line, changed).to_pandas()["tension span b [N]"].to_numpy()
    assert np.abs(unchanged - table["tension span b [N]"].to_numpy()).max() > 1e-3  # the parameters matter


def test_fmu_command_writes_the_fmu(tmp_path):
    from pathlib import Path

    from typer.testing import CliRunner

    from webline.cli import app

    examples = Path(__file__).resolve().parents[1] / "examples" / "ewl"
    done = CliRunner().invoke(app, ["fmu", str(examples / "line.toml"), str(examples / "startup.toml"),
                                    "-o", str(tmp_path / "line.fmu")])
    assert done.exit_code == 0, done.output
    assert "FMI 2.0 co-simulation, 13 inputs, 29 outputs" in done.output
    assert fmpy.read_model_description(str(tmp_path / "line.fmu")).coSimulation.modelIdentifier == "WeblineLine"
