"""The slip audit against stick/slip simulation: the numbers of docs/audit.md,
"Audit against simulation".

    .venv/bin/python benchmarks/audit_vs_simulation.py

Uses the cases of tests/test_audit_simulation.py (same lines, profiles and settings):

1. For each small-line case, the audit's threshold, the outcome of the runs at 0.98 and
   1.02 times it, and the simulated threshold found by bisection on the same factor
   (to 0.05 %): the largest factor whose run does not slip.
2. The EWL start-up (shortened: 10 s ramp, run to 25 s) with air entrainment on a
   smooth idler 9, at several top speeds: idler 9's speed loss against the audit's
   quasi-steady estimate 2 (V - v_crit air).

Runs in about 15 s (most of it compiling the kernel once).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_audit_simulation import (  # noqa: E402  (the tests' cases, one definition)
    AIR_RAMP, AIR_TENSION, BEARING_RAMP, BEARING_TENSION, INERTIA_TENSION, SMOOTH_IDLER_ROUGHNESS, SpeedProfile,
    air_case, audit, audited_idler, bearing_case, ewl_short_startup, inertia_line, ramp_to, run, smooth_idler_ewl,
)

from webline.examples.ewl import FPM  # noqa: E402


def bearing_run(factor):
    line, critical, _ = bearing_case()
    profile, duration = ramp_to(factor * critical, BEARING_RAMP)
    return run(line, profile, duration, BEARING_TENSION), profile


def air_run(factor):
    line, r = air_case()
    profile, duration = ramp_to(factor * r.critical_speed_air, AIR_RAMP)
    return run(line, profile, duration, AIR_TENSION, air=True), profile


def inertia_run(direction):
    def go(factor):
        line = inertia_line()
        r = audited_idler(line, INERTIA_TENSION, speed=5.0, air=False)
        limit = r.max_acceleration if direction == "acceleration" else r.max_deceleration
        accel = factor * limit * (1 if direction == "acceleration" else -1)
        start = 4.0 if direction == "acceleration" else 10.0
        profile = SpeedProfile([(2.0, start), (7.0, start + 5.0 * accel)], rounding=3.0)
        return run(line, profile, 10.0, INERTIA_TENSION), profile
    return go


def slips(go, factor) -> bool:
    return bool(go(factor)[0].slip_events())


def simulated_threshold(go, low=0.9, high=1.1, tolerance=5e-4) -> float:
    """The largest factor (of the audit's threshold) whose run does not slip, by bisection."""
    assert not slips(go, low) and slips(go, high)
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if not slips(go, middle) else (low, middle)
    return 0.5 * (low + high)


def small_lines() -> None:
    line, critical, _ = bearing_case()
    _, air = air_case()
    inertia = audited_idler(inertia_line(), INERTIA_TENSION, speed=5.0, air=False)
    cases = [
        ("(a) bearing drag {18}, critical speed", f"{critical:.4f} m/s", bearing_run),
        ("(b) inertia, largest acceleration", f"{inertia.max_acceleration:.4f} m/s^2", inertia_run("acceleration")),
        ("(b) inertia, largest deceleration", f"{inertia.max_deceleration:.4f} m/s^2", inertia_run("deceleration")),
        ("(c) air entrainment, critical speed", f"{air.critical_speed_air:.4f} m/s", air_run),
    ]
    print("| case | audit threshold | run at 0.98 | run at 1.02 | simulated threshold / audit |")
    print("|---|---|---|---|---|")
    for name, predicted, go in cases:
        outcome = {f: ("slips" if slips(go, f) else "no slip") for f in (0.98, 1.02)}
        ratio = simulated_threshold(go)
        print(f"| {name} | {predicted} | {outcome[0.98]} | {outcome[1.02]} | {ratio:.4f} |")


def ewl(top_speeds=(200, 300, 400, 500)) -> None:
    line = smooth_idler_ewl()
    print(f"\nEWL start-up, smooth idler 9 (combined Rq {SMOOTH_IDLER_ROUGHNESS * 1e6:g} um), air entrainment")
    print("| top speed [FPM] | audit v_crit air, idler 9 [FPM] | slips | idler 9 at 25 s [FPM] "
          "| speed loss [FPM] | 2 (V - v_crit) [FPM] | loss at 16 s [FPM] |")
    print("|---|---|---|---|---|---|---|")
    for top in top_speeds:
        result = ewl_short_startup(line, top * FPM)
        critical = next(r for r in audit(line, speed=top * FPM).points[0].rollers
                        if r.name == "idler 9").critical_speed_air / FPM
        slipped = any(e["roller"] == "idler 9" for e in result.slip_events())
        loss = (result.speed("lead 10") - result.speed("idler 9")) / FPM
        at16 = loss[abs(result.time - 16.0).argmin()]
        estimate = f"{2 * (top - critical):.1f}" if top > critical else "(no slip)"
        print(f"| {top} | {critical:.1f} | {'yes' if slipped else 'no'} | {result.speed('idler 9')[-1] / FPM:.1f} "
              f"| {loss[-1]:.2f} | {estimate} | {at16:.2f} |")


if __name__ == "__main__":
    small_lines()
    ewl()
