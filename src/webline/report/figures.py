"""The interactive figures of a run (plotly): speeds, tensions, tension zones, slack, dancer,
currents, slip.

Each trace keeps every extreme of its series: a long run is thinned to at most
:data:`MAX_POINTS` points per trace by keeping, in each of ``MAX_POINTS / 2`` equal
buckets of samples, the smallest and the largest value (in time order). Peaks,
slip spikes and mode changes therefore all show; the page says when a trace is thinned.
"""

from __future__ import annotations

import numpy as np

from ..elements import Dancer, LinearDancer
from ..plots import DRIVES
from ..result import Result
from ..units import DEG, INCH
from .display import DisplayUnits, Unit

#: Points per trace at most (two per bucket: its minimum and its maximum).
MAX_POINTS = 4000

#: Names of the slip modes (Result.slip_mode; physics-notes 4).
MODE_NAMES = {-1: "slip-", 0: "stick", 1: "slip+"}


def thin(values: np.ndarray, max_points: int = MAX_POINTS) -> np.ndarray:
    """Sample indices keeping each bucket's minimum and maximum, in order; all of them if few."""
    n = len(values)
    if n <= max_points:
        return np.arange(n)
    buckets = max_points // 2
    edges = np.linspace(0, n, buckets + 1).astype(int)
    keep = [0, n - 1]
    for start, stop in zip(edges[:-1], edges[1:]):
        if stop > start:
            part = values[start:stop]
            keep += [start + int(np.argmin(part)), start + int(np.argmax(part))]
    return np.unique(np.asarray(keep))


def _layout(fig, title: str, y_title: str, *, height: int = 380) -> None:
    fig.update_layout(
        title=dict(text=title, x=0.01, font=dict(size=15)), height=height, template="plotly_white",
        margin=dict(l=70, r=20, t=50, b=45), hovermode="closest", legend=dict(font=dict(size=11)),
        xaxis=dict(title="time [s]", showspikes=True), yaxis=dict(title=y_title),
    )


def _series(fig, time, values, name: str, unit: Unit, other: Unit | None, quantity: str, **style):
    """One trace of an SI series shown in ``unit``, the hover giving ``other`` as well."""
    import plotly.graph_objects as go

    index = thin(values)
    shown = (values[index] / unit.factor).astype(np.float32)
    trace = dict(x=time[index], y=shown, name=name, mode="lines", line=dict(width=1.4), **style)
    if other is not None and other.factor != unit.factor:
        trace["customdata"] = (values[index] / other.factor).astype(np.float32)
        trace["hovertemplate"] = (f"{name}<br>t = %{{x:.4g}} s<br>{quantity} %{{y:.5g}} {unit.name} "
                                  f"(%{{customdata:.5g}} {other.name})<extra></extra>")
    else:
        trace["hovertemplate"] = f"{name}<br>t = %{{x:.4g}} s<br>{quantity} %{{y:.5g}} {unit.name}<extra></extra>"
    fig.add_trace(go.Scatter(**trace))
    return len(index) < len(values)


def _figure(result: Result, title: str, quantity: str, unit: Unit, other: Unit | None,
            series: list[tuple[str, np.ndarray]]):
    import plotly.graph_objects as go

    fig = go.Figure()
    thinned = False
    for name, values in series:
        thinned |= _series(fig, result.time, values, name, unit, other, quantity)
    _layout(fig, f"{title}: {result.compiled.scenario.name}", f"{quantity} [{unit.name}]")
    return fig, thinned


def run_figures(result: Result, units: DisplayUnits) -> list[tuple[str, object, str]]:
    """The figures of a run: ``(id, figure, note)`` in the order of the page."""
    line = result.compiled.line
    out = []

    def add(key, made, note=""):
        fig, thinned = made
        if thinned:
            note = (note + " " if note else "") + f"Traces thinned to at most {MAX_POINTS} points (bucket minima and maxima kept)."
        out.append((key, fig, note))

    add("speeds", _figure(result, "Surface speed of the rollers", "speed", units.speed, units.speed_other,
                          [(r.name, result.speed(r.name)) for r in line.rollers]))
    add("tensions", _figure(result, "Tension of the spans", "tension", units.tension, units.tension_other,
                            [(s.name, result.tension(s.name)) for s in line.spans]))
    zones = zone_tensions_figure(result, units)
    if zones is not None:
        add("tension-zones", zones)
    slack = slack_figure(result, units)
    if slack is not None:
        add("slack", slack, "Spans that went slack (zero tension) during the run; summary.json \"slack\" lists "
                            "the intervals.")
    dancers = [r for r in line.rollers if isinstance(r, Dancer)]
    if dancers:
        add("dancer", _figure(result, "Angle of the dancer arm", "angle", Unit("deg", DEG), Unit("rad", 1.0),
                              [(d.name, result.dancer_angle(d.name)) for d in dancers]))
    carriages = [r for r in line.rollers if isinstance(r, LinearDancer)]
    if carriages:
        add("carriage", _figure(result, "Position of the linear dancer's carriage", "position", Unit("mm", 1e-3),
                                Unit("m", 1.0), [(d.name, result.state(d.name, "carriage position")) for d in carriages]))
    columns = result.to_pandas()
    motors = [r for r in line.rollers if isinstance(r, DRIVES) and f"current {r.name} [A]" in columns]
    if motors:
        add("currents", _figure(result, "Current of the motors", "current", Unit("A", 1.0), None,
                                [(r.name, result.current(r.name)) for r in motors]))
    out.extend(slip_figures(result, units))
    return out


def zone_tensions_figure(result: Result, units: DisplayUnits):
    """Span tensions with one panel per tension zone (:mod:`webline.zones`), each on its own
    scale, as ``tension_zones.png``; ``(figure, thinned)``, or None for a line of one zone
    (the tension figure already shows it)."""
    from plotly.subplots import make_subplots

    from ..zones import tension_zones, what_sets

    zones = tension_zones(result.compiled.line)
    if len(zones) < 2:
        return None
    scenario = result.compiled.scenario
    fig = make_subplots(rows=len(zones), cols=1, shared_xaxes=True, vertical_spacing=0.25 / len(zones),
                        subplot_titles=[f"{z.name} (set by {what_sets(z, scenario)})" for z in zones])
    thinned = False
    for row, zone in enumerate(zones, start=1):
        start = len(fig.data)
        for name in zone.span_names:
            thinned |= _series(fig, result.time, result.tension(name), name, units.tension, units.tension_other,
                               "tension")
        for trace in fig.data[start:]:
            trace.update(xaxis=f"x{row if row > 1 else ''}", yaxis=f"y{row if row > 1 else ''}")
        fig.update_yaxes(title_text=f"tension [{units.tension.name}]", row=row, col=1)
    _layout(fig, f"Span tensions by tension zone, own scale each: {scenario.name}",
            f"tension [{units.tension.name}]", height=120 + 230 * len(zones))
    fig.update_xaxes(title_text="")
    fig.update_xaxes(title_text="time [s]", row=len(zones), col=1)
    fig.update_annotations(font_size=11, xanchor="left", x=0.0)
    fig.update_layout(margin=dict(t=90))  # room for the first zone's title below the figure's
    return fig, thinned


def slack_figure(result: Result, units: DisplayUnits):
    """Slack length of each span that went slack (physics-notes 10), in inches beside lbf and
    millimetres beside newtons; ``(figure, thinned)``, or None if no span went slack."""
    spans = [s.name for s in result.compiled.line.spans if result.slack_length(s.name).max() > 0.0]
    if not spans:
        return None
    inch, mm = Unit("in", INCH), Unit("mm", 1e-3)
    shown, other = (inch, mm) if units.tension.name == "lbf" else (mm, inch)
    return _figure(result, "Slack length of the spans", "slack", shown, other,
                   [(name, result.slack_length(name)) for name in spans])


def slip_figures(result: Result, units: DisplayUnits) -> list[tuple[str, object, str]]:
    """Slip velocity and slip mode of the rollers that slipped (else of those that may), events marked."""
    import plotly.graph_objects as go

    from ..outputs import slip_rollers, slipping_rollers

    names = slipping_rollers(result)
    note = "Rollers that left stick during the run." if names else ""
    if not names:
        names = slip_rollers(result)
        note = "No roller slipped; shown are the rollers that may slip." if names else ""
    if not names:
        return []
    events = [e for e in result.slip_events() if e["roller"] in names]
    velocity, thinned = _figure(result, "Slip velocity, web minus roller surface (> 0: web faster, slip+)",
                                "slip velocity", units.speed, units.speed_other,
                                [(n, result.slip_velocity(n)) for n in names])
    modes = go.Figure()
    for name in names:
        mode = result.slip_mode(name).astype(float)
        index = thin(mode)
        modes.add_trace(go.Scatter(
            x=result.time[index], y=mode[index], name=name, mode="lines", line=dict(width=1.4, shape="hv"),
            hovertemplate=f"{name}<br>t = %{{x:.4g}} s<br>mode %{{y}}<extra></extra>"))
    for fig, pick in ((velocity, lambda e: float(np.interp(e["time [s]"], result.time,
                                                           result.slip_velocity(e["roller"]))) / units.speed.factor),
                      (modes, lambda e: float(e["to"]))):
        if events:
            fig.add_trace(go.Scatter(
                x=[e["time [s]"] for e in events], y=[pick(e) for e in events], name="slip events", mode="markers",
                marker=dict(symbol="x", size=9, color="crimson"),
                text=[f"{e['roller']}: {MODE_NAMES[e['from']]} -> {MODE_NAMES[e['to']]}" for e in events],
                hovertemplate="%{text}<br>t = %{x:.6g} s<extra>slip event</extra>"))
    _layout(modes, f"Slip mode (x: located mode changes): {result.compiled.scenario.name}", "slip mode")
    modes.update_yaxes(tickvals=[-1, 0, 1], ticktext=[MODE_NAMES[m] for m in (-1, 0, 1)], range=[-1.4, 1.4])
    events_note = f" {len(events)} slip event(s) marked (x)." if events else " No slip events."
    thinned_note = f" Traces thinned to at most {MAX_POINTS} points (bucket minima and maxima kept)." if thinned else ""
    return [("slip-velocity", velocity, note + events_note + thinned_note), ("slip-modes", modes, note + events_note)]


__all__ = ["MAX_POINTS", "MODE_NAMES", "run_figures", "slack_figure", "slip_figures", "thin", "zone_tensions_figure"]
