"""The full-line example (examples/full-line, docs/whole-lines.md): its three scenarios run
to the end with the web taut and the web inventory exact, each zone's tension is what sets
it (closed forms: the dancer's loading, the load-cell loop's set point, the nip's draw, the
rewind's taper T(R)), `webline audit` reads them, and a sweep varies their set points by name.

The runs take the default step (half the stability limit, 5 ms): 6,800 - 10,000 steps
each, seconds with a compiled general kernel (shared with the rest of the suite)."""

from __future__ import annotations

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
    """Unstretched web held in the spans, sum of L_k (1 - t_k / EA_k) + S_k [m] (physics-notes 7; a
    slack span holds its length and its slack S_k, physics-notes 10)."""
    return sum(result.span_length(s.name) * (1 - result.tension(s.name) / line.span_EA(s))
               + result.slack_length(s.name) for s in line.spans)


@pytest.mark.parametrize("name", SCENARIOS)
def test_each_scenario_runs_to_the_end_with_the_web_taut(runs, name):
    """Exit OK: the run finishes its whole duration; tension never negative in any span (the
    e-stop included: 400 FPM to rest in 0.02 s, its slack zone at zero tension). Only the e-stop
    lists slack events."""
    line, result = runs[name]
    assert result.statistics.status == "finished", result.statistics.message
    assert result.time[-1] == pytest.approx(load_scenario(FULL_LINE / f"{name}.toml")[1].duration)
    lowest = min(float(result.tension(s.name).min()) for s in line.spans)
    assert lowest >= 0.0
    assert (len(result.slack_events()) > 0) == (name == "estop")
    if name != "estop":
        assert lowest > 0.0


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_web_inventory_is_exact(runs, name):
    """Physics-notes 7: the unstretched web in the spans changes by the web paid out at the
    unwind minus the web wound on at the rewind, through the dancer's moving spans and the
    e-stop's slipping rollers and slack spans. Each side is integrated by the same RK4 steps; the residual
    is the round-off of quadratures plus the integration error of a nonlinear invariant (the
    dancer's sin(gamma)): below 1e-10 of the web paid out, as for the EWL (tests/test_core_engine.py)."""
    line, result = runs[name]
    paid = result.state("unwind 1", "web paid out")
    taken = result.state("rewind 13", "web taken up")
    stored = stored_web(line, result)
    assert paid[-1] > 30.0  # the line did run: tens of metres of web
    assert np.ptp(stored) > 1e-4  # and the spans' store did change: the check is not trivially met
    assert np.max(np.abs((stored - stored[0]) - (paid - taken))) < 1e-10 * paid[-1]


def test_the_estop_sends_zone_4_slack_and_runs_on(runs):
    """The 0.02 s stop (nearly a step of the reference) puts every speed-held drive at its 30 A
    current limit; the rewind, braked with the profile by its inertia compensation, stops faster
    than the nip can: the rewind's zone (spans 10 - 12) goes slack and taut again, twice, and the
    run goes on to its end. Each listed slack interval is one where the span carries no tension and
    holds slack (sampled inside it), ends taut well before the run's end, and the web inventory
    above passes through it. The rollers that slipped stick again at rest."""
    line, result = runs["estop"]
    for drive in ("unwind 1", "pull 5", "pull 6", "nip 10"):
        assert np.max(np.abs(result.current(drive))) == pytest.approx(30.0, rel=1e-12)  # the clip at current_limit
    events = result.slack_events()
    assert {e["span"] for e in events} == {"span 10", "span 11", "span 12"}
    for event in events:
        assert 30.0 < event["slack at [s]"] < event["taut at [s]"] < 31.0
        inside = (result.time > event["slack at [s]"]) & (result.time < event["taut at [s]"])
        if inside.any():
            assert np.all(result.tension(event["span"])[inside] == 0.0)
            assert np.all(result.slack_length(event["span"])[inside] > 0.0)
    assert max(e["max slack [m]"] for e in events) > 1e-3  # millimetres of slack, not round-off
    slipped = {e["roller"] for e in result.slip_events()}
    assert {"pull 5", "pull 6", "nip 10", "idler 12"} <= slipped
    at_rest = result.time > 31.0
    assert all(np.all(result.slip_mode(name)[at_rest] == 0) for name in slipped)


def taper(line, scenario, result) -> np.ndarray:
    """The rewind's taper set point T(R) = T0 (1 - k (1 - R_core / R)) at the true radius [N]
    (physics-notes 10), an independent evaluation of the law the file states."""
    control = scenario.control["rewind 13"]
    core = line.element("rewind 13").core_radius
    return control.tension * (1 - control.taper * (1 - core / result.radius("rewind 13")))


def test_steady_zone_tensions_are_what_sets_each_zone(runs):
    """At the end of the start-up's 24 s hold at 400 FPM, each zone's tension has its closed form:

    - zone 1: the dancer at rest holds arm_in t_in + arm_out t_out = f_q (paper {8} at gamma = 0),
      f_q loaded for 20 lbf; algebraic once the transients decay: 1e-5;
    - everywhere: one unstretched web flux, v_{k+1} (1 - t_k/EA) the same for every span
      (physics-notes 7, steady state), which is zone 3's draw over pull 6 and zone 4's over the
      nip; zone 4's spans, whose tension falls with the taper, store web at L/EA |dt/dt|, which is
      added back: 2e-6 relative (the speed loops' settling, startup.toml's estimate);
    - zone 3: load cell 8's reading is the loop's 25 lbf set point, held by the integral of the
      tension error. A steadily drifting need of trim r leaves an error r / ki_tension; the need
      drifts with the unwind's shrinking roll by well under 2e-6 m/s per second: 0.02 N.
    """
    line, result = runs["startup"]
    ea = line.web.EA
    final = {s.name: float(result.tension(s.name)[-1]) for s in line.spans}
    dancer = line.element("dancer 3")
    held = (dancer.moment_arm_in * final["span 2"] + dancer.moment_arm_out * final["span 3"]) / (
        dancer.moment_arm_in + dancer.moment_arm_out)
    assert held == pytest.approx(20 * LBF, rel=1e-5)
    rollers = line.rollers
    last_second = np.searchsorted(result.time, result.time[-1] - 1.0)
    flux, stored_rate = [], 0.0
    for k, s in enumerate(line.spans):
        # zone 4's tension falls with the taper, so its spans store web at L/EA |dt/dt| (physics-notes 7):
        # the flux out of each is the flux in less that; added back, every span carries the same flux
        tension = result.tension(s.name)
        rate = (tension[-1] - tension[last_second]) / (result.time[-1] - result.time[last_second])
        stored_rate += -float(result.span_length(s.name)[-1]) / ea * rate
        flux.append(float(result.speed(rollers[k + 1].name)[-1]) * (1 - final[s.name] / ea) + stored_rate)
    assert (max(flux) - min(flux)) / np.mean(flux) < 2e-6
    reading = result.columns()["load cell reading load cell 8 [N]"]
    assert reading[-1] == pytest.approx(25 * LBF, abs=0.02)
    # the cell on the wrap bisector reads the mean of its two spans (docs/file-formats.md)
    assert reading[-1] == pytest.approx(0.5 * (final["span 7"] + final["span 8"]), abs=1e-3)


def test_the_rewind_holds_its_taper_while_the_roll_grows(runs):
    """Zone 4: the winder's indirect torque T(R) R from the computed diameter, with inertia and
    friction compensation, holds the last span at the taper T(R) within 1 % (issue 15) through
    the ramp and the hold, while the roll grows; the taper's own fall over the run is larger
    than that, so a constant tension would not pass."""
    line, scenario = load_scenario(FULL_LINE / "startup.toml")
    _, result = runs["startup"]
    running = result.time > 2.0  # the drive's computed diameter is held below 0.05 m/s (the profile's first second)
    wanted = taper(line, scenario, result)[running]
    wound = result.tension("span 12")[running]
    assert result.radius("rewind 13")[-1] > 1.15 * result.radius("rewind 13")[0]  # 2 in to 2.39 in
    assert np.max(np.abs(wound / wanted - 1)) < 0.01
    assert wanted[0] / wanted[-1] - 1 > 0.02


def test_zones_isolate_the_splice_and_the_set_point_step(runs):
    """The unwind's splice pulse (30 s) moves zone 1's tension by pounds; the S-wrap's speed-held
    rolls pass a fraction of it to the process zone: zone 3's largest excursion in the 4 s after
    the splice is below a third of zone 1's (a speed-held roller isolates only as far as its speed
    loop holds). Load cell 8's +3 lbf set-point step (38 s) is reached in the 12 s after it (the
    loop's slowest mode, near its 0.67 rad/s integral corner, has decayed e^-8; 0.05 N), and the nip
    keeps it out of zone 4: the rewind's span stays within 1 % of its taper T(R) through it."""
    _, result = runs["splice-step"]
    window = (result.time > 29.9) & (result.time < 34.0)
    before = np.searchsorted(result.time, 29.9)

    def excursion(span, window, before):
        tension = result.tension(span)
        return float(np.max(np.abs(tension[window] - tension[before])))

    assert excursion("span 1", window, before) > 2 * LBF
    assert excursion("span 9", window, before) < excursion("span 1", window, before) / 3
    reading = result.columns()["load cell reading load cell 8 [N]"]
    assert reading[-1] == pytest.approx(28 * LBF, abs=0.05)
    line, scenario = load_scenario(FULL_LINE / "splice-step.toml")
    after = result.time > 37.9
    held = result.tension("span 12")[after] / taper(line, scenario, result)[after] - 1
    assert np.max(np.abs(held)) < 0.01  # the step passed on would be 3 lbf in 16: 19 %


def test_webline_audit_reads_each_scenario_and_the_nips_grip():
    """`webline audit` runs on each scenario; it gives nip 10 the grip of two rolls turning
    together, (mu1 + mu2) N = (0.24 + 0.5) x 40 lbf (physics-notes 10)."""
    import json

    from typer.testing import CliRunner

    from webline.cli import app

    for name in SCENARIOS:
        done = CliRunner().invoke(app, ["audit", str(FULL_LINE / f"{name}.toml"), "--json"], catch_exceptions=False)
        assert done.exit_code == 0, done.output
        nip = next(r for r in json.loads(done.stdout)["points"][0]["rollers"] if r["name"] == "nip 10")
        assert nip["nip_grip"] == pytest.approx((0.24 + 0.5) * 40 * LBF, rel=1e-12)


def test_a_sweep_varies_full_line_set_points_by_name(tmp_path):
    """docs/sweeps.md's parameter paths reach any element's controller by the element's name:
    load cell 8's set point ("nip 10.control.setpoint") and the rewind's T0 ("rewind 13.control
    .tension"), zipped. Each run's load cell reads its own set point (0.02 N, as above); the
    rewind's span scales with T0 (the same radius and speeds in both: the ratio of the two
    T(R) is T0's, to the 1e-3 the compensations' absolute terms allow)."""
    from webline.sweep import InlineExecutor, load_results, read_sweep, run_sweep

    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'''
name = "full line set points"
scenario = "{(FULL_LINE / "startup.toml").as_posix()}"
combine = "zip"

[[parameter]]
name = "nip 10.control.setpoint"
values = ["22 lbf", "27 lbf"]      # assumed: a 5 lbf spread of the process tension

[[parameter]]
name = "rewind 13.control.tension"
values = ["16 lbf", "19 lbf"]      # assumed: a 3 lbf spread of the winding tension

[keep]
figures = ["final_tension"]
spans = ["span 7", "span 8", "span 12"]
''')
    plan = read_sweep(sweep)
    run_sweep(plan, tmp_path / "out", executor=InlineExecutor(1))
    table = load_results(tmp_path / "out")
    assert list(table["status"]) == ["finished", "finished"]
    rows = table.to_dict("records")
    for row, setpoint in zip(rows, (22, 27)):
        mean = 0.5 * (row["final tension span 7 [N]"] + row["final tension span 8 [N]"])
        assert mean == pytest.approx(setpoint * LBF, abs=0.02), sorted(row)
    ratio = rows[1]["final tension span 12 [N]"] / rows[0]["final tension span 12 [N]"]
    assert ratio == pytest.approx(19 / 16, rel=1e-3)


@pytest.mark.slow  # the kernel generated for this topology compiles for minutes on a cold cache
def test_the_generated_kernel_runs_the_full_line_bit_for_bit(monkeypatch):
    """The full line is a topology no other test has (driven rollers inside the line, two wound
    rolls, a load-cell idler): the kernel generated for it (which long runs and the benchmark
    use) gives the general kernel's numbers bit for bit, through the e-stop's slip of the pull
    rolls, the nip and the idlers (the generated kernel's slow path) and its slack zone, with the
    load-cell loop and the winder's taper (tests/test_specialised_kernel.py's comparison)."""
    from test_specialised_kernel import assert_identical, both

    from webline.compile import compile_line
    from webline.kernel.specialise import specialisable

    line, scenario = load_scenario(FULL_LINE / "estop.toml")
    compiled = compile_line(line, scenario)
    ri, _, si, _, gp, _, _, di, _ = compiled.kernel_args()
    # else both runs would be the general kernel's (the generator writes the nip, the load-cell
    # loop and the winder's taper: GENERATED_CONTROLS)
    assert specialisable(ri, si, gp, di, compiled.y0.size)
    general, specialised = both(monkeypatch, line, scenario)
    assert any(e["roller"] == "pull 5" for e in general.slip_events())
    assert_identical(general, specialised)
