"""Plots of a run, and drawings of a line's web path (PNG, matplotlib's Agg renderer).

Plots are drawn in the units of the shop floor (speeds in FPM, tensions in lbf,
dancer angles in degrees) with SI on the right-hand axis. Figures are made with
:class:`matplotlib.figure.Figure` directly, never pyplot: no global state, no GUI
backend, safe in tests, threads and servers.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

from .elements import Dancer, DrivenRoller, WoundRoll
from .result import Result
from .units import DEG, FPM, LBF


def _matplotlib_config_dir() -> None:
    """Give matplotlib a writable config/cache folder before it is imported.

    matplotlib writes a font cache under ``MPLCONFIGDIR`` (default ``~/.config``); on a
    read-only home (CI, containers) it warns and falls back slowly. A user's own
    setting is kept.
    """
    if "MPLCONFIGDIR" in os.environ:
        return
    home = Path.home() / ".config" / "matplotlib"
    try:
        home.mkdir(parents=True, exist_ok=True)
        if os.access(home, os.W_OK):
            return
    except OSError:
        pass
    folder = Path(tempfile.gettempdir()) / f"webline-matplotlib-{os.getuid() if hasattr(os, 'getuid') else 'user'}"
    folder.mkdir(parents=True, exist_ok=True)
    os.environ["MPLCONFIGDIR"] = str(folder)


def _figure(width: float = 9.0, height: float = 5.0):
    _matplotlib_config_dir()
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=110, layout="constrained")


def _time_series(result: Result, columns: list[tuple[str, str]], scale: float, quantity: str, unit: str,
                 si_unit: str, title: str, path: Path) -> Path:
    """One figure of several series against time, in ``unit`` with SI on the right axis."""
    frame = result.to_pandas()
    time = frame["time [s]"].to_numpy()
    fig = _figure()
    ax = fig.add_subplot()
    for column, label in columns:
        ax.plot(time, frame[column].to_numpy() / scale, label=label, linewidth=1.2)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{quantity} [{unit}]")
    ax.set_title(f"{title}: {result.compiled.scenario.name}")
    ax.grid(True, alpha=0.3)
    if scale != 1.0:
        secondary = ax.secondary_yaxis("right", functions=(lambda x: x * scale, lambda x: x / scale))
        secondary.set_ylabel(f"{quantity} [{si_unit}]")
    ncol = 1 if len(columns) <= 6 else 2
    ax.legend(fontsize="small", ncol=ncol, loc="best")
    fig.savefig(path)
    return path


def plot_speeds(result: Result, path: str | Path) -> Path:
    """Roller surface speeds [FPM] (SI on the right axis) against time."""
    rollers = result.compiled.line.rollers
    columns = [(f"speed {r.name} [m/s]", r.name) for r in rollers]
    return _time_series(result, columns, FPM, "speed", "FPM", "m/s", "Surface speed of the rollers", Path(path))


def plot_tensions(result: Result, path: str | Path) -> Path:
    """Span tensions [lbf] (SI on the right axis) against time."""
    spans = result.compiled.line.spans
    columns = [(f"tension {s.name} [N]", s.name) for s in spans]
    return _time_series(result, columns, LBF, "tension", "lbf", "N", "Tension of the spans", Path(path))


def plot_dancers(result: Result, path: str | Path) -> Path | None:
    """Dancer arm angles [deg] (rad on the right axis); None if the line has no dancer."""
    dancers = [r for r in result.compiled.line.rollers if isinstance(r, Dancer)]
    if not dancers:
        return None
    columns = [(f"angle {d.name} [rad]", d.name) for d in dancers]
    return _time_series(result, columns, DEG, "angle", "deg", "rad", "Angle of the dancer arm", Path(path))


def plot_currents(result: Result, path: str | Path) -> Path | None:
    """Motor currents [A]; None if no roller has a motor current."""
    frame = result.to_pandas()
    rollers = [r for r in result.compiled.line.rollers if isinstance(r, (WoundRoll, DrivenRoller))]
    columns = [(f"current {r.name} [A]", r.name) for r in rollers if f"current {r.name} [A]" in frame]
    if not columns:
        return None
    return _time_series(result, columns, 1.0, "current", "A", "A", "Current of the motors", Path(path))


# -- slip ------------------------------------------------------------------------------

#: The slip plots by short name, written only when a roller slipped.
SLIP_PLOTS = {"slip velocity plot": "slip_velocity.png", "slip modes plot": "slip_modes.png",
              "tension ratio plot": "tension_ratio.png"}

#: Zoom the slip plots onto the slip when it fills less than this fraction of the run.
SLIP_ZOOM_FRACTION = 0.25


def slip_window(result: Result) -> tuple[float, float] | None:
    """The time span around the slip [s], padded, or None if the slip spans most of the run.

    The span runs from the first to the last slip event (or sample out of stick), padded
    by half its length and at least 2 % of the run on each side, so the approach and
    the re-stick show.
    """
    from .slips import slipping_rollers

    frame = result.to_pandas()
    time = frame["time [s]"].to_numpy()
    names = slipping_rollers(result)
    times = [e["time [s]"] for e in result.slip_events() if e["roller"] in names]
    for name in names:
        out_of_stick = frame[f"slip mode {name} [-]"].to_numpy() != 0
        times += list(time[out_of_stick][[0, -1]]) if out_of_stick.any() else []
    if not times:
        return None
    run = time[-1] - time[0]
    first, last = min(times), max(times)
    if run <= 0 or (last - first) > SLIP_ZOOM_FRACTION * run:
        return None
    pad = max(0.5 * (last - first), 0.02 * run)
    return max(time[0], first - pad), min(time[-1], last + pad)


def _zoomed(ax, window: tuple[float, float] | None) -> None:
    if window is not None:
        ax.set_xlim(*window)


def _window_note(window: tuple[float, float] | None) -> str:
    return "" if window is None else f" (t = {window[0]:.4g} to {window[1]:.4g} s, around the slip)"


def _save_panels(fig, panels, window, title: str, xlabel: str, result: Result, path: str | Path) -> Path:
    """Stacked per-roller panels: zoom, the shared x label, the title with the run's name; saved."""
    _zoomed(panels[-1], window)
    panels[-1].set_xlabel(xlabel)
    panels[0].set_title(f"{title}{_window_note(window)}\n{result.compiled.scenario.name}", fontsize=10)
    path = Path(path)
    fig.savefig(path)
    return path


def _slip_plot_inputs(result: Result):
    """What every slip plot starts from: the slipping rollers, the table, its time [s], the zoom window.

    None when no roller slipped (the slip plots are then not drawn).
    """
    from .slips import slipping_rollers

    names = slipping_rollers(result)
    if not names:
        return None
    frame = result.to_pandas()
    return names, frame, frame["time [s]"].to_numpy(), slip_window(result)


def plot_slip_velocity(result: Result, path: str | Path) -> Path | None:
    """Slip velocity (web minus roller surface speed) of each slipping roller [FPM], m/s on the right.

    With a short slip in a long run, a second panel zooms onto it. None if nothing slipped.
    """
    inputs = _slip_plot_inputs(result)
    if inputs is None:
        return None
    names, frame, time, window = inputs
    fig = _figure(9.0, 7.0 if window is not None else 5.0)
    panels = fig.subplots(2 if window is not None else 1, 1, squeeze=False)[:, 0]
    for k, ax in enumerate(panels):
        for name in names:
            ax.plot(time, frame[f"slip velocity {name} [m/s]"].to_numpy() / FPM, label=name, linewidth=1.2)
        ax.axhline(0.0, color="0.5", linewidth=0.8)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("slip velocity [FPM]")
        ax.grid(True, alpha=0.3)
        secondary = ax.secondary_yaxis("right", functions=(lambda x: x * FPM, lambda x: x / FPM))
        secondary.set_ylabel("slip velocity [m/s]")
        if k == 1:
            _zoomed(ax, window)
            ax.set_title(f"zoom{_window_note(window)}", fontsize=10)
    panels[0].set_title("Slip velocity, web minus roller surface (> 0: web faster, slip+)\n"
                        f"{result.compiled.scenario.name}", fontsize=10)
    panels[0].legend(fontsize="small", ncol=1 if len(names) <= 6 else 2, loc="best")
    path = Path(path)
    fig.savefig(path)
    return path


def plot_slip_modes(result: Result, path: str | Path) -> Path | None:
    """Slip mode of each slipping roller against time, one panel each; None if nothing slipped."""
    from .slips import SLIP_MODE_NAMES

    inputs = _slip_plot_inputs(result)
    if inputs is None:
        return None
    names, frame, time, window = inputs
    fig = _figure(9.0, min(12.0, 1.5 + 1.6 * len(names)))
    panels = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    events = result.slip_events()
    for ax, name in zip(panels, names):
        ax.step(time, frame[f"slip mode {name} [-]"].to_numpy(), where="post", linewidth=1.2)
        for event in events:
            if event["roller"] == name:
                ax.axvline(event["time [s]"], color="tab:red", linewidth=0.6, alpha=0.5)
        ax.set_yticks([-1, 0, 1], [SLIP_MODE_NAMES[m] for m in (-1, 0, 1)])
        ax.set_ylim(-1.4, 1.4)
        ax.set_ylabel(name, rotation=0, ha="right", va="center")
        ax.grid(True, alpha=0.3)
    return _save_panels(fig, panels, window, "Slip mode (slip+: web faster than the roller)",
                        "time [s]  (red: located mode changes)", result, path)


def plot_tension_ratio(result: Result, path: str | Path) -> Path | None:
    """Tension ratio t_out / t_in of each slipping roller against its capstan limits.

    The static limits e^{+/- mu_s theta} bound stick; the kinetic ones e^{+/- mu_k theta}
    hold in the ``stick_slip`` model's slip (physics-notes 3, 4). The limits are drawn as
    the run computed them (:meth:`Result.capstan_limits`), so they move where air
    entrainment or a ``cof_decay_speed`` changes the COF. None if nothing slipped.
    """
    import numpy as np

    inputs = _slip_plot_inputs(result)
    if inputs is None:
        return None
    names, frame, time, window = inputs
    line = result.compiled.line
    fig = _figure(9.0, min(12.0, 1.5 + 2.2 * len(names)))
    panels = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(panels, names):
        index = line.roller_index(name)
        span_in, span_out = line.spans[index - 1].name, line.spans[index].name
        ratio = frame[f"tension {span_out} [N]"].to_numpy() / frame[f"tension {span_in} [N]"].to_numpy()
        ax.plot(time, ratio, linewidth=1.2, label=f"t({span_out}) / t({span_in})")
        static, kinetic = result.capstan_limits(name)
        varies = bool(np.ptp(static) > 0 or np.ptp(kinetic) > 0)
        note = ", moving with the COF" if varies else ""
        for sign in (1, -1):
            ax.plot(time, static ** sign, color="tab:red", linestyle="--", linewidth=0.9,
                    label=f"static limits e^(+/- mu_s theta){note}" if sign == 1 else None)
            if not np.array_equal(kinetic, static):
                ax.plot(time, kinetic ** sign, color="tab:orange", linestyle=":", linewidth=0.9,
                        label="kinetic limits e^(+/- mu_k theta)" if sign == 1 else None)
        ax.set_ylabel(f"{name}\nt_out / t_in [-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small", loc="best")
    return _save_panels(fig, panels, window, "Tension ratio across the slipping rollers and the capstan limits",
                        "time [s]", result, path)


def plot_result(result: Result, folder: str | Path) -> dict[str, Path]:
    """Every plot of a run into ``folder``; returns the files written by short name.

    The slip plots are written only when a roller slipped.
    """
    folder = Path(folder)
    written = {
        "speeds plot": plot_speeds(result, folder / "speeds.png"),
        "tensions plot": plot_tensions(result, folder / "tensions.png"),
        "dancer plot": plot_dancers(result, folder / "dancer.png"),
        "currents plot": plot_currents(result, folder / "currents.png"),
        "slip velocity plot": plot_slip_velocity(result, folder / "slip_velocity.png"),
        "slip modes plot": plot_slip_modes(result, folder / "slip_modes.png"),
        "tension ratio plot": plot_tension_ratio(result, folder / "tension_ratio.png"),
    }
    for name in SLIP_PLOTS:
        if written[name] is None:  # a run without slip: no slip plots, none left from an earlier run
            (folder / SLIP_PLOTS[name]).unlink(missing_ok=True)
    return {name: path for name, path in written.items() if path is not None}


def draw_line(loaded, path: str | Path) -> tuple[Path, bool]:
    """Draw a line's web path to scale: rollers, wraps, spans, dancer arms, names.

    Parameters
    ----------
    loaded : webline.files.LoadedLine
        A line read from a file. With roller positions the drawing is to scale; with
        span lengths only, it is a schematic: rollers in a row, spans to length.
    path : str or Path
        PNG file to write.

    Returns
    -------
    (Path, bool)
        The file, and whether the drawing is to scale (False: schematic).
    """
    from matplotlib.patches import Circle as CirclePatch

    from .geometry import straight_layout

    line = loaded.line
    layout = loaded.layout
    to_scale = layout is not None
    if layout is None:
        layout = straight_layout([r.name for r in line.rollers], [r.radius for r in line.rollers],
                                 [s.length for s in line.spans])
    xs = [c.centre[0] for c in layout.circles]
    ys = [c.centre[1] for c in layout.circles]
    extent = max(max(xs) - min(xs), max(ys) - min(ys), 1e-3)
    aspect = (max(ys) - min(ys) + 0.3 * extent) / (max(xs) - min(xs) + 0.3 * extent) if to_scale else 0.35
    fig = _figure(11.0, max(3.0, min(9.0, 11.0 * aspect)))
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    web_style = dict(color="tab:blue", linewidth=2.0, solid_capstyle="round")

    for span, element in zip(layout.spans, line.spans):
        ax.plot([span.start[0], span.end[0]], [span.start[1], span.end[1]], **web_style)
        mid = (0.5 * (span.start[0] + span.end[0]), 0.5 * (span.start[1] + span.end[1]))
        ax.annotate(f"{element.name}\n{element.length:.3g} m", mid, fontsize=7, color="tab:blue",
                    ha="center", va="center", xytext=(0, 9), textcoords="offset points")

    for i, (circle, roller) in enumerate(zip(layout.circles, line.rollers)):
        filled = isinstance(roller, (WoundRoll, DrivenRoller))
        ax.add_patch(CirclePatch(circle.centre, circle.radius, facecolor="0.85" if filled else "white",
                                 edgecolor="black", linewidth=1.0))
        ax.plot(*circle.centre, marker="+", color="black", markersize=4)
        if to_scale and 0 < i < len(layout.circles) - 1:
            # the web on the roller: from where the incoming span arrives to where the next leaves
            arrive = layout.spans[i - 1].end
            start = math.atan2(arrive[1] - circle.centre[1], arrive[0] - circle.centre[0])
            wrap = layout.wraps[i]
            steps = max(8, int(wrap / 0.05))
            angles = [start + circle.sense * wrap * k / steps for k in range(steps + 1)]
            ax.plot([circle.centre[0] + circle.radius * math.cos(a) for a in angles],
                    [circle.centre[1] + circle.radius * math.sin(a) for a in angles], **web_style)
        label = roller.name
        if roller.wrap is not None:
            label += f"\n{math.degrees(roller.wrap):.0f} deg"
        ax.annotate(label, circle.centre, fontsize=8, ha="center", va="top",
                    xytext=(0, -8), textcoords="offset points")
        if isinstance(roller, Dancer) and to_scale and i in layout.arms:
            pivot = layout.arms[i].pivot
            ax.plot([pivot[0], circle.centre[0]], [pivot[1], circle.centre[1]], color="tab:red", linewidth=3.0)
            ax.plot(*pivot, marker="o", color="tab:red", markersize=6)
            ax.annotate("pivot", pivot, fontsize=7, color="tab:red", xytext=(4, 4), textcoords="offset points")

    margin = 0.08 * extent
    biggest = max(c.radius for c in layout.circles)
    ax.set_xlim(min(xs) - margin - biggest, max(xs) + margin + biggest)
    if to_scale:
        ax.set_ylim(min(ys) - biggest - margin, max(ys) + biggest + margin)
    else:  # a row of rollers: leave room for the labels above and below
        ax.set_ylim(-0.12 * extent, 0.12 * extent)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.2)
    if to_scale:
        ax.set_title(f"{line.name}: web path to scale")
    else:
        ax.set_title(f"{line.name}: schematic (the file gives span lengths, not roller positions;\n"
                     "rollers drawn in a row, spans to length, wraps not shown)", fontsize=10)
    path = Path(path)
    fig.savefig(path)
    return path, to_scale


__all__ = [
    "draw_line", "plot_currents", "plot_dancers", "plot_result", "plot_slip_modes", "plot_slip_velocity",
    "plot_speeds", "plot_tension_ratio", "plot_tensions", "SLIP_PLOTS", "slip_window",
]
