"""Faults injected on purpose (issue 13): interrupts, killed workers, hostile sizes and inputs.

What each test checks is a property of the files on disk or of the processes left, never
a timing: an interrupted write leaves the previous set or nothing; a killed worker's
chunk is retried or recorded failed and the sweep goes on; a terminated sweep leaves no
process; oversized inputs are refused with the field, the size and the way out; the
same input gives bit-identical files. Subprocesses use the worktree's ``webline``
command and one warm numba cache (``NUMBA_CACHE_DIR``, docs/development.md).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sweep_cases import SWEEP, STARTUP, edit, write_sweep
from webline import Idler, Line, Span, simulate
from webline.cli import app
from webline.errors import LineDefinitionError
from webline.files import FileFormatError

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
WEBLINE = Path(sys.executable).with_name("webline")


def command_env() -> dict[str, str]:
    """The environment of a ``webline`` subprocess: one warm kernel cache, no display."""
    return {**os.environ, "NUMBA_CACHE_DIR": str(ROOT / ".cache" / "numba"), "MPLBACKEND": "Agg",
            "MPLCONFIGDIR": str(ROOT / ".cache" / "matplotlib")}


def digest(folder: Path) -> dict[str, str]:
    """sha256 of every file of a folder (hidden ones too), by name."""
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def copy_line(tmp_path: Path, old: str = "", new: str = "", name: str = "line.toml") -> Path:
    """The EWL line file with one edit, beside a copy of its start-up scenario."""
    text = (EXAMPLES / "ewl" / "line.toml").read_text()
    if old:
        assert old in text, old
        text = text.replace(old, new, 1)
    (tmp_path / name).write_text(text)
    return tmp_path / name


def copy_scenario(tmp_path: Path, old: str = "", new: str = "", name: str = "startup.toml") -> Path:
    text = (EXAMPLES / "ewl" / "startup.toml").read_text()
    if old:
        assert old in text, old
        text = text.replace(old, new, 1)
    (tmp_path / name).write_text(text)
    if not (tmp_path / "line.toml").exists():
        copy_line(tmp_path)
    return tmp_path / name


def error_of(*args) -> str:
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exit_code == 1, result.output
    return " ".join(result.output.split())


# -- plausibility bounds, names, output_interval ----------------------------------------------

def test_a_span_of_1e300_m_is_refused_naming_the_span_length_and_its_plausible_range(tmp_path):
    line = copy_line(tmp_path, 'length = "1.0 m"', 'length = "1e300 m"')
    message = error_of("check", line)
    assert "element[2] 'span 1'.length: is not a plausible span length: expected between 0.0001 and 1000 m" in message


def test_a_modulus_of_1e300_is_named_as_the_modulus_not_as_a_too_stiff_step(tmp_path):
    line = copy_line(tmp_path, 'modulus = "4.8 GPa"', 'modulus = "1e300 Pa"')
    message = error_of("check", line)
    assert "web.modulus: is not a plausible web modulus: expected between 10000 and 1.2e+12 Pa" in message
    assert "stiff" not in message


def test_the_python_api_applies_the_same_bounds(web):
    from conftest import ideal_roller

    with pytest.raises(LineDefinitionError, match="^idler: field 'radius': is not a plausible roller radius: expected between 0.0001 and 5 m"):
        Line(web=web, elements=[ideal_roller("A"), Span(name="a", length=1.0),
                                Idler(name="idler", radius=50.0, inertia=1e-3, wrap=1.0),  # 50 m: cm typed as m
                                Span(name="b", length=1.0), ideal_roller("C")])


@pytest.mark.parametrize("name, shown", [("span\\n1", "'\\n'"), ("span\\u00001", "'\\x00'")])
def test_element_names_must_be_printable(tmp_path, name, shown):
    line = copy_line(tmp_path, 'name = "span 1"', f'name = "{name}"')
    message = error_of("check", line)
    assert f".name: must be printable text; it holds the control character {shown}" in message


def test_an_output_interval_longer_than_the_duration_is_an_error(tmp_path):
    scenario = copy_scenario(tmp_path, 'output_interval = "0.01 s"', 'output_interval = "200 s"')
    message = error_of("check", scenario)
    assert "output_interval: is longer than the duration (120 s): the run would save only its initial state" in message


def test_a_scenario_whose_line_is_itself_is_told_so(tmp_path):
    scenario = copy_scenario(tmp_path, 'line = "line.toml"', 'line = "self.toml"', name="self.toml")
    message = error_of("check", scenario)
    assert "line: names this very file ('self.toml')" in message
    assert "[web]" in message and "missing the [web] table" not in message


def test_a_circle_of_scenario_files_is_told_so(tmp_path):
    first = copy_scenario(tmp_path, 'line = "line.toml"', 'line = "b.toml"', name="a.toml")
    copy_scenario(tmp_path, 'line = "line.toml"', 'line = "a.toml"', name="b.toml")
    message = error_of("check", first)
    assert "line: names 'b.toml', which names this file back (line = 'a.toml'): a circle of scenario files" in message


# -- output folders --------------------------------------------------------------------------

def test_an_output_folder_that_is_a_file_is_told_so(tmp_path):
    scenario = copy_scenario(tmp_path)
    (tmp_path / "out").write_text("not a folder")
    assert error_of("run", scenario, "-o", tmp_path / "out").endswith(
        "out: is a file, not a folder; give a folder for the results (it is created if needed)")
    assert "cannot be created: " + str(tmp_path / "out") + " is a file, not a folder" in error_of(
        "run", scenario, "-o", tmp_path / "out" / "sub")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere: no folder can be made unwritable")
def test_an_output_folder_that_cannot_be_created_is_told_so(tmp_path):
    scenario = copy_scenario(tmp_path)
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    assert "cannot be created: no permission to write in" in error_of("run", scenario, "-o", locked / "out")


# -- size guards -------------------------------------------------------------------------------

#: Forks and execs a command from a bare interpreter and prints the child's exit code and
#: peak resident memory (kB): Linux keeps a child's ru_maxrss across exec, so a child
#: forked from the test process itself would report the test process's size.
PEAK_RSS = """
import os, sys
pid = os.fork()
if pid == 0:
    os.execv(sys.argv[1], sys.argv[1:])
_, status, usage = os.wait4(pid, 0)
print(os.waitstatus_to_exitcode(status), usage.ru_maxrss)
"""


def run_with_peak_memory(args: list[str]) -> tuple[int, str, int]:
    """(exit code, stderr, peak resident memory [kB]) of a command, measured by the kernel."""
    done = subprocess.run([sys.executable, "-S", "-c", PEAK_RSS, *args], env=command_env(),
                          capture_output=True, text=True)
    code, peak = done.stdout.split()[-2:]
    return int(code), " ".join(done.stderr.split()), int(peak)


def test_a_run_saving_20_million_samples_is_refused_before_it_allocates(tmp_path):
    """2,000 s saved every 1e-4 s: 20 million rows of over 300 values (50 GB). The child's peak
    resident memory is read from the kernel (wait4), and must stay below 300 MB."""
    scenario = copy_scenario(tmp_path, 'output_interval = "0.01 s"', 'output_interval = "1e-4 s"')
    text = scenario.read_text().replace('duration = "120 s"', 'duration = "2000 s"')
    scenario.write_text(text)
    code, stderr, peak = run_with_peak_memory([str(WEBLINE), "run", str(scenario), "-o", str(tmp_path / "out")])
    assert code == 1, stderr
    assert "output_interval: the run would save 20,000,002 samples (one every 0.0001 s over 2000 s)" in stderr
    assert "above the limit of 2 GB: raise output_interval to" in stderr and "--max-memory" in stderr
    assert peak < 300 * 1024, f"{peak / 1024:.0f} MB resident"  # ru_maxrss is in kB on Linux


def test_the_run_size_limit_is_a_python_keyword_too():
    from webline.examples.ewl import ewl_line, ewl_startup_scenario

    line = ewl_line()
    # 100 steps of 1e-4 s, each saved: 102 rows (the engine's n // every + 2) of 2.7 kB, 273 kB
    scenario = dataclasses.replace(ewl_startup_scenario(), duration=0.01, output_interval=1e-4)
    with pytest.raises(LineDefinitionError, match="field .output_interval.: the run would save 102 samples"):
        simulate(line, scenario, max_memory=100_000)
    assert len(simulate(line, scenario, max_memory=1e6).time) == 101  # allowed more, it runs: t = 0 and 100 steps


@pytest.mark.parametrize("spec, where, count", [
    ('range = { start = 0.1, stop = 0.3, num = 1000000000 }', "parameter[1] 'idler 9.cof'.range.num", "1,000,000,000"),
    ('range = { start = 0.1, stop = 0.3, step = 1e-10 }', "parameter[1] 'idler 9.cof'.range.step", "2,000,000,001"),
])
def test_a_sweep_axis_of_a_billion_values_is_refused(tmp_path, spec, where, count):
    path = write_sweep(tmp_path, edit(SWEEP, 'values = [0.10, 0.30]', spec))
    message = error_of("sweep", path, "-o", tmp_path / "out")
    assert f"{where}: gives {count} scenarios" in message
    assert "above the limit of 1,000,000" in message and "--max-scenarios" in message
    assert not (tmp_path / "out").exists()


def test_a_billion_random_samples_are_refused(tmp_path):
    text = edit(SWEEP, 'values = [0.10, 0.30]', 'uniform = { low = 0.1, high = 0.3 }')
    path = write_sweep(tmp_path, edit(text, "chunk_size = 3", "chunk_size = 3\nsamples = 1000000000"))
    message = error_of("sweep", path, "-o", tmp_path / "out")
    assert "samples: gives 4,000,000,000 scenarios" in message  # 2 speeds x 2 weights x 1e9 draws


def test_the_sweep_limit_is_a_flag_and_a_keyword(tmp_path):
    from webline.sweep.spec import read_sweep

    path = write_sweep(tmp_path, SWEEP)  # 2 x 2 x 2 = 8 scenarios
    with pytest.raises(FileFormatError, match="parameter: gives 8 scenarios, .* above the limit of 4"):
        read_sweep(path, max_scenarios=4)
    assert read_sweep(path, max_scenarios=8).size == 8
    assert "above the limit of 7" in error_of("sweep", path, "-o", tmp_path / "out", "--max-scenarios", "7")


def test_an_audit_over_a_trillion_speeds_is_refused(tmp_path):
    message = error_of("audit", EXAMPLES / "ewl" / "line.toml", "--speed-range", "1 fpm:1e9 fpm:0.001 fpm")
    assert "speed range': gives 999,999,999,002 speeds" in message and "--max-points" in message
    assert "above the limit of 3" in error_of("audit", EXAMPLES / "ewl" / "line.toml", "--speed-range",
                                              "100 fpm:400 fpm:50", "--max-points", "3")


def test_oversized_sweep_and_audit_fail_in_little_memory(tmp_path):
    """The sweep over a billion values and the audit over a trillion speeds are refused
    before anything of that size is allocated: each command's peak resident memory, read
    from the kernel, stays below 300 MB (the issue's bound; the interpreter with numba,
    pandas and pint loaded is about 240 MB of it)."""
    sweep = write_sweep(tmp_path, edit(SWEEP, 'values = [0.10, 0.30]',
                                       'range = { start = 0.1, stop = 0.3, num = 1000000000 }'))
    for args in ([str(WEBLINE), "sweep", str(sweep), "-o", str(tmp_path / "out")],
                 [str(WEBLINE), "audit", str(EXAMPLES / "ewl" / "line.toml"), "--speed-range", "1 fpm:1e9 fpm:0.001 fpm"]):
        code, stderr, peak = run_with_peak_memory(args)
        assert code == 1 and "above the limit of" in stderr, stderr
        assert peak < 300 * 1024, f"{args[1]}: {peak / 1024:.0f} MB resident"


def test_running_out_of_memory_is_reported_as_such_not_as_a_bug(tmp_path, monkeypatch):
    engine = sys.modules["webline.simulate"]  # the module (the package's ``simulate`` is the function)

    def no_memory(*args, **kwargs):
        raise MemoryError()

    monkeypatch.setattr(engine, "simulate", no_memory)
    message = error_of("run", copy_scenario(tmp_path), "-o", tmp_path / "out")
    assert "out of memory: the machine could not give this command the memory it needs" in message
    assert "bug" not in message


# -- output sets ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def short_run():
    """The EWL start-up, 0.05 s of it: a real result to write."""
    from webline.examples.ewl import ewl_line, ewl_startup_scenario

    return simulate(ewl_line(), dataclasses.replace(ewl_startup_scenario(), duration=0.05))


def test_a_run_set_names_its_files_and_a_second_run_refuses_the_folder(tmp_path, short_run):
    from webline.outputs import write_outputs
    from webline.outputset import OutputFolderError

    written = write_outputs(short_run, tmp_path, plots=False)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["files"] == ["result.parquet", "summary.json"]
    assert set(written.values()) == {tmp_path / "result.parquet", tmp_path / "summary.json"}
    with pytest.raises(OutputFolderError, match="already holds the run set .* give --overwrite"):
        write_outputs(short_run, tmp_path)


def test_overwrite_replaces_the_whole_set_and_leaves_other_files_alone(tmp_path, short_run):
    from webline.outputs import write_outputs

    write_outputs(short_run, tmp_path, csv=True, plots=False)
    (tmp_path / "notes.txt").write_text("mine")
    write_outputs(short_run, tmp_path, plots=False, overwrite=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["manifest.json", "notes.txt", "result.parquet",
                                                          "summary.json"]  # the old set's CSV went with it


def test_a_signal_during_the_renames_waits_until_the_set_is_whole():
    from webline import signals

    with signals.interrupts():
        with pytest.raises(signals.Interrupted) as caught:
            with signals.deferred():
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.05)  # the handler has run by now, and held the signal
                finished = True
        assert finished and caught.value.exit_status == 143


@pytest.mark.parametrize("signum, status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_an_interrupt_while_writing_keeps_the_previous_set_byte_for_byte(tmp_path, monkeypatch, signum, status):
    """A signal delivered while the plots of a second run are drawn (in-process, through the command)."""
    scenario = copy_scenario(tmp_path)
    out = tmp_path / "out"
    first = CliRunner().invoke(app, ["run", str(scenario), "-o", str(out), "--duration", "0.05 s", "--no-plots"])
    assert first.exit_code == 0, first.output
    before = digest(out)

    import webline.plots

    def plot_then_interrupted(result, folder):
        os.kill(os.getpid(), signum)
        time.sleep(0.05)
        raise AssertionError("the signal should have stopped the command")

    monkeypatch.setattr(webline.plots, "plot_result", plot_then_interrupted)
    second = CliRunner().invoke(app, ["run", str(scenario), "-o", str(out), "--duration", "0.1 s", "--overwrite"])
    assert second.exit_code == status, second.output
    assert f"interrupted by {signal.Signals(signum).name}" in second.output
    assert f"nothing written; {out} keeps its previous results" in " ".join(second.output.split())
    assert digest(out) == before
    assert not list(out.glob(".*"))  # no staging folder left


def test_the_engine_releases_the_gil_so_the_main_thread_runs_while_it_integrates(monkeypatch):
    """A signal can act during a run only if the main thread gets to run while the engine
    integrates (signals.interruptible). With the engine in a helper thread, the main thread
    counts its wake-ups until the engine is done: a kernel holding the GIL would let it wake
    at most once or twice (before the call starts and after it returns); 300,000 general
    kernel steps (about a second) give dozens of wake-ups 10 ms apart."""
    import threading

    from conftest import idler_section, ideal_control
    from webline import Scenario, SpeedProfile

    monkeypatch.setenv("WEBLINE_KERNEL", "general")  # warm in the suite; no new topology to compile
    line = idler_section()
    scenario = Scenario(profile=SpeedProfile([(0.0, 2.0)]), duration=30.0, control=ideal_control(),
                        initial_tension=90.0, dt=1e-4, output_interval=1.0)
    simulate(line, dataclasses.replace(scenario, duration=0.01, output_interval=0.01))  # compiled before the count
    engine = threading.Thread(target=simulate, args=(line, scenario))
    engine.start()
    wakes = 0
    while engine.is_alive():
        wakes += 1
        time.sleep(0.01)
    engine.join()
    assert wakes >= 20, f"the main thread woke {wakes} times while the engine ran"


@pytest.mark.slow
def test_ctrl_c_during_a_long_run_stops_it_at_once_with_nothing_written(tmp_path):
    """SIGINT to `webline run` of a 2,000 s run (millions of steps in one engine call): the
    command stops within 10 s of the signal (the engine alone takes far longer) with exit
    status 130, says that nothing was written, and leaves no output folder behind."""
    scenario = copy_scenario(tmp_path)
    out = tmp_path / "out"
    process = subprocess.Popen([str(WEBLINE), "run", str(scenario), "-o", str(out), "--duration", "2000 s",
                                "--no-plots"], env=command_env(), stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
    time.sleep(8.0)  # past the start-up: compiling or loading the engine, or integrating
    assert process.poll() is None, process.stderr.read()
    process.send_signal(signal.SIGINT)
    status = process.wait(timeout=10)
    stderr = " ".join(process.stderr.read().split())
    assert status == 130 and "interrupted by SIGINT" in stderr and "nothing written" in stderr, stderr
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.slow
def test_sigterm_at_random_moments_of_a_run_leaves_a_whole_set_old_or_new(tmp_path):
    """Real subprocesses, SIGTERM as soon as the staging folder appears and later: each time the
    folder holds either the first run's files unchanged or the complete second set."""
    scenario = copy_scenario(tmp_path)
    out = tmp_path / "out"
    base = [str(WEBLINE), "run", str(scenario), "-o", str(out)]
    subprocess.run(base + ["--duration", "0.05 s", "--no-plots"], env=command_env(), check=True, capture_output=True)
    before = digest(out)
    outcomes = set()
    for delay in (0.0, 0.3, 1.0):
        process = subprocess.Popen(base + ["--duration", "0.1 s", "--overwrite"], env=command_env(),
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while not list(out.glob(".set.*.tmp")) and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.002)
        time.sleep(delay)
        process.send_signal(signal.SIGTERM)
        status = process.wait(timeout=60)
        stderr = process.stderr.read()
        after = digest(out)
        if after == before:
            outcomes.add("previous")
            assert status == 143 and "interrupted by SIGTERM" in stderr and "keeps its previous results" in stderr
        else:
            outcomes.add("new")
            manifest = json.loads((out / "manifest.json").read_text())
            assert set(manifest["files"]) | {"manifest.json"} == set(after), "a mixed folder"
            summary = json.loads((out / "summary.json").read_text())
            assert math.isclose(summary["statistics"]["simulated time [s]"], 0.1)
            subprocess.run(base + ["--duration", "0.05 s", "--no-plots", "--overwrite"], env=command_env(),
                           check=True, capture_output=True)
            before = digest(out)
        assert not list(out.glob(".set.*.tmp"))
    assert "previous" in outcomes


def test_the_same_run_twice_gives_bit_identical_files(tmp_path):
    scenario = copy_scenario(tmp_path)
    for name in ("a", "b"):
        result = CliRunner().invoke(app, ["run", str(scenario), "-o", str(tmp_path / name), "--duration", "0.1 s",
                                          "--csv", "--no-plots"])
        assert result.exit_code == 0, result.output
    a, b = digest(tmp_path / "a"), digest(tmp_path / "b")
    for name in ("result.parquet", "result.csv"):
        assert a[name] == b[name], name
    summaries = [json.loads((tmp_path / n / "summary.json").read_text()) for n in ("a", "b")]
    for summary in summaries:
        for timing in ("wall time [s]", "compile time [s]", "load time [s]"):  # measurements of the machine
            summary["statistics"].pop(timing)
    assert summaries[0] == summaries[1]


# -- sweeps: dead workers, raising chunks, SIGTERM, resume ------------------------------------

#: 4 scenarios of 0.2 s, one per chunk: small enough for subprocess tests.
TINY = edit(edit(SWEEP, 'chunk_size = 3', 'chunk_size = 1'), '"scenario.duration" = "2 s"', '"scenario.duration" = "0.2 s"')
TINY = edit(TINY, 'values = ["0 lbf", "3.4 lbf"]', 'values = ["0 lbf"]')


@dataclasses.dataclass
class FaultyPlan:
    """Wraps a SweepPlan; building scenario ``victim`` kills the worker (or raises), up to ``times`` times.

    The count of faults already done lives in a file, so it survives the killed process.
    """

    plan: object
    victim: int
    fault: str
    times: int
    ledger: str

    def __getattr__(self, name):
        if name.startswith("__") or name == "plan":  # pickling looks these up before plan is set
            raise AttributeError(name)
        return getattr(self.plan, name)

    def build(self, index):
        if index == self.victim:
            ledger = Path(self.ledger)
            done = int(ledger.read_text()) if ledger.exists() else 0
            if done < self.times:
                ledger.write_text(str(done + 1))
                if self.fault == "kill":
                    os.kill(os.getpid(), signal.SIGKILL)
                raise RuntimeError("injected fault")
        return self.plan.build(index)


def faulty(tmp_path, fault: str, times: int):
    from webline.sweep.spec import read_sweep

    return FaultyPlan(read_sweep(write_sweep(tmp_path, TINY)), victim=2, fault=fault, times=times,
                      ledger=str(tmp_path / "ledger"))


@pytest.mark.slow
@pytest.mark.parametrize("fault", ["kill", "raise"])
def test_a_chunk_that_fails_once_is_retried_and_the_sweep_completes(tmp_path, fault):
    from webline.sweep import load_results
    from webline.sweep.runner import InlineExecutor, ProcessExecutor, run_sweep

    plan = faulty(tmp_path, fault, times=1)
    executor = ProcessExecutor(1) if fault == "kill" else InlineExecutor()
    report = run_sweep(plan, tmp_path / "out", executor=executor)
    executor.close()
    frame = load_results(tmp_path / "out")
    assert report.failed == 0 and sorted(frame["scenario"]) == [0, 1, 2, 3]
    assert (frame["status"] == "finished").all()
    assert (tmp_path / "ledger").read_text() == "1"  # the fault did happen, once


@pytest.mark.slow
@pytest.mark.parametrize("fault, reason", [
    ("kill", "the worker process was killed by SIGKILL (often the out-of-memory killer) while running this chunk, "
             "on each of 2 attempts"),
    ("raise", "the chunk raised RuntimeError: injected fault (2 attempts)"),
])
def test_a_chunk_that_always_fails_is_recorded_failed_with_the_reason_and_the_rest_finish(tmp_path, fault, reason):
    from webline.sweep import load_results
    from webline.sweep.runner import ProcessExecutor, run_sweep

    plan = faulty(tmp_path, fault, times=99)
    executor = ProcessExecutor(1)
    report = run_sweep(plan, tmp_path / "out", executor=executor)
    executor.close()
    frame = load_results(tmp_path / "out").set_index("scenario")
    assert report.failed == 1
    assert frame.loc[2, "status"] == "failed" and frame.loc[2, "message"] == reason
    assert (frame.drop(index=2)["status"] == "finished").all()
    assert (tmp_path / "ledger").read_text() == "2"  # tried twice, not more
    # resume: the failed chunk is stored (with its reason), nothing is left to run
    resumed = run_sweep(plan.plan, tmp_path / "out", resume=True, executor=ProcessExecutor(1))
    assert resumed.chunks_run == 0


def group_processes(group: int) -> list[str]:
    """Processes (pid and command) of a process group still alive, zombies excluded."""
    alive = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == group and fields[0] != "Z":
            alive.append(stat.parent.name + " " + (stat.parent / "cmdline").read_bytes().replace(b"\0", b" ").decode()[:80])
    return alive


@pytest.mark.slow
@pytest.mark.parametrize("executor", [[], ["--dask-local", "1"]], ids=["process pool", "dask"])
def test_sigterm_to_a_sweep_stops_it_leaves_no_process_and_resume_finishes_it(tmp_path, executor):
    from webline.sweep import SweepStore, load_results

    if executor:
        pytest.importorskip("dask.distributed")
    sweep = write_sweep(tmp_path, edit(TINY, 'values = [0.10, 0.30]', 'values = [0.10, 0.15, 0.20, 0.25, 0.30, 0.35]'))
    folder = tmp_path / "out"
    process = subprocess.Popen([str(WEBLINE), "sweep", str(sweep), "-o", str(folder), *executor], env=command_env(),
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and process.poll() is None:
        if len(list((folder / "chunks").glob("chunk-*.parquet"))) >= 1:
            break
        time.sleep(0.01)
    assert process.poll() is None, f"the sweep ended before it could be stopped: {process.stderr.read()}"
    assert len(group_processes(process.pid)) >= 3  # the command, a worker and a helper (forkserver, tracker) at least
    process.send_signal(signal.SIGTERM)  # to the command only, as `kill PID` does
    status = process.wait(timeout=60)
    stored = len(list((folder / "chunks").glob("chunk-*.parquet")))
    stderr = " ".join(process.stderr.read().split())
    assert status == 143, stderr
    assert "interrupted by SIGTERM" in stderr and "of 12 scenarios stored in" in stderr
    assert "continue with --resume" in stderr and "Traceback" not in stderr
    left = group_processes(process.pid)
    for _ in range(50):
        if not left:
            break
        time.sleep(0.1)
        left = group_processes(process.pid)
    assert not left, f"left running 5 s after the sweep ended: {left}"
    assert not list(folder.rglob("*.tmp"))
    done = subprocess.run([str(WEBLINE), "sweep", str(sweep), "-o", str(folder), "--resume", "--workers", "0"],
                          env=command_env(), capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    frame = load_results(folder)
    assert sorted(frame["scenario"]) == list(range(12)) and (frame["status"] == "finished").all()
    assert len(SweepStore(folder).runs()) == 2 and stored < 12


@pytest.mark.slow
def test_the_same_sweep_twice_gives_bit_identical_chunk_files(tmp_path):
    sweep = write_sweep(tmp_path, TINY)
    for name in ("a", "b"):
        result = CliRunner().invoke(app, ["sweep", str(sweep), "-o", str(tmp_path / name), "--workers", "0"])
        assert result.exit_code == 0, result.output
    assert digest(tmp_path / "a" / "chunks") == digest(tmp_path / "b" / "chunks")
    assert digest(tmp_path / "a" / "chunks")  # not vacuous: there are chunk files


@pytest.mark.slow
def test_on_dask_a_chunk_that_raises_is_retried_once_then_recorded_failed(tmp_path):
    pytest.importorskip("dask.distributed")
    from webline.sweep import load_results
    from webline.sweep.runner import DaskExecutor, run_sweep

    once, always = tmp_path / "once", tmp_path / "always"
    once.mkdir()
    always.mkdir()
    dask = DaskExecutor(local_workers=1, threads=1)
    try:
        run_sweep(faulty(once, "raise", times=1), once / "out", executor=dask)
        run_sweep(faulty(always, "raise", times=99), always / "out", executor=dask)
    finally:
        dask.close()
    assert (load_results(once / "out")["status"] == "finished").all()
    assert (once / "ledger").read_text() == "1"
    frame = load_results(always / "out").set_index("scenario")
    assert frame.loc[2, "message"] == "the chunk failed on Dask: RuntimeError: injected fault (2 attempts)"
    assert (frame.drop(index=2)["status"] == "finished").all()
