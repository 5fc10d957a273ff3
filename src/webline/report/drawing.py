"""The line's web path as a plotly figure: rollers, wraps, spans, dancer arms, a nip's
second roll, a linear dancer's guide, names.

The same drawing as :func:`webline.plots.draw_line` (to scale where the file places
rollers by position, else a schematic with the rollers in a row), made zoomable.
"""

from __future__ import annotations

import math

from ..drawing import linear_dancer_guide, nip_second_roll
from ..elements import Dancer, DrivenRoller, LinearDancer, WoundRoll
from ..kinds.nip import NipRoller

_WEB = dict(color="#1f77b4", width=2.5)


def line_drawing(line, layout=None):
    """``(figure, to_scale)`` of ``line``; ``layout`` is the file's (:class:`webline.geometry.Layout`) or None."""
    import plotly.graph_objects as go

    from ..geometry import straight_layout

    to_scale = layout is not None
    if layout is None:
        layout = straight_layout([r.name for r in line.rollers], [r.radius for r in line.rollers],
                                 [s.length for s in line.spans])
    fig = go.Figure()
    web_x: list[float | None] = []
    web_y: list[float | None] = []
    for span in layout.spans:
        web_x += [span.start[0], span.end[0], None]
        web_y += [span.start[1], span.end[1], None]
    for i, circle in enumerate(layout.circles):
        if to_scale and 0 < i < len(layout.circles) - 1 and layout.wraps[i]:
            arrive = layout.spans[i - 1].end
            start = math.atan2(arrive[1] - circle.centre[1], arrive[0] - circle.centre[0])
            steps = max(8, int(layout.wraps[i] / 0.05))
            for k in range(steps + 1):
                angle = start + circle.sense * layout.wraps[i] * k / steps
                web_x.append(circle.centre[0] + circle.radius * math.cos(angle))
                web_y.append(circle.centre[1] + circle.radius * math.sin(angle))
            web_x.append(None)
            web_y.append(None)
    for i, (circle, roller) in enumerate(zip(layout.circles, line.rollers)):
        ring = [2 * math.pi * k / 48 for k in range(49)]
        driven = isinstance(roller, (WoundRoll, DrivenRoller))
        fig.add_trace(go.Scatter(
            x=[circle.centre[0] + circle.radius * math.cos(a) for a in ring],
            y=[circle.centre[1] + circle.radius * math.sin(a) for a in ring],
            fill="toself", fillcolor="#d9d9d9" if driven else "white", line=dict(color="black", width=1),
            mode="lines", name=roller.name, showlegend=False, hoverinfo="text",
            text=f"{roller.name} ({roller.kind}), radius {roller.radius * 1e3:.4g} mm"
                 + (f", wrap {math.degrees(roller.wrap):.0f} deg" if roller.wrap is not None else "")))
        if isinstance(roller, Dancer) and to_scale and i in layout.arms:
            pivot = layout.arms[i].pivot
            fig.add_trace(go.Scatter(x=[pivot[0], circle.centre[0]], y=[pivot[1], circle.centre[1]],
                                     mode="lines+markers", line=dict(color="crimson", width=4), showlegend=False,
                                     marker=dict(size=[8, 0]), hoverinfo="text", text=f"{roller.name}: arm pivot"))
        if isinstance(roller, NipRoller):
            centre, radius = nip_second_roll(layout, i, roller)
            fig.add_trace(go.Scatter(
                x=[centre[0] + radius * math.cos(a) for a in ring], y=[centre[1] + radius * math.sin(a) for a in ring],
                fill="toself", fillcolor="#d9d9d9" if roller.second_roll == "together" else "white",
                line=dict(color="black", width=1, dash="dot"), mode="lines", showlegend=False, hoverinfo="text",
                text=f"{roller.name}: second roll ({roller.second_roll}), radius {radius * 1e3:.4g} mm"))
        if isinstance(roller, LinearDancer):
            low, high = linear_dancer_guide(circle, roller)
            fig.add_trace(go.Scatter(
                x=[low[0], high[0]], y=[low[1], high[1]], mode="lines+markers", showlegend=False,
                line=dict(color="crimson", width=4), marker=dict(symbol="line-ns", size=14, line=dict(width=3)),
                hoverinfo="text", text=f"{roller.name}: guide, stops at {roller.travel_min * 1e3:.4g} and "
                                       f"{roller.travel_max * 1e3:.4g} mm"))
    fig.add_trace(go.Scatter(x=web_x, y=web_y, mode="lines", line=_WEB, name="web", showlegend=False,
                             hoverinfo="skip"))
    fig.add_trace(go.Scatter(
        x=[c.centre[0] for c in layout.circles], y=[c.centre[1] - c.radius for c in layout.circles],
        mode="text", text=[r.name for r in line.rollers], textposition="bottom center", showlegend=False,
        hoverinfo="skip", textfont=dict(size=10)))
    fig.add_trace(go.Scatter(
        x=[0.5 * (s.start[0] + s.end[0]) for s in layout.spans],
        y=[0.5 * (s.start[1] + s.end[1]) for s in layout.spans],
        mode="text", text=[f"{s.name}<br>{s.length:.3g} m" for s in line.spans], textposition="top center",
        showlegend=False, hoverinfo="skip", textfont=dict(size=9, color="#1f77b4")))
    title = (f"{line.name}: web path to scale" if to_scale else
             f"{line.name}: schematic (span lengths only, rollers in a row; wraps not shown)")
    fig.update_layout(title=dict(text=title, x=0.01, font=dict(size=15)), height=420, template="plotly_white",
                      margin=dict(l=60, r=20, t=50, b=45), xaxis=dict(title="x [m]"),
                      yaxis=dict(title="y [m]", scaleanchor="x" if to_scale else None))
    return fig, to_scale


__all__ = ["line_drawing"]
