"""Convergence of the fixed-step RK4 engine to the event-located adaptive integrator
on a slip onset and re-stick (docs/integrators.md).

Case: a braked idler (R 38.1 mm, J 3.5e-3 kg m^2, 90 degree wrap, mu_s 0.24, mu_k 0.20)
between two speed-set rollers at 2 m/s, 90 N. The braking torque is continuous:
it rises from zero at 12 N m/s from t = 0 past the capstan capacity (about 1.08 N m)
to 3 N m at 0.25 s, then falls back to zero at 0.375 s; the idler slips, loses speed, and re-sticks when
friction has spun it back up to web speed. The torque has no jump, so the only
first-order error source of the fixed-step engine is its per-step mode switching.
The steps are powers of two, so every kink of the torque lies on every step grid.

Reference: ``simulate(..., Adaptive(...))`` at rtol 1e-12 and atol 1e-13 (absolute, in each
state's SI unit; switches bracketed to 1e-12 s).
Columns: the fixed-step onset and re-stick times minus the reference (in units of
dt: the fixed-step engine applies a switch at the first step start after it, so a
timing error in [0, 1) dt is the method's resolution), and the largest idler-speed
error before the onset, while slipping, and after re-stick. The observed order is the
least-squares slope of log error against log dt.

Run: ``.venv/bin/python benchmarks/convergence_slip.py``
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from webline import (
    Bearing, DrivenRoller, IdealSpeed, Idler, Line, Scenario, Span, SpeedProfile, TorqueDisturbance, Web,
    simulate,
)
from webline.solvers import Adaptive

WEB = Web(modulus=4.8e9, width=0.1524, thickness=50.8e-6, density=1390.0)
SPEED = 2.0  # m/s
TENSION = 90.0  # N
SAMPLE = 2.0 ** -9  # s, a multiple of every step below
STEPS = tuple(2.0 ** -k for k in range(11, 16))  # 4.9e-4 ... 3.1e-5 s
MARGIN = 0.01  # s kept clear of each switch when measuring the trace error away from it


def braked_idler_line(mu_static: float = 0.24, mu_kinetic: float | None = 0.20) -> Line:
    """Speed-set roller A -> span 0 (1 m) -> braked idler 1 -> span 1 (1.2 m) -> roller C."""
    return Line(web=WEB, elements=[
        DrivenRoller(name="roller A", radius=0.05, inertia=0.01, wrap=1.0),
        Span(name="span 0", length=1.0),
        Idler(name="idler 1", radius=0.0381, inertia=3.5e-3, wrap=math.pi / 2, cof=mu_static,
              kinetic_cof=mu_kinetic, bearing=Bearing(viscous=1e-5)),
        Span(name="span 1", length=1.2),
        DrivenRoller(name="roller C", radius=0.05, inertia=0.01, wrap=1.0),
    ])


def overload_scenario(dt: float | None = None, duration: float = 0.75) -> Scenario:
    """Brake torque 12 t N m from t = 0; from 0.25 s (3 N m) it falls at 24 N m/s to
    exactly zero at 0.375 s, where both windows end: continuous, kinks at 0.25 and 0.375 s
    (exact binary fractions, on every step grid)."""
    brake = [
        TorqueDisturbance(element="idler 1", torque=0.0, rate=-12.0, start=0.0, end=0.375),
        TorqueDisturbance(element="idler 1", torque=0.0, rate=36.0, start=0.25, end=0.375),
    ]
    return Scenario(profile=SpeedProfile([(0.0, SPEED)]), duration=duration,
                    control={"roller A": IdealSpeed(), "roller C": IdealSpeed()}, initial_tension=TENSION,
                    dt=dt, output_interval=SAMPLE, disturbances=brake, slip_model="stick_slip")


def observed_order(steps, errors) -> float:
    """Least-squares slope of log(error) against log(dt)."""
    return float(np.polyfit(np.log(steps), np.log(errors), 1)[0])


def convergence_table(line: Line | None = None, steps=STEPS, reference_rtol: float = 1e-12) -> dict:
    """Run the reference and each fixed step; return the rows and the observed orders."""
    line = line or braked_idler_line()
    reference = simulate(line, overload_scenario(), Adaptive(rtol=reference_rtol, atol=reference_rtol * 1e-1,
                                                             event_tolerance=1e-12))
    switches = [e["time [s]"] for e in reference.slip_events()]
    if len(switches) != 2:
        raise RuntimeError(f"expected one onset and one re-stick, got {reference.slip_events()}")
    onset, restick = switches
    t = reference.time
    windows = {
        "before onset": t < onset,
        "slipping": (t > onset + MARGIN) & (t < restick - MARGIN),
        "after re-stick": t > restick + MARGIN,
    }
    rows = []
    for dt in steps:
        start = time.perf_counter()
        fixed = simulate(line, overload_scenario(dt))
        wall = time.perf_counter() - start
        times = [e["time [s]"] for e in fixed.slip_events()]
        error = np.abs(fixed.speed("idler 1") - reference.speed("idler 1"))
        rows.append({
            "dt [s]": dt,
            "onset error [dt]": (times[0] - onset) / dt,
            "re-stick error [dt]": (times[1] - restick) / dt if len(times) > 1 else math.nan,
            "switches": len(times),
            **{f"speed error {name} [m/s]": float(error[mask].max()) for name, mask in windows.items()},
            "wall [s]": wall,
        })
    orders = {key: observed_order([r["dt [s]"] for r in rows], [r[key] for r in rows])
              for key in rows[0] if key.startswith("speed error")}
    onset_abs = [abs(r["onset error [dt]"]) * r["dt [s]"] for r in rows]
    orders["onset time"] = observed_order([r["dt [s]"] for r in rows], onset_abs)
    return {"onset [s]": onset, "re-stick [s]": restick, "rows": rows, "orders": orders,
            "reference": reference.statistics}


def format_table(table: dict) -> str:
    rows = table["rows"]
    lines = [
        f"reference (adaptive DOP853, rtol 1e-12): onset {table['onset [s]']:.9f} s, "
        f"re-stick {table['re-stick [s]']:.9f} s, {table['reference'].steps} steps",
        "",
        "| dt [s] | onset error [dt] | re-stick error [dt] | speed error before onset [m/s] "
        "| while slipping [m/s] | after re-stick [m/s] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['dt [s]']:.3e} | {r['onset error [dt]']:+.3f} | {r['re-stick error [dt]']:+.3f} "
            f"| {r['speed error before onset [m/s]']:.2e} | {r['speed error slipping [m/s]']:.2e} "
            f"| {r['speed error after re-stick [m/s]']:.2e} |")
    o = table["orders"]
    lines += ["", f"observed order (slope of log error vs log dt): onset time {o['onset time']:.2f}, "
                  f"speed before onset {o['speed error before onset [m/s]']:.2f}, "
                  f"while slipping {o['speed error slipping [m/s]']:.2f}, "
                  f"after re-stick {o['speed error after re-stick [m/s]']:.2f}"]
    return "\n".join(lines)


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    simulate(braked_idler_line(), overload_scenario(STEPS[0], duration=0.01))  # compile once, untimed
    print(format_table(convergence_table()))


if __name__ == "__main__":
    main()
