"""The nip in the event-located adaptive integrator (webline.adaptive, physics-notes 10).

The adaptive driver locates the nip's switches on the cone widened by its grip,
``(t_in - G_s) / e^{mu_s theta} <= t_out <= e^{mu_s theta} t_in + G_s`` (G_s = g mu_s N), and
in slip holds ``t_out = k t_in + G_k`` (tension rising) through the kernel's own flux
solve, with the dN/dt term of a force profile. Checked here against the capacity formula
(on an adhesion run, which has no slip modes at all, stopped at the located onset), and
against the fixed-step engine, whose switch placement is first order in dt, as dt -> 0.

The line is tests/test_nip.py's two-zone line: roller C draws 1 % faster than the speed-set
nip, span b's tension rises until it slips (+1) at N = 200 N; from 0.3 s the nip force rises
at 1100 N/s, which raises the kinetic hold 2 mu_k N faster than the draw builds span b, so
the web through the nip slows to the nip's speed and re-sticks (at 0.3296 s, inside the
ramp, not at its corner: the slip velocity drops there by 6.3e-6 m/s per N/s of the rate's
jump, 7e-3 of the 7.4e-3 m/s it had, and crosses zero 30 ms later).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_roller
from test_nip import LENGTH, MU_K, T0, THETA, capacity, ideal, nip, scenario, zone_line
from webline import IdealSpeed, Line, Span, simulate
from webline.solvers import Adaptive

#: N(t) [s, N]: 200 N, then a rise at 1100 N/s from 0.3 s.
FORCE_PROFILE = ((0.0, 200.0), (0.3, 200.0), (0.6, 530.0))
#: dN/dt's jump at the ramp's corner [N/s].
RATE_JUMP = (FORCE_PROFILE[2][1] - FORCE_PROFILE[1][1]) / (FORCE_PROFILE[2][0] - FORCE_PROFILE[1][0])
DURATION = 0.6
#: Tight enough that the adaptive run is the reference the fixed-step runs converge to:
#: its tension errors are of order rtol * 100 N per step, 1e-8 N, four orders below the
#: fixed-step differences measured here (1e-3 N at dt = 2.5e-5 s).
ADAPTIVE = Adaptive(rtol=1e-10, atol=1e-9, event_tolerance=1e-10, max_step=1e-3)
FIXED_STEPS = (1e-4, 5e-5, 2.5e-5)


def tightening_nip_run(solver=None, *, dt=1e-4, duration=DURATION, slip_model="stick_slip"):
    run = scenario(ideal(1.0, 1.01), duration=duration, dt=dt, output_interval=1e-3, slip_model=slip_model)
    line = zone_line(nip(None, nip_force_points=FORCE_PROFILE))
    return simulate(line, run, solver) if solver is not None else simulate(line, run)


def held_residual(result):
    """t_b - (e^{mu_k theta} t_a + 2 mu_k N(t)): the kinetic hold of a nip slipping +1."""
    force = np.interp(result.time, *zip(*FORCE_PROFILE))
    return result.tension("span b") - (math.exp(MU_K * THETA) * result.tension("span a") + 2 * MU_K * force)


@pytest.fixture(scope="module")
def adaptive_run():
    return tightening_nip_run(ADAPTIVE)


@pytest.fixture(scope="module")
def fixed_runs():
    return {dt: tightening_nip_run(dt=dt) for dt in FIXED_STEPS}


def test_the_adaptive_nip_slips_and_re_sticks_inside_the_force_ramp(adaptive_run):
    events = adaptive_run.slip_events()
    assert [(e["roller"], e["from"], e["to"]) for e in events] == [("nip", 0, 1), ("nip", 1, 0)]
    onset, restick = events[0]["time [s]"], events[1]["time [s]"]
    assert onset < FORCE_PROFILE[1][0] < restick - 0.01  # re-sticks well inside the ramp, not at its corner
    slipping = adaptive_run.slip_mode("nip") == 1
    assert slipping.sum() > 100
    assert np.all(adaptive_run.slip_velocity("nip")[slipping] > 0.0)  # the web runs ahead of the nip


def test_the_adaptive_slip_onset_is_the_capacity_formula(adaptive_run):
    """The adhesion run (no slip modes) stopped at the located onset: there the tension
    difference is the capacity g mu_s N + t_a (e^{mu_s theta} - 1) (slack side upstream).
    Bound: the bracket (event_tolerance 1e-10 s times the excess's rate, 490 N/s: 5e-8 N)
    plus the two runs' different step sequences, each step's error of order rtol times
    the ~100 N tensions (1e-8 N) over ~200 steps: 2e-6 N in all (measured 1.6e-8 N). A
    fixed step of 1e-4 s places it to one step's change, 0.05 N."""
    onset = adaptive_run.slip_events()[0]["time [s]"]
    held = tightening_nip_run(ADAPTIVE, duration=onset, slip_model="none")
    assert held.time[-1] == onset and held.slip_events() == []
    t_a, t_b = held.tension("span a"), held.tension("span b")
    excess = (t_b - t_a) - capacity(200.0, t_a)
    assert abs(excess[-1]) <= 2e-6
    assert np.all(excess[:-1] < 0.0)  # held below the capacity until then
    rate = (excess[-1] - excess[-2]) / (held.time[-1] - held.time[-2])
    assert rate > 100.0  # a clean crossing: 2e-6 N is < 2e-8 s of it


def test_the_adaptive_nip_holds_the_kinetic_tension_while_it_slips(adaptive_run):
    """t_b = e^{mu_k theta} t_a + 2 mu_k N(t) at every slipping sample, through the force's
    rise (its offset moving at 2 mu_k dN/dt, carried by the flux solve): the flux is
    algebraic, so the hold drifts only by the integration error, rtol * 100 N per step;
    1e-7 N bounds ten steps of it (measured 1e-12 N)."""
    slipping = adaptive_run.slip_mode("nip") == 1
    assert np.max(np.abs(held_residual(adaptive_run)[slipping])) < 1e-7


def test_fixed_step_runs_converge_to_the_adaptive_nip_run(adaptive_run, fixed_runs):
    """As dt -> 0 the fixed-step engine's runs approach the adaptive one:

    - each switch (onset, re-stick) lies within one step of the located time: the fixed
      engine decides modes at step starts, so it takes a switch at the first step start
      past it (measured: up to 0.49 dt);
    - the slip velocity and span b's tension differ by a first-order amount (the switch
      placed within a step): halving dt at least roughly halves the difference (ratio
      <= 0.6, measured 0.50), down to 1e-7 m/s (of 7.4e-3) and 2e-3 N at 2.5e-5 s;
    - both hold t_b = k t_a + G_k while slipping. The fixed kernel to 1e-6 N (as
      tests/test_nip.py finds) plus what it loses at the ramp's corner: a step starting a
      rounding error before 0.3 s takes its first RK4 stage (weight 1/6) at the old dN/dt,
      so the offset misses 2 mu_k (1100 N/s) dt / 6 (9.2e-3 N at 1e-4 s), which the flux,
      holding the offset's rate and not its level, keeps: first order in dt, gone as
      dt -> 0 (the adaptive run restarts at the corner: tested above to 1e-7 N)."""
    located = [e["time [s]"] for e in adaptive_run.slip_events()]
    velocity_errors, tension_errors = [], []
    for dt, run in fixed_runs.items():
        times = [e["time [s]"] for e in run.slip_events()]
        assert len(times) == 2
        for fixed_time, adaptive_time in zip(times, located):
            assert abs(fixed_time - adaptive_time) <= dt
        assert np.array_equal(run.slip_mode("nip"), adaptive_run.slip_mode("nip"))  # same samples slip
        slipping = run.slip_mode("nip") == 1
        velocity_errors.append(np.max(np.abs(run.slip_velocity("nip") - adaptive_run.slip_velocity("nip"))[slipping]))
        tension_errors.append(np.max(np.abs(run.tension("span b") - adaptive_run.tension("span b"))))
        corner_miss = 2 * MU_K * RATE_JUMP * dt / 6
        assert np.max(np.abs(held_residual(run)[slipping])) < 1e-6 + corner_miss * (1 + 1e-6)
    for errors in (velocity_errors, tension_errors):
        assert all(finer <= 0.6 * coarser for coarser, finer in zip(errors, errors[1:])), errors
    assert velocity_errors[-1] < 1e-7 and tension_errors[-1] < 2e-3


def test_the_adaptive_nip_slips_backwards_at_the_capacity_of_its_downstream_slack_side():
    """Roller C 1 % slower, N = 20 N: span b slackens until t_a - t_b reaches g mu_s N
    + t_b (e^{mu_s theta} - 1) (slack side downstream), and the web slips through slower
    than the nip (-1). The adhesion run stopped at the located onset is on that capacity
    (bound as above: 2e-6 N); with t_a in the capstan term it would be 2.8 N higher."""
    force = 20.0
    line = zone_line(nip(force))
    located = simulate(line, scenario(ideal(1.0, 0.99), duration=0.08, output_interval=1e-3), ADAPTIVE)
    events = located.slip_events()
    assert events and events[0]["roller"] == "nip" and events[0]["to"] == -1
    onset = events[0]["time [s]"]
    held = simulate(line, scenario(ideal(1.0, 0.99), duration=onset, output_interval=1e-3, slip_model="none"),
                    ADAPTIVE)
    t_a, t_b = held.tension("span a")[-1], held.tension("span b")[-1]
    assert abs((t_a - t_b) - capacity(force, t_b)) <= 2e-6
    assert abs((t_a - t_b) - capacity(force, t_a)) > 1.0
    # in slip the flux holds t_a = e^{mu_k theta} t_b + 2 mu_k N (slack side downstream)
    slipping = located.slip_mode("nip") == -1
    assert slipping.sum() > 10
    residual = located.tension("span a") - (math.exp(MU_K * THETA) * located.tension("span b") + 2 * MU_K * force)
    assert np.max(np.abs(residual[slipping])) < 1e-7


def test_the_adaptive_nip_ending_the_section_slips_against_the_exit_tension():
    """The nip as the section's last roller, 1 % faster than roller A, the exit tension T0
    beyond it: slip (-1) where t_a - T0 reaches 2 mu_s N + T0 (e^{mu_s theta} - 1) (the
    adhesion run stopped at the located onset; bound as above, 2e-6 N), then span a holds
    t_a = e^{mu_k theta} T0 + 2 mu_k N for good: the projection on entry puts it there
    against the boundary's fixed tension (kernel/switching.py), and the flux keeps it
    (1e-9 relative, as tests/test_nip.py's fixed-step run)."""
    force = 20.0
    line = Line(web=WEB, elements=[ideal_roller("roller A"), Span(name="span a", length=LENGTH), nip(force)])
    control = {"roller A": IdealSpeed(), "nip": IdealSpeed(speed_ratio=1.01)}
    result = simulate(line, scenario(control, duration=1.0, output_interval=1e-3), ADAPTIVE)
    events = result.slip_events()
    assert len(events) == 1 and events[0]["roller"] == "nip" and events[0]["to"] == -1
    held = simulate(line, scenario(control, duration=events[0]["time [s]"], output_interval=1e-3,
                                   slip_model="none"), ADAPTIVE)
    assert abs((held.tension("span a")[-1] - T0) - capacity(force, T0)) <= 2e-6
    assert result.tension("span a")[-1] == pytest.approx(math.exp(MU_K * THETA) * T0 + 2 * MU_K * force, rel=1e-9)
