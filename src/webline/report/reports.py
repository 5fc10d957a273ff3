"""The three reports: of a run, of a slip audit, of a sweep; each one HTML page."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .display import SHOP_FLOOR, DisplayUnits, units_of_files
from .html import escape, pairs, table
from .page import Page


def units_of(loaded) -> DisplayUnits:
    """The units the loaded files use (:func:`units_of_files`); the shop floor's without files."""
    if loaded is None:
        return SHOP_FLOOR
    from ..files.load import LoadedScenario

    files = [loaded.file, loaded.line.file] if isinstance(loaded, LoadedScenario) else [loaded.file]
    return units_of_files(files)


def _statistics_rows(result) -> list[tuple[str, Any]]:
    from ..outputs import summary

    stats = summary(result)["statistics"]
    rows = [(key, value) for key, value in stats.items() if key != "warnings" and value not in (None, "")]
    rows += [("warning", w) for w in stats["warnings"]]
    return rows


def _extremes_table(result, units: DisplayUnits) -> str:
    line = result.compiled.line
    v, t = units.speed, units.tension
    rows = []
    for roller in line.rollers:
        speed = result.speed(roller.name) / v.factor
        rows.append((roller.name, roller.kind, f"speed [{v.name}]", float(speed.min()), float(speed.max()),
                     float(speed[-1])))
    for span in line.spans:
        tension = result.tension(span.name)
        rows.append((span.name, "span", f"tension [{t.name}]", float(tension.min() / t.factor),
                     float(tension.max() / t.factor), float(tension[-1] / t.factor)))
        rows.append((span.name, "span", f"tension [{units.tension_other.name}]",
                     float(tension.min() / units.tension_other.factor),
                     float(tension.max() / units.tension_other.factor),
                     float(tension[-1] / units.tension_other.factor)))
    return table(("element", "kind", "quantity", "min", "max", "final"), rows, caption="Extremes of the run")


def _slip_tables(result, units: DisplayUnits) -> str:
    from ..outputs import slip_summary
    from .figures import MODE_NAMES

    slip = slip_summary(result)
    if not slip["rollers"]:
        return "<p>No roller of this run can slip (slip model 'none' and no roller with a cof).</p>"
    v = units.speed
    rows = []
    for name, r in slip["rollers"].items():
        peak = r["max |slip velocity| [m/s]"] / v.factor
        rows.append((name, r["model"], r["slipped"], r["events"], r["time slipping [s]"], peak,
                     r.get("sliding distance [m]"), r.get("friction energy [J]"), r["min traction margin [N m]"],
                     r["min traction margin at [s]"]))
    html = table(("roller", "model", "slipped", "events", "time slipping [s]", f"max |slip velocity| [{v.name}]",
                  "sliding distance [m]", "friction energy [J]", "min traction margin [N m]", "at [s]"), rows,
                 caption="Slip per roller")
    events = slip["events"]
    if events:
        shown = events[:200]
        html += table(("time [s]", "roller", "from", "to"),
                      [(e["time [s]"], e["roller"], MODE_NAMES[e["from"]], MODE_NAMES[e["to"]]) for e in shown],
                      caption=f"Slip events ({len(shown)} of {slip['events total']} shown)", digits=7)
    return html


def _scenario_rows(scenario, units: DisplayUnits) -> list[tuple[str, Any]]:
    t = units.tension
    rows = [("name", scenario.name), ("duration [s]", scenario.duration),
            (f"top speed [{units.speed.name}]", scenario.profile.top_speed / units.speed.factor),
            (f"exit tension [{t.name}]", scenario.exit_tension / t.factor)]
    if scenario.initial_tension is not None:
        rows.append((f"initial tension [{t.name}]", scenario.initial_tension / t.factor))
    rows += [("dt [s]", scenario.dt if scenario.dt is not None else "engine default"),
             ("slip model", scenario.slip_model)]
    rows += [(f"slip model of {name}", model) for name, model in scenario.slip_models.items()]
    rows += [(f"control of {name}", type(c).__name__) for name, c in scenario.control.items()]
    rows += [(f"disturbance on {d.element}", f"{d.torque:g} N m from {d.start:g} s to {d.end:g} s")
             for d in scenario.disturbances]
    return rows


def _not_audited(line, scenario) -> str:
    """What the run has and the audit leaves out: its drag is bearings and inertia only (docs/audit.md)."""
    left = [f"the band brake on {r.name}" for r in line.rollers if getattr(r, "band_brake", None) is not None]
    left += [f"the friction brake on {r.name}" for r in line.rollers if getattr(r, "friction_brake", None) is not None]
    left += [f"the disturbance on {d.element} ({d.torque:g} N m from {d.start:g} s)" for d in scenario.disturbances]
    if not left:
        return ""
    return ("Not in this audit, but in the run: " + ", ".join(left) + ". The audit's drag is the bearings' and the "
            "inertia's; `webline audit --torque ROLLER=TORQUE` adds a torque.")


def run_audit(line, scenario):
    """The slip audit of the run's line at its top speed (the tension as ``webline audit`` takes it)."""
    from ..audit import audit
    from ..elements import Dancer

    tension = None
    if not any(isinstance(r, Dancer) for r in line.rollers):
        tension = scenario.initial_tension if scenario.initial_tension is not None else scenario.exit_tension
    return audit(line, [scenario.profile.top_speed], tension=tension)


def run_report(result, loaded=None, *, units: DisplayUnits | None = None) -> Page:
    """The report of a run: drawing, traces, slip, audit, statistics and inputs.

    Parameters
    ----------
    result : Result
    loaded : LoadedScenario, optional
        The files it came from: their units, the drawing to scale, the inputs with sources.
    units : DisplayUnits, optional
        Default: those of the files (:func:`units_of`).
    """
    from ..errors import WeblineError
    from .audit_section import audit_figures, audit_tables
    from .drawing import line_drawing
    from .figures import run_figures
    from .inputs import inputs_section

    units = units or units_of(loaded)
    line, scenario = result.compiled.line, result.compiled.scenario
    stats = result.statistics
    page = Page(f"webline run: {scenario.name}",
                f"line {line.name}; {result.final_time:.4g} s simulated, {stats.steps} steps, {stats.status}"
                + (f" ({stats.message})" if stats.message else "") + f"; {units.note}.")
    page.section("line", "The line")
    drawing, _ = line_drawing(line, loaded.line.layout if loaded is not None else None)
    page.add_figure("line", drawing)
    page.section("traces", "Traces")
    for key, fig, note in run_figures(result, units):
        page.add_figure(key, fig, note)
    page.section("slip", "Slip")
    page.add_html(_slip_tables(result, units))
    page.section("audit", "Slip audit at the top speed")
    try:
        audited = run_audit(line, scenario)
    except WeblineError as error:
        page.add_note(f"no audit of this line: {error}")
    else:
        page.add_note("The steady traction balance of every roller (webline audit, docs/audit.md): safety factor = "
                      "traction capacity / drag; red < 1 slips, amber < 2, green >= 2.")
        page.add_note(_not_audited(line, scenario))
        page.add_html(audit_tables(audited, units))
        for key, fig, note in audit_figures(audited, units):
            page.add_figure(key, fig, note)
    page.section("statistics", "Run statistics")
    page.add_html(pairs(_statistics_rows(result), caption="How the run went (summary.json \"statistics\")"))
    page.add_html(_extremes_table(result, units))
    page.section("inputs", "Inputs")
    page.add_html(pairs(_scenario_rows(scenario, units), caption="Scenario"))
    if loaded is not None:
        page.add_html(inputs_section(loaded))
    else:
        page.add_html(line._repr_html_() if hasattr(line, "_repr_html_") else f"<pre>{escape(repr(line))}</pre>")
    return page


def audit_report(result, loaded=None, *, units: DisplayUnits | None = None) -> Page:
    """The report of a slip audit: the tables with coloured safety factors, the plots, the line and its inputs."""
    from .audit_section import audit_figures, audit_tables
    from .drawing import line_drawing
    from .inputs import inputs_section

    units = units or units_of(loaded)
    from ..files.load import LoadedScenario

    loaded_line = loaded.line if isinstance(loaded, LoadedScenario) else loaded
    page = Page(f"webline audit: {result.line}",
                f"{len(result.points)} operating point(s); air entrainment {'on' if result.air else 'off'}; "
                f"{units.note}.")
    if loaded_line is not None:
        page.section("line", "The line")
        page.add_figure("line", line_drawing(loaded_line.line, loaded_line.layout)[0])
    page.section("audit", "Slip audit")
    page.add_note("safety factor = traction capacity / drag (docs/audit.md); red < 1 slips, amber < 2, green >= 2.")
    page.add_html(audit_tables(result, units))
    for key, fig, note in audit_figures(result, units):
        page.add_figure(key, fig, note)
    if loaded is not None:
        page.section("inputs", "Inputs")
        page.add_html(inputs_section(loaded))
    return page


def sweep_report(frame, manifest: dict, *, figure: str | None = None, x: str | None = None, y: str | None = None,
                 reduce: str = "max") -> Page:
    """The report of a sweep: a key figure against a parameter (or a heat map over two), and the table."""
    import plotly.graph_objects as go

    from ..sweep.plots import _PREFERRED, _pick  # the column choice of webline sweep-plot, shared

    parameters = [p["column"] for p in manifest["parameters"]]
    fixed = {"scenario", "status", "message", "chunk", "session", "steps", "end time [s]"}
    figures = [c for c in frame.columns if c not in fixed and c not in parameters]
    default = next((c for p in _PREFERRED for c in figures if c.startswith(p)), figures[0] if figures else None)
    figure = _pick(figure, figures, "key figure", default)
    x = _pick(x, parameters, "parameter", parameters[0])
    data = frame.copy()
    data.loc[data["status"] == "failed", figure] = float("nan")
    page = Page(f"webline sweep: {manifest.get('name', '')}",
                f"{len(frame)} of {manifest.get('scenarios', len(frame))} scenarios finished; "
                f"{int((frame['status'] == 'failed').sum())} failed (left blank)")
    page.section("figure", "Key figure")
    fig = go.Figure()
    if y is not None:
        y = _pick(y, parameters, "parameter")
        grid = data.groupby([y, x])[figure].agg(reduce).unstack(x)
        fig.add_trace(go.Heatmap(x=grid.columns.to_numpy(float), y=grid.index.to_numpy(float), z=grid.to_numpy(float),
                                 colorscale="Viridis", colorbar=dict(title=figure), name=figure))
        fig.update_layout(xaxis=dict(title=x), yaxis=dict(title=y))
    else:
        others = [p for p in parameters if p != x]
        groups = data.groupby(others[0]) if others else [(None, data)]
        for value, group in groups:
            series = group.groupby(x)[figure].agg(reduce)
            fig.add_trace(go.Scatter(x=series.index.to_numpy(float), y=series.to_numpy(float), mode="lines+markers",
                                     name=figure if value is None else f"{others[0]} = {value:.4g}"))
        fig.update_layout(xaxis=dict(title=x), yaxis=dict(title=figure))
    fig.update_layout(title=dict(text=f"{figure} ({reduce} over the other draws)", x=0.01), height=450,
                      template="plotly_white")
    page.add_figure("sweep", fig)
    page.section("table", "Results")
    shown = frame.head(500)
    page.add_html(table(list(shown.columns), shown.itertuples(index=False, name=None),
                        caption=f"the first {len(shown)} of {len(frame)} scenarios"))
    page.section("inputs", "Sweep")
    page.add_html(pairs([(k, str(v)) for k, v in manifest.items() if k not in ("parameters",)],
                        caption="manifest.json"))
    page.add_html(table(("parameter", "column", "form"),
                        [(p.get("name"), p.get("column"), p.get("form")) for p in manifest["parameters"]]))
    return page


def write_report(page: Page, path: str | Path) -> Path:
    """Write the page to ``path`` whole or not at all (:func:`webline.outputset.atomic_file`)."""
    from ..outputset import atomic_file

    path = Path(path)
    with atomic_file(path) as staged:
        staged.write_text(page.html(), encoding="utf-8")
    return path


__all__ = ["audit_report", "run_audit", "run_report", "sweep_report", "units_of", "write_report"]
