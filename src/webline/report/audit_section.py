"""The slip audit in a report: a table per operating point with the safety factors
coloured (red: slips, < 1; amber: < 2; green: >= 2, the bands of ``webline audit``),
and the safety factors along the line and against speed (plotly)."""

from __future__ import annotations

import math

from ..units import DEG
from .display import DisplayUnits
from .html import table

#: Safety-factor bands: below the first the roller slips; below the second the margin is thin.
SLIP, THIN = 1.0, 2.0


def safety_css(value: float | None) -> str:
    """CSS class of a safety factor: ``sf-slips`` (< 1), ``sf-thin`` (< 2), ``sf-ok``."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return "sf-slips" if value < SLIP else ("sf-thin" if value < THIN else "sf-ok")


def point_table(point, units: DisplayUnits) -> str:
    """One operating point: each roller's traction balance and limits."""
    t, v = units.tension, units.speed
    title = f"{point.speed / v.factor:.4g} {v.name}, acceleration {point.acceleration:g} m/s^2"
    if point.reference_tension is not None:
        title += f", reference tension {point.reference_tension / t.factor:.4g} {t.name}"

    def scaled(value, factor):
        return None if value is None else value / factor

    rows = []
    for r in point.rollers:
        rows.append((
            r.number, r.name, r.kind, r.status, scaled(r.tension_in, t.factor), scaled(r.tension_out, t.factor),
            None if r.wrap is None else r.wrap / DEG, r.cof, r.effective_cof if r.air_assessed else None,
            r.traction_capacity, r.drag, (r.safety_factor, safety_css(r.safety_factor)),
            scaled(r.critical_speed_bearing, v.factor), scaled(r.critical_speed_air, v.factor)))
    header = ("#", "roller", "kind", "status", f"t in [{t.name}]", f"t out [{t.name}]", "wrap [deg]", "mu",
              "mu eff (air)", "capacity [N m]", "drag [N m]", "safety factor", f"v crit bearing [{v.name}]",
              f"v crit air [{v.name}]")
    return table(header, rows, caption=title, css="webline-table audit")


def audit_tables(result, units: DisplayUnits, max_points: int = 3) -> str:
    """The audit's tables: every point if few, else each roller's worst point."""
    if len(result.points) <= max_points:
        return "".join(point_table(p, units) for p in result.points)
    v = units.speed
    rows = []
    for name, point, worst, slipping in result.worst_cases():
        rows.append((name, (worst.safety_factor, safety_css(worst.safety_factor)), point.speed / v.factor, slipping))
    return table(("roller", "lowest safety factor", f"at [{v.name}]", "points slipping"), rows,
                 caption=f"{len(result.points)} operating points: each roller's worst case", css="webline-table audit")


def audit_figures(result, units: DisplayUnits) -> list[tuple[str, object, str]]:
    """Safety factor of each audited roller along the line (first point) and, over several speeds, against speed."""
    import plotly.graph_objects as go

    out = []
    first = result.points[0]
    audited = [r for r in first.rollers if r.audited]
    if audited:
        shown = [min(r.safety_factor, 50.0) for r in audited]
        colours = {"sf-slips": "crimson", "sf-thin": "orange", "sf-ok": "seagreen", "": "grey"}
        fig = go.Figure(go.Bar(
            x=[r.name for r in audited], y=shown, marker_color=[colours[safety_css(r.safety_factor)] for r in audited],
            text=[f"{r.safety_factor:.3g}" for r in audited], name="safety factor",
            hovertemplate="%{x}: safety factor %{text}<extra></extra>"))
        fig.add_hline(y=SLIP, line=dict(color="crimson", dash="dash"))
        fig.update_layout(title=dict(text=f"Safety factor along the line at {first.speed / units.speed.factor:.4g} "
                                          f"{units.speed.name} (capped at 50 for the bars)", x=0.01),
                          height=360, template="plotly_white", yaxis=dict(title="safety factor", type="log"),
                          margin=dict(l=60, r=20, t=50, b=60))
        out.append(("audit-along-line", fig, "Red: slips (< 1); amber: < 2; green: >= 2."))
    speeds = sorted({p.speed for p in result.points})
    if len(speeds) > 1:
        fig = go.Figure()
        for index, name in enumerate(result.roller_names):
            values = [(p.speed / units.speed.factor, p.rollers[index].safety_factor) for p in result.points
                      if p.rollers[index].audited]
            if values:
                fig.add_trace(go.Scatter(x=[x for x, _ in values], y=[min(y, 1e3) for _, y in values], name=name,
                                         mode="lines+markers", marker=dict(size=4)))
        fig.add_hline(y=SLIP, line=dict(color="crimson", dash="dash"))
        fig.update_layout(title=dict(text="Safety factor against line speed", x=0.01), height=380,
                          template="plotly_white", xaxis=dict(title=f"line speed [{units.speed.name}]"),
                          yaxis=dict(title="safety factor", type="log"), margin=dict(l=60, r=20, t=50, b=45))
        out.append(("audit-against-speed", fig, "Below the dashed line (1) the roller slips."))
    return out


__all__ = ["audit_figures", "audit_tables", "point_table", "safety_css"]
