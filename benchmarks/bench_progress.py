"""Benchmark: the engine's steps/s with and without a progress callback, side by side.

With ``simulate(..., progress=...)`` the compiled engine runs in a helper thread while
the calling thread reads the latest sample time from the engine's output array every
0.1 s (webline.simulate.simulated_time) and calls the callback; the engine itself
counts nothing extra. This measures that it costs the engine nothing: the Euclid Web
Line start-up (the bench_engine.py case, dt = 1e-4 s), runs with and without progress
interleaved, the best of each.

Run: ``.venv/bin/python benchmarks/bench_progress.py [--duration 120] [--rounds 5]``.
Ends with one line: ``steps/s without progress: N0  with progress: N1  ratio: R``.
"""

from __future__ import annotations

import argparse

from webline import simulate
from webline.examples.ewl import ewl_line, ewl_startup_scenario


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=120.0, help="simulated time [s]")
    parser.add_argument("--rounds", type=int, default=5, help="runs of each kind, interleaved")
    args = parser.parse_args(argv)
    line = ewl_line()
    scenario = ewl_startup_scenario(dt=1e-4, duration=args.duration, output_interval=0.01)
    simulate(line, scenario)  # compile or load the kernel the timed runs use

    calls = []
    best = {"without": 0.0, "with": 0.0}
    for _ in range(args.rounds):
        for kind in ("without", "with"):
            progress = (lambda t, total: calls.append(t)) if kind == "with" else None
            stats = simulate(line, scenario, progress=progress).statistics
            rate = stats.steps / stats.wall_time
            best[kind] = max(best[kind], rate)
            print(f"{kind:7s} progress: {stats.steps} steps in {stats.wall_time:.3f} s = {rate / 1e6:.3f} M steps/s")
    print(f"progress callback calls in all: {len(calls)}")
    print(f"steps/s without progress: {best['without']:.0f}  with progress: {best['with']:.0f}  "
          f"ratio: {best['with'] / best['without']:.3f}")


if __name__ == "__main__":
    main()
