"""Plots of a run (PNG, matplotlib's Agg renderer); the drawing of a line is in
:mod:`webline.drawing`.

Plots are drawn in the units of the shop floor (speeds in FPM, tensions in lbf,
dancer angles in degrees) with SI on the right-hand axis, legends outside the data.
What an engineer looks for comes first: the speeds as their deviation from the line
speed with the slipping rollers highlighted, each drive's current on its own axes.
Figures are made with :class:`matplotlib.figure.Figure` directly, never pyplot
(:mod:`webline.plot_style`).
"""

from __future__ import annotations

from pathlib import Path

from .drawing import draw_line
from .elements import Dancer, DrivenRoller, LinearDancer, WoundRoll
from .kinds.nip import NipRoller
from .plot_style import figure as _figure_with_canvas
from .plot_style import legend_outside, with_fonts
from .result import Result
from .units import DEG, FPM, INCH, LBF

#: Rollers drawn in colour in the speeds plot when none slipped: the largest deviations.
HIGHLIGHTED_WHEN_NO_SLIP = 3


def _figure(width: float = 9.0, height: float = 5.0):
    return _figure_with_canvas(width, height)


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
    _si_axis(ax, scale, quantity, si_unit)
    legend_outside(ax, ncol=1 if len(columns) <= 12 else 2)
    fig.savefig(path)
    return path


def _si_axis(ax, scale: float, quantity: str, si_unit: str) -> None:
    """The same values in SI on the right-hand axis (nothing if the unit is SI already)."""
    if scale != 1.0:
        secondary = ax.secondary_yaxis("right", functions=(lambda x: x * scale, lambda x: x / scale))
        secondary.set_ylabel(f"{quantity} [{si_unit}]")


def speeds_figure(result: Result):
    """The figure of :func:`plot_speeds` (not saved)."""
    import numpy as np

    from .slips import slipping_rollers

    frame = result.to_pandas()
    time = frame["time [s]"].to_numpy()
    rollers = [r.name for r in result.compiled.line.rollers]
    line_speed = np.asarray(result.compiled.scenario.profile(time), dtype=float)
    deviation = {name: frame[f"speed {name} [m/s]"].to_numpy() - line_speed for name in rollers}
    slipping = slipping_rollers(result)
    if slipping:
        highlighted, why = slipping, "slipping rollers in colour"
    else:
        largest = sorted(rollers, key=lambda n: -float(np.max(np.abs(deviation[n]))))
        highlighted = largest[:HIGHLIGHTED_WHEN_NO_SLIP]
        why = f"no roller slipped; the {len(highlighted)} largest deviations in colour"
    fig = _figure(9.0, 6.5)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(1, 2))
    top.plot(time, line_speed / FPM, color="black", linewidth=1.4, label="line speed (profile)")
    top.set_ylabel("line speed [FPM]")
    top.grid(True, alpha=0.3)
    _si_axis(top, FPM, "line speed", "m/s")
    legend_outside(top)
    others = [n for n in rollers if n not in highlighted]
    for k, name in enumerate(others):
        bottom.plot(time, deviation[name] / FPM, color="0.65", linewidth=0.8,
                    label=f"other rollers ({len(others)})" if k == 0 else None)
    for name in highlighted:
        bottom.plot(time, deviation[name] / FPM, linewidth=2.0, label=name)
    bottom.axhline(0.0, color="black", linewidth=0.6)
    bottom.set_ylabel("roller surface speed minus line speed [FPM]")
    bottom.set_xlabel("time [s]")
    bottom.grid(True, alpha=0.3)
    _si_axis(bottom, FPM, "speed deviation", "m/s")
    legend_outside(bottom)
    top.set_title(f"Surface speed of the rollers against the line speed ({why})\n"
                  f"{result.compiled.scenario.name}", fontsize=10)
    return fig


@with_fonts
def plot_speeds(result: Result, path: str | Path) -> Path:
    """The line speed [FPM], and each roller's surface speed minus it [FPM] (SI on the right).

    The slipping rollers are drawn in colour, the others thin and grey; when none
    slipped, the :data:`HIGHLIGHTED_WHEN_NO_SLIP` largest deviations are in colour.
    """
    path = Path(path)
    speeds_figure(result).savefig(path)
    return path


@with_fonts
def plot_tensions(result: Result, path: str | Path) -> Path:
    """Span tensions [lbf] (SI on the right axis) against time."""
    spans = result.compiled.line.spans
    columns = [(f"tension {s.name} [N]", s.name) for s in spans]
    return _time_series(result, columns, LBF, "tension", "lbf", "N", "Tension of the spans", Path(path))


@with_fonts
def plot_slack(result: Result, path: str | Path) -> Path | None:
    """Slack length [in] (SI on the right axis) of each span that went slack (physics-notes
    10); None if none did."""
    spans = [s.name for s in result.compiled.line.spans if result.slack_length(s.name).max() > 0.0]
    if not spans:
        return None
    columns = [(f"slack {name} [m]", name) for name in spans]
    return _time_series(result, columns, INCH, "slack", "in", "m", "Slack length of the spans", Path(path))


@with_fonts
def plot_dancers(result: Result, path: str | Path) -> Path | None:
    """Dancer arm angles [deg] (rad on the right axis); None if the line has no dancer."""
    dancers = [r for r in result.compiled.line.rollers if isinstance(r, Dancer)]
    if not dancers:
        return None
    columns = [(f"angle {d.name} [rad]", d.name) for d in dancers]
    return _time_series(result, columns, DEG, "angle", "deg", "rad", "Angle of the dancer arm", Path(path))


@with_fonts
def plot_carriages(result: Result, path: str | Path) -> Path | None:
    """Linear dancers' carriage positions [mm] (m on the right axis); None if the line has none."""
    carriages = [r for r in result.compiled.line.rollers if isinstance(r, LinearDancer)]
    if not carriages:
        return None
    columns = [(f"position {d.name} [m]", d.name) for d in carriages]
    return _time_series(result, columns, 1e-3, "position", "mm", "m", "Position of the linear dancer's carriage",
                        Path(path))


#: The roller kinds that may carry a motor (a nip's drives the pair from its first roll's shaft).
DRIVES = (WoundRoll, DrivenRoller, NipRoller)


def currents_figure(result: Result):
    """The figure of :func:`plot_currents` (not saved), or None if no roller has a motor current."""
    frame = result.to_pandas()
    drives = [r.name for r in result.compiled.line.rollers
              if isinstance(r, DRIVES) and f"current {r.name} [A]" in frame]
    if not drives:
        return None
    time = frame["time [s]"].to_numpy()
    fig = _figure(9.0, min(12.0, 1.2 + 1.5 * len(drives)))
    panels = fig.subplots(len(drives), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(panels, drives):
        ax.plot(time, frame[f"current {name} [A]"].to_numpy(), linewidth=1.2)
        ax.set_ylabel(f"{name}\n[A]", rotation=0, ha="right", va="center")
        ax.grid(True, alpha=0.3)
    panels[-1].set_xlabel("time [s]")
    panels[0].set_title(f"Motor current of each drive, own scale each [A]: {result.compiled.scenario.name}",
                        fontsize=10)
    return fig


@with_fonts
def plot_currents(result: Result, path: str | Path) -> Path | None:
    """Motor current [A] of each drive on its own axes (a 0.1 A idle drive beside a 5 A one
    stays readable); None if no roller has a motor current."""
    fig = currents_figure(result)
    if fig is None:
        return None
    path = Path(path)
    fig.savefig(path)
    return path



# -- tension zones (docs/whole-lines.md) ------------------------------------------------

def zone_tensions_figure(result: Result, unit: str = "lbf", factor: float = LBF):
    """The figure of :func:`plot_zone_tensions` (not saved)."""
    from .zones import tension_zones, what_sets

    frame = result.to_pandas()
    time = frame["time [s]"].to_numpy()
    zones = tension_zones(result.compiled.line)
    fig = _figure(9.0, min(14.0, 1.4 + 2.1 * len(zones)))
    panels = fig.subplots(len(zones), 1, sharex=True, squeeze=False)[:, 0]
    for ax, zone in zip(panels, zones):
        for name in zone.span_names:
            ax.plot(time, frame[f"tension {name} [N]"].to_numpy() / factor, label=name, linewidth=1.2)
        ax.set_title(f"{zone.name} (set by {what_sets(zone, result.compiled.scenario)})", fontsize=9, loc="left")
        ax.set_ylabel(f"tension [{unit}]")
        ax.grid(True, alpha=0.3)
        _si_axis(ax, factor, "tension", "N")
        legend_outside(ax, fontsize="x-small", ncol=1 if len(zone.spans) <= 8 else 2)
    panels[-1].set_xlabel("time [s]")
    fig.suptitle(f"Span tensions by tension zone, own scale each: {result.compiled.scenario.name}", fontsize=10)
    return fig


@with_fonts
def plot_zone_tensions(result: Result, path: str | Path, unit: str = "lbf", factor: float = LBF) -> Path:
    """Span tensions with one axes per tension zone (:mod:`webline.zones`), each on its own
    scale, in ``unit`` (``factor`` N per unit; N on the right axis unless the unit is N).

    A zone's axes are titled with its bounding rollers and what sets its tension.
    ``webline run`` draws it as ``tension_zones.png`` in the tension unit of its input files.
    """
    path = Path(path)
    zone_tensions_figure(result, unit, factor).savefig(path)
    return path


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


@with_fonts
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
    legend_outside(panels[0], ncol=1 if len(names) <= 12 else 2)
    path = Path(path)
    fig.savefig(path)
    return path


@with_fonts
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


@with_fonts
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
        t_out, t_in = frame[f"tension {span_out} [N]"].to_numpy(), frame[f"tension {span_in} [N]"].to_numpy()
        # no ratio while the incoming span is slack (t_in = 0, physics-notes 10): a gap, not inf
        ratio = np.divide(t_out, t_in, out=np.full_like(t_out, np.nan), where=t_in > 0.0)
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
        legend_outside(ax, fontsize="x-small")
    return _save_panels(fig, panels, window, "Tension ratio across the slipping rollers and the capstan limits",
                        "time [s]", result, path)


def plot_result(result: Result, folder: str | Path) -> dict[str, Path]:
    """Every plot of a run into ``folder``; returns the files written by short name.

    The slip plots are written only when a roller slipped, the slack plot only when a
    span went slack.
    """
    folder = Path(folder)
    written = {
        "speeds plot": plot_speeds(result, folder / "speeds.png"),
        "tensions plot": plot_tensions(result, folder / "tensions.png"),
        "dancer plot": plot_dancers(result, folder / "dancer.png"),
        "carriage plot": plot_carriages(result, folder / "carriage.png"),  # linear dancers
        "currents plot": plot_currents(result, folder / "currents.png"),
        "slip velocity plot": plot_slip_velocity(result, folder / "slip_velocity.png"),
        "slip modes plot": plot_slip_modes(result, folder / "slip_modes.png"),
        "tension ratio plot": plot_tension_ratio(result, folder / "tension_ratio.png"),
        "slack plot": plot_slack(result, folder / "slack.png"),
    }
    for name in SLIP_PLOTS:
        if written[name] is None:  # a run without slip: no slip plots, none left from an earlier run
            (folder / SLIP_PLOTS[name]).unlink(missing_ok=True)
    if written["slack plot"] is None:  # likewise: a run without slack has no slack plot
        (folder / "slack.png").unlink(missing_ok=True)
    return {name: path for name, path in written.items() if path is not None}


__all__ = [
    "draw_line", "plot_carriages", "plot_currents", "plot_dancers", "plot_result", "plot_slack", "plot_slip_modes",
    "plot_slip_velocity",
    "plot_speeds", "plot_tension_ratio", "plot_tensions", "SLIP_PLOTS", "slip_window", "currents_figure",
    "speeds_figure", "HIGHLIGHTED_WHEN_NO_SLIP", "plot_zone_tensions", "zone_tensions_figure",
]
