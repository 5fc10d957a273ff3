"""How the rollers of a run slipped: which ones, when, how fast and for how long.

The slip part of ``summary.json`` (:mod:`webline.outputs`) and the slip plots
(:mod:`webline.plots`) both read it, so both say the same thing.
"""

from __future__ import annotations

from typing import Any

from .result import Result
from .units import FPM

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


__all__ = ["SLIP_MODE_NAMES", "slip_rollers", "slip_summary", "slipping_rollers"]
