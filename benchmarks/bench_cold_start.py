"""Cold start: what a new user waits for, measured in subprocesses as they would run it.

    .venv/bin/python benchmarks/bench_cold_start.py            # --help, check, cold and warm EWL run
    .venv/bin/python benchmarks/bench_cold_start.py --check    # --help and check only (seconds)
    .venv/bin/python benchmarks/bench_cold_start.py --demo     # and `make demo` on a fresh clone

1. ``webline --help`` (best and median of five) and ``webline check
   examples/ewl/startup.toml``, side by side: five times each, interleaved, with the
   stable-step estimate computed (its disk cache emptied before the run: numba is
   imported and the estimate's compiled right-hand side loaded, as before that cache)
   and read from the entry the run before wrote (no numba). check has a numba cache of
   its own, warmed by one run first, so that the cold run below compiles everything
   (``--repeat N``: N of each instead of five).
   ``--baseline COMMIT`` adds check as that commit's code runs it (e.g. before the
   stability cache and the common units: ``--baseline 53029e2``), interleaved too.
2. ``webline run examples/ewl/startup.toml`` with a fresh, empty numba cache directory
   (``NUMBA_CACHE_DIR``): the cold run, every kernel compiled, first with
   ``WEBLINE_COMPILE_AHEAD=0`` (everything in the one process: the baseline), then as
   shipped (the generated loop in a second process, :mod:`webline.compile_ahead`), each
   into its own empty cache; then the same command again with the second cache: the warm
   run, every kernel loaded. Printed: the wall times, the ratios cold / one-process cold
   and cold / warm, the run's own ``compile time`` and ``load time`` from summary.json, and
   the compile seconds of each kernel, from numba's ``numba:compile`` events (inclusive:
   a kernel's time includes the functions it calls that compiled with it).
3. With ``--demo``: ``git clone`` of this checkout's HEAD into a temporary folder, and
   ``make demo`` there with an empty numba cache: venv, install and the demo run, the
   whole first experience (pip's own download cache is the user's, as for a user).

The goals (issue 14): a cold EWL run under 30 s, ``--help`` under 1 s, ``make demo`` on
a fresh clone under 2 minutes, on the project's machine class (2 cores). The machine's
load average is printed with each figure: other processes slow a compile down directly.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WEBLINE = Path(sys.executable).parent / "webline"
STARTUP = ROOT / "examples" / "ewl" / "startup.toml"
GOALS = {"cold EWL run": 30.0, "webline --help": 1.0, "webline check": 1.0, "make demo (fresh clone)": 120.0}

#: Runs `webline run` in this process with numba's compile events recorded; writes them as JSON.
_RECORDING_RUN = """
import json, sys, threading, time
from numba.core import event

spans, stack, lock = [], {}, threading.Lock()

class Listener(event.Listener):
    def on_start(self, e):
        with lock:
            stack.setdefault(threading.get_ident(), []).append(time.perf_counter())
    def on_end(self, e):
        with lock:
            start = stack[threading.get_ident()].pop()
        dispatcher = e.data["dispatcher"]
        function = getattr(dispatcher, "py_func", None)
        name = f"{function.__module__}.{function.__qualname__}" if function else str(dispatcher)
        spans.append({"kernel": name, "seconds": time.perf_counter() - start,
                      "depth": len(stack[threading.get_ident()])})

event.register("numba:compile", Listener())
record, sys.argv = sys.argv[1], ["webline", *sys.argv[2:]]
from webline.cli import app
try:
    app()
except SystemExit as done:
    code = done.code or 0
else:
    code = 0
json.dump(spans, open(record, "w"))
sys.exit(code)
"""


def load() -> str:
    try:
        return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    except OSError:
        return "load average unknown"


def timed(argv: list[str], env: dict, cwd: Path = ROOT, timeout: float = 3600) -> tuple[float, subprocess.CompletedProcess]:
    start = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, argv))} failed ({done.returncode}):\n{done.stdout[-3000:]}\n"
                         f"{done.stderr[-3000:]}")
    return seconds, done


def repeated(argv: list[str], env: dict, times: int = 5) -> tuple[float, float]:
    seconds = [timed(argv, env)[0] for _ in range(times)]
    return min(seconds), statistics.median(seconds)


def run_recorded(folder: Path, out: Path, env: dict) -> tuple[float, dict, list[dict]]:
    record = folder / f"{out.name}-compiles.json"
    seconds, _ = timed([sys.executable, "-c", _RECORDING_RUN, str(record), "run", str(STARTUP), "-o", str(out),
                        "--overwrite"], env)
    summary = json.loads((out / "summary.json").read_text())["statistics"]
    return seconds, summary, json.loads(record.read_text())


def kernel_table(spans: list[dict]) -> list[tuple[str, float, int]]:
    """Seconds per kernel (summed over its compiles), outermost first."""
    totals: dict[str, list] = {}
    for span in spans:
        entry = totals.setdefault(span["kernel"], [0.0, span["depth"], 0])
        entry[0] += span["seconds"]
        entry[1] = min(entry[1], span["depth"])
        entry[2] += 1
    return sorted(((name, t, depth) for name, (t, depth, _) in totals.items()), key=lambda r: (r[2], -r[1]))


def demo(env: dict) -> float:
    """`make demo` in a fresh clone of HEAD, with an empty numba cache [s]."""
    with tempfile.TemporaryDirectory(prefix="webline-demo-") as scratch:
        clone = Path(scratch) / "webline"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
        fresh = {**env, "NUMBA_CACHE_DIR": str(Path(scratch) / "numba")}
        fresh.pop("VIRTUAL_ENV", None)
        seconds, _ = timed(["make", "demo"], fresh, cwd=clone)
        return seconds


def check_side_by_side(folder: Path, base_env: dict, baseline: str | None, times: int = 5) -> float:
    """``webline check`` with the estimate computed and read (and, given ``baseline``, a
    commit, as that commit's code runs it), interleaved; prints the best and median of each
    and the ratios, returns the median of the read ones (what a user's next check costs)."""
    argv = [sys.executable, "-c", "from webline.cli import app; app()", "check", str(STARTUP)]
    kinds = {"estimate computed (numba loaded)": {**base_env, "NUMBA_CACHE_DIR": str(folder / "numba")}}
    kinds["estimate read (no numba)"] = kinds["estimate computed (numba loaded)"]
    if baseline:
        source = folder / "baseline"
        source.mkdir(parents=True)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", baseline, "src"], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(source)], input=archive, check=True)
        kinds[f"as {baseline}"] = {**base_env, "NUMBA_CACHE_DIR": str(source / "numba"),
                                   "PYTHONPATH": str(source / "src")}
    stored = folder / "stability"  # webline.cache.stability_cache_dir(): beside NUMBA_CACHE_DIR
    for name, env in kinds.items():
        if name != "estimate read (no numba)":  # warm numba's cache (the estimate's right-hand side)
            warm_up, _ = timed(argv, env)
            print(f"webline check {name}: first run {warm_up:6.2f} s (compiles)   ({load()})")
    seconds: dict[str, list[float]] = {name: [] for name in kinds}
    for _ in range(times):
        for name, env in kinds.items():
            if name == "estimate computed (numba loaded)":
                shutil.rmtree(stored, ignore_errors=True)
            seconds[name].append(timed(argv, env)[0])
    medians = {name: statistics.median(values) for name, values in seconds.items()}
    read = medians["estimate read (no numba)"]
    for name, values in seconds.items():
        print(f"webline check, {name:<34} best {min(values):6.2f} s  median {medians[name]:6.2f} s"
              f"  {medians[name] / read:5.2f} x read")
    print(f"  ({load()})")
    return read


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demo", action="store_true", help="also time `make demo` on a fresh clone (minutes)")
    parser.add_argument("--check", action="store_true", help="time --help and check only (no EWL runs)")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each check variant (default 5)")
    parser.add_argument("--baseline", metavar="COMMIT", help="also time check as COMMIT's code runs it (its src/ "
                        "extracted with git archive, first on PYTHONPATH), interleaved with this tree's")
    options = parser.parse_args()
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="webline-cold-") as scratch:
        folder = Path(scratch)
        env = {**os.environ, "NUMBA_CACHE_DIR": str(folder / "numba"), "MPLBACKEND": "Agg",
               "MPLCONFIGDIR": str(folder / "matplotlib")}
        print(f"machine: {os.cpu_count()} cores, {load()}")
        best, median = repeated([str(WEBLINE), "--help"], env)
        figures["webline --help"] = median
        print(f"webline --help                     best {best:6.2f} s  median {median:6.2f} s   ({load()})")
        figures["webline check"] = check_side_by_side(folder / "check", env, options.baseline, options.repeat)
        if not options.check:
            runs(folder, env, figures)
    if options.demo:
        if shutil.which("make") is None or shutil.which("git") is None:
            raise SystemExit("--demo needs make and git")
        seconds = demo({k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"})
        figures["make demo (fresh clone)"] = seconds
        print(f"make demo on a fresh clone         {seconds:7.1f} s   ({load()})")
    print("against the goals (issue 14):")
    for name, goal in GOALS.items():
        if name in figures:
            value = figures[name]
            print(f"  {name:<26} {value:8.2f} s   goal {goal:6.0f} s   {value / goal:5.2f} x the goal")


def runs(folder: Path, env: dict, figures: dict[str, float]) -> None:
    """The cold EWL run into an empty numba cache with everything compiled in the one
    process (the baseline), the cold run as shipped (the generated loop compiled in a
    second process, webline.compile_ahead) into another, then the warm one."""
    one_process = {**env, "NUMBA_CACHE_DIR": str(folder / "alone-cache" / "numba"), "WEBLINE_COMPILE_AHEAD": "0"}
    alone, alone_stats, _ = run_recorded(folder, folder / "alone", one_process)
    print(f"cold run, one process (baseline)   {alone:7.1f} s wall; compile time "
          f"{alone_stats['compile time [s]']:.1f} s, engine {alone_stats['wall time [s]']:.2f} s   ({load()})")
    cold, cold_stats, spans = run_recorded(folder, folder / "cold", env)
    figures["cold EWL run"] = cold
    print(f"cold run (empty numba cache)       {cold:7.1f} s wall; compile time {cold_stats['compile time [s]']:.1f} s,"
          f" engine {cold_stats['wall time [s]']:.2f} s   ({load()})")
    print(f"cold / cold in one process         {cold / alone:7.2f}")
    warm, warm_stats, warm_spans = run_recorded(folder, folder / "warm", env)
    print(f"warm run (the cache of the cold)   {warm:7.1f} s wall; load time {warm_stats['load time [s]']:.2f} s,"
          f" compile time {warm_stats['compile time [s]']:.2f} s, engine {warm_stats['wall time [s]']:.2f} s"
          f"   ({load()})")
    print(f"cold / warm                        {cold / warm:7.1f}")
    print("compile seconds per kernel (cold run; indented: compiled inside the one above; the generated loop,\n"
          "compiled in the second process, is not among them: the run's compile time includes its wait for it)")
    for name, seconds, depth in kernel_table(spans):
        print(f"  {'  ' * depth}{name:<60} {seconds:7.2f} s")
    if warm_spans:
        print(f"warm run compiled {len(warm_spans)} function(s) again: "
              + ", ".join(sorted({s['kernel'] for s in warm_spans})))


if __name__ == "__main__":
    main()
