"""Run a sweep: chunks of scenarios on an executor, each finished chunk stored at once.

:func:`run_chunk` is the unit of work every executor runs: build the chunk's
scenarios, run them in the batched kernel, return one row of key figures per
scenario (and the full traces of the scenarios in ``keep.traces``). A scenario whose
parameters are invalid, or whose run fails (divergence, slack web, ...), gets
``status = "failed"`` and its message; the others are not affected.

Executors (all give the same rows, since each scenario's numbers do not depend on
where or with what it runs):

- :class:`InlineExecutor`: in this process (tests, small sweeps, ``--workers 0``);
- :class:`ProcessExecutor`: a local process pool, the default. Workers are started
  with ``forkserver`` (``spawn`` where that does not exist), never ``fork``: numba's
  OpenMP threads do not survive a fork of a process that ran a ``prange`` kernel;
- :class:`DaskExecutor`: a Dask distributed cluster (``pip install -e .[dask]``), at a
  scheduler address or a ``LocalCluster`` of N workers started here.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
from dataclasses import dataclass, field
from typing import Callable, Iterator

import numpy as np
import pandas as pd

from ..errors import WeblineError
from ..kernel import layout as K
from .batch import (
    OC_ELEMENT, OC_EVENTS, OC_STATUS, OC_STEP, RF_EVENTS, RF_FRICTION_ENERGY, RF_MAX_SLIP_VELOCITY,
    RF_MIN_MARGIN, RF_MIN_SPEED, RF_ONSET_MODE, RF_ONSET_TIME, RF_SLIDING_DISTANCE, SF_FINAL_TENSION,
    SF_MAX_TENSION, SF_MIN_TENSION,
)
from .spec import SweepPlan
from .store import SweepStore

_ROLLER_COLUMNS = {
    "slip_onset": [("slip onset time {} [s]", RF_ONSET_TIME), ("slip onset mode {} [-]", RF_ONSET_MODE)],
    "slip_events": [("slip events {} [-]", RF_EVENTS)],
    "min_speed": [("min speed {} [m/s]", RF_MIN_SPEED)],
    "max_slip_velocity": [("max slip velocity {} [m/s]", RF_MAX_SLIP_VELOCITY)],
    "sliding_distance": [("sliding distance {} [m]", RF_SLIDING_DISTANCE)],
    "friction_energy": [("friction energy {} [J]", RF_FRICTION_ENERGY)],
    "min_margin": [("min traction margin {} [N m]", RF_MIN_MARGIN)],
}
_SPAN_COLUMNS = {
    "min_tension": [("min tension {} [N]", SF_MIN_TENSION)],
    "max_tension": [("max tension {} [N]", SF_MAX_TENSION)],
    "final_tension": [("final tension {} [N]", SF_FINAL_TENSION)],
}


def _figure_slots(plan: SweepPlan) -> Iterator[tuple[str, bool, int, int]]:
    """Each key-figure column of a sweep, in order: (name, of a roller?, element index, figure column).

    The one place that orders the columns: :func:`figure_columns` and :func:`figure_row` both walk it.
    """
    roller_index = {r.name: i for i, r in enumerate(plan.line.rollers)}
    span_index = {s.name: k for k, s in enumerate(plan.line.spans)}
    for name in plan.keep.figures:
        for template, column in _ROLLER_COLUMNS.get(name, []):
            for r in plan.keep.rollers:
                yield template.format(r), True, roller_index[r], column
        for template, column in _SPAN_COLUMNS.get(name, []):
            for s in plan.keep.spans:
                yield template.format(s), False, span_index[s], column


def figure_columns(plan: SweepPlan) -> list[str]:
    """Names of the key-figure columns of a sweep, in order."""
    return [name for name, *_ in _figure_slots(plan)]


def figure_row(plan: SweepPlan, roller_figures: np.ndarray | None, span_figures: np.ndarray | None) -> dict:
    """Key-figure columns of one scenario (NaN throughout when it never ran)."""
    if roller_figures is None or span_figures is None:
        return {name: math.nan for name in figure_columns(plan)}
    return {name: float((roller_figures if of_roller else span_figures)[index, column])
            for name, of_roller, index, column in _figure_slots(plan)}


@dataclass
class ChunkOutput:
    """What a worker sends back for one chunk."""

    index: int
    rows: list[dict]
    traces: dict[int, pd.DataFrame] = field(default_factory=dict)
    wall_time: float = 0.0
    steps: int = 0


def run_chunk(plan: SweepPlan, index: int, scenario_ids: list[int], threads: int | None = None) -> ChunkOutput:
    """Run the scenarios ``scenario_ids`` of ``plan`` (chunk ``index``) in the batched kernel."""
    from ..errors import SimulationError
    from ..simulate import simulate
    from .engine import failure_message, prepare, run_prepared

    started = time.perf_counter()
    rows: dict[int, dict] = {}
    prepared, prepared_ids = [], []
    to_trace = {}  # scenario -> (line, scenario) of the valid scenarios in keep.traces, built once
    for s in scenario_ids:
        base = {"scenario": s, **{c: plan.table[c][s] for c in plan.parameter_columns}}
        try:
            line, scenario = plan.build(s)
            item = prepare(line, scenario)
        except (WeblineError, ValueError) as error:
            rows[s] = {**base, "status": "failed", "message": f"invalid scenario: {error}", "end time [s]": math.nan,
                       "steps": 0, "slip events [-]": 0, **figure_row(plan, None, None)}
            continue
        rows[s] = base
        prepared.append(item)
        prepared_ids.append(s)
        if s in plan.keep.traces:
            to_trace[s] = (line, scenario)
    results = run_prepared(prepared, threads=threads) if prepared else []
    steps = 0
    for s, item, (rf, sf, outcome) in zip(prepared_ids, prepared, results):
        status = int(outcome[OC_STATUS])
        step = int(outcome[OC_STEP])
        steps += step
        message = "" if status == K.STATUS_OK else failure_message(item, status, step, int(outcome[OC_ELEMENT]))
        rows[s].update({
            "status": "finished" if status == K.STATUS_OK else "failed", "message": message,
            "end time [s]": step * item.dt, "steps": step, "slip events [-]": int(outcome[OC_EVENTS]),
            **figure_row(plan, rf, sf),
        })
    traces = {}
    for s, (line, scenario) in to_trace.items():
        # a trace is the single run's full table (the batch keeps key figures only); a failed
        # run's partial table is kept, since the failure is what one wants to look at
        try:
            result = simulate(line, scenario)
        except SimulationError as error:
            result = error.partial
        if result is not None:
            traces[s] = result.to_pandas()
    return ChunkOutput(index, [rows[s] for s in scenario_ids], traces, time.perf_counter() - started, steps)


# -- executors --------------------------------------------------------------------

class InlineExecutor:
    """Run the chunks one after the other in this process."""

    def __init__(self, threads: int | None = None):
        self.threads = threads
        self.description = f"inline ({threads or 'all'} threads)"

    def map(self, plan: SweepPlan, chunks: list[tuple[int, list[int]]]) -> Iterator[ChunkOutput]:
        for index, ids in chunks:
            yield run_chunk(plan, index, ids, self.threads)

    def close(self) -> None:
        pass


def _pool_context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


class ProcessExecutor:
    """A local process pool (forkserver / spawn, never fork), chunks as tasks.

    Parameters
    ----------
    workers : int
        Processes (default 1: one process whose batched kernel uses every core).
    threads : int, optional
        numba threads per process (default: cores / workers).
    """

    def __init__(self, workers: int = 1, threads: int | None = None):
        from concurrent.futures import ProcessPoolExecutor

        self.workers = max(1, int(workers))
        self.threads = threads or max(1, (os.cpu_count() or 1) // self.workers)
        self.pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=_pool_context())
        self.description = f"process pool ({self.workers} x {self.threads} threads)"

    def map(self, plan: SweepPlan, chunks: list[tuple[int, list[int]]]) -> Iterator[ChunkOutput]:
        from concurrent.futures import as_completed

        # keep at most two chunks per worker in flight, so a kill loses little work
        pending = list(chunks)
        running = set()
        while pending or running:
            while pending and len(running) < 2 * self.workers:
                index, ids = pending.pop(0)
                running.add(self.pool.submit(run_chunk, plan, index, ids, self.threads))
            future = next(as_completed(running))
            running.discard(future)
            yield future.result()

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor:
    """Chunks as tasks on a Dask distributed cluster.

    Parameters
    ----------
    address : str, optional
        A scheduler address (``tcp://host:8786``).
    local_workers : int, optional
        Start a ``LocalCluster`` of this many single-threaded worker processes instead.
    threads : int, optional
        numba threads per task (default: cores / local workers, or 1 on a remote cluster).
    """

    def __init__(self, address: str | None = None, local_workers: int | None = None, threads: int | None = None):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the install
            raise WeblineError("Dask is not installed: pip install -e '.[dask]' (or pip install 'dask[distributed]')") from None
        self.cluster = None
        if local_workers is not None:
            self.cluster = LocalCluster(n_workers=int(local_workers), threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)
            self.threads = threads or max(1, (os.cpu_count() or 1) // int(local_workers))
            self.description = f"Dask LocalCluster ({local_workers} workers x {self.threads} threads)"
        else:
            self.client = Client(address)
            self.threads = threads or 1
            self.description = f"Dask at {address}"

    def map(self, plan: SweepPlan, chunks: list[tuple[int, list[int]]]) -> Iterator[ChunkOutput]:
        from dask.distributed import as_completed

        # a fresh key per call (hash=False): releasing an earlier call's copy must not drop this one
        plan_future = self.client.scatter(plan, broadcast=True, hash=False)
        futures = [self.client.submit(run_chunk, plan_future, index, ids, self.threads, pure=False)
                   for index, ids in chunks]
        for future in as_completed(futures):
            yield future.result()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


# -- the driver ---------------------------------------------------------------------

@dataclass
class SweepReport:
    """How a sweep session went."""

    folder: str
    scenarios: int
    chunks_done_before: int
    chunks_run: int
    failed: int
    wall_time: float
    steps: int
    executor: str


def run_sweep(
    plan: SweepPlan, folder, *, resume: bool = False, overwrite: bool = False, executor=None,
    on_chunk: Callable[[ChunkOutput, int, int], None] | None = None,
) -> SweepReport:
    """Run ``plan`` into the sweep folder, chunk by chunk, storing each finished chunk at once.

    Parameters
    ----------
    plan : SweepPlan
    folder : path
    resume : bool
        Finish the sweep already in ``folder``: its finished chunks are kept, not rerun.
    overwrite : bool
        Start afresh in a folder that holds a sweep.
    executor : InlineExecutor, ProcessExecutor or DaskExecutor, optional
        Default: a one-process :class:`ProcessExecutor`.
    on_chunk : callable(output, scenarios done, scenarios in all), optional
        Called after each stored chunk (progress bars).
    """
    store = SweepStore(folder)
    if resume:
        store.check_resumable(plan)
        store.clean_temporaries()
    else:
        store.create(plan, overwrite=overwrite)
    chunks = plan.chunks()
    done = store.finished_chunks()
    todo = [(i, ids) for i, ids in enumerate(chunks) if i not in done]
    own = executor is None
    executor = executor or ProcessExecutor()
    session = len(store.runs()) + 1
    store.log_run({"session": session, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "executor": executor.description,
                   "resume": resume, "chunks_done": len(done), "chunks_to_run": [i for i, _ in todo]})
    finished = sum(len(chunks[i]) for i in done)
    failed = 0
    steps = 0
    started = time.perf_counter()
    try:
        for output in executor.map(plan, todo):
            frame = pd.DataFrame(output.rows)
            frame["chunk"] = output.index
            frame["session"] = session
            store.write_chunk(output.index, frame, output.traces)
            finished += len(output.rows)
            failed += int((frame["status"] == "failed").sum())
            steps += output.steps
            if on_chunk is not None:
                on_chunk(output, finished, plan.size)
    finally:
        if own:
            executor.close()
    return SweepReport(str(folder), plan.size, len(done), len(todo), failed, time.perf_counter() - started, steps,
                       executor.description)


__all__ = [
    "ChunkOutput", "DaskExecutor", "InlineExecutor", "ProcessExecutor", "SweepReport", "figure_columns",
    "run_chunk", "run_sweep",
]
