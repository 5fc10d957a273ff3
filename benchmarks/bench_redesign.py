"""Benchmark: the engine before the redesign (commit 37c4f0a) against this tree's, interleaved.

Checks the pre-redesign commit out into a git worktree under /tmp (once), then runs
the two engines alternately for several rounds, each run in its own subprocess with
its own numba cache (so neither loads the other's compiled code): the EWL start-up,
0 to 400 FPM and back, 120 s at dt = 1e-4 s (1.2 million steps, the generated kernel
of bench_engine.py), best of three timed runs per subprocess after a warm-up run
that compiles or loads the kernel. Alternating makes the comparison fair on a loaded
machine: both see the same load, round by round.

``--kernel general`` times the general kernel instead (``WEBLINE_KERNEL=general``).

Prints each round's steps/s of both, then the best of each and their ratio
(``ratio = new / before``; 1.0 is no change).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

BASELINE = "37c4f0a"
ROOT = Path(__file__).resolve().parents[1]

#: one subprocess: warm up (compile or load), then the best of three timed runs
TIMING = """
from webline import simulate
from webline.examples.ewl import ewl_line, ewl_startup_scenario
line = ewl_line()
simulate(line, ewl_startup_scenario(dt=1e-4, duration=10.0))
best = min(simulate(line, ewl_startup_scenario(dt=1e-4, duration={duration}, output_interval=0.01)).statistics
           .wall_time for _ in range(3))
steps = round({duration} / 1e-4)
print(steps / best)
"""


def baseline_tree(folder: Path) -> Path:
    """A worktree of the pre-redesign commit (created on first use)."""
    if not (folder / "src" / "webline").is_dir():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(folder), BASELINE], check=True,
                       stdout=subprocess.DEVNULL)
    return folder


def steps_per_second(source: Path, cache: Path, duration: float, kernel: str) -> float:
    env = dict(os.environ, PYTHONPATH=str(source / "src"), NUMBA_CACHE_DIR=str(cache), MPLBACKEND="Agg",
               WEBLINE_KERNEL=kernel)
    env.pop("WEBLINE_KERNEL_DIR", None)
    done = subprocess.run([sys.executable, "-c", TIMING.format(duration=duration)], env=env, check=True,
                          capture_output=True, text=True)
    return float(done.stdout.split()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4, help="alternating rounds (each runs both engines)")
    parser.add_argument("--duration", type=float, default=120.0, help="simulated time per run [s]")
    parser.add_argument("--kernel", choices=("auto", "general"), default="auto",
                        help="auto: the generated kernel (as simulate picks it); general: the general kernel")
    parser.add_argument("--work", type=Path, default=Path("/tmp/webline-bench-redesign"),
                        help="folder for the baseline worktree and the two caches")
    args = parser.parse_args(argv)
    args.work.mkdir(parents=True, exist_ok=True)
    engines = {"before": baseline_tree(args.work / "baseline"), "new": ROOT}
    best = {name: 0.0 for name in engines}
    for round_ in range(args.rounds):
        order = list(engines) if round_ % 2 == 0 else list(reversed(engines))  # alternate who goes first
        rates = {}
        for name in order:
            rates[name] = steps_per_second(engines[name], args.work / f"cache-{name}", args.duration, args.kernel)
            best[name] = max(best[name], rates[name])
        print(f"round {round_ + 1}: before {rates['before'] / 1e6:.3f}  new {rates['new'] / 1e6:.3f} million steps/s"
              f"  (ratio {rates['new'] / rates['before']:.3f})", flush=True)
    print(f"kernel {args.kernel}: before ({BASELINE}): {best['before']:.0f} steps/s  new: {best['new']:.0f} steps/s  "
          f"ratio: {best['new'] / best['before']:.3f}")


if __name__ == "__main__":
    main()
