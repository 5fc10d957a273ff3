"""Plots of the experiments, drawn like the paper's figures.

Figures are built on :class:`matplotlib.figure.Figure` with the Agg canvas, not with
``pyplot``, so plotting works on a headless machine and leaves no global state behind.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..plot_style import legend_outside, with_fonts
from .spindown import SpinDownResult

# The paper's Figure 12 draws the viscous fit blue dot-dashed; the others follow on.
_FIT_STYLES = {
    "viscous": {"color": "tab:blue", "linestyle": "-.", "label": "viscous frict."},
    "coulomb": {"color": "tab:red", "linestyle": "--", "label": "Coulomb frict."},
    "combined": {"color": "tab:green", "linestyle": ":", "label": "Coulomb + viscous"},
}


@with_fonts
def plot_spindown(results: SpinDownResult | Mapping[str, SpinDownResult], path: str | Path | None = None,
                  *, dpi: int = 120):
    """Spin-down data against the three fitted models, as in the paper's Figure 12.

    Parameters
    ----------
    results : SpinDownResult or mapping of str to SpinDownResult
        One result, or several side by side with their panel titles (for example
        ``{"cold": cold_result, "warm": warm_result}``).
    path : str or pathlib.Path, optional
        Where to write the figure as PNG.
    dpi : int
        Resolution of the PNG.

    Returns
    -------
    matplotlib.figure.Figure
        Speeds are drawn in the unit the first run was given in; time from release [s].
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    panels = {"": results} if isinstance(results, SpinDownResult) else dict(results)
    figure = Figure(figsize=(7.5 * len(panels), 4.2), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(1, len(panels), squeeze=False)[0]
    for ax, (title, result) in zip(axes, panels.items()):
        factor = result.runs[0].speed_factor
        unit = result.runs[0].speed_unit
        for index, run in enumerate(result.runs):
            ax.plot(run.time, run.angular_speed / factor, color="0.25", linewidth=1.2,
                    label="measured" if index == 0 else None)
            dense = np.linspace(0.0, run.time[-1], 200)
            for name, fit in result.models.items():
                style = dict(_FIT_STYLES[name])
                if index > 0:
                    style.pop("label")
                elif name == result.best_model:
                    style["label"] += f" (best, {result.criterion})"
                ax.plot(dense, fit.angular_speed(dense, index) / factor, linewidth=1.4, **style)
        ax.set_xlabel("time since release [s]")
        ax.set_ylabel(f"roller speed [{unit}]")
        ax.set_title(title or f"spin-down: best fit {result.best_model}")
        ax.grid(True, alpha=0.3)
        legend_outside(ax, fontsize="x-small")  # each panel names its own best model
    if path is not None:
        figure.savefig(path, dpi=dpi)
    return figure
