"""The key figures a sweep keeps of each scenario, as table columns: their names (with
units) and their values from the batched kernel's per-roller and per-span figures
(:mod:`webline.sweep.batch`), in one order.
"""

from __future__ import annotations

import math
from typing import Iterator

import numpy as np

from .batch import (
    RF_EVENTS, RF_FRICTION_ENERGY, RF_MAX_SLIP_VELOCITY, RF_MIN_MARGIN, RF_MIN_SPEED, RF_ONSET_MODE,
    RF_ONSET_TIME, RF_SLIDING_DISTANCE, SF_FINAL_TENSION, SF_MAX_TENSION, SF_MIN_TENSION,
)
from .spec import SweepPlan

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


__all__ = ["figure_columns", "figure_row"]
