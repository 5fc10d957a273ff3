"""A run's results on disk: the time series as Parquet (and CSV), a JSON summary, plots.

Layout of an output folder (docs/outputs.md)::

    result.parquet   every time series, one column each, units in the names
    result.csv       the same table as text (``webline run --csv``)
    summary.json     per roller min / max / final speed, per span tension, per dancer
                     angle, the run's statistics, and slip: the events (time, roller,
                     from, to) and per-roller slip figures
    speeds.png, tensions.png, dancer.png, currents.png
    slip_velocity.png, slip_modes.png, tension_ratio.png   only when a roller slipped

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


#: Names of the slip modes of ``Result.slip_mode`` (physics-notes 4).
SLIP_MODE_NAMES = {-1: "slip-", 0: "stick", 1: "slip+"}


def slip_rollers(result: Result) -> list[str]:
    """Rollers that can slip or whose traction is reported: those with slip columns in the table."""
    frame = result.to_pandas()
    return [r.name for r in result.compiled.line.rollers if f"slip mode {r.name} [-]" in frame]


def slipping_rollers(result: Result) -> list[str]:
    """Rollers that left stick at some time of the run (an event, or a slip mode in the table)."""
    frame = result.to_pandas()
    with_events = {event["roller"] for event in result.slip_events()}
    return [name for name in slip_rollers(result)
            if name in with_events or bool((frame[f"slip mode {name} [-]"] != 0).any())]


def _time_slipping(events: list[dict], initial_mode: int, end_time: float) -> float:
    """Total time out of stick [s], from the located mode changes of one roller."""
    total, mode, since = 0.0, initial_mode, 0.0
    for event in events:
        if mode != 0 and event["to"] == 0:
            total += event["time [s]"] - since
        elif mode == 0 and event["to"] != 0:
            since = event["time [s]"]
        mode = event["to"]
    if mode != 0:
        total += end_time - since
    return total


def slip_summary(result: Result) -> dict[str, Any]:
    """The slip part of ``summary.json``: models, the events table, per-roller figures.

    Parameters
    ----------
    result : Result

    Returns
    -------
    dict
        ``model``, ``overrides``, ``stick_slip torque``, ``slipped`` (a roller left
        stick), ``events`` (time [s], roller, from, to: modes -1, 0, +1), ``events total``
        (more than are listed if the engine's event buffer filled), and ``rollers``: for
        every roller with slip columns, its model, number of events, time slipping,
        max |slip velocity| (m/s and FPM), sliding distance, friction energy (models
        other than ``none``) and the smallest traction margin and when it occurred.
    """
    frame = result.to_pandas()
    scenario = result.compiled.scenario
    time = frame["time [s]"]
    end_time = float(time.iloc[-1])
    events = result.slip_events()
    rollers: dict[str, Any] = {}
    for name in slip_rollers(result):
        mine = [e for e in events if e["roller"] == name]
        mode = frame[f"slip mode {name} [-]"]
        speed = frame[f"slip velocity {name} [m/s]"].abs()
        margin = frame[f"traction margin {name} [N m]"]
        initial = int(mine[0]["from"]) if mine else int(mode.iloc[0])
        entry: dict[str, Any] = {
            "model": scenario.slip_models.get(name, scenario.slip_model),
            "slipped": bool(mine) or bool((mode != 0).any()),
            "events": len(mine),
            "time slipping [s]": _time_slipping(mine, initial, end_time),
            "max |slip velocity| [m/s]": float(speed.max()),
            "max |slip velocity| [FPM]": float(speed.max()) / FPM,
        }
        for quantity, unit in (("sliding distance", "m"), ("friction energy", "J")):
            column = f"{quantity} {name} [{unit}]"
            if column in frame:
                entry[f"{quantity} [{unit}]"] = float(frame[column].iloc[-1])
        lowest = int(margin.to_numpy().argmin())
        entry["min traction margin [N m]"] = float(margin.iloc[lowest])
        entry["min traction margin at [s]"] = float(time.iloc[lowest])
        rollers[name] = entry
    return {
        "model": scenario.slip_model,
        "overrides": dict(scenario.slip_models),
        "stick_slip torque": scenario.stick_slip_torque,
        "slipped": any(entry["slipped"] for entry in rollers.values()),
        "events": events,
        "events total": int(result.statistics.slip_events),
        "rollers": rollers,
    }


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
    }


def write_outputs(result: Result, folder: str | Path, *, csv: bool = False, plots: bool = True,
                  overwrite: bool = False) -> dict[str, Path]:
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
    return {key: staged.files[path.name] for key, path in staged_paths.items() if path.name in staged.files}


__all__ = ["SLIP_MODE_NAMES", "SUMMARY_FORMAT", "slip_rollers", "slip_summary", "slipping_rollers", "summary",
           "write_outputs"]
