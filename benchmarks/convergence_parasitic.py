"""Convergence of the EWL parasitic-torque runs under Whitworth and SFDR (docs/validation.md,
Figures 13 to 15): each run at the engine's default step and at half of it.

The default step is the accuracy-limited one while idler 9 slips (physics-notes 8,
``webline.stability``); "half of it" halves both accuracy fractions (the step while the
idler turns in slip and while it is held at rest). Printed per run: the first slip,
whether and when idler 9 stops, its final and quasi-steady speeds (FPM), the final
tensions of spans 8 and 9 (N), the sub-steps taken and the wall time. Only the weights
at which these models slip are run (below their dry onset they adhere, and the step is
the stability one, the same as before).

Run: ``.venv/bin/python benchmarks/convergence_parasitic.py [--workers 2] [--scales 1,0.5]``
(1.3e6 sub-steps a run at the default step, twice that at half of it; about 10 min
with two workers on the shared test machine).
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

#: (surface, roller COF, weights [lbf]): the slipping weights of the rusty and cleaned sweeps.
CASES = (("rusty", None, (2.569, 3.379)), ("cleaned", 0.12, (1.419, 1.568)))
MODELS = ("whitworth", "sfdr")


def one_run(job: tuple) -> dict:
    surface, cof, weight, model, scale = job
    from webline import stability
    from webline.examples.ewl import ewl_line, ewl_startup_scenario
    from webline.experiments import parasitic as P
    from webline.units import FPM, LBF

    base = stability.ACCURACY_TENSION_FRACTION, stability.HELD_TENSION_FRACTION
    stability.ACCURACY_TENSION_FRACTION, stability.HELD_TENSION_FRACTION = base[0] * scale, base[1] * scale
    start = time.perf_counter()
    try:  # a pool worker runs several jobs: put the fractions back for the next one
        result, run, _ = P.run_once(ewl_line(), ewl_startup_scenario(), "idler 9", model, weight * LBF, cof=cof)
    finally:
        stability.ACCURACY_TENSION_FRACTION, stability.HELD_TENSION_FRACTION = base
    speed = result.speed("idler 9")
    after = result.time > (run.first_slip if run.first_slip is not None else np.inf)
    stopped_at = result.time[after][speed[after] <= P.STOPPED_SPEED]
    return {
        "surface": surface, "model": model, "weight [lbf]": weight, "scale": scale,
        "first slip [s]": run.first_slip, "stops at [s]": float(stopped_at[0]) if stopped_at.size else None,
        "final [FPM]": speed[-1] / FPM, "quasi-steady [FPM]": run.quasi_steady_speed / FPM,
        "span 8 [N]": float(result.tension("span 8")[-1]), "span 9 [N]": float(result.tension("span 9")[-1]),
        "slip dt [s]": result.statistics.slip_dt, "held slip dt [s]": result.statistics.held_slip_dt,
        "sub-steps": result.statistics.slip_steps, "wall [s]": time.perf_counter() - start,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scales", default="1,0.5", help="accuracy-fraction scales to run (1: the default step)")
    args = parser.parse_args()
    scales = [float(x) for x in args.scales.split(",")]
    jobs = [(surface, cof, weight, model, scale) for surface, cof, weights in CASES for weight in weights
            for model in MODELS for scale in scales]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        rows = list(pool.map(one_run, jobs))
    header = ("surface", "model", "weight [lbf]", "scale", "first slip [s]", "stops at [s]", "final [FPM]",
              "quasi-steady [FPM]", "span 8 [N]", "span 9 [N]", "slip dt [s]", "held slip dt [s]", "sub-steps",
              "wall [s]")
    print(" | ".join(header))
    for row in rows:
        print(" | ".join(f"{row[k]:.5g}" if isinstance(row[k], float) else str(row[k]) for k in header))
    if scales != [1.0, 0.5]:
        return
    print("\nat dt and dt/2 (scale 1 and 0.5):")
    for i in range(0, len(rows), 2):
        a, b = rows[i], rows[i + 1]
        print(f"{a['surface']:8s} {a['model']:10s} {a['weight [lbf]']:.3f} lbf: final {a['final [FPM]']:.2f} / "
              f"{b['final [FPM]']:.2f} FPM, stops at {a['stops at [s]']} / {b['stops at [s]']} s, span 8 "
              f"{a['span 8 [N]']:.3f} / {b['span 8 [N]']:.3f} N, span 9 {a['span 9 [N]']:.3f} / {b['span 9 [N]']:.3f} N")


if __name__ == "__main__":
    main()
