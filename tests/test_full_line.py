"""The full-line example (examples/full-line, docs/whole-lines.md): its three scenarios run
to the end with the web taut and the web inventory exact, each zone's steady tension is
what sets it (closed forms), and a sweep varies its parameters by name.

The runs take the default step (half the stability limit, 5 ms): 7,000 - 10,000 steps
each, seconds with a compiled general kernel (shared with the rest of the suite)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from webline import simulate
from webline.files import load_scenario

FULL_LINE = Path(__file__).resolve().parents[1] / "examples" / "full-line"
SCENARIOS = ("startup", "splice-step", "estop")
LBF = 4.4482216152605


@pytest.fixture(scope="module")
def runs():
    """Each scenario's line and result, run once for the module."""
    done = {}
    for name in SCENARIOS:
        line, scenario = load_scenario(FULL_LINE / f"{name}.toml")
        done[name] = (line, simulate(line, scenario))
    return done


def stored_web(line, result) -> np.ndarray:
    """Unstretched web held in the spans, sum of L_k (1 - t_k / EA_k) [m] (physics-notes 7)."""
    return sum(result.span_length(s.name) * (1 - result.tension(s.name) / line.span_EA(s)) for s in line.spans)


@pytest.mark.parametrize("name", SCENARIOS)
def test_each_scenario_runs_to_the_end_with_the_web_taut(runs, name):
    """Exit OK: the run finishes its whole duration; tension never negative in any span (the
    e-stop included: 400 FPM to rest in 0.3 s)."""
    line, result = runs[name]
    assert result.statistics.status == "finished", result.statistics.message
    assert result.time[-1] == pytest.approx(load_scenario(FULL_LINE / f"{name}.toml")[1].duration)
    lowest = min(float(result.tension(s.name).min()) for s in line.spans)
    assert lowest > 0.0


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_web_inventory_is_exact(runs, name):
    """Physics-notes 7: the unstretched web in the spans changes by the web paid out at the
    unwind minus the web wound on at the rewind, through the dancer's moving spans and the
    e-stop's slipping nip roller. Each side is integrated by the same RK4 steps; the residual
    is the round-off of quadratures plus the integration error of a nonlinear invariant (the
    dancer's sin(gamma)): below 1e-10 of the web paid out, as for the EWL (tests/test_core_engine.py)."""
    line, result = runs[name]
    paid = result.state("unwind 1", "web paid out")
    taken = result.state("rewind 13", "web taken up")
    stored = stored_web(line, result)
    assert paid[-1] > 30.0  # the line did run: tens of metres of web
    assert np.ptp(stored) > 1e-4  # and the spans' store did change: the check is not trivially met
    assert np.max(np.abs((stored - stored[0]) - (paid - taken))) < 1e-10 * paid[-1]


def test_the_estop_slips_the_nip_stand_in_and_restores_stick(runs):
    """The inventory check above passes through slip: the e-stop slips nip 10 (70 deg of wrap)
    and it sticks again at rest."""
    _, result = runs["estop"]
    events = [e for e in result.slip_events() if e["roller"] == "nip 10"]
    assert events and events[-1]["to"] == 0
    assert np.all(result.slip_mode("nip 10")[result.time > 31.0] == 0)


def test_steady_zone_tensions_are_what_sets_each_zone(runs):
    """At the end of the start-up's 24 s hold at 400 FPM, each zone's tension has its closed form:

    - zone 1: the dancer at rest holds arm_in t_in + arm_out t_out = f_q (paper {8} at gamma = 0),
      f_q loaded for 20 lbf;
    - everywhere: one unstretched web flux, v_{k+1} (1 - t_k/EA) the same for every span
      (physics-notes 7, steady state);
    - zone 3: the steady draw, 1 - t_9/EA = (1 - t_5/EA) / 1.0006, the nip's speed ratio over
      pull 6's (physics-notes 7 applied across the zone);
    - zone 4: the rewind's torque balance, J(R) domega/dt = T R - t_12 R - B omega with
      domega/dt = -omega^2 h / (2 pi R) at constant surface speed (physics-notes 2).

    Tolerances: the speed loops settle a draw in a time of the order of a second
    (startup.toml's estimate), and the 24 s hold leaves their speed ratios within about 1e-6
    of their references, which moves a zone tension by EA x 1e-6 = 0.037 N: 2e-6 relative in
    flux, 0.08 N in t_9.
    The dancer and the rewind balance are algebraic once the transients decay: 1e-5."""
    line, result = runs["startup"]
    ea = line.web.EA
    final = {s.name: float(result.tension(s.name)[-1]) for s in line.spans}
    dancer = line.element("dancer 3")
    held = (dancer.moment_arm_in * final["span 2"] + dancer.moment_arm_out * final["span 3"]) / (
        dancer.moment_arm_in + dancer.moment_arm_out)
    assert held == pytest.approx(20 * LBF, rel=1e-5)
    rollers = line.rollers
    flux = [float(result.speed(rollers[k + 1].name)[-1]) * (1 - final[s.name] / ea) for k, s in enumerate(line.spans)]
    assert (max(flux) - min(flux)) / np.mean(flux) < 2e-6
    assert final["span 9"] == pytest.approx(ea * (1 - (1 - final["span 5"] / ea) / 1.0006), abs=0.08)
    assert final["span 9"] > 24.9 * LBF  # the draw was chosen for 25 lbf at the nip
    rewind = line.element("rewind 13")
    radius = float(result.radius("rewind 13")[-1])
    omega = float(result.speed("rewind 13")[-1]) / radius
    inertia = rewind.core_inertia + rewind.motor.reflected_inertia + math.pi / 2 * line.web.density * \
        line.web.width * (radius**4 - rewind.core_radius**4)  # physics-notes 2
    viscous = rewind.bearing.viscous + rewind.motor.damping
    domega = -omega**2 * line.web.thickness / (2 * math.pi * radius)
    expected = 16 * LBF - viscous * omega / radius - inertia * domega / radius
    assert final["span 12"] == pytest.approx(expected, rel=1e-5)


def test_zones_isolate_the_splice(runs):
    """The unwind's splice pulse (30 s) moves zone 1's tension by pounds; the S-wrap's speed-held
    rolls pass a fraction of it to the process zone: zone 3's largest excursion in the 4 s after
    the splice is below a third of zone 1's (a speed-held roller isolates only as far as its speed
    loop holds: it is no nip)."""
    _, result = runs["splice-step"]
    window = (result.time > 29.9) & (result.time < 34.0)
    before = np.searchsorted(result.time, 29.9)

    def excursion(span):
        tension = result.tension(span)
        return float(np.max(np.abs(tension[window] - tension[before])))

    assert excursion("span 1") > 2 * LBF
    assert excursion("span 9") < excursion("span 1") / 3


def test_a_sweep_varies_full_line_parameters_by_name(tmp_path):
    """docs/sweeps.md's parameter paths reach any element's controller by the element's name:
    the nip's draw ("nip 10.control.speed_ratio") and the rewind's tension
    ("rewind 13.control.tension"), zipped. Each scenario's zone 3 takes its own steady draw
    (closed form above; 0.08 N for the speed loops' settling) and zone 4 rises with the rewind's
    tension by the step given (the drag terms are the same to 1e-3 N at the same speed: 0.05 N)."""
    from webline.sweep import InlineExecutor, load_results, read_sweep, run_sweep

    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'''
name = "full line draw and rewind tension"
scenario = "{(FULL_LINE / "startup.toml").as_posix()}"
combine = "zip"

[[parameter]]
name = "nip 10.control.speed_ratio"
values = [1.0004, 1.0008]          # assumed: draws for about 23.4 and 26.7 lbf at the nip

[[parameter]]
name = "rewind 13.control.tension"
values = ["14 lbf", "18 lbf"]      # assumed: a 4 lbf spread of the winding tension

[keep]
figures = ["final_tension"]
spans = ["span 5", "span 9", "span 12"]
''')
    plan = read_sweep(sweep)
    run_sweep(plan, tmp_path / "out", executor=InlineExecutor(1))
    table = load_results(tmp_path / "out")
    assert list(table["status"]) == ["finished", "finished"]
    line = plan.build(0)[0]
    ea = line.web.EA
    rows = table.to_dict("records")
    for row, ratio in zip(rows, (1.0004, 1.0008)):
        assert row["nip 10.control.speed_ratio [-]"] == ratio, sorted(row)
        t5, t9 = row["final tension span 5 [N]"], row["final tension span 9 [N]"]
        assert t9 == pytest.approx(ea * (1 - (1 - t5 / ea) / ratio), abs=0.08)
    step = rows[1]["final tension span 12 [N]"] - rows[0]["final tension span 12 [N]"]
    assert step == pytest.approx(4 * LBF, abs=0.05)


@pytest.mark.slow  # the kernel generated for this topology compiles for minutes on a cold cache
def test_the_generated_kernel_runs_the_full_line_bit_for_bit(monkeypatch):
    """The full line is a topology no other test has (driven rollers inside the line, two wound
    rolls, a load-cell idler): the kernel generated for it (which long runs and the benchmark
    use) gives the general kernel's numbers bit for bit, through the e-stop's slip of nip 10
    (the generated kernel's slow path) (tests/test_specialised_kernel.py's comparison)."""
    from test_specialised_kernel import assert_identical, both

    from webline.compile import compile_line
    from webline.kernel.specialise import specialisable

    line, scenario = load_scenario(FULL_LINE / "estop.toml")
    compiled = compile_line(line, scenario)
    ri, _, si, _, gp, _, _, di, _ = compiled.kernel_args()
    assert specialisable(ri, si, gp, di, compiled.y0.size)  # else both runs were the general kernel's
    general, specialised = both(monkeypatch, line, scenario)
    assert any(e["roller"] == "nip 10" for e in general.slip_events())
    assert_identical(general, specialised)
