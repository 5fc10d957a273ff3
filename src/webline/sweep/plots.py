"""Pictures of a sweep: a key figure against one parameter, or a heat map over two.

Drawn in the units the sweep file used: each parameter in the unit its values were
written in (``"3.4 lbf"`` -> lbf, ``"500 fpm"`` -> FPM), and the key figures in the
shop floor's units (FPM, lbf, in) when the file wrote any parameter in them (SI
otherwise). Axis labels are words (``idler 9: band brake weight [lbf]``), not paths;
the title says over which parameters and how the scenarios at one point were reduced.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import WeblineError
from ..files.errors import suggest

#: A unit as written in a sweep file -> how a label writes it.
_UNIT_NAMES = {"fpm": "FPM", "ft/min": "FPM", "lbf": "lbf", "in": "in", "inch": "in", "mil": "mil", "pli": "PLI"}
#: Units that say the file is in the shop floor's (US) units.
_US_UNITS = {"FPM", "lbf", "in", "mil", "PLI", "ft", "lbf in", "lbf ft"}
#: Key figures in US units: SI unit -> (unit, its size in SI).
_US_FIGURE_UNITS = {"m/s": ("FPM", 0.00508), "N": ("lbf", 4.4482216152605), "N m": ("lbf in", 4.4482216152605 * 0.0254),
                    "m": ("in", 0.0254)}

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


class _Axis:
    """A column drawn in a unit: its label and the factor that turns SI into it."""

    def __init__(self, column: str, label: str, unit: str, factor: float):
        self.column, self.unit, self.factor = column, unit, factor
        self.label = f"{label} [{unit}]"


def _split(column: str) -> tuple[str, str]:
    """``"sliding distance idler 9 [m]"`` -> (``"sliding distance idler 9"``, ``"m"``)."""
    name, _, unit = column.rpartition(" [")
    return (name, unit[:-1]) if name else (column, "-")


def _written_units(manifest: dict) -> dict[str, tuple[str, float]]:
    """Each parameter's unit as the sweep file wrote it: address -> (unit, its size in SI).

    Read from the sweep file (manifest ``sweep_file``); a parameter given as bare numbers,
    or a file no longer there, is left out (drawn in SI).
    """
    import tomllib

    from ..units import UnitError, parse_quantity

    try:
        data = tomllib.loads(Path(manifest.get("sweep_file", "")).read_text())
    except (OSError, ValueError):
        return {}
    units = {}
    for entry in data.get("parameter", []):
        if not isinstance(entry, dict):
            continue
        given = [entry.get("values")] + [entry.get(k) for k in ("range", "uniform", "normal")]
        texts = []
        for item in given:
            if isinstance(item, list):
                texts += item
            elif isinstance(item, dict):
                texts += list(item.values())
        for text in texts:
            if isinstance(text, str) and len(text.split(None, 1)) == 2:
                unit = text.split(None, 1)[1].strip()
                try:
                    factor, _ = parse_quantity(f"1 {unit}")
                except UnitError:
                    continue
                units[str(entry.get("name"))] = (_UNIT_NAMES.get(unit.lower(), unit), factor)
                break
    return units


def _axes(manifest: dict, figures: list[str]) -> dict[str, _Axis]:
    """How each parameter and key figure column is drawn (label, unit, factor from SI)."""
    from ..plot_style import readable_parameter

    written = _written_units(manifest)
    out = {}
    for parameter in manifest["parameters"]:
        address, column = parameter["name"], parameter["column"]
        unit, factor = written.get(address, (_split(column)[1], 1.0))
        out[column] = _Axis(column, readable_parameter(address), unit, factor)
    us = any(unit in _US_UNITS for unit, _ in written.values())
    for column in figures:
        name, unit = _split(column)
        unit, factor = _US_FIGURE_UNITS.get(unit, (unit, 1.0)) if us else (unit, 1.0)
        out[column] = _Axis(column, name, unit, factor)
    return out


def _value(axis: _Axis, value: float) -> str:
    unit = "" if axis.unit == "-" else f" {axis.unit}"
    return f"{axis.label.rsplit(' [', 1)[0]} = {value / axis.factor:.4g}{unit}"


def _reduced_note(reduce: str, reduced: list[str], data: pd.DataFrame, axes: dict[str, _Axis]) -> str:
    """What the title says of the scenarios combined at one point."""
    if not reduced:
        return ""
    words = {"max": "largest", "min": "smallest", "mean": "mean"}[reduce]
    over = ", ".join(f"{axes[c].label.rsplit(' [', 1)[0]} ({data[c].nunique()} values)" for c in reduced)
    return f"{words} over {over}"


def sweep_plot(frame: pd.DataFrame, manifest: dict, output: str | Path, *, figure: str | None = None,
               x: str | None = None, y: str | None = None, reduce: str = "max") -> Path:
    """Draw ``figure`` against parameter ``x`` (one line per value of the others), or a heat
    map over ``x`` and ``y`` (one panel per value of a third parameter, if the sweep has one).

    Failed scenarios are left blank (NaN) and counted in the title. Several scenarios
    at one point are combined with ``reduce``: random parameters beyond the axes, and
    every parameter not drawn; the title names them. A line plot draws one line per
    value of the first other parameter only; a heat map makes panels of the first other
    parameter only when it has at most 6 values (else its values are reduced into one
    panel too). The colour scale is shared by the panels. ``figure`` and the parameters
    may be given by the start of their column name, or without the unit. Values are
    drawn in the units the sweep file used (module docstring).
    """
    from ..plot_style import fonts

    with fonts():
        return _sweep_plot(frame, manifest, output, figure=figure, x=x, y=y, reduce=reduce)


def _sweep_plot(frame, manifest, output, *, figure, x, y, reduce) -> Path:
    from ..plot_style import figure as new_figure
    from ..plot_style import legend_outside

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
    axes_of = _axes(manifest, [figure])
    fx, fy, ff = axes_of[x], axes_of[y] if y is not None else None, axes_of[figure]
    data = frame.copy()
    failed = int((data["status"] == "failed").sum())
    data.loc[data["status"] == "failed", figure] = np.nan
    data[figure] = data[figure] / ff.factor
    blank = f"; {failed} failed runs left blank" if failed else ""
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    others = [p for p in parameters if p not in (x, y)]
    if y is None:
        fig = new_figure(9.5, 4.8)
        ax = fig.subplots()
        lines_of = others[0] if others else None
        reduced = others[1:]
        if lines_of:
            for value, group in data.groupby(lines_of):
                series = group.groupby(x)[figure].agg(reduce)
                ax.plot(series.index / fx.factor, series.values, marker="o", label=_value(axes_of[lines_of], value))
            legend_outside(ax)
        else:
            series = data.groupby(x)[figure].agg(reduce)
            ax.plot(series.index / fx.factor, series.values, marker="o")
        ax.set_xlabel(fx.label)
        ax.set_ylabel(ff.label)
        ax.grid(True, alpha=0.3)
        note = _reduced_note(reduce, reduced, data, axes_of)
        ax.set_title(f"{manifest.get('name', '')}\n{ff.label}" + (f": {note}" if note else "") + blank, fontsize=9)
    else:
        facet = others[0] if others and data[others[0]].nunique() <= 6 else None
        reduced = [p for p in others if p != facet]
        facet_values = sorted(data[facet].unique()) if facet else [None]
        columns = min(len(facet_values), 3)
        rows = math.ceil(len(facet_values) / columns)
        fig = new_figure(4.2 * columns + 1.2, 3.6 * rows + 0.9)
        axes = fig.subplots(rows, columns, squeeze=False)
        finite = data[figure].replace([np.inf, -np.inf], np.nan)
        vmin, vmax = (float(np.nanmin(finite)), float(np.nanmax(finite))) if finite.notna().any() else (0.0, 1.0)
        if vmax <= vmin:
            vmax = vmin + 1e-12
        image = None
        for k, value in enumerate(facet_values):
            ax = axes[k // columns][k % columns]
            subset = data if facet is None else data[data[facet] == value]
            grid = subset.groupby([y, x])[figure].agg(reduce).unstack(x)
            xs, ys = grid.columns.to_numpy(float) / fx.factor, grid.index.to_numpy(float) / fy.factor
            image = ax.pcolormesh(_edges(xs), _edges(ys), grid.to_numpy(float), vmin=vmin, vmax=vmax,
                                  cmap="viridis", shading="flat")
            ax.set_xlabel(fx.label, fontsize=8)
            ax.set_ylabel(fy.label, fontsize=8)
            if facet is not None:
                ax.set_title(_value(axes_of[facet], value), fontsize=9)
        for k in range(len(facet_values), rows * columns):
            axes[k // columns][k % columns].axis("off")
        fig.colorbar(image, ax=axes.ravel().tolist(), label=ff.label)
        note = _reduced_note(reduce, reduced, data, axes_of)
        fig.suptitle(f"{manifest.get('name', '')}\n{ff.label}" + (f": {note}" if note else "") + blank,
                     fontsize=10)
    fig.savefig(output, dpi=110)
    return output


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres (a single value gets a unit-wide cell)."""
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


__all__ = ["SweepPlotError", "sweep_plot"]
