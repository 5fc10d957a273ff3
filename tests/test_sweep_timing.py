"""A sweep reports the time spent compiling (or loading) its engine apart from the time
spent running it (issue 14: an engine time that includes the compile misleads)."""

from __future__ import annotations

import time

from sweep_cases import SWEEP, write_sweep


def test_compile_time_of_a_chunk_is_kept_out_of_its_engine_time(tmp_path, monkeypatch):
    """A compile of known length inside a chunk (0.5 s added to numba's own, of whatever
    length) shows up as compile time, and the chunk's engine time is what is left of its
    elapsed time: engine + compile + load never exceed the elapsed time."""
    import webline.kernel.loading as loading
    from webline.sweep.runner import run_chunk
    from webline.sweep.spec import read_sweep

    real = loading.make_ready

    def slow_compile(dispatcher, arguments):
        seconds, _ = real(dispatcher, arguments)
        time.sleep(0.5)
        return seconds + 0.5, True  # reported as a compile, as a cache miss would be

    monkeypatch.setattr(loading, "make_ready", slow_compile)
    plan = read_sweep(write_sweep(tmp_path, SWEEP))
    ids = plan.chunks()[0]
    started = time.perf_counter()
    output = run_chunk(plan, 0, ids)
    elapsed = time.perf_counter() - started
    assert output.compile_time >= 0.5
    assert output.wall_time > 0.0
    # 1 ms: the clock reads of run_chunk and of this test are not the same instants
    assert output.wall_time + output.compile_time + output.load_time <= elapsed + 1e-3
    assert all(row["status"] == "finished" for row in output.rows)
