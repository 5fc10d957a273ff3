"""Honest timings: numba's compile of the kernels a run needs is made before the engine's
call is timed, and reported apart (``compile_time``, or ``load_time`` when the kernel came
from the disk cache), so ``wall_time`` is the engine's time alone (docs/outputs.md)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ideal_control, idler_section
from webline import Scenario, SpeedProfile, simulate
from webline.outputs import summary

#: 100 steps of a five-element line: an engine call of milliseconds.
SCENARIO = Scenario(profile=SpeedProfile([(0.0, 1.0)]), control=ideal_control(), duration=0.01, dt=1e-4,
                    initial_tension=50.0)


def numba_compiles() -> int:
    """Compiles numba has made so far of the kernels a short fixed-step run calls (its cache misses)."""
    from webline.kernel.integrate import integrate_rk4_general
    from webline.kernel.rhs import line_rhs

    return sum(sum(f.stats.cache_misses.values()) for f in (integrate_rk4_general, line_rhs))


def test_a_second_run_in_the_same_process_compiles_nothing():
    """The first run compiles (compile_time > 0) exactly when numba records a compile; the
    second finds the kernels in memory: no compile or load time at all. summary.json
    carries both figures as the statistics have them."""
    before = numba_compiles()
    first = simulate(idler_section(), SCENARIO)
    compiled = numba_compiles() > before
    assert (first.statistics.compile_time > 0) == compiled
    if not compiled:
        assert first.statistics.compile_time == 0.0
    second = simulate(idler_section(), SCENARIO)
    assert second.statistics.compile_time == 0.0
    assert second.statistics.load_time == 0.0
    statistics = json.loads(json.dumps(summary(second)))["statistics"]
    assert statistics["compile time [s]"] == second.statistics.compile_time
    assert statistics["load time [s]"] == second.statistics.load_time
    assert statistics["wall time [s]"] == second.statistics.wall_time


#: Two runs in one process, printing their statistics as JSON (one line each).
RUNS = """
import json
from dataclasses import asdict
from conftest import ideal_control, idler_section
from test_run_timing import SCENARIO
from webline import simulate
for _ in range(2):
    print(json.dumps(asdict(simulate(idler_section(), SCENARIO).statistics)))
"""


def two_runs(cache: Path) -> list[dict]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(Path(__file__).parent))
    done = subprocess.run([sys.executable, "-c", RUNS], env=env, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


@pytest.mark.slow  # compiles the engine from an empty cache in a subprocess: minutes
def test_a_cold_run_reports_its_compile_apart_from_the_engine_time(tmp_path):
    """An empty cache: the first run compiles (seconds at least), and its engine time of 100
    steps stays far below that (a compile counted in would make it larger); the second run
    of the process compiles nothing. A new process with the cache loads, not compiles."""
    cold, warm = two_runs(tmp_path / "numba")
    assert cold["compile_time"] > 0
    assert cold["wall_time"] < cold["compile_time"]  # milliseconds of engine against seconds of compiling
    assert warm["compile_time"] == warm["load_time"] == 0.0
    loaded, again = two_runs(tmp_path / "numba")
    assert loaded["compile_time"] == 0.0 and loaded["load_time"] > 0
    assert again["compile_time"] == again["load_time"] == 0.0
