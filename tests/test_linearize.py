"""The linear model (webline.linearize) against the closed forms of physics-notes 7 and
against small-step nonlinear runs (docs/linear-models.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

control = pytest.importorskip("control", reason="python-control is the optional extra webline[tools]")

from conftest import WEB, ideal_control, ideal_roller, idler_section  # noqa: E402

from webline import Bearing, Line, Scenario, Span, SpeedProfile, TorqueDisturbance, linearize, simulate  # noqa: E402
from webline.linear import LinearModelError, operating_point  # noqa: E402

EA = WEB.modulus * WEB.width * WEB.thickness


def constant_speed(speed: float, tension: float, **settings) -> Scenario:
    """Ideal rollers A and C at ``speed``, every span (and the boundaries) at ``tension``."""
    return Scenario(profile=SpeedProfile([(0.0, speed)]), duration=settings.pop("duration", 1.0),
                    control=ideal_control(), exit_tension=tension, initial_tension=tension, **settings)


def single_span(length: float) -> Line:
    return Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=length), ideal_roller("roller C")])


def test_span_time_constant_is_length_over_speed():
    """physics-notes 7: a span between two speed-held rollers answers a speed step as a
    first-order lag of time constant L / v, with the steady-draw gain
    dt/dv_C = (EA - t) / v_C (from t = (EA (v_C - v_A) + v_A t_0) / v_C). The span
    equation is linear in its own tension and in v_C, so the central differences are
    exact but for rounding (1e-10 here): 1e-6 leaves a margin."""
    length, speed, tension = 2.0, 1.5, 50.0
    system = linearize(single_span(length), constant_speed(speed, tension), at=speed)
    assert system.state_labels == ["span a tension"]
    (pole,) = np.linalg.eigvals(system.A)
    assert -1.0 / pole.real == pytest.approx(length / speed, rel=1e-6)
    gain = control.dcgain(system["tension span a", "speed command roller C"])
    assert gain == pytest.approx((EA - tension) / speed, rel=1e-6)


def test_idler_natural_frequency_matches_the_closed_form():
    """physics-notes 7: omega_n^2 = R^2 (EA/L_a + EA/L_b) / J for an idler between two
    speed-held rollers. The closed form is the small-strain one: the model's span
    stiffness carries the strain transport factor (1 - e_a) (flux form of {5}), which
    moves omega_n by e_a / 2 = 1.3e-4 at 10 N; the v/L terms shift |lambda| by about
    (v/L)^2 / omega_n^2 = 4e-5. Both are inside 1e-3 (the issue's tolerance)."""
    radius, inertia, l_a, l_b, tension = 0.0381, 3.5e-3, 1.0, 1.5, 10.0
    line = idler_section(Bearing(), length_in=l_a, length_out=l_b, radius=radius, inertia=inertia)
    system = linearize(line, constant_speed(1.0, tension), at=1.0)
    poles = np.linalg.eigvals(system.A)
    oscillating = poles[np.abs(poles.imag) > 0]
    closed_form = radius * math.sqrt(EA * (1 / l_a + 1 / l_b) / inertia)
    assert np.abs(oscillating) == pytest.approx([closed_form] * 2, rel=1e-3)
    # with the strain factor the agreement is that of the v/L terms alone
    assert np.abs(oscillating) == pytest.approx([closed_form * math.sqrt(1 - tension / EA)] * 2, rel=1e-4)


@pytest.fixture(scope="module")
def ewl_400fpm():
    from webline.examples.ewl import FPM, ewl_line, ewl_startup_scenario

    line, scenario = ewl_line(), ewl_startup_scenario()
    return linearize(line, scenario, at=400 * FPM), operating_point(line, scenario, at=400 * FPM)


@pytest.mark.parametrize("roller", [2, 3, 4, 5, 6, 7, 8, 9])
def test_ewl_idler_frequencies_at_400_fpm(ewl_400fpm, roller):
    """The EWL at 400 FPM: each idler (and the dancer's roller) rocking on its two spans
    with its neighbours held at speed (the closed form's assumption: the rows and columns
    of its speed and its two tensions in A) has omega_n = R sqrt((1 - e_{n-1}) EA
    (1/L_{n-1} + 1/L_n) / J) (physics-notes 7 with the strain-transport factor of {5};
    e_{n-1} the strain of the span upstream at the operating point) to 1e-3 relative
    (measured at most 3e-5: the v/L terms). The small-strain form of physics-notes 7
    reads e/2 = 1.2e-3 high at the EWL's 20 lbf (also checked, to 1e-4)."""
    from webline.examples.ewl import SPAN_LENGTHS, p

    system, point = ewl_400fpm
    name = "dancer 4" if roller == 4 else f"idler {roller}"
    labels = system.state_labels
    rows = [labels.index(f"span {roller - 1} tension"), labels.index(f"{name} angular speed"),
            labels.index(f"span {roller} tension")]
    poles = np.linalg.eigvals(system.A[np.ix_(rows, rows)])
    model = float(np.abs(poles[np.abs(poles.imag) > 0]).max())
    l_in, l_out = SPAN_LENGTHS[roller - 2], SPAN_LENGTHS[roller - 1]
    small_strain = p("idler radius") * math.sqrt(EA * (1 / l_in + 1 / l_out) / p("idler inertia"))
    strain = point.value(f"span {roller - 1} tension") / EA
    assert model == pytest.approx(small_strain * math.sqrt(1 - strain), rel=1e-3)
    assert model / small_strain - 1 == pytest.approx(-strain / 2, abs=1e-4)


def test_ewl_model_has_named_signals_and_is_stable(ewl_400fpm):
    """The names the issue asks for, and a steady operating point that is one: every pole
    of the closed-loop EWL at 400 FPM in the left half plane."""
    system, point = ewl_400fpm
    assert "tension span 8" in system.output_labels and "speed idler 9" in system.output_labels
    assert "dancer angle dancer 4" in system.output_labels and "current lead 10" in system.output_labels
    assert {"speed command lead 10", "current command unwind 1", "disturbance torque idler 9"} <= set(system.input_labels)
    assert point.residual < 1e-9
    assert np.all(np.linalg.eigvals(system.A).real < 0)


def test_small_step_response_matches_the_nonlinear_run_to_first_order():
    """A torque step on the idler from the steady state at t = 0: the nonlinear run minus
    the linear model's step response is second order in the step, so doubling the step
    multiplies it by 4 (3.5 to 4.5), and it stays below 1e-3 of the response (measured
    1.3e-4 at 0.02 N m). The step acts from t = 0, the start of an engine step: a step
    starting inside the run would fall between RK4 stages and shift the response by
    about dt/6, an error first order in the step. The linear step response is exact
    (python-control's matrix exponential); the engine's RK4 error (dt 1e-4 s,
    omega_n dt = 0.016) is about 1e-9 of the response."""
    line = idler_section(Bearing())
    tension, speed = 10.0, 1.0

    def scenario(torque: float) -> Scenario:
        return constant_speed(speed, tension, duration=0.4, dt=1e-4, output_interval=1e-3,
                              disturbances=[TorqueDisturbance(element="idler", torque=torque, start=0.0)])

    system = linearize(line, scenario(0.0), at=speed)
    plant = system[["tension span a", "tension span b"], "disturbance torque idler"]
    errors, sizes = [], []
    for torque in (0.02, 0.04):
        result = simulate(line, scenario(torque))
        table = result.to_pandas()
        nonlinear = np.vstack([table[f"tension span {s} [N]"].to_numpy() - tension for s in "ab"])
        linear = torque * control.step_response(plant, result.time).outputs[:, 0, :]
        errors.append(float(np.abs(nonlinear - linear).max()))
        sizes.append(float(np.abs(linear).max()))
    assert errors[0] < 1e-3 * sizes[0]
    assert 3.5 < errors[1] / errors[0] < 4.5


def test_zero_speed_is_refused_with_the_reason():
    with pytest.raises(LinearModelError, match="stiction"):
        linearize(single_span(1.0), constant_speed(1.0, 10.0), at=0.0)


def test_linearize_command_prints_modes_and_writes_bode(tmp_path):
    """`webline linearize`: the pole table (the EWL's slowest mode, the dancer trim loop),
    the Bode PNG of the pairs asked for, and a clear error for an unknown signal."""
    from pathlib import Path

    from typer.testing import CliRunner

    from webline.cli import app

    examples = Path(__file__).resolve().parents[1] / "examples" / "ewl"
    png = tmp_path / "bode.png"
    runner = CliRunner()
    done = runner.invoke(app, ["linearize", str(examples / "line.toml"), str(examples / "startup.toml"),
                               "--at", "400 fpm", "--bode", "speed command lead 10:tension span 8", "-o", str(png)])
    assert done.exit_code == 0, done.output
    assert "24 states at 400 fpm" in done.output and "damping ratio" in done.output
    assert png.stat().st_size > 10_000
    bad = runner.invoke(app, ["linearize", str(examples / "startup.toml"), "--bode", "speed command lead 11:tension span 8"])
    assert bad.exit_code == 1
    assert "no input 'speed command lead 11'" in bad.output and "Traceback" not in bad.output
