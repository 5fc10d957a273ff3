"""Run a sweep: chunks of scenarios on an executor, each finished chunk stored at once.

:func:`run_chunk` is the unit of work every executor runs: build the chunk's
scenarios, run them in the batched kernel, return one row of key figures per
scenario (and the full traces of the scenarios in ``keep.traces``). A scenario whose
parameters are invalid, or whose run fails (divergence, an empty roll, ...), gets
``status = "failed"`` and its message; the others are not affected.

Executors (all give the same rows, since each scenario's numbers do not depend on
where or with what it runs):

- :class:`InlineExecutor`: in this process (tests, small sweeps, ``--workers 0``);
- :class:`ProcessExecutor`: a local process pool, the default. Workers are started
  with ``forkserver`` (``spawn`` where that does not exist), never ``fork``: numba's
  OpenMP threads do not survive a fork of a process that ran a ``prange`` kernel;
- :class:`DaskExecutor`: a Dask distributed cluster (``pip install -e .[dask]``), at a
  scheduler address or a ``LocalCluster`` of N workers started here.

Faults of the environment do not stop a sweep (docs/sweeps.md): a chunk whose worker
process dies (killed, out of memory) or whose run raises is run once more; if it fails
again its scenarios are stored as failed with the reason, and the sweep goes on. In
the process pool a chunk retried after a worker death runs alone, so that a second
death is surely its own. :meth:`terminate` stops every worker at once (an
interrupted sweep), leaving no process behind.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import time
from dataclasses import dataclass, field
from typing import Callable, Iterator

import pandas as pd

from .. import signals
from ..errors import WeblineError
from ..kernel import layout as K
from .batch import OC_ELEMENT, OC_EVENTS, OC_STATUS, OC_STEP
from .figures import figure_columns, figure_row  # noqa: F401  (figure_columns: the chunk rows' columns)
from .spec import SweepPlan
from .store import SweepStore

@dataclass
class ChunkOutput:
    """What a worker sends back for one chunk."""

    index: int
    rows: list[dict]
    traces: dict[int, pd.DataFrame] = field(default_factory=dict)
    wall_time: float = 0.0  # [s] running the chunk, without compile_time and load_time
    steps: int = 0
    compile_time: float = 0.0  # [s] compiling engines for the chunk (the first chunk of a topology in a process)
    load_time: float = 0.0  # [s] loading compiled engines from numba's cache


def failed_chunk(plan: SweepPlan, index: int, scenario_ids: list[int], reason: str) -> ChunkOutput:
    """A chunk that could not be run: each of its scenarios failed, with the reason."""
    rows = [{"scenario": s, **{c: plan.table[c][s] for c in plan.parameter_columns}, "status": "failed",
             "message": reason, "end time [s]": math.nan, "steps": 0, "slip events [-]": 0,
             **figure_row(plan, None, None)} for s in scenario_ids]
    return ChunkOutput(index, rows)


#: How often a chunk is run in all before its scenarios are recorded as failed.
ATTEMPTS = 2


def _raised(error: BaseException) -> str:
    return f"{type(error).__name__}: {error}".rstrip(": ")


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
    timing = {"compile": 0.0, "load": 0.0}  # kept apart from the chunk's engine time (issue 14)
    results = run_prepared(prepared, threads=threads, timing=timing) if prepared else []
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
            timing["compile"] += result.statistics.compile_time
            timing["load"] += result.statistics.load_time
    engine = time.perf_counter() - started - timing["compile"] - timing["load"]
    return ChunkOutput(index, [rows[s] for s in scenario_ids], traces, engine, steps, timing["compile"], timing["load"])


# -- executors --------------------------------------------------------------------

class InlineExecutor:
    """Run the chunks one after the other in this process."""

    def __init__(self, threads: int | None = None):
        self.threads = threads
        self.description = f"inline ({threads or 'all'} threads)"

    def map(self, plan: SweepPlan, chunks: list[tuple[int, list[int]]]) -> Iterator[ChunkOutput]:
        for index, ids in chunks:
            for attempt in range(1, ATTEMPTS + 1):
                try:
                    yield run_chunk(plan, index, ids, self.threads)
                    break
                except Exception as error:  # a chunk that raises: retry, then record it
                    if attempt == ATTEMPTS:
                        yield failed_chunk(plan, index, ids, f"the chunk raised {_raised(error)} "
                                                             f"({ATTEMPTS} attempts)")

    def close(self) -> None:
        pass

    def terminate(self) -> None:
        pass


def _pool_context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _worker_start() -> None:
    """In each worker: Ctrl-C is the main process's to handle (it stops the workers), and a
    worker whose parent dies is killed with it (Linux), so none runs on as an orphan."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        pass


def _death(exitcode: int | None) -> str:
    """How a worker process ended, in words."""
    if exitcode is None:
        return "the worker process died"
    if exitcode < 0:
        name = signal.Signals(-exitcode).name if -exitcode in signal.valid_signals() else str(-exitcode)
        hint = " (often the out-of-memory killer)" if -exitcode == signal.SIGKILL else ""
        return f"the worker process was killed by {name}{hint}"
    return f"the worker process exited with status {exitcode}"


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
        self.workers = max(1, int(workers))
        self.threads = threads or max(1, (os.cpu_count() or 1) // self.workers)
        self.pool = self._new_pool()
        self.description = f"process pool ({self.workers} x {self.threads} threads)"

    def _new_pool(self):
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(max_workers=self.workers, mp_context=_pool_context(), initializer=_worker_start)

    def _processes(self) -> list:
        return list((getattr(self.pool, "_processes", None) or {}).values())

    def map(self, plan: SweepPlan, chunks: list[tuple[int, list[int]]]) -> Iterator[ChunkOutput]:
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool

        # at most two chunks per worker in flight, so a kill loses little work; a chunk
        # retried after a worker death runs alone ("suspects"), so that its own fault is told
        # apart from a neighbour's
        pending = list(chunks)
        suspects: list[tuple[int, list[int]]] = []
        attempts: dict[int, int] = {}
        running: dict = {}
        processes: list = []
        while pending or suspects or running:
            if suspects and not running:
                index, ids = suspects.pop(0)
                attempts[index] = attempts.get(index, 0) + 1
                running[self.pool.submit(run_chunk, plan, index, ids, self.threads)] = (index, ids)
            while not suspects and pending and len(running) < 2 * self.workers:
                index, ids = pending.pop(0)
                attempts[index] = attempts.get(index, 0) + 1
                running[self.pool.submit(run_chunk, plan, index, ids, self.threads)] = (index, ids)
            processes = self._processes() or processes
            done, _ = wait(list(running), return_when=FIRST_COMPLETED)
            broken = []
            for future in done:
                index, ids = running.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    broken.append((index, ids))
                except Exception as error:  # the chunk raised in the worker
                    if attempts[index] < ATTEMPTS:
                        pending.insert(0, (index, ids))
                    else:
                        yield failed_chunk(plan, index, ids, f"the chunk raised {_raised(error)} ({ATTEMPTS} attempts)")
            if broken:
                # every chunk in flight fails with the pool; the pool is replaced
                for future, item in running.items():
                    broken.append(item)
                running.clear()
                # the pool terminates its other workers (SIGTERM) when one dies: name the other death
                dead = sorted((p.exitcode for p in processes if p.exitcode not in (None, 0)),
                              key=lambda code: code == -signal.SIGTERM)
                reason = _death(dead[0] if dead else None)
                self.pool.shutdown(wait=False, cancel_futures=True)
                self.pool = self._new_pool()
                processes = []
                for index, ids in sorted(broken):
                    if attempts[index] < ATTEMPTS:
                        suspects.append((index, ids))
                    else:
                        yield failed_chunk(plan, index, ids, f"{reason} while running this chunk, on each of "
                                                             f"{ATTEMPTS} attempts")

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)

    def terminate(self) -> None:
        """Stop now: kill the workers (their chunks in flight are lost, not stored) and shut the pool down."""
        processes = self._processes()
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=2)
            if process.is_alive():
                process.kill()
                process.join(timeout=2)
        # the pool's manager thread sees its workers gone and ends; waiting for it frees the
        # pool's queues. The forkserver and the resource tracker end with this process (they
        # watch a pipe to it); stopping them here would report the queues' semaphores as leaked.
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
        items = {}
        for index, ids in chunks:
            items[self.client.submit(run_chunk, plan_future, index, ids, self.threads, pure=False)] = (index, ids, 1)
        self._futures = list(items)
        queue = as_completed(list(items))
        for future in queue:
            index, ids, attempt = items.pop(future)
            try:
                yield future.result()
            except Exception as error:  # raised, or the worker died (KilledWorker)
                if attempt < ATTEMPTS:
                    again = self.client.submit(run_chunk, plan_future, index, ids, self.threads, pure=False)
                    items[again] = (index, ids, attempt + 1)
                    self._futures.append(again)
                    queue.add(again)
                else:
                    yield failed_chunk(plan, index, ids, f"the chunk failed on Dask: {_raised(error)} "
                                                         f"({ATTEMPTS} attempts)")

    def terminate(self) -> None:
        """Stop now: cancel every chunk, kill the workers of a cluster started here, close it and the client.

        A worker busy in the engine cannot answer a polite close (the compiled call holds
        its interpreter), so the local workers are killed first, as the process pool's are."""
        try:
            self.client.cancel(getattr(self, "_futures", []), force=True)
        except Exception:  # noqa: BLE001 - the cluster may be gone already
            pass
        if self.cluster is not None:
            for nanny in list(getattr(self.cluster, "workers", {}).values()):
                pid = getattr(getattr(nanny, "process", None), "pid", None)
                if pid:
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except OSError:  # already gone
                        pass
        self.close()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


# -- the driver ---------------------------------------------------------------------

def _stored(finished: int, total: int, folder) -> str:
    """What an interrupted sweep keeps, for its last line."""
    left = "; continue with --resume" if finished < total else ""
    return f"{finished:,} of {total:,} scenarios stored in {folder}{left}"


@dataclass
class SweepReport:
    """How a sweep session went."""

    folder: str
    scenarios: int
    chunks_done_before: int
    chunks_run: int
    failed: int
    wall_time: float  # [s] the session, from start to end
    steps: int
    executor: str
    engine_time: float = 0.0  # [s] running the chunks, summed over workers (without compiling or loading)
    compile_time: float = 0.0  # [s] compiling engines, summed over workers
    load_time: float = 0.0  # [s] loading compiled engines from numba's cache, summed over workers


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
    times = {"engine": 0.0, "compile": 0.0, "load": 0.0}
    started = time.perf_counter()
    signals.note(_stored(finished, plan.size, folder))
    try:
        for output in executor.map(plan, todo):
            frame = pd.DataFrame(output.rows)
            frame["chunk"] = output.index
            frame["session"] = session
            with signals.deferred():  # a computed chunk is stored whole before an interrupt acts
                store.write_chunk(output.index, frame, output.traces)
                finished += len(output.rows)
                signals.note(_stored(finished, plan.size, folder))
            failed += int((frame["status"] == "failed").sum())
            steps += output.steps
            times["engine"] += output.wall_time
            times["compile"] += output.compile_time
            times["load"] += output.load_time
            if on_chunk is not None:
                on_chunk(output, finished, plan.size)
    except BaseException:  # interrupted (or a store error): stop every worker now, keep what is stored
        getattr(executor, "terminate", executor.close)()
        raise
    finally:
        if own:
            executor.close()
    return SweepReport(str(folder), plan.size, len(done), len(todo), failed, time.perf_counter() - started, steps,
                       executor.description, times["engine"], times["compile"], times["load"])


__all__ = [
    "ATTEMPTS", "ChunkOutput", "DaskExecutor", "InlineExecutor", "ProcessExecutor", "SweepReport", "failed_chunk",
    "figure_columns", "run_chunk", "run_sweep",
]
