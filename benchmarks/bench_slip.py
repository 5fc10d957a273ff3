"""Benchmark: the fixed-step engine with slip switching on against adhesion only.

Case: the EWL parasitic-torque start-up (examples/ewl/parasitic.toml: 0 to 400 FPM,
hold, stop, 120 s simulated at dt = 1e-4 s, a braking torque on idler 9 that makes it
slip), run in one process

1. with the file's ``stick_slip`` model on every roller that can slip (the idlers and
   the dancer: per-step mode evaluation, the algebraic flux solve while slipping, the
   sliding-distance and friction-energy states);
2. with ``slip_model = "none"`` on the same line and scenario (adhesion only).

Both are compiled first (a short run each), then timed over the whole run
``--repeat`` times each, the two interleaved (other work on the machine hits both
alike); the rates are the medians. Issue 4's target: (1) keeps at least half the
steps per second of (2).

Ends with one line: ``slip steps/s: <N>  adhesion steps/s: <M>  ratio: <N/M>``.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time
from pathlib import Path

from webline import simulate
from webline.files import load_scenario

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "ewl" / "parasitic.toml"


def timed(line, scenario):
    """Wall time of one run, and its result."""
    start = time.perf_counter()
    result = simulate(line, scenario)
    return time.perf_counter() - start, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s] (default: the file's)")
    args = parser.parse_args()

    line, slipping = load_scenario(EXAMPLE, duration=args.duration)
    adhesion = dataclasses.replace(slipping, slip_model="none", slip_models={})
    for scenario in (slipping, adhesion):  # compile (cached after the first time)
        simulate(line, dataclasses.replace(scenario, duration=0.01))

    cases = (("stick_slip", slipping), ("none", adhesion))
    walls = {label: [] for label, _ in cases}
    results = {}
    for _ in range(args.repeat):
        for label, scenario in cases:
            wall, results[label] = timed(line, scenario)
            walls[label].append(wall)
    rates = {}
    for label, _ in cases:
        result = results[label]
        steps = result.statistics.steps
        wall = statistics.median(walls[label])
        rates[label] = steps / wall
        print(f"{label:>10}: {steps} steps in {wall:.3f} s (median of {args.repeat}, best {min(walls[label]):.3f} s)"
              f" = {rates[label] / 1e6:.2f} M steps/s, {result.statistics.slip_events} slip events, "
              f"min idler 9 speed {result.speed('idler 9').min() / 0.00508:.0f} FPM")
    ratio = rates["stick_slip"] / rates["none"]
    print(f"target: slip >= 0.5 x adhesion steps/s -> {'met' if ratio >= 0.5 else 'NOT met'}")
    print(f"slip steps/s: {rates['stick_slip']:.4g}  adhesion steps/s: {rates['none']:.4g}  ratio: {ratio:.3f}")


if __name__ == "__main__":
    main()
