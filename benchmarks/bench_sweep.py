"""Sweep throughput: scenario-steps per second for the EWL adhesion case, side by side.

    .venv/bin/python benchmarks/bench_sweep.py [--scenarios 48] [--duration 2]

The same scenarios (the EWL start-up, adhesion, dt = 1e-4 s, top speed varied) run
four ways: a loop of single ``simulate`` runs in one process; the batched kernel
(``prange`` over scenarios) on 2 threads, with and without the Python preparation
(compile_line and the stability estimate per scenario); Dask with 1 and 2 local
workers (one thread each), after a warm-up run that loads the compiled engine.
Target (issue 7): batched >= 1.8 x the loop and >= 5 million scenario-steps/s.
Numbers taken while other work runs on the machine are low and noisy.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

ROOT = Path(__file__).resolve().parents[1]


def sweep_file(folder: Path, scenarios: int, duration: float) -> Path:
    speeds = ", ".join(f'"{300 + 100 * k / max(1, scenarios - 1):.6g} fpm"' for k in range(scenarios))
    path = folder / "bench.toml"
    path.write_text(f"""
name = "EWL adhesion benchmark"
scenario = "{(ROOT / 'examples' / 'ewl' / 'startup.toml').as_posix()}"
chunk_size = {max(1, scenarios // 4)}
[set]
"scenario.duration" = "{duration} s"
"scenario.slip_model" = "none"
"profile.ramp_time" = "{duration} s"
[[parameter]]
name = "profile.top_speed"
values = [{speeds}]
""")
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, default=48)
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per scenario")
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()

    from webline import simulate
    from webline.sweep.engine import prepare, run_prepared
    from webline.sweep.runner import run_chunk
    from webline.sweep.spec import read_sweep

    folder = Path(tempfile.mkdtemp())
    plan = read_sweep(sweep_file(folder, args.scenarios, args.duration))
    built = [plan.build(s) for s in range(plan.size)]
    prepared = [prepare(*b) for b in built]
    steps = sum(p.n_steps for p in prepared)
    print(f"{plan.size} scenarios x {prepared[0].n_steps} steps (dt {prepared[0].dt:g} s, {len(plan.line.rollers)} rollers, "
          f"{prepared[0].compiled.y0.size} states) = {steps / 1e6:.3g} million scenario-steps; cores: {os.cpu_count()}")

    simulate(*built[0])  # warm-up (load the compiled kernels)
    run_prepared(prepared, threads=2)  # the whole stack: it picks the same (generated) kernel as the timed runs
    rates = {}

    start = time.perf_counter()
    for line, scenario in built:
        simulate(line, scenario)
    rates["loop of single runs, 1 process"] = steps / (time.perf_counter() - start)

    for threads in (1, 2):
        start = time.perf_counter()
        run_prepared(prepared, threads=threads)
        rates[f"batched kernel, {threads} thread{'s' if threads > 1 else ''}"] = steps / (time.perf_counter() - start)
    start = time.perf_counter()
    run_chunk(plan, 0, list(range(plan.size)), threads=2)
    rates["batched, 2 threads, with preparation"] = steps / (time.perf_counter() - start)

    if not args.no_dask:
        from webline.sweep.runner import DaskExecutor

        chunks = list(enumerate(plan.chunks()))
        for workers in (1, 2):
            executor = DaskExecutor(local_workers=workers, threads=1)
            try:
                # warm-up: the whole sweep once, so that every worker has loaded the engine (the
                # scheduler may give a short warm-up to one worker only)
                list(executor.map(plan, chunks))
                start = time.perf_counter()
                list(executor.map(plan, chunks))
                rates[f"Dask LocalCluster, {workers} worker{'s' if workers > 1 else ''}"] = steps / (time.perf_counter() - start)
            finally:
                executor.close()

    loop = rates["loop of single runs, 1 process"]
    print(f"{'method':42s} {'scenario-steps/s':>18s} {'vs loop':>8s}")
    for name, rate in rates.items():
        print(f"{name:42s} {rate:18,.0f} {rate / loop:8.2f}")
    batched = rates["batched kernel, 2 threads"]
    print(f"batched / loop: {batched / loop:.2f} (target >= 1.8); batched: {batched / 1e6:.2f} million/s (target >= 5)")
    if "Dask LocalCluster, 2 workers" in rates:
        print(f"Dask 2 workers / 1 worker: {rates['Dask LocalCluster, 2 workers'] / rates['Dask LocalCluster, 1 worker']:.2f}")


if __name__ == "__main__":
    main()
