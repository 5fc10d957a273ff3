"""The generated loop compiled in a second process while the run compiles the rest
(webline.compile_ahead, issue 14's cold start): the run loads the loop that process put
in numba's cache, and its numbers are the ones of a run that compiled everything
itself, bit for bit (the same source and types); a second process that dies only means
the run compiles the loop itself; no second process outlives the run or its parent."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ideal_control, idler_section
from webline import Scenario, SpeedProfile, simulate
from webline import compile_ahead
from webline.errors import LineDefinitionError

#: A cold EWL start-up of 100,000 steps (the generated kernel's threshold) in this
#: subprocess; prints a digest of every saved array and who compiled the loop.
COLD_RUN = """
import hashlib, json, sys
import numpy as np
from webline import simulate
from webline.examples.ewl import ewl_line, ewl_startup_scenario
result = simulate(ewl_line(), ewl_startup_scenario(duration=10.0))
loop = next(m for n, m in sys.modules.items() if n.startswith("webline_generated_rk4_")).integrate_states
arrays = (result.time, result.states, result.roller_outputs, result.span_outputs)
print(json.dumps({"digest": hashlib.sha256(b"".join(np.ascontiguousarray(a).tobytes() for a in arrays)).hexdigest(),
                  "compiled here": sum(loop.stats.cache_misses.values()),
                  "loaded": sum(loop.stats.cache_hits.values()), "rows": len(result.time)}))
"""

#: Put on PYTHONPATH, it ends the second process as it starts (the run's own process goes on).
KILL_SECOND_PROCESS = """
import os, sys
if "child_main" in " ".join(getattr(sys, "orig_argv", [])):
    os._exit(1)
"""


def cold_run(tmp_path: Path, name: str, ahead: str, pythonpath: str | None = None) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / name / "numba"), WEBLINE_COMPILE_AHEAD=ahead)
    env.pop("WEBLINE_KERNEL", None)
    env.pop("WEBLINE_KERNEL_DIR", None)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", COLD_RUN], env=env, capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.splitlines()[-1])


@pytest.mark.slow  # three cold compiles of the EWL kernels in subprocesses: a minute or more
def test_the_loop_compiled_in_a_second_process_gives_the_same_numbers(tmp_path):
    """Empty caches each. With the second process the run loads the loop (numba's cache
    hit, no miss here); with it off, or dead at its start, the run compiles the loop
    itself; every saved array is the same bit for bit in all three."""
    assert os.cpu_count() and os.cpu_count() > 1, "the project's machines have two cores or more"
    ahead = cold_run(tmp_path, "ahead", "1")
    alone = cold_run(tmp_path, "alone", "0")
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "sitecustomize.py").write_text(KILL_SECOND_PROCESS)
    dead = cold_run(tmp_path, "dead", "1", pythonpath=str(tmp_path / "site"))
    assert ahead["compiled here"] == 0 and ahead["loaded"] == 1, ahead
    assert alone["compiled here"] == 1, alone
    assert dead["compiled here"] == 1, dead
    assert ahead["rows"] == alone["rows"] == dead["rows"] > 900  # 10 s saved every 0.01 s
    assert ahead["digest"] == alone["digest"] == dead["digest"]


def test_a_run_refused_before_it_needs_the_loop_stops_the_second_process(monkeypatch):
    """A dt above the stability limit is refused after the second process started: the
    refusal reaches the caller, and the process is ended, not left compiling."""
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    try:
        monkeypatch.setattr(compile_ahead, "start_for_run",
                            lambda *args: (compile_ahead.AheadCompile(sleeper, None, []), 0.0))
        scenario = Scenario(profile=SpeedProfile([(0.0, 1.0)]), control=ideal_control(), duration=1.0, dt=0.5,
                            initial_tension=50.0)
        with pytest.raises(LineDefinitionError, match="stability limit"):
            simulate(idler_section(), scenario)
        assert sleeper.poll() is not None
    finally:
        if sleeper.poll() is None:
            sleeper.kill()
            sleeper.wait()


#: A stand-in for a generated module: its 'loop' takes a minute to compile.
SLOW_MODULE = """
import time
class Slow:
    def compile(self, signature):
        time.sleep(60)
loop = Slow()
"""

#: Starts the second process for SLOW_MODULE, prints its pid and exits at once.
PARENT = """
import os, pickle, subprocess, sys
child = subprocess.Popen([sys.executable, "-c", "from webline.compile_ahead import child_main; child_main()"],
                         stdin=subprocess.PIPE)
child.stdin.write(pickle.dumps({"path": sys.argv[1], "module": "slow_stand_in", "function": "loop",
                                "signature": None, "parent": os.getpid()}))
child.stdin.close()
print(child.pid, flush=True)
"""


def _alive(pid: int) -> bool:
    """Running (a zombie waiting for a reaper that does not reap is not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads process states from /proc (Linux)")
def test_the_second_process_ends_when_its_parent_does(tmp_path):
    """Its parent gone (killed, or its thread that started it abandoned), the second
    process stops within a second instead of compiling on for nobody."""
    module = tmp_path / "slow_stand_in.py"
    module.write_text(SLOW_MODULE)
    parent = subprocess.run([sys.executable, "-c", PARENT, str(module)], capture_output=True, text=True, timeout=60)
    assert parent.returncode == 0, parent.stderr
    child = int(parent.stdout.split()[0])
    deadline = time.monotonic() + 30.0  # its watch polls every 0.25 s; the rest is a loaded machine's slack
    while _alive(child) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(child)


def test_the_request_the_second_process_reads_is_picklable_numba_types():
    """The loop's types go to the second process pickled: numba's types survive the trip
    equal, so it compiles exactly the signature this process will look up."""
    import numpy as np

    from webline.kernel import loading
    from webline.kernel.outputs import save_state_row

    arguments = (0, 0.0, np.zeros(3), np.zeros(2, dtype=np.int64), np.zeros(2), np.zeros(1), np.zeros((1, 3)),
                 np.zeros((1, 2), dtype=np.int64), np.zeros((1, 2)))
    wanted = loading.signature(save_state_row, arguments)
    assert pickle.loads(pickle.dumps(wanted)) == wanted
