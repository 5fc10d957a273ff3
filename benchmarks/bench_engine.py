"""Benchmark: the compiled fixed-step RK4 engine against scipy on the same equations.

Case: the Euclid Web Line unwind section, 0 to 400 FPM start-up, hold, stop (120 s
simulated). In one run:

1. webline's compiled RK4 at dt = 1e-4 s (steps per second after compilation; the
   kernel generated for the EWL's topology, webline.kernel.specialise);
2. scipy ``solve_ivp`` RK45 and LSODA, rtol 1e-6, on the same equations with a plain
   Python right-hand side (``line_rhs_at.py_func``, the kernel's own source run as
   Python);
3. the error of each against a webline run at dt = 1e-5 s, on idler 9's speed and
   span 8's tension sampled every 0.1 s;
4. a hand-written numba RK4 of the same line with every state a scalar
   (benchmarks/hand_written_ewl.py, the physical reference for this machine: what a
   person would write for this one line), same dt and samples; its states are
   compared with webline's run (they agree bit for bit when both compute the same
   operations).

An adaptive solver has no per-step friction mode, and ``-M_c sgn(omega)`` makes it
chatter at rest (the line starts at rest), so the scipy right-hand side smooths the
Coulomb sign as ``tanh(omega / 0.01 rad/s)``, the usual regularisation; the idlers
break free within the first milliseconds either way. To compare integration error
rather than that modelling difference, errors are measured over the hold at 400 FPM
(25 s to 100 s), where every roller turns fast and the smoothed sign is exactly 1.

5. the full line (examples/full-line/startup.toml: unwind with dancer, S-wrap, process
   zone, nip stand-in, rewind; 13 rollers) beside the EWL, at the same dt = 1e-4 s,
   output interval and duration (the full line's 400 FPM hold lasts to the end), runs
   of the two interleaved (best of five each), both in adhesion
   (like for like: the file's stick_slip model is timed too, on its own line). Each is
   reported in steps/s and in state-steps/s, steps/s times the number of states the
   engine integrates: the speed per state, the figure issue 15 compares ("the full-line
   example runs at the speed of the EWL per state"); the ratio full line / EWL ends the
   line ``full line: ...``. ``--full-line-only --processes N`` repeats that comparison in
   N fresh processes and prints the median and range of the ratios: one process's ratio
   moves by tens of percent with where its code and data land (docs/performance.md).

Ends with one line: ``steps/s: <N>  speedup vs scipy: <R>  vs hand-written: <H>`` (R
against the faster scipy method, H = N / the hand-written kernel's steps/s), after the
``full line:`` line (``--skip-full-line`` leaves it out).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import dataclasses

import numpy as np
from scipy.integrate import solve_ivp

from webline import simulate
from webline.compile import compile_line
from webline.examples.ewl import ewl_line, ewl_startup_scenario
from webline.kernel import layout as K
from webline.kernel.profile import profile_speed_accel
from webline.kernel.rhs import line_rhs_at

sys.path.insert(0, str(Path(__file__).resolve().parent))
from hand_written_ewl import hand_written_run  # noqa: E402

SAMPLE = 0.1  # s between compared samples
COULOMB_SMOOTHING = 0.01  # rad/s, scipy's regularised Coulomb sign (about 0.4 mm/s at an idler)


def observed(result, times):
    """Idler 9 speed and span 8 tension at ``times`` (interpolated)."""
    return np.interp(times, result.time, result.speed("idler 9")), np.interp(
        times, result.time, result.tension("span 8"))


def relative_error(a, b):
    speed_a, tension_a = a
    speed_b, tension_b = b
    return max(np.max(np.abs(speed_a - speed_b)) / np.max(np.abs(speed_b)),
               np.max(np.abs(tension_a - tension_b)) / np.max(np.abs(tension_b)))


def scipy_run(compiled, method, duration, rtol):
    ri, rp, si, sp, gp, knot_t, knot_v, di, df = compiled.kernel_args()
    n_r, n_s = ri.shape[0], si.shape[0]
    ro, so = np.zeros((n_r, K.N_RO)), np.zeros((n_s, K.N_SO))
    stuck = np.zeros(n_r, dtype=np.int64)
    slip_mode = np.zeros(n_r, dtype=np.int64)  # adhesion: the benchmark case does not slip
    rhs_python = line_rhs_at.py_func
    profile_python = profile_speed_accel.py_func
    omega_index = ri[:, K.RI_OMEGA]
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        dy = np.empty_like(y)
        direction = np.tanh(y[omega_index] / COULOMB_SMOOTHING)
        v_line, a_line = profile_python(t, knot_t, knot_v, gp[K.GP_ROUNDING])
        rhs_python(t, v_line, a_line, y, dy, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so)
        return dy

    start = time.perf_counter()
    solution = solve_ivp(rhs, (0.0, duration), compiled.y0, method=method, rtol=rtol,
                         atol=1e-9, dense_output=True, max_step=0.5)
    wall = time.perf_counter() - start
    return solution, wall, calls[0]


FULL_LINE = Path(__file__).resolve().parents[1] / "examples" / "full-line" / "startup.toml"


def full_line_scenario(slip_model: str, dt: float = 1e-4, duration: float | None = None):
    """The full line's start-up as its file gives it, at the EWL benchmark's dt and samples."""
    from webline.files import load_scenario

    line, scenario = load_scenario(FULL_LINE)
    changes = {"dt": dt, "output_interval": 0.01, "slip_model": slip_model}
    if duration is not None:
        changes["duration"] = duration
    return line, dataclasses.replace(scenario, **changes)


def state_rate(result) -> tuple[float, int, float]:
    """(steps/s, states, state-steps/s) of a run's engine time."""
    steps_per_second = result.statistics.steps / result.statistics.wall_time
    states = int(result.states.shape[1])
    return steps_per_second, states, steps_per_second * states


def full_line_comparison(ewl, ewl_scenario, repeats: int = 5) -> str:
    """Time the full line's start-up beside the EWL's, interleaved, best of ``repeats`` each (the
    same number of steps: the full line's start-up held to the EWL run's duration); print both;
    return the summary line."""
    line, scenario = full_line_scenario("none", duration=ewl_scenario.duration)
    slip_line, slip_scenario = full_line_scenario("stick_slip", duration=ewl_scenario.duration)
    # compile (or load) the kernels generated for the full line's topology, adhesion and stick/slip
    simulate(line, dataclasses.replace(scenario, duration=10.0))
    simulate(slip_line, dataclasses.replace(slip_scenario, duration=10.0))
    best: dict[str, object] = {}
    for _ in range(repeats):
        for key, (this_line, this_scenario) in {"ewl": (ewl, ewl_scenario), "full": (line, scenario),
                                                "full stick_slip": (slip_line, slip_scenario)}.items():
            result = simulate(this_line, this_scenario)
            if key not in best or result.statistics.wall_time < best[key].statistics.wall_time:
                best[key] = result
    rates = {key: state_rate(result) for key, result in best.items()}
    for key, label in (("ewl", "EWL start-up (adhesion)"), ("full", "full-line start-up (adhesion)"),
                       ("full stick_slip", "full-line start-up (stick_slip, as its file)")):
        steps, states, per_state = rates[key]
        print(f"{label}: {best[key].statistics.steps} steps in {best[key].statistics.wall_time:.3f} s = "
              f"{steps / 1e6:.3f} million steps/s x {states} states = {per_state / 1e6:.1f} million state-steps/s")
    ratio = rates["full"][2] / rates["ewl"][2]
    slip_ratio = rates["full stick_slip"][2] / rates["ewl"][2]
    return (f"full line: {rates['full'][2]:.4g} state-steps/s ({rates['full'][1]} states)  EWL: {rates['ewl'][2]:.4g} "
            f"({rates['ewl'][1]} states)  ratio per state: {ratio:.2f} (stick_slip: {slip_ratio:.2f})")


def across_processes(count: int, duration: float) -> str:
    """:func:`full_line_comparison` in ``count`` fresh processes; each one's ratio per state,
    then the median and the range of the ratios."""
    import re
    import statistics
    import subprocess

    ratios = []
    for k in range(count):
        done = subprocess.run([sys.executable, __file__, "--full-line-only", "--duration", str(duration)],
                              capture_output=True, text=True, check=True)
        last = done.stdout.strip().splitlines()[-1]
        ratios.append(float(re.search(r"ratio per state: ([0-9.]+)", last).group(1)))
        print(f"process {k + 1}: {last}", flush=True)
    return (f"full line / EWL per state over {count} processes: median {statistics.median(ratios):.2f}, "
            f"range {min(ratios):.2f} - {max(ratios):.2f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=120.0, help="simulated time [s]")
    parser.add_argument("--skip-scipy", action="store_true", help="time webline only")
    parser.add_argument("--skip-full-line", action="store_true", help="leave out the full line beside the EWL")
    parser.add_argument("--full-line-only", action="store_true", help="time the full line beside the EWL only")
    parser.add_argument("--processes", type=int, default=1, metavar="N",
                        help="with --full-line-only: the comparison in N fresh processes, one after the other, "
                             "each ratio printed, then their median and range (a process's code and data "
                             "placement moves its speed by tens of percent on this machine class)")
    args = parser.parse_args(argv)
    if args.full_line_only and args.processes > 1:
        print(across_processes(args.processes, args.duration))
        return
    line = ewl_line()
    scenario = ewl_startup_scenario(dt=1e-4, duration=args.duration, output_interval=0.01)
    if args.full_line_only:
        simulate(line, ewl_startup_scenario(dt=1e-4, duration=10.0))
        print(full_line_comparison(line, scenario))
        return

    # compile (or load from the cache) the kernel the timed runs use: 10 s = 100,000
    # steps, so that simulate picks the one generated for this topology, as for 120 s
    simulate(line, ewl_startup_scenario(dt=1e-4, duration=10.0))
    best = None
    for _ in range(3):
        result = simulate(line, scenario)
        best = result if best is None or result.statistics.wall_time < best.statistics.wall_time else best
    wall = best.statistics.wall_time
    steps_per_second = best.statistics.steps / wall
    print(f"webline RK4 dt=1e-4: {best.statistics.steps} steps in {wall:.3f} s "
          f"= {steps_per_second / 1e6:.2f} million steps/s")

    compiled = compile_line(line, scenario)
    save_every = int(round(0.01 / 1e-4))
    hand_written_run(compiled, 1e-4, 1000, save_every)  # compile (or load from the cache)
    hand_wall = None
    for _ in range(3):
        start = time.perf_counter()
        hand = hand_written_run(compiled, 1e-4, best.statistics.steps, save_every)
        elapsed = time.perf_counter() - start
        hand_wall = elapsed if hand_wall is None else min(hand_wall, elapsed)
    hand_rate = best.statistics.steps / hand_wall
    same = hand.shape == best.states.shape and np.array_equal(hand, best.states)
    difference = "bit-identical" if same else (
        f"max relative difference {np.max(np.abs(hand - best.states)) / np.max(np.abs(best.states)):.2e}"
        if hand.shape == best.states.shape else f"shapes differ {hand.shape} {best.states.shape}")
    print(f"hand-written scalar RK4 dt=1e-4: {hand_wall:.3f} s = {hand_rate / 1e6:.2f} million steps/s; "
          f"states vs webline's run: {difference}")
    ratio = f"{steps_per_second / hand_rate:.2f}"

    reference = simulate(line, ewl_startup_scenario(dt=1e-5, duration=args.duration, output_interval=0.01))
    times = np.arange(min(25.0, 0.5 * args.duration), min(100.0, args.duration), SAMPLE)
    ref = observed(reference, times)
    error_webline = relative_error(observed(best, times), ref)
    print(f"  error vs dt=1e-5 reference: {error_webline:.2e}")
    full = None if args.skip_full_line else full_line_comparison(line, scenario)
    if full is not None:
        print(full)
    if args.skip_scipy:
        print(f"steps/s: {steps_per_second:.0f}  speedup vs scipy: n/a (skipped)  vs hand-written: {ratio}")
        return

    scipy_walls = {}
    for method in ("RK45", "LSODA"):
        solution, scipy_wall, calls = scipy_run(compiled, method, args.duration, rtol=1e-6)
        if not solution.success:
            print(f"scipy {method}: failed: {solution.message}")
            continue
        ys = solution.sol(times)
        speed = ys[compiled.ri[8, K.RI_OMEGA]] * compiled.rp[8, K.RP_RADIUS]
        tension = ys[compiled.si[7, K.SI_TENSION]]
        error = relative_error((speed, tension), ref)
        scipy_walls[method] = scipy_wall
        print(f"scipy {method} rtol=1e-6: {scipy_wall:.2f} s, {solution.t.size - 1} steps, {calls} RHS calls, "
              f"error vs reference: {error:.2e}; webline is {scipy_wall / wall:.0f} x faster")
    faster = min(scipy_walls.values())
    print(f"steps/s: {steps_per_second:.0f}  speedup vs scipy: {faster / wall:.1f}  vs hand-written: {ratio}")


if __name__ == "__main__":
    main()
