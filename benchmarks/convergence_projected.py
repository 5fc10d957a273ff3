"""Convergence of the Whitworth and SFDR models with the step (physics-notes 8;
docs/integrators.md, "The projected models").

Case: the braked idler of tests/test_projected_slip.py (R 38.1 mm, J 3.5e-3 kg m^2,
90 deg wrap, mu 0.24, between two speed-set rollers at 2 m/s and 90 N), braked by
1.7 N m from 0.1 s, beyond its capstan capacity (about 1.57 N m): gross slip for 0.3 s.

Two tables:

* fixed steps (a scenario dt, as the paper ran them): the idler's final speed under
  Whitworth and SFDR;
* the engine's default, the accuracy limit while the idler slips, with the tension
  fraction f of ``webline.stability.ACCURACY_TENSION_FRACTION`` scaled by 4, 2, 1, 1/2:
  the final speed, the change from the previous row (in % of the speed lost), and
  the gap to the dt -> 0 limits, the stick/slip model with the same torque
  (R (t_out - t_in) for Whitworth, SFDR's mu_k F_n R for SFDR, mu_k = mu_s).

Run: ``.venv/bin/python benchmarks/convergence_projected.py``
"""

from __future__ import annotations

import dataclasses
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from webline import simulate, stability  # noqa: E402
from webline.stability import StepAccuracyWarning  # noqa: E402
from test_projected_slip import V, braked_idler_line, overload  # noqa: E402

FIXED_STEPS = (2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2.5e-5, 1e-5)
SCALES = (4.0, 2.0, 1.0, 0.5)
LIMIT_TORQUE = {"whitworth": "tension", "sfdr": "sfdr"}


def final_speed(model: str, dt: float | None = None, **extra) -> tuple[float, object, float]:
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StepAccuracyWarning)  # the fixed steps are above it on purpose
        result = simulate(braked_idler_line(), overload(model, dt=dt, **extra))
    return float(result.speed("idler 1")[-1]), result.statistics, time.perf_counter() - start


def main() -> None:
    line = braked_idler_line()
    limits = {}
    for model, torque in LIMIT_TORQUE.items():
        scenario = dataclasses.replace(overload("stick_slip"), stick_slip_torque=torque)
        limits[model] = float(simulate(line, scenario).speed("idler 1")[-1])
    print(f"dt -> 0 limits (stick_slip, mu_k = mu_s): whitworth {limits['whitworth']:.5f} m/s, "
          f"sfdr {limits['sfdr']:.5f} m/s (line {V} m/s)")
    print("\nfixed steps (scenario dt):")
    print(f"{'dt [s]':>10} {'whitworth [m/s]':>16} {'sfdr [m/s]':>12}")
    for dt in FIXED_STEPS:
        speeds = [final_speed(model, dt)[0] for model in LIMIT_TORQUE]
        print(f"{dt:10.2e} {speeds[0]:16.5f} {speeds[1]:12.5f}")
    base = stability.ACCURACY_TENSION_FRACTION
    print("\ndefault step, accuracy fraction scaled:")
    print(f"{'model':>10} {'f':>8} {'slip dt [s]':>12} {'final [m/s]':>12} {'change [% lost]':>16} "
          f"{'gap to limit [% lost]':>22} {'wall [s]':>9}")
    try:
        for model in LIMIT_TORQUE:
            previous = None
            for scale in SCALES:
                stability.ACCURACY_TENSION_FRACTION = base * scale
                speed, stats, wall = final_speed(model)
                lost = V - speed
                change = "" if previous is None else f"{100 * (speed - previous) / lost:.2f}"
                gap = 100 * (speed - limits[model]) / (V - limits[model])
                print(f"{model:>10} {base * scale:8.1e} {stats.slip_dt:12.3e} {speed:12.5f} {change:>16} "
                      f"{gap:22.2f} {wall:9.2f}")
                previous = speed
    finally:
        stability.ACCURACY_TENSION_FRACTION = base


if __name__ == "__main__":
    main()
