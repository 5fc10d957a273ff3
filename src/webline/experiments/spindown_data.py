"""Spin-down data: coast-down runs as :class:`SpinDownTrace` (times and angular speeds in
SI), from arrays in any supported unit or from a CSV table (wide: one speed column per
run; long: a run column). The fits are :mod:`webline.experiments.spindown`'s."""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import LineDefinitionError
from ..units import (
    ANGULAR_SPEED_UNITS, LENGTH_UNITS, SURFACE_SPEED_UNITS, TIME_UNITS, name_without_unit, unit_factor, unit_in_name,
)

#: Samples each run must keep after truncation: with its own omega0 a run needs
#: more points than the two shape parameters it informs, or it carries no information.
MIN_POINTS_PER_RUN = 3

#: Default stop threshold, as a fraction of each run's largest speed.
DEFAULT_STOP_FRACTION = 0.01


def angular_speed_factor(speed_unit: str, radius: float | None = None, *,
                         element: str = "spin-down data") -> float:
    """Factor that turns speeds in ``speed_unit`` into angular speed [rad/s].

    Parameters
    ----------
    speed_unit : str
        An angular unit (``"rad/s"``, ``"rpm"``, ``"rev/s"``) or a surface speed unit
        (``"FPM"``, ``"ft/min"``, ``"ft/s"``, ``"m/s"``, ``"m/min"``); case-insensitive.
    radius : float, optional
        Roller radius [m]; required for surface speeds (``omega = v / R``).
    element : str
        Name used in error messages.

    Returns
    -------
    float
        rad/s per unit of ``speed_unit``.
    """
    key = str(speed_unit).strip().lower()
    if key in ANGULAR_SPEED_UNITS:
        return ANGULAR_SPEED_UNITS[key]
    if key in SURFACE_SPEED_UNITS:
        if radius is None:
            raise LineDefinitionError(
                element, "radius",
                f"the roller radius is needed to turn a surface speed in {speed_unit} into "
                "an angular speed; pass radius=... (and radius_unit=...)")
        if not (math.isfinite(radius) and radius > 0):
            raise LineDefinitionError(element, "radius", "must be a positive finite length", radius)
        return SURFACE_SPEED_UNITS[key] / radius
    return unit_factor(speed_unit, {**ANGULAR_SPEED_UNITS, **SURFACE_SPEED_UNITS}, "speed unit", element)


@dataclass(frozen=True)
class SpinDownTrace:
    """One coast-down run: sample times and angular speeds, in SI.

    Build it with :meth:`from_arrays` (any supported units) or
    :func:`read_spindown_traces` (a table). The trace must start when the roller is
    released; samples after it stops are cut by :func:`fit_spindown`.

    Attributes
    ----------
    time : ndarray
        Sample times [s], strictly increasing.
    angular_speed : ndarray
        Roller angular speed [rad/s].
    label : str
        Name of the run, used in results and plots.
    speed_unit : str
        Unit the speeds were given in; used to show results and to read ``stop_threshold``.
    speed_factor : float
        rad/s per unit of ``speed_unit``.
    """

    time: np.ndarray
    angular_speed: np.ndarray
    label: str = "run 1"
    speed_unit: str = "rad/s"
    speed_factor: float = 1.0

    @classmethod
    def from_arrays(cls, time, speed, *, speed_unit: str, time_unit: str = "s",
                    radius: float | None = None, radius_unit: str = "m",
                    label: str = "run 1") -> "SpinDownTrace":
        """Make a trace from time and speed arrays in the given units.

        Parameters
        ----------
        time : array_like
            Sample times, strictly increasing, in ``time_unit``.
        speed : array_like
            Roller speed in ``speed_unit`` (angular, or surface speed with ``radius``).
        speed_unit : str
            See :func:`angular_speed_factor`.
        time_unit : str
            ``"s"``, ``"ms"`` or ``"min"``.
        radius : float, optional
            Roller radius in ``radius_unit``; required for surface speeds.
        radius_unit : str
            ``"m"``, ``"mm"``, ``"in"`` or ``"ft"``.
        label : str
            Name of the run.

        Returns
        -------
        SpinDownTrace

        Raises
        ------
        LineDefinitionError
            Unknown unit, arrays of different length or shape, non-finite values,
            fewer than three samples, or times that do not strictly increase.
        """
        element = f"spin-down {label}"
        seconds_per_unit = unit_factor(time_unit, TIME_UNITS, "time unit", element)
        radius_m = None
        if radius is not None:
            radius_m = float(radius) * unit_factor(radius_unit, LENGTH_UNITS, "radius unit", element)
        factor = angular_speed_factor(speed_unit, radius_m, element=element)
        time_s = _as_series(time, element, "time") * seconds_per_unit
        speed_raw = _as_series(speed, element, "speed")
        if time_s.size != speed_raw.size:
            raise LineDefinitionError(element, "speed", f"must have as many samples as time ({time_s.size})",
                                      speed_raw.size)
        if time_s.size < MIN_POINTS_PER_RUN:
            raise LineDefinitionError(element, "time", f"needs at least {MIN_POINTS_PER_RUN} samples",
                                      time_s.size)
        steps = np.diff(time_s)
        if np.any(steps <= 0):
            bad = int(np.argmax(steps <= 0)) + 1
            raise LineDefinitionError(
                element, "time",
                f"must increase strictly; sample {bad} (t = {time_s[bad]:g} s) is not after "
                f"sample {bad - 1} (t = {time_s[bad - 1]:g} s); sort the data or split the runs",
            )
        return cls(time=time_s, angular_speed=speed_raw * factor, label=str(label),
                   speed_unit=str(speed_unit), speed_factor=factor)


def _as_series(values, element: str, name: str) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise LineDefinitionError(element, name, "must be a sequence of numbers") from None
    if array.ndim != 1:
        raise LineDefinitionError(element, name, "must be one-dimensional (one value per sample)",
                                  f"array of shape {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = int(np.argmax(~np.isfinite(array)))
        raise LineDefinitionError(element, name, f"must be finite; sample {bad} is", array[bad])
    return array


def _unit_from_column(column: str, given: str | None, element: str, what: str) -> str:
    """The unit given explicitly, else the one in the column name (``"speed [FPM]"``)."""
    if given is not None:
        return given
    unit = unit_in_name(column)
    if unit is None:
        raise LineDefinitionError(element, what,
                                  f"a unit for column {column!r}: pass {what.replace(' ', '_')}=... "
                                  "or name the column like 'speed [FPM]'")
    return unit


def _load_table(source, element: str):
    import pandas as pd

    if isinstance(source, pd.DataFrame):
        return source
    if isinstance(source, (str, Path)):
        return pd.read_csv(source)
    raise LineDefinitionError(element, "source", "a pandas DataFrame or the path of a CSV file",
                              type(source).__name__)


def _require_column(table, column: str, element: str) -> None:
    if column not in table.columns:
        names = [str(c) for c in table.columns]
        close = difflib.get_close_matches(str(column), names, n=3, cutoff=0.4)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise LineDefinitionError(element, "column", f"one of the table's columns {names}{hint}", column)


def read_spindown_traces(source, *, time_column: str, speed_column: str | Sequence[str],
                         time_unit: str | None = None, speed_unit: str | None = None,
                         run_column: str | None = None, radius: float | None = None,
                         radius_unit: str = "m") -> list[SpinDownTrace]:
    """Read spin-down runs from a table.

    Two layouts are understood: *wide*, one time column and one speed column per run
    (pass a list of speed columns; a blank speed cell ends that run early), and
    *long*, one speed column with a ``run_column`` naming the run of each row.

    Parameters
    ----------
    source : pandas.DataFrame or str or pathlib.Path
        The table, or the path of a CSV file with a header row.
    time_column : str
        Column of sample times.
    speed_column : str or sequence of str
        Column(s) of roller speed.
    time_unit, speed_unit : str, optional
        Units of those columns; if omitted, read from the column name's trailing
        brackets (``"time [s]"``, ``"speed [FPM]"``).
    run_column : str, optional
        Column naming the run of each row (long layout).
    radius : float, optional
        Roller radius in ``radius_unit``; required for surface speeds.
    radius_unit : str
        ``"m"``, ``"mm"``, ``"in"`` or ``"ft"``.

    Returns
    -------
    list of SpinDownTrace
        One per run, in the order they appear.
    """
    element = "spin-down data"
    table = _load_table(source, element)
    speed_columns = [speed_column] if isinstance(speed_column, str) else list(speed_column)
    if not speed_columns:
        raise LineDefinitionError(element, "speed_column", "at least one column name", speed_column)
    if run_column is not None and len(speed_columns) > 1:
        raise LineDefinitionError(element, "run_column",
                                  "use either run_column (long layout) or several speed columns (wide layout)")
    for column in [time_column, *speed_columns] + ([run_column] if run_column else []):
        _require_column(table, column, element)
    time_unit = _unit_from_column(time_column, time_unit, element, "time unit")

    traces = []
    if run_column is not None:
        column = speed_columns[0]
        unit = _unit_from_column(column, speed_unit, element, "speed unit")
        for run in dict.fromkeys(table[run_column].tolist()):  # first-appearance order
            rows = table[table[run_column] == run]
            traces.append(SpinDownTrace.from_arrays(
                rows[time_column].to_numpy(float), rows[column].to_numpy(float),
                speed_unit=unit, time_unit=time_unit, radius=radius, radius_unit=radius_unit,
                label=f"{run_column} {run}"))
        return traces
    for column in speed_columns:
        unit = _unit_from_column(column, speed_unit, element, "speed unit")
        rows = table[[time_column, column]].dropna(subset=[column])  # runs of unequal length
        label = name_without_unit(column)
        traces.append(SpinDownTrace.from_arrays(
            rows[time_column].to_numpy(float), rows[column].to_numpy(float),
            speed_unit=unit, time_unit=time_unit, radius=radius, radius_unit=radius_unit,
            label=label))
    return traces


def truncate_at_stop(trace: SpinDownTrace, stop_threshold: float | None) -> tuple[SpinDownTrace, int]:
    """Cut the samples from the first one at or below the stop threshold; shift t to 0."""
    element = f"spin-down {trace.label}"
    speed = trace.angular_speed
    peak = float(np.max(speed))
    if stop_threshold is None:
        threshold = DEFAULT_STOP_FRACTION * max(peak, 0.0)
    else:
        if not (math.isfinite(stop_threshold) and stop_threshold >= 0):
            raise LineDefinitionError(element, "stop_threshold", "must be a finite speed >= 0", stop_threshold)
        threshold = stop_threshold * trace.speed_factor
    if peak <= 0 and not np.any(speed < 0):
        raise LineDefinitionError(element, "speed", "must rise above 0: the roller never moves in this trace")
    if np.any(speed < -threshold) or peak <= 0:
        worst = float(np.min(speed)) / trace.speed_factor
        raise LineDefinitionError(
            element, "speed",
            "must be >= 0 (a coasting roller does not reverse); if it spun the other way, "
            f"pass the magnitude of the speed; lowest value {worst:g} {trace.speed_unit}")
    stopped = speed <= threshold
    end = int(np.argmax(stopped)) if np.any(stopped) else speed.size
    if end < MIN_POINTS_PER_RUN:
        raise LineDefinitionError(
            element, "speed",
            f"needs at least {MIN_POINTS_PER_RUN} samples above the stop threshold "
            f"({threshold / trace.speed_factor:g} {trace.speed_unit}) before the roller stops; "
            f"it has {end}. Start the trace at release, or lower stop_threshold")
    time = trace.time[:end] - trace.time[0]
    kept = SpinDownTrace(time=time, angular_speed=speed[:end], label=trace.label,
                         speed_unit=trace.speed_unit, speed_factor=trace.speed_factor)
    return kept, speed.size - end


__all__ = ["DEFAULT_STOP_FRACTION", "MIN_POINTS_PER_RUN", "SpinDownTrace", "angular_speed_factor",
           "read_spindown_traces", "truncate_at_stop"]
