"""Pictures of a sweep: a key figure against one parameter, or a heat map over two."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import WeblineError
from ..files.errors import suggest

_PREFERRED = ("sliding distance", "max slip velocity", "slip onset time", "min traction margin")


class SweepPlotError(WeblineError, ValueError):
    """A sweep plot was asked for a column or parameter the sweep does not have."""


def _pick(name: str | None, columns: list[str], what: str, default: str | None = None) -> str:
    if name is None:
        if default is None:
            raise SweepPlotError(f"name the {what}; one of: {', '.join(columns)}")
        return default
    if name in columns:
        return name
    matches = [c for c in columns if c.startswith(name) or c.split(" [")[0] == name]
    if len(matches) == 1:
        return matches[0]
    hint = suggest(name, columns) or f" (one of: {', '.join(columns)})"
    if len(matches) > 1:
        hint = f": it matches {', '.join(repr(c) for c in matches)}; give the full name"
    raise SweepPlotError(f"the sweep has no {what} {name!r}{hint}")


def sweep_plot(frame: pd.DataFrame, manifest: dict, output: str | Path, *, figure: str | None = None,
               x: str | None = None, y: str | None = None, reduce: str = "max") -> Path:
    """Draw ``figure`` against parameter ``x`` (one line per value of the others), or a heat
    map over ``x`` and ``y`` (one panel per value of a third parameter, if the sweep has one).

    Failed scenarios are left blank (NaN) and counted in the title. Several scenarios
    at one point are combined with ``reduce``: random parameters beyond the axes, and
    every parameter not drawn. A line plot draws one line per value of the first other
    parameter only; a heat map makes panels of the first other parameter only when it
    has at most 6 values (else its values are reduced into one panel too). The colour
    scale is shared by the panels. ``figure`` and the parameters may be given by the
    start of their column name, or without the unit.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    parameters = [p["column"] for p in manifest["parameters"]]
    fixed = {"scenario", "status", "message", "chunk", "session", "steps", "end time [s]"}
    figures = [c for c in frame.columns if c not in fixed and c not in parameters]
    default_figure = next((c for p in _PREFERRED for c in figures if c.startswith(p)), figures[0] if figures else None)
    figure = _pick(figure, figures, "key figure", default_figure)
    x = _pick(x, parameters, "parameter", parameters[0])
    if y is not None:
        y = _pick(y, parameters, "parameter")
        if y == x:
            raise SweepPlotError("--x and --y must be different parameters")
    if reduce not in ("max", "min", "mean"):
        raise SweepPlotError(f"--reduce must be max, min or mean; got {reduce!r}")
    data = frame.copy()
    failed = int((data["status"] == "failed").sum())
    data.loc[data["status"] == "failed", figure] = np.nan
    title = f"{figure}" + (f"  ({failed} failed runs left blank)" if failed else "")
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    others = [p for p in parameters if p not in (x, y)]
    if y is None:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        if others:
            groups = data.groupby(others[0])
            for value, group in groups:
                series = group.groupby(x)[figure].agg(reduce)
                ax.plot(series.index, series.values, marker="o", label=f"{others[0]} = {value:.4g}")
            ax.legend(fontsize=8)
        else:
            series = data.groupby(x)[figure].agg(reduce)
            ax.plot(series.index, series.values, marker="o")
        ax.set_xlabel(x)
        ax.set_ylabel(figure)
        ax.grid(True, alpha=0.3)
        ax.set_title(title, fontsize=10)
    else:
        facet = others[0] if others and data[others[0]].nunique() <= 6 else None
        facet_values = sorted(data[facet].unique()) if facet else [None]
        columns = min(len(facet_values), 3)
        rows = math.ceil(len(facet_values) / columns)
        fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns + 1.2, 3.6 * rows + 0.6), squeeze=False,
                                 layout="constrained")
        finite = data[figure].replace([np.inf, -np.inf], np.nan)
        vmin, vmax = (float(np.nanmin(finite)), float(np.nanmax(finite))) if finite.notna().any() else (0.0, 1.0)
        if vmax <= vmin:
            vmax = vmin + 1e-12
        image = None
        for k, value in enumerate(facet_values):
            ax = axes[k // columns][k % columns]
            subset = data if facet is None else data[data[facet] == value]
            grid = subset.groupby([y, x])[figure].agg(reduce).unstack(x)
            xs, ys = grid.columns.to_numpy(float), grid.index.to_numpy(float)
            image = ax.pcolormesh(_edges(xs), _edges(ys), grid.to_numpy(float), vmin=vmin, vmax=vmax,
                                  cmap="viridis", shading="flat")
            ax.set_xlabel(x, fontsize=8)
            ax.set_ylabel(y, fontsize=8)
            if facet is not None:
                ax.set_title(f"{facet} = {value:.4g}", fontsize=9)
        for k in range(len(facet_values), rows * columns):
            axes[k // columns][k % columns].axis("off")
        fig.colorbar(image, ax=axes.ravel().tolist(), label=figure)
        fig.suptitle(f"{manifest.get('name', '')}: {title}", fontsize=10)
    fig.savefig(output, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return output


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres (a single value gets a unit-wide cell)."""
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


__all__ = ["SweepPlotError", "sweep_plot"]
