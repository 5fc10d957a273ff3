"""Plots of a slip audit (``webline audit --plot``): the safety factor along the line and
against speed, in the shop floor's units (FPM, lbf) beside the audit's tables.

The title says what was assessed: air entrainment only where the audit assessed it (air
on and a roughness given, :attr:`webline.audit.RollerAudit.air_assessed`). Legends sit
outside the data (:func:`webline.plot_style.legend_outside`); long titles wrap.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..plot_style import figure, legend_outside, with_fonts
from ..units import FPM, LBF

if TYPE_CHECKING:
    from .results import LineAudit

#: Titles wrap at this many characters, so the figure never cuts them off.
TITLE_WIDTH = 70


def _plottable(value: float | None) -> float:
    return math.nan if value is None or not math.isfinite(value) else value


def air_note(result: LineAudit) -> str:
    """What the audit assessed of air entrainment, for a title."""
    audited = [r for r in result.points[0].rollers if r.audited]
    assessed = [r for r in audited if r.air_assessed]
    if not result.air:
        return "air entrainment off"
    if not assessed:
        return "air entrainment not assessed (no roller roughness given)"
    if len(assessed) == len(audited):
        return "with air entrainment"
    return f"with air entrainment on {len(assessed)} of {len(audited)} rollers (the others: no roughness given)"


def _title(text: str) -> str:
    return "\n".join(textwrap.wrap(text, TITLE_WIDTH))


def _point_label(point) -> str:
    label = f"{point.speed / FPM:.0f} FPM, a = {point.acceleration:g} m/s^2"
    if point.reference_tension is not None:
        label += f", {point.reference_tension / LBF:.4g} lbf"
    return label


def safety_along_line_figure(result: LineAudit, *, max_points: int = 4):
    """The figure of :func:`plot_safety_along_line` (not saved)."""
    points = list(result.points)
    if len(points) > max_points:
        picks = np.unique(np.linspace(0, len(points) - 1, max_points).round().astype(int))
        points = [points[k] for k in picks]
    audited = [r.name for r in points[0].rollers if r.audited]
    fig = figure(max(6.0, 0.8 * len(audited) + 2) + 3.0, 4.6, dpi=120)
    ax = fig.subplots()
    width = 0.8 / max(len(points), 1)
    x = np.arange(len(audited))
    for k, point in enumerate(points):
        by_name = {r.name: r for r in point.rollers}
        values = [by_name[name].safety_factor for name in audited]
        ax.bar(x + (k - (len(points) - 1) / 2) * width, [min(_plottable(v), 1e9) for v in values], width,
               label=_point_label(point))
    ax.axhline(1.0, color="tab:red", linestyle="--", linewidth=1.2, label="slip (safety factor 1)")
    ax.set_yscale("log")
    ax.set_xticks(x, audited, rotation=30, ha="right")
    ax.set_ylabel("traction safety factor [-]\ncapacity / drag")
    ax.set_title(_title(f"{result.line}: traction safety factor, {air_note(result)}"), fontsize=10)
    ax.grid(True, axis="y", alpha=0.3, which="both")
    legend_outside(ax, title="operating point")
    return fig


@with_fonts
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
    fig = safety_along_line_figure(result, max_points=max_points)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def safety_against_speed_figure(result: LineAudit):
    """The figure of :func:`plot_safety_against_speed` (not saved)."""
    first = result.points[0]
    points = [p for p in result.points
              if p.acceleration == first.acceleration and p.reference_tension == first.reference_tension]
    fig = figure(9.0, 4.8, dpi=120)
    ax = fig.subplots()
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
    ax.set_ylabel("traction safety factor [-]")
    tension = "" if first.reference_tension is None else f", reference tension {first.reference_tension / LBF:.4g} lbf"
    ax.set_title(_title(f"{result.line}: safety factor against speed (a = {first.acceleration:g} m/s^2{tension}), "
                        f"{air_note(result)}"), fontsize=10)
    ax.grid(True, alpha=0.3, which="both")
    legend_outside(ax, ncol=1 if len(result.roller_names) <= 14 else 2)
    return fig


@with_fonts
def plot_safety_against_speed(result: LineAudit, path: str | Path | None = None, *, dpi: int = 120):
    """Safety factor against line speed [FPM], a line per audited roller.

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
    fig = safety_against_speed_figure(result)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


__all__ = ["air_note", "plot_safety_against_speed", "plot_safety_along_line", "safety_against_speed_figure",
           "safety_along_line_figure"]
