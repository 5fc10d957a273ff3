"""A sweep killed part way finishes with --resume: no finished chunk is recomputed and
every scenario ends up in the store exactly once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from typer.testing import CliRunner

from sweep_cases import SWEEP, edit, write_sweep
from webline.cli import app
from webline.sweep import SweepStore, load_results

# 24 scenarios of 3 s at dt = 1e-4 s, one per chunk: long enough to kill the run between chunks.
RESUME_SWEEP = edit(edit(SWEEP, 'chunk_size = 3', 'chunk_size = 1'), '"scenario.duration" = "2 s"',
                    '"scenario.duration" = "3 s"\n"scenario.dt" = "1e-4 s"')
RESUME_SWEEP = edit(RESUME_SWEEP, 'values = [0.10, 0.30]', 'values = [0.10, 0.15, 0.20, 0.25, 0.30, 0.35]')


def test_resume_after_a_killed_sweep_recomputes_no_finished_chunk(tmp_path):
    sweep = write_sweep(tmp_path, RESUME_SWEEP)
    folder = tmp_path / "out"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    command = [sys.executable, "-c", "from webline.cli import app; app()", "sweep", str(sweep), "-o", str(folder)]
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               start_new_session=True)
    chunks = folder / "chunks"
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline:
            if chunks.is_dir() and len(list(chunks.glob("chunk-*.parquet"))) >= 2:
                break
            if process.poll() is not None:
                raise AssertionError(f"the sweep ended before it could be killed: {process.stderr.read().decode()}")
            time.sleep(0.005)
        os.killpg(process.pid, signal.SIGKILL)  # the run and its worker processes
    finally:
        process.wait(timeout=60)
    before = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in chunks.glob("chunk-*.parquet")}
    total = SweepStore(folder).manifest()["chunks"]
    assert 2 <= len(before) < total, f"kill came too late to test anything: {len(before)} chunks done"

    result = CliRunner().invoke(app, ["sweep", str(sweep), "-o", str(folder), "--resume", "--workers", "0"])
    assert result.exit_code == 0, result.output
    after = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in chunks.glob("chunk-*.parquet")}
    for name, stamp in before.items():
        assert after[name] == stamp, f"{name} was rewritten by the resume"
    frame = load_results(folder)
    assert sorted(frame["scenario"]) == list(range(24))  # every scenario exactly once
    assert (frame["status"] == "finished").all()
    sessions = SweepStore(folder).runs()
    assert [s["session"] for s in sessions] == [1, 2]
    resumed = set(sessions[1]["chunks_to_run"])
    assert not resumed & {int(Path(n).stem.split("-")[1]) for n in before}
    assert set(frame.loc[frame["session"] == 2, "chunk"]) == resumed
    assert not list(folder.rglob("*.tmp"))


def test_a_new_sweep_refuses_a_folder_that_holds_one_and_resume_refuses_another_sweep(tmp_path):
    sweep = write_sweep(tmp_path, edit(SWEEP, 'values = [0.10, 0.30]', 'values = [0.30]'))
    folder = tmp_path / "out"
    runner = CliRunner()
    assert runner.invoke(app, ["sweep", str(sweep), "-o", str(folder), "--workers", "0"]).exit_code == 0
    again = runner.invoke(app, ["sweep", str(sweep), "-o", str(folder), "--workers", "0"])
    assert again.exit_code == 1 and "already holds a sweep" in again.output
    other = write_sweep(tmp_path, SWEEP, "other.toml")
    changed = runner.invoke(app, ["sweep", str(other), "-o", str(folder), "--resume", "--workers", "0"])
    assert changed.exit_code == 1 and "holds a different sweep" in changed.output
    done = runner.invoke(app, ["sweep", str(sweep), "-o", str(folder), "--resume", "--workers", "0"])
    assert done.exit_code == 0 and "0 chunks run" in done.output
