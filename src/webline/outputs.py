"""A run's results on disk: the time series as Parquet (and CSV), a JSON summary, plots.

Layout of an output folder (docs/outputs.md)::

    result.parquet   every time series, one column each, units in the names
    result.csv       the same table as text (``webline run --csv``)
    summary.json     per roller min / max / final speed, per span tension, per dancer
                     angle, the run's statistics, and slip: the events (time, roller,
                     from, to) and per-roller slip figures, and slack: the slack
                     events (span, time slack, time taut again, largest slack length)
    speeds.png, tensions.png, dancer.png, currents.png
    slip_velocity.png, slip_modes.png, tension_ratio.png   only when a roller slipped
    slack.png        only when a span went slack

The summary is computed from the very table written to ``result.parquet`` (the slip
events from the result's event list, located to the step), so the two always agree.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from .elements import Dancer
from .result import Result
from .slack import slack_summary
from .slips import SLIP_MODE_NAMES, slip_rollers, slip_summary, slipping_rollers
from .units import DEG, FPM, LBF

SUMMARY_FORMAT = 1
"""Version of the layout of ``summary.json``; raised when keys change meaning."""


def _extremes(values, scale: float = 1.0) -> dict[str, float]:
    """min, max and final value of a series, divided by ``scale`` (SI -> display unit)."""
    return {
        "min": float(values.min()) / scale,
        "max": float(values.max()) / scale,
        "final": float(values.iloc[-1]) / scale,
    }


def _finite_or_none(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def summary(result: Result) -> dict[str, Any]:
    """The run in numbers: extremes and final values per element, and the run statistics.

    Parameters
    ----------
    result : Result

    Returns
    -------
    dict
        JSON-ready; keys carry their units (``"speed [FPM]"``).
    """
    from . import __version__

    frame = result.to_pandas()
    line = result.compiled.line
    scenario = result.compiled.scenario
    stats = result.statistics
    rollers = {}
    for roller in line.rollers:
        speed = frame[f"speed {roller.name} [m/s]"]
        entry = {"kind": roller.kind, "speed [m/s]": _extremes(speed), "speed [FPM]": _extremes(speed, FPM)}
        if isinstance(roller, Dancer):
            angle = frame[f"angle {roller.name} [rad]"]
            entry["angle [rad]"] = _extremes(angle)
            entry["angle [deg]"] = _extremes(angle, DEG)
        rollers[roller.name] = entry
    spans = {}
    for span in line.spans:
        tension = frame[f"tension {span.name} [N]"]
        spans[span.name] = {"tension [N]": _extremes(tension), "tension [lbf]": _extremes(tension, LBF)}
    return {
        "format": SUMMARY_FORMAT,
        "webline version": __version__,
        "line": line.name,
        "scenario": scenario.name,
        "sources": {"line": dict(getattr(line, "sources", {})), "scenario": dict(getattr(scenario, "sources", {}))},
        "statistics": {
            "status": stats.status,
            "message": stats.message,
            "solver": stats.solver,
            "rhs calls": stats.rhs_calls,
            "steps": int(stats.steps),
            "dt [s]": float(stats.dt),
            "max stable dt [s]": _finite_or_none(stats.max_stable_dt),
            "step limit": stats.step_limit,
            "accuracy dt [s]": _finite_or_none(stats.accuracy_dt),
            "slip dt [s]": _finite_or_none(stats.slip_dt),
            "held slip dt [s]": _finite_or_none(stats.held_slip_dt),
            "slip steps": int(stats.slip_steps),
            "wall time [s]": float(stats.wall_time),
            "compile time [s]": float(stats.compile_time),
            "load time [s]": float(stats.load_time),
            "simulated time [s]": float(frame["time [s]"].iloc[-1]),
            "samples": int(len(frame)),
            "slip events": int(stats.slip_events),
            "warnings": list(stats.warnings),
        },
        "rollers": rollers,
        "spans": spans,
        "slip": slip_summary(result),
        "slack": slack_summary(result),
    }


def import_writers(plots: bool = True) -> None:
    """Import the libraries :func:`write_outputs` uses: pandas and pyarrow's parquet
    writer, and with ``plots`` matplotlib, its font fallback and :mod:`webline.plots`.

    A command calls it in a thread while the run computes (``webline run``): the engine
    releases the GIL and a cold run waits for its compile, so the 1 - 1.5 s of imports
    cost nothing there, and the writing starts at once. Joined before writing. An import
    that fails here is left for :func:`write_outputs` to report as it would have."""
    try:
        import pandas  # noqa: F401
        import pyarrow.parquet  # noqa: F401  (pandas' parquet engine)

        if plots:
            from . import plots as _plots  # noqa: F401  (matplotlib's figure and Agg canvas on first use)
            from .plot_style import fallback_font, matplotlib_config_dir

            matplotlib_config_dir()
            import matplotlib.backends.backend_agg  # noqa: F401
            import matplotlib.figure  # noqa: F401

            fallback_font()
    except Exception:  # noqa: BLE001  (reported by the write itself)
        return


def write_outputs(result: Result, folder: str | Path, *, csv: bool = False, plots: bool = True,
                  overwrite: bool = False, extra=None) -> dict[str, Path]:
    """Write a run's results to ``folder`` (created if needed) as one output set.

    The files are written under temporary names and put in place together with a
    ``manifest.json`` naming them (:mod:`webline.outputset`): an interrupted write
    leaves the folder as it was.

    Parameters
    ----------
    result : Result
        A finished run, or the partial result of a failed one.
    folder : str or Path
    csv : bool
        Also write ``result.csv``.
    plots : bool
        Write the PNG plots.
    overwrite : bool
        Replace the set of an earlier run in ``folder`` (else refused).
    extra : callable, optional
        ``extra(result, staging_folder) -> {short name: path}`` writes more files of the
        set (the HTML report, :func:`webline.report.commands.run_report_files`).

    Returns
    -------
    dict of str to Path
        What was written, by short name.
    """
    from .outputset import output_set

    frame = result.to_pandas()
    staged_paths: dict[str, Path] = {}
    with output_set(folder, "run", name=result.compiled.scenario.name, overwrite=overwrite) as staged:
        stage = staged.staging
        staged_paths["table"] = stage / "result.parquet"
        frame.to_parquet(staged_paths["table"], index=False)
        if csv:
            staged_paths["csv"] = stage / "result.csv"
            frame.to_csv(staged_paths["csv"], index=False)
        staged_paths["summary"] = stage / "summary.json"
        staged_paths["summary"].write_text(json.dumps(summary(result), indent=2) + "\n")
        if plots:
            from .plots import plot_result

            staged_paths.update(plot_result(result, stage))
        if extra is not None:
            staged_paths.update(extra(result, stage))
    return {key: staged.files[path.name] for key, path in staged_paths.items() if path.name in staged.files}


__all__ = ["SLIP_MODE_NAMES", "SUMMARY_FORMAT", "import_writers", "slip_rollers", "slip_summary", "slipping_rollers",
           "summary", "write_outputs"]
