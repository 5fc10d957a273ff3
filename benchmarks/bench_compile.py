"""Benchmark: where the cold compile of the EWL start-up goes, per compiled function.

Runs ``webline run examples/ewl/startup.toml``'s engine call (``simulate`` of that
file's line and scenario) in a subprocess with a fresh, empty numba cache, and records
numba's ``numba:compile`` events: for every function numba compiled (not loaded), the
seconds spent compiling it including the functions it compiled on the way
(inclusive) and without them (own). Prints the table, largest own time first, then
the total, the process's CPU seconds and its wall time.

CPU seconds are the figure to compare on a loaded machine (wall time grows with the
other processes' load, CPU time much less). ``--source DIR`` times another checkout's
``src`` (e.g. the pre-redesign commit, benchmarks/bench_redesign.py's worktree).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, resource, sys, time
from numba.core import event

records, stack = [], []

class Timer(event.Listener):
    def on_start(self, ev):
        d = ev.data["dispatcher"]
        stack.append([f"{d.py_func.__module__}.{d.py_func.__qualname__}", time.perf_counter(), 0.0])

    def on_end(self, ev):
        name, start, children = stack.pop()
        total = time.perf_counter() - start
        if stack:
            stack[-1][2] += total
        records.append((name, total, total - children))

event.register("numba:compile", Timer())
start = time.perf_counter()
from webline import simulate
from webline.files import load_scenario
line, scenario = load_scenario(sys.argv[1])[:2]
result = simulate(line, scenario)
wall = time.perf_counter() - start
cpu = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"records": records, "wall": wall, "cpu": cpu.ru_utime + cpu.ru_stime,
                  "compile_time": result.statistics.compile_time, "engine": result.statistics.wall_time}))
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=ROOT, help="checkout whose src/ to time")
    parser.add_argument("--file", type=Path, default=ROOT / "examples" / "ewl" / "startup.toml")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="webline-cold-") as cache:
        env = dict(os.environ, PYTHONPATH=str(args.source / "src"), NUMBA_CACHE_DIR=cache, MPLBACKEND="Agg")
        env.pop("WEBLINE_KERNEL", None)
        env.pop("WEBLINE_KERNEL_DIR", None)
        done = subprocess.run([sys.executable, "-c", CHILD, str(args.file)], env=env, check=True,
                              capture_output=True, text=True)
    data = json.loads(done.stdout.strip().splitlines()[-1])
    records = sorted(data["records"], key=lambda r: -r[2])
    print(f"{'function':<72} {'own s':>8} {'incl. s':>8}")
    for name, total, own in records:
        if own >= 0.05:
            print(f"{name[-72:]:<72} {own:8.2f} {total:8.2f}")
    small = [r for r in records if r[2] < 0.05]
    print(f"({len(small)} more functions under 0.05 s each, {sum(r[2] for r in small):.2f} s in all)")
    print(f"compiled functions: {len(records)}  compile (own, summed): {sum(r[2] for r in records):.1f} s  "
          f"simulate's compile_time: {data['compile_time']:.1f} s  process CPU: {data['cpu']:.1f} s  "
          f"wall: {data['wall']:.1f} s")


if __name__ == "__main__":
    main()
