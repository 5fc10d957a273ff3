"""The audit's plots: safety factor along the line, and against line speed (docs/audit.md)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..units import FPM
from .results import LineAudit


def _figure(size):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _plottable(value: float | None) -> float:
    return math.nan if value is None or not math.isfinite(value) else value


def plot_safety_along_line(result: LineAudit, path: str | Path | None = None, *, max_points: int = 4,
                           dpi: int = 120):
    """Safety factor of each audited roller, a bar per roller (grouped by operating point).

    Parameters
    ----------
    result : LineAudit
    path : str or Path, optional
        PNG file to write.
    max_points : int
        At most this many operating points are drawn (the first, the last and evenly
        between).
    dpi : int
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
    """
    points = list(result.points)
    if len(points) > max_points:
        picks = np.unique(np.linspace(0, len(points) - 1, max_points).round().astype(int))
        points = [points[k] for k in picks]
    audited = [r.name for r in points[0].rollers if r.audited]
    figure = _figure((max(6.0, 0.8 * len(audited) + 2), 4.2))
    ax = figure.subplots()
    width = 0.8 / max(len(points), 1)
    x = np.arange(len(audited))
    for k, point in enumerate(points):
        by_name = {r.name: r for r in point.rollers}
        values = [by_name[name].safety_factor for name in audited]
        label = f"{point.speed / FPM:.0f} FPM, a = {point.acceleration:g} m/s^2"
        if point.reference_tension is not None:
            label += f", {point.reference_tension:.4g} N"
        ax.bar(x + (k - (len(points) - 1) / 2) * width, [min(_plottable(v), 1e9) for v in values], width,
               label=label)
    ax.axhline(1.0, color="tab:red", linestyle="--", linewidth=1.2, label="slip (safety factor 1)")
    ax.set_yscale("log")
    ax.set_xticks(x, audited, rotation=30, ha="right")
    ax.set_ylabel("traction safety factor  capacity / drag")
    ax.set_title(f"{result.line}: traction safety factor" + (" (with air entrainment)" if result.air else ""))
    ax.grid(True, axis="y", alpha=0.3, which="both")
    ax.legend(fontsize="small")
    if path is not None:
        figure.savefig(path, dpi=dpi)
    return figure


def plot_safety_against_speed(result: LineAudit, path: str | Path | None = None, *, dpi: int = 120):
    """Safety factor against line speed, a line per audited roller.

    Uses the points of the first tension and acceleration of ``result``.

    Parameters
    ----------
    result : LineAudit
    path : str or Path, optional
        PNG file to write.
    dpi : int
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
    """
    first = result.points[0]
    points = [p for p in result.points
              if p.acceleration == first.acceleration and p.reference_tension == first.reference_tension]
    figure = _figure((7.0, 4.5))
    ax = figure.subplots()
    speeds = np.array([p.speed / FPM for p in points])
    for name in result.roller_names:
        rows = [next(r for r in p.rollers if r.name == name) for p in points]
        if not rows[0].audited:
            continue
        ax.plot(speeds, [_plottable(r.safety_factor) for r in rows], marker="o" if len(points) < 15 else None,
                markersize=3, label=name)
    ax.axhline(1.0, color="tab:red", linestyle="--", linewidth=1.2, label="slip")
    ax.set_yscale("log")
    ax.set_xlabel("line speed [FPM]")
    ax.set_ylabel("traction safety factor")
    tension = "" if first.reference_tension is None else f", reference tension {first.reference_tension:.4g} N"
    ax.set_title(f"{result.line}: safety factor against speed (a = {first.acceleration:g} m/s^2{tension})",
                 fontsize="medium")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="small", ncol=2)
    if path is not None:
        figure.savefig(path, dpi=dpi)
    return figure


__all__ = ["plot_safety_against_speed", "plot_safety_along_line"]
