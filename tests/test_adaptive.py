"""The event-located adaptive integrator (docs/integrators.md) against closed forms and
against the fixed-step RK4 engine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller, idler_section
from webline import (
    BandBrake, Bearing, Idler, Line, LineDefinitionError, Scenario, SimulationError, Span, SpeedProfile,
    TorqueDisturbance, simulate,
)
from webline.solvers import Adaptive
from webline import adaptive as adaptive_module
from webline import adaptive_switching
from webline.adaptive import discontinuity_times
from webline.compile import compile_line
from webline.kernel import layout as K
from webline.kernel.friction import breakaway_torque

R = 0.0381  # idler radius [m]
J = 3.5e-3  # idler inertia [kg m^2]
B = 1e-5  # idler viscous bearing [N m s/rad]
T0 = 90.0  # N
V = 2.0  # m/s
THETA = math.pi / 2
L_IN, L_OUT = 1.0, 1.2


def braked_idlers(cof=0.24, kinetic=None, n_idlers=1) -> Line:
    """Speed-set roller A -> span 0 -> idler 1 [-> span 1 -> idler 2] -> span n -> roller C."""
    elements = [ideal_roller("roller A"), Span(name="span 0", length=L_IN)]
    for n in range(1, n_idlers + 1):
        elements += [Idler(name=f"idler {n}", radius=R, inertia=J, wrap=THETA, cof=cof, kinetic_cof=kinetic,
                           bearing=Bearing(viscous=B)),
                     Span(name=f"span {n}", length=L_OUT)]
    elements.append(ideal_roller("roller C"))
    return Line(web=WEB, elements=elements)


def scenario(disturbances, duration, dt=1e-4, interval=None, model="stick_slip", profile=None, **extra):
    return Scenario(profile=profile or SpeedProfile([(0.0, V)]), duration=duration, control=ideal_control(),
                    initial_tension=T0, dt=dt, output_interval=interval or dt, disturbances=disturbances,
                    slip_model=model, **extra)


def ratio(result, n=1):
    return result.tension(f"span {n}") / result.tension(f"span {n - 1}")


def test_adhesion_agrees_with_fixed_step_rk4():
    """Without switching both integrators solve the same smooth ODE: a start-up over a
    rounded ramp (the profile's corners are restart points of the adaptive run). RK4 at
    dt = 1e-4 s is accurate to about 1e-10 here (order 4 on a 30 Hz idler mode; the
    corners only kink the jerk) and the adaptive run is held to rtol 1e-10, so speeds
    and tensions agree to 1e-8 relative, far below any modelling difference.

    (A torque window is left out on purpose: the fixed-step engine's last RK4 stage of the
    step ending at a window's start already sees the torque, a first-order error of
    dt/6 * R dM / J per edge, 3.6e-5 m/s for 0.2 N m at dt = 1e-4 s; docs/integrators.md.)"""
    line = idler_section(Bearing(viscous=2e-4))
    profile = SpeedProfile([(0.0, 0.0), (0.1, 0.0), (0.4, 3.0), (0.8, 3.0)], rounding=0.1)
    sc = Scenario(profile=profile, duration=1.0, control=ideal_control(), initial_tension=T0, dt=1e-4,
                  output_interval=1e-3)
    fixed = simulate(line, sc)
    adaptive = simulate(line, sc, Adaptive(rtol=1e-10, atol=1e-11))
    assert np.allclose(adaptive.time, fixed.time, rtol=0, atol=1e-12)
    assert np.max(np.abs(adaptive.speed("idler") - fixed.speed("idler"))) < 1e-8 * 3.0
    for span in ("span a", "span b"):
        assert np.max(np.abs(adaptive.tension(span) - fixed.tension(span))) < 1e-8 * T0
    assert adaptive.statistics.restarts >= 5  # one segment between each pair of corner ends
    assert adaptive.slip_events() == []


def capstan_crossing_time(mu, rate):
    """Closed form of the slip onset of a braked idler (torque rate * t, t >= 0) between two
    rollers at V, starting in equilibrium at T0.

    Quasi-static part, exact for the nonlinear equations: in steady adhesion the web flux
    is the same at every roller, so t_1 = T0 (the web leaves at its entry strain), the
    idler turns at v = V (EA - T0) / (EA - t_0), and R (t_1 - t_0) = M + B v / R. The
    ratio t_1 / t_0 reaches e^{mu theta} at the brake M* = R T0 (1 - e^{-mu theta}) - B v* / R.
    Dynamic part: a linear system driven by a ramp follows it with a constant delay
    Delta = -c A^-2 b / (c A^-1 b) (A, b: the equations linearised at the crossing; c the
    switching function t_1 - e^{mu theta} t_0), so the crossing is at M* / rate + Delta.
    """
    ea = WEB.EA
    k = math.exp(mu * THETA)
    t0 = T0 / k
    v = V * (ea - T0) / (ea - t0)
    brake = R * (T0 - t0) - B * v / R
    # states (t_0, t_1, v): L0 t0' = EA (v - V) + V T0 - v t0; L1 t1' = EA (V - v) + v t0 - V t1;
    # J/R v' = R (t1 - t0) - M - B v / R
    a = np.array([
        [-v / L_IN, 0.0, (ea - t0) / L_IN],
        [v / L_OUT, -V / L_OUT, (t0 - ea) / L_OUT],
        [-R * R / J, R * R / J, -B / J],
    ])
    b = np.array([0.0, 0.0, -R / J])
    c = np.array([-k, 1.0, 0.0])
    inv_b = np.linalg.solve(a, b)
    delay = -(c @ np.linalg.solve(a, inv_b)) / (c @ inv_b)
    return brake / rate + delay


@pytest.mark.parametrize("mu", [0.12, 0.24])
def test_slip_onset_located_at_the_capstan_crossing(mu):
    """A slowly rising brake (0.05 N m/s) on an idler: the adaptive run locates slip+ where
    the tension ratio reaches e^{mu theta}, at the closed-form time of
    :func:`capstan_crossing_time` (about 11.9 s and 21.7 s, of which 0.5 s is the delay).

    Tolerance 2e-5 s: the linearised delay leaves out terms second order in the small
    deviations (tension / EA, delay x ramp rate / tension); measured 2e-6 s (mu 0.12) and
    4e-9 s (mu 0.24). The event itself is located to 1e-9 s; the fixed-step engine can
    only name the 1e-4 s step it fell in."""
    rate = 0.05
    expected = capstan_crossing_time(mu, rate)
    line = braked_idlers(cof=mu)
    brake = [TorqueDisturbance(element="idler 1", torque=0.0, rate=-rate, end=expected + 0.1)]
    result = simulate(line, scenario(brake, duration=expected + 0.2, interval=0.01),
                      Adaptive(rtol=1e-10, atol=1e-11))
    onset = result.slip_events()[0]
    assert (onset["roller"], onset["from"], onset["to"]) == ("idler 1", 0, 1)
    assert onset["time [s]"] == pytest.approx(expected, abs=2e-5)
    # before the located onset the roller sticks: the ratio was inside the cone at every sample
    before = result.time < onset["time [s]"]
    assert np.all(ratio(result)[before] <= math.exp(mu * THETA))
    assert np.all(result.slip_velocity("idler 1")[before] == 0.0)


# Convergence case (benchmarks/convergence_slip.py, smaller): a continuous brake 12 t N m,
# falling back from 3 N m at 0.25 s to zero at 0.375 s; mu_s 0.24, mu_k 0.20.
PEAK_BRAKE = 3.0
CONVERGENCE_BRAKE = [TorqueDisturbance(element="idler 1", torque=0.0, rate=-12.0, start=0.0, end=0.375),
                     TorqueDisturbance(element="idler 1", torque=0.0, rate=36.0, start=0.25, end=0.375)]


def test_fixed_step_converges_to_the_adaptive_result():
    """Fixed-step RK4 with per-step switching converges to the event-located solution, at
    first order once a switch has happened (physics: a switch applied up to one step late
    leaves the idler on the wrong torque for that long).

    Steps are powers of two (2^-11 ... 2^-14 s) so the brake's kinks lie on every grid and
    the switches are the only first-order error source. Checked:
    - onset: the fixed-step engine switches at the first step start after the located
      onset: error in [0, dt] (plus the trajectory error, 1e-9 s here);
    - before the onset the speed error falls at RK4's order (slope > 3; measured 3.3 with
      a round-off floor near 4e-12 m/s);
    - after the onset the speed error is below R M_peak / J * dt (the largest wrong
      acceleration for one step), and while slipping it falls at order >= 0.8 (measured
      1.3; the constant depends on where the switch falls within its step, so no sharper
      claim holds for every dt).
    """
    line = braked_idlers(cof=0.24, kinetic=0.20)
    interval = 2.0 ** -9
    reference = simulate(line, scenario(CONVERGENCE_BRAKE, 0.75, interval=interval),
                         Adaptive(rtol=1e-11, atol=1e-12, event_tolerance=1e-12))
    onset, restick = (e["time [s]"] for e in reference.slip_events())
    t = reference.time
    before = t < onset
    slipping = (t > onset + 0.01) & (t < restick - 0.01)
    after = t > onset + 0.01
    steps = [2.0 ** -k for k in range(11, 15)]
    errors_before, errors_slipping = [], []
    for dt in steps:
        fixed = simulate(line, scenario(CONVERGENCE_BRAKE, 0.75, dt=dt, interval=interval))
        events = fixed.slip_events()
        assert [(e["from"], e["to"]) for e in events] == [(0, 1), (1, 0)]
        assert -1e-9 <= events[0]["time [s]"] - onset <= dt + 1e-9
        assert abs(events[1]["time [s]"] - restick) <= 2 * dt  # late by < dt, plus the trajectory's O(dt)
        error = np.abs(fixed.speed("idler 1") - reference.speed("idler 1"))
        errors_before.append(error[before].max())
        errors_slipping.append(error[slipping].max())
        assert error[after].max() < R * PEAK_BRAKE / J * dt
    order_before = np.polyfit(np.log(steps[:3]), np.log(errors_before[:3]), 1)[0]
    order_slipping = np.polyfit(np.log(steps), np.log(errors_slipping), 1)[0]
    assert order_before > 3.0
    assert order_slipping > 0.8


def test_restick_after_short_overload_located_to_tolerance():
    """After a 0.1 s overload the idler slips, friction spins it back to web speed and it
    re-sticks: exactly two switches (no chattering), zero slip velocity after, and the
    re-stick time does not move by more than the event tolerance (1e-6 s) plus the
    solver's own error (rtol 1e-10: below 1e-8 s) when the tolerance is tightened to
    1e-11 s."""
    line = braked_idlers(cof=0.24, kinetic=0.2)
    overload = [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.2, end=0.3)]
    sc = scenario(overload, duration=0.8, interval=1e-3)
    loose = simulate(line, sc, Adaptive(rtol=1e-10, atol=1e-11, event_tolerance=1e-6))
    tight = simulate(line, sc, Adaptive(rtol=1e-10, atol=1e-11, event_tolerance=1e-11))
    for result in (loose, tight):
        assert [(e["from"], e["to"]) for e in result.slip_events()] == [(0, 1), (1, 0)]
    t_loose, t_tight = loose.slip_events()[1]["time [s]"], tight.slip_events()[1]["time [s]"]
    # the loose run applies the onset up to 1e-6 s late too, which shifts the later re-stick
    # by the same order: 3e-6 s bounds both
    assert abs(t_loose - t_tight) <= 3e-6
    after = tight.time >= t_tight
    assert np.all(tight.slip_velocity("idler 1")[after] == 0.0)
    assert np.all(tight.slip_velocity("idler 1")[(tight.time > 0.21) & ~after] > 0.0)  # web faster: slip+
    # the fixed-step engine re-sticks in the step after (1e-4 s); the extra 2e-5 s is the
    # fixed-step trajectory's own first-order error, as in the two-roller test below
    fixed = simulate(line, sc)
    assert 0.0 <= fixed.slip_events()[1]["time [s]"] - t_tight < 1e-4 + 2e-5


def test_two_adjacent_rollers_slip_together():
    """Two neighbouring idlers braked beyond capacity slip at once (the tridiagonal flux
    solve); idler 2 soon re-sticks and idler 1 goes through a stick-slip cycle. Every
    switch of the fixed-step engine (dt = 1e-4 s) is the adaptive run's switch, in the
    same order, taken at the first step start after the located time (0 to dt late,
    plus 2e-5 s for the fixed-step trajectory's own first-order error). While both slip
    each holds its kinetic capstan ratio to the solver's accuracy (rtol 1e-10 -> 1e-8),
    and the web inventory (physics-notes 7) holds to 1e-9 m. (Measured 1e-15 m: the
    inventory is linear in the states (no dancer: the span lengths are fixed), which a Runge-Kutta step keeps exactly, and the
    projection keeps the spans' elongation; so 1e-9 m is loose on purpose and fails
    only if a switch or the flux solve breaks the balance.)"""
    mu = 0.24
    line = braked_idlers(cof=mu, n_idlers=2)
    brakes = [TorqueDisturbance(element="idler 1", torque=-1.0, start=0.05),
              TorqueDisturbance(element="idler 2", torque=-1.0, start=0.05)]
    sc = scenario(brakes, duration=0.4, interval=1e-4)
    adaptive = simulate(line, sc, Adaptive(rtol=1e-10, atol=1e-11))
    fixed = simulate(line, sc)
    located, stepped = adaptive.slip_events(), fixed.slip_events()
    assert [(e["roller"], e["from"], e["to"]) for e in located] == \
        [(e["roller"], e["from"], e["to"]) for e in stepped]
    assert len(located) >= 6
    for a, f in zip(located, stepped):
        assert -2e-5 <= f["time [s]"] - a["time [s]"] <= 1e-4 + 2e-5
    both = (adaptive.slip_mode("idler 1") == 1) & (adaptive.slip_mode("idler 2") == 1)
    assert both.sum() > 100
    k = math.exp(mu * THETA)
    for n in (1, 2):
        assert np.max(np.abs(ratio(adaptive, n)[both] / k - 1)) < 1e-8
    stored = sum(adaptive.span_length(s.name) * (1 - adaptive.tension(s.name) / WEB.EA) for s in line.spans)
    paid = adaptive.state("roller A", "web paid out")
    taken = adaptive.state("roller C", "web taken up")
    assert np.max(np.abs((stored - stored[0]) - (paid - taken))) < 1e-9


def test_stiction_breakaway_located_and_held_roller_exactly_at_rest():
    """A stopped idler (line at rest) with a Coulomb bearing (M_s 0.05 N m) under a torque
    rising at 0.1 N m/s: the spans carry no torque while it is held, so it breaks away when
    the applied torque alone reaches M_s, at exactly 0.5 s (located to 1e-9 s); before that
    it stays exactly at rest. (Afterwards the spans wind up against it and, with
    M_c < M_s, the bearing stick-slips: also located, not checked here.)"""
    line = idler_section(Bearing(coulomb=0.04, static=0.05))
    push = [TorqueDisturbance(element="idler", torque=0.0, rate=0.1)]
    sc = Scenario(profile=SpeedProfile([(0.0, 0.0)]), duration=0.6, control=ideal_control(),
                  initial_tension=T0, output_interval=1e-3, disturbances=push)
    result = simulate(line, sc, Adaptive(event_tolerance=1e-9))
    events = result.statistics.bearing_events
    # 2e-9 s: the bracket is 1e-9 s wide and the held roller's switching function is the
    # linear torque ramp (no integration error), so 2e-9 is the bracket width with a
    # margin of 2
    # held from t = 0, then freed (after that the spans wind up and the bearing stick-slips)
    assert [(i, a, b) for _, i, a, b in events[:2]] == [(1, 0, 1), (1, 1, 0)]
    assert events[1][0] == pytest.approx(0.5, abs=2e-9)
    held = result.time < 0.5
    assert np.all(result.speed("idler")[held] == 0.0)
    assert np.any(result.speed("idler")[~held] > 0.0)


@pytest.mark.parametrize("model", ["whitworth", "sfdr"])
def test_projection_models_are_refused_with_the_reason(model):
    """Whitworth and SFDR redistribute tensions by a projection after each fixed step:
    there is no switching surface to locate, so the adaptive integrator says so and names
    what it supports."""
    with pytest.raises(LineDefinitionError, match="supports \\['none', 'stick_slip'"):
        simulate(braked_idlers(), scenario([], 0.1, model=model), Adaptive())


# --- A band brake before its window (issue 10: the adaptive hang) and the stall guard ------
BRAKE_START = 10.0  # [s] the window of the issue's case


def four_idler_line(brake_on: int | None = 2) -> Line:
    """The issue's case: an open line, speed-set roller A -> 4 idlers -> roller C, a band
    brake (10 N on a quarter wrap, mu_c 0.3) on idler ``brake_on`` from 10 s, bearings
    viscous only (no Coulomb friction: before the window the brake idler has no dry
    friction at all)."""
    elements = [ideal_roller("roller A"), Span(name="span 0", length=L_IN)]
    for n in range(1, 5):
        brake = BandBrake(weight=10.0, wrap=math.pi / 2, cof=0.3, start=BRAKE_START) if n == brake_on else None
        elements += [Idler(name=f"idler {n}", radius=R, inertia=J, wrap=THETA, cof=0.24, bearing=Bearing(viscous=B),
                           band_brake=brake),
                     Span(name=f"span {n}", length=L_OUT)]
    elements.append(ideal_roller("roller C"))
    return Line(web=WEB, elements=elements)


START_UP = SpeedProfile([(0.0, 0.0), (5.0, V)])  # from rest to 2 m/s in 5 s
AT_REST = SpeedProfile([(0.0, 0.0)])
#: a short push that rocks the brake idler of a line at rest through zero speed (its
#: 30 Hz mode on the spans), many zero crossings before the window
ROCKING_PUSH = [TorqueDisturbance(element="idler 2", torque=0.05, start=0.0, end=0.02)]


@pytest.mark.parametrize("profile, push", [(START_UP, []), (AT_REST, ROCKING_PUSH)], ids=["start-up", "rocking"])
def test_band_brake_before_its_window_changes_nothing(profile, push):
    """Before its window a band brake exerts nothing, so the line must move exactly as the
    same line without it: both integrators give bit-identical states. This fails if the
    idler is held by stiction at a zero breakaway torque (the adaptive hang: its
    switching function |torque| - 0 sat on zero and fired every event_tolerance / 4,
    365,544 restarts for the first 1e-4 s), or if the fixed-step engine's zero-crossing
    clamp stops it as if braked (before the fix: 1.4e-4 m/s, 2 % of the rocking
    amplitude). Without a switch to locate, every adaptive restart is a known
    discontinuity (the push's end)."""
    sc = Scenario(profile=profile, duration=0.5, control=ideal_control(), initial_tension=T0, dt=1e-4,
                  output_interval=1e-3, disturbances=push, slip_model="stick_slip")
    braked, free = four_idler_line(), four_idler_line(brake_on=None)
    assert np.array_equal(simulate(braked, sc).states, simulate(free, sc).states)
    adaptive = simulate(braked, sc, Adaptive())
    assert np.array_equal(adaptive.states, simulate(free, sc, Adaptive()).states)
    assert adaptive.statistics.mode_switches == 0 and adaptive.statistics.bearing_events == []
    assert adaptive.statistics.restarts == len(discontinuity_times(compile_line(braked, sc), sc.duration)) + 1


@pytest.mark.slow
def test_generated_kernel_frees_the_brake_idler_before_its_window_too(monkeypatch):
    """The generated fixed-step kernel (kernel/specialise.py) carries its own copy of the
    friction-mode rule: on the rocking case it must give the general kernel's states bit
    for bit, and so the brake-free line's. (Slow: one topology compiled, 30 to 100 s.)"""
    sc = Scenario(profile=AT_REST, duration=0.5, control=ideal_control(), initial_tension=T0, dt=1e-4,
                  output_interval=1e-3, disturbances=ROCKING_PUSH, slip_model="stick_slip")
    general = simulate(four_idler_line(brake_on=None), sc).states
    monkeypatch.setenv("WEBLINE_KERNEL", "specialised")
    assert np.array_equal(simulate(four_idler_line(), sc).states, general)


def test_band_brake_case_of_the_issue_finishes_and_agrees_with_fixed_step():
    """The issue's case run through its window: start-up from rest, the brake hangs from
    10 s, 11 s simulated. The idler turns forward throughout and the brake's drag,
    W (e^{mu_c theta_c} - 1) = 6.0 N, is far below what its wrap transmits
    (T0 (e^{mu theta} - 1) = 41 N), so the physics has no switch at all: the run locates
    no event, and restarts only at the profile's corner and the window's start.
    Its accepted steps are within 2x of the brake-free line's run (measured 2129 against
    1911 at this tolerance: the brake adds one restart and a constant drag; the hang took
    365,544 restarts for 1e-4 s). Both integrators solve the same smooth ODE here, and
    fixed-step RK4 at 2e-4 s is ~1e-9 from the solution (a 30 Hz mode, order 4, steps on the
    corner and the window start), so the difference is the adaptive run's own error:
    rtol 1e-10 accumulated over ~2000 steps, bounded by 1e-7 relative (measured 4e-9 of
    the speed, 2e-8 of the tension; 50 times larger at rtol 1e-8, as it should be)."""
    sc = Scenario(profile=START_UP, duration=11.0, control=ideal_control(), initial_tension=T0, dt=2e-4,
                  output_interval=1e-2, slip_model="stick_slip")
    line = four_idler_line()
    adaptive = simulate(line, sc, Adaptive(rtol=1e-10, atol=1e-11))
    free = simulate(four_idler_line(brake_on=None), sc, Adaptive(rtol=1e-10, atol=1e-11))
    stats = adaptive.statistics
    assert stats.mode_switches == 0 and stats.bearing_events == [] and stats.restarts == 3
    assert stats.steps <= 2 * free.statistics.steps
    fixed = simulate(line, sc)
    for n in range(1, 5):
        assert np.max(np.abs(adaptive.speed(f"idler {n}") - fixed.speed(f"idler {n}"))) < 1e-7 * V
    for k in range(5):
        assert np.max(np.abs(adaptive.tension(f"span {k}") - fixed.tension(f"span {k}"))) < 1e-7 * T0
    # the brake acts from its window on: its meter reads W e^{mu_c theta_c} while the idler turns
    meter = adaptive.brake_meter("idler 2")
    assert np.all(meter[adaptive.time < BRAKE_START] == 0.0)
    assert meter[-1] == pytest.approx(10.0 * math.exp(0.3 * math.pi / 2), rel=1e-12)


def held_at_zero_breakaway(t, y, ri, rp, ro, stuck, direction):
    """The stiction rule before the fix (update_friction_modes without its dry-friction
    test), in Python: a roller at rest is held while |torque| <= breakaway, also when the
    breakaway torque is zero. Used to rebuild the hang and check that the guard stops it."""
    changed = False
    for i in range(ri.shape[0]):
        if ri[i, K.RI_HAS_COULOMB] == 0 or ri[i, K.RI_CONTROL] == K.CTRL_IDEAL:
            continue
        omega, torque = y[ri[i, K.RI_OMEGA]], ro[i, K.RO_TORQUE]
        new_stuck, new_direction = 0, float(np.sign(omega))
        if omega == 0.0:
            if abs(torque) <= breakaway_torque(i, torque, ri, rp, ro):
                new_stuck, new_direction = 1, 0.0
            else:
                new_direction = 1.0 if torque > 0.0 else -1.0
        if new_stuck != stuck[i] or new_direction != direction[i]:
            changed = True
            stuck[i], direction[i] = new_stuck, new_direction
    return changed


def test_switching_function_that_re_triggers_stops_the_run_naming_it(monkeypatch):
    """The hang rebuilt (the old stiction rule): the brake idler held at rest with a zero
    breakaway torque, its function |torque| - 0 fires again and again without a switch,
    each time a quarter tolerance later. The guard stops the run after 20 such events
    with a SimulationError naming the roller and the function, and the partial result."""
    monkeypatch.setattr(adaptive_switching, "update_friction_modes", held_at_zero_breakaway)
    sc = Scenario(profile=START_UP, duration=0.05, control=ideal_control(), initial_tension=T0,
                  output_interval=1e-3, slip_model="stick_slip")
    with pytest.raises(SimulationError, match="time no longer advances") as failure:
        simulate(four_idler_line(), sc, Adaptive())
    message = str(failure.value)
    assert "'idler 2'" in message and "breakaway |torque| - breakaway torque" in message
    assert f"re-triggered {adaptive_module.STALL_IDLE_EVENTS} times in a row" in message
    assert failure.value.partial.time[-1] < 1e-3  # it stopped where it stalled


def test_switches_that_accumulate_stop_the_run_naming_the_roller(monkeypatch):
    """Zeno: a stick -> slip+ switch that is taken and at once undone (a patched apply:
    slip, then stick again at the same instant) fires again a quarter tolerance later,
    every time changing modes; 50 such switches inside 1000 event tolerances stop the run
    with a SimulationError naming the roller and the function."""
    def slip_and_undo(self, t, y, slots):
        for slot in slots:
            i = int(slot) // adaptive_module.EVENT_SLOTS
            self.record(t, i, 0, 1, True)
            self.record(t, i, 1, 0, True)
    monkeypatch.setattr(adaptive_module._AdaptiveRun, "apply", slip_and_undo)
    overload = [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.01)]
    with pytest.raises(SimulationError, match="switches accumulate") as failure:
        simulate(braked_idlers(cof=0.24), scenario(overload, duration=0.1, interval=1e-3), Adaptive())
    message = str(failure.value)
    assert "'idler 1'" in message and "stick -> slip+" in message
    assert f"{adaptive_module.STALL_EVENTS} located switches" in message


def test_solver_crawling_without_a_switching_function_stops_the_run(monkeypatch):
    """A right-hand side that switches inside a segment with no switching function for it
    (patched in: a state driven by -1000 sign(y - y*), which chatters on y* once there)
    makes the solver crawl at steps of about 1e-11 s (measured 1.2e-11 to 1.6e-11 s),
    forever: 1e10 steps for this 0.1 s run. The step guard stops it after 1000 accepted
    steps in a row shorter than 1e-9 of the run (1e-10 s here), with a SimulationError
    saying so."""
    original = adaptive_module._AdaptiveRun.fun

    def chattering(self, t, y):
        dy = original(self, t, y)
        k = int(self.gp[K.GP_OUTFLOW])  # the web taken up: nothing else depends on it
        dy[k] -= 1000.0 * np.sign(y[k] - 1e-4)
        return dy
    monkeypatch.setattr(adaptive_module._AdaptiveRun, "fun", chattering)
    with pytest.raises(SimulationError, match="time no longer advances: 1000 accepted DOP853 steps in a row"):
        simulate(braked_idlers(), scenario([], duration=0.1, interval=1e-3), Adaptive())
