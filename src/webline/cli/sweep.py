"""``webline sweep`` and ``webline sweep-plot``: run a sweep file, draw its key figures (docs/sweeps.md)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer
from rich.markup import escape

from .console import app, console, errors, fail, reported_errors


@app.command("sweep")
def sweep_command(
    file: Path = typer.Argument(..., help="A sweep file (TOML, docs/sweeps.md)."),
    output: Path = typer.Option(..., "-o", "--output", help="Sweep folder (manifest, chunk files, traces)."),
    resume: bool = typer.Option(False, "--resume", help="Finish the sweep in OUTPUT; finished chunks are kept."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Start afresh in a folder that holds a sweep."),
    workers: int = typer.Option(1, "--workers", help="Local worker processes (0: run in this process)."),
    threads: Optional[int] = typer.Option(None, "--threads", help="numba threads per worker (default: cores / workers)."),
    dask: Optional[str] = typer.Option(None, "--dask", help="Run on the Dask scheduler at this address."),
    dask_local: Optional[int] = typer.Option(None, "--dask-local", help="Start a Dask LocalCluster of N workers."),
    chunk_size: Optional[int] = typer.Option(None, "--chunk-size", help="Scenarios per chunk (default: the file's, else 16; ignored with --resume)."),
    max_scenarios: Optional[int] = typer.Option(None, "--max-scenarios", help="Allow a sweep of more scenarios (default 1,000,000)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
) -> None:
    """Run every scenario of a sweep file; key figures per chunk into OUTPUT (docs/sweeps.md)."""
    with reported_errors():
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        from ..sweep.spec import read_sweep

        if dask is not None and dask_local is not None:
            fail("give --dask ADDRESS or --dask-local N, not both")
        if resume and overwrite:
            fail("--resume keeps the finished chunks, --overwrite deletes them: give one")
        from ..guards import MAX_SWEEP_SCENARIOS

        plan = read_sweep(file, max_scenarios=max_scenarios or MAX_SWEEP_SCENARIOS)
        if chunk_size is not None:
            if chunk_size < 1:
                fail(f"--chunk-size must be >= 1; got {chunk_size}")
            plan.chunk_size = chunk_size
        # imported after the size guards, which then fail before pandas and the engine are loaded
        from ..sweep.runner import DaskExecutor, InlineExecutor, ProcessExecutor, run_sweep
        from ..sweep.store import SweepStore

        if resume:
            manifest = SweepStore(output).manifest()
            plan.chunk_size = manifest["chunk_size"]  # the chunks are those of the first session
        if dask is not None:
            executor = DaskExecutor(address=dask, threads=threads)
        elif dask_local is not None:
            executor = DaskExecutor(local_workers=dask_local, threads=threads)
        elif workers == 0:
            executor = InlineExecutor(threads)
        else:
            executor = ProcessExecutor(workers, threads)
        console.print(f"sweep [bold]{escape(plan.name)}[/bold]: {plan.size} scenarios in {len(plan.chunks())} "
                      f"chunks on {escape(executor.description)}")
        progress = Progress(
            TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("scenarios"),
            TextColumn("{task.fields[rate]}"), TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
            console=errors, transient=False, disable=quiet,  # progress on stderr, as every command's (webline.progress)
        )
        state = {"start": time.perf_counter(), "first": None}
        with progress:
            task = progress.add_task("running", total=plan.size, rate="")

            def on_chunk(output_chunk, done, total):
                if state["first"] is None:
                    state["first"] = done - len(output_chunk.rows)
                elapsed = max(time.perf_counter() - state["start"], 1e-9)
                rate = (done - state["first"]) / elapsed
                progress.update(task, completed=done, rate=f"{rate:.3g}/s")

            try:
                store = SweepStore(output)
                if resume:
                    store.check_resumable(plan)
                    chunks = plan.chunks()
                    already = sum(len(chunks[i]) for i in store.finished_chunks() if i < len(chunks))
                    progress.update(task, completed=already)
                report = run_sweep(plan, output, resume=resume, overwrite=overwrite, executor=executor,
                                   on_chunk=on_chunk)
            finally:
                executor.close()
        rate = report.steps / report.engine_time if report.engine_time > 0 else 0.0
        console.print(
            f"[green]done[/green]: {report.chunks_run} chunks run ({report.chunks_done_before} were done already), "
            f"{report.failed} failed scenarios, {report.wall_time:.3g} s in all")
        if report.compile_time > 0:
            console.print(f"  compiled the engine in {report.compile_time:.3g} s (cached for the next runs)")
        console.print(f"  engine time {report.engine_time:.3g} s (summed over workers), "
                      f"{rate / 1e6:.3g} million scenario-steps/s per worker")
        if report.failed:
            console.print("  failed scenarios are in the table with status = 'failed' and their message "
                          "(a worker that died or a chunk that raised is named there)")
        console.print(f"  results in {escape(str(output))} (webline sweep-plot {escape(str(output))})")


@app.command("sweep-plot")
def sweep_plot_command(
    folder: Path = typer.Argument(..., help="A sweep folder written by 'webline sweep'."),
    figure: Optional[str] = typer.Option(None, "--figure", help="Key figure column (a unique prefix will do)."),
    x: Optional[str] = typer.Option(None, "--x", help="Parameter on the x axis (default: the first)."),
    y: Optional[str] = typer.Option(None, "--y", help="Second parameter: draw a heat map over x and y."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="PNG file (default: FOLDER/sweep-plot.png)."),
    reduce: str = typer.Option("max", "--reduce", help="Combine several runs at one point: max, min or mean."),
    report: bool = typer.Option(False, "--report", help="Also write FOLDER/report.html (interactive, opens off-line)."),
) -> None:
    """Draw a key figure of a sweep against one parameter, or a heat map over two (a slip map)."""
    with reported_errors():
        from ..sweep.plots import sweep_plot
        from ..sweep.store import SweepStore, SweepStoreError, load_results

        manifest = SweepStore(folder).manifest()
        frame = load_results(folder)
        if frame.empty:
            raise SweepStoreError(f"{folder}: no finished chunk yet")
        from ..outputset import atomic_file

        path = Path(output or Path(folder) / "sweep-plot.png")
        with atomic_file(path) as staged:
            sweep_plot(frame, manifest, staged, figure=figure, x=x, y=y, reduce=reduce)
        console.print(f"wrote {escape(str(path))} ({len(frame)} of {manifest['scenarios']} scenarios)")
        if report:
            from ..report.commands import sweep_report_file

            console.print(f"wrote {escape(str(sweep_report_file(folder, frame, manifest, figure=figure, x=x, y=y, reduce=reduce)))}")


__all__ = ["sweep_command", "sweep_plot_command"]
