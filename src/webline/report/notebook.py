"""Compact displays of a Line, a Scenario and a Result: one summary line for ``repr``
and a small table for a notebook (``_repr_html_``), instead of a dataclass repr of
thousands of characters.

The classes call these lazily from their ``__repr__`` and ``_repr_html_``; this module
imports only :mod:`webline.units` and the leaf :mod:`webline.report.html` at import
time, so a repr never loads plotly, numba or pandas.
"""

from __future__ import annotations

import math
from dataclasses import fields, is_dataclass
from typing import Any

from ..units import DEG, FPM, INCH, LBF
from .html import escape, pairs, table

_STYLE = "<style>.webline-repr table{border-collapse:collapse;font-size:0.85em}" \
         ".webline-repr td,.webline-repr th{border:1px solid #ddd;padding:1px 6px;text-align:right}" \
         ".webline-repr td:first-child{text-align:left}.webline-repr caption{text-align:left;font-weight:600}</style>"


def _names(items, limit: int = 6) -> str:
    names = [item.name for item in items]
    if len(names) <= limit:
        return " -> ".join(names)
    return f"{names[0]} -> {names[1]} -> ... ({len(names) - 3} more) -> {names[-1]}"


def _wrap(title: str, body: str) -> str:
    return f'<div class="webline-repr">{_STYLE}<b>{escape(title)}</b>{body}</div>'


# -- Line ---------------------------------------------------------------------------

def line_repr(line) -> str:
    rollers, spans = line.rollers, line.spans
    return (f"Line({line.name!r}: {len(rollers)} rollers, {len(spans)} spans, {_names(rollers)}; "
            f"web EA {line.web.EA:.4g} N, width {line.web.width * 1e3:.4g} mm)")


def line_html(line) -> str:
    web = line.web
    rows = []
    for number, element in enumerate(line.elements, start=1):
        is_span = element.kind == "span"
        rows.append((
            number, element.kind, element.name,
            None if is_span else element.radius / INCH,
            None if is_span or element.wrap is None else element.wrap / DEG,
            element.length if is_span else None,
            getattr(element, "inertia", None), getattr(element, "cof", None)))
    body = table(("#", "kind", "name", "radius [in]", "wrap [deg]", "length [m]", "inertia [kg m^2]", "cof"), rows)
    head = (f" web: E {web.modulus / 1e9:.4g} GPa, {web.width * 1e3:.4g} mm x {web.thickness * 1e6:.4g} um, "
            f"EA {web.EA:.4g} N")
    return _wrap(f"Line {line.name!r}: {len(line.rollers)} rollers, {len(line.spans)} spans.", escape(head) + body)


# -- Scenario -----------------------------------------------------------------------

def _controller(controller) -> str:
    if not is_dataclass(controller):
        return type(controller).__name__
    values = ", ".join(f"{f.name}={getattr(controller, f.name)!r}" for f in fields(controller)
                       if not isinstance(getattr(controller, f.name), (dict, list, tuple)))
    return f"{type(controller).__name__}({values})"


def scenario_repr(scenario) -> str:
    top = scenario.profile.top_speed
    control = ", ".join(f"{name}: {type(c).__name__}" for name, c in scenario.control.items())
    return (f"Scenario({scenario.name!r}: {scenario.duration:g} s, top speed {top:.4g} m/s ({top / FPM:.4g} FPM); "
            f"control {control or 'none'}; slip {scenario.slip_model}"
            + (f", {len(scenario.disturbances)} disturbance(s)" if scenario.disturbances else "") + ")")


def scenario_html(scenario) -> str:
    top = scenario.profile.top_speed
    rows: list[tuple[str, Any]] = [
        ("duration [s]", scenario.duration),
        ("top speed", f"{top:.4g} m/s ({top / FPM:.4g} FPM)"),
        ("exit tension", f"{scenario.exit_tension:.4g} N ({scenario.exit_tension / LBF:.4g} lbf)"),
        ("initial tension", "default" if scenario.initial_tension is None else
         f"{scenario.initial_tension:.4g} N ({scenario.initial_tension / LBF:.4g} lbf)"),
        ("dt [s]", "engine default" if scenario.dt is None else scenario.dt),
        ("output interval [s]", "default" if scenario.output_interval is None else scenario.output_interval),
        ("slip model", scenario.slip_model),
    ]
    rows += [(f"slip model of {name}", model) for name, model in scenario.slip_models.items()]
    rows += [(f"control of {name}", _controller(c)) for name, c in scenario.control.items()]
    rows += [(f"disturbance on {d.element}",
              f"{d.torque:g} N m from {d.start:g} s" + ("" if math.isinf(d.end) else f" to {d.end:g} s"))
             for d in scenario.disturbances]
    return _wrap(f"Scenario {scenario.name!r}", pairs(rows))


# -- Result -------------------------------------------------------------------------

def result_repr(result) -> str:
    c, s = result.compiled, result.statistics
    return (f"Result({c.scenario.name!r} on {c.line.name!r}: {len(result.time)} samples, t = {result.time[0]:g} to "
            f"{result.final_time:g} s, {s.steps} steps of {s.dt:.3g} s, {s.status}; {len(c.state_names)} states; "
            f"{s.slip_events} slip event(s))")


def result_html(result) -> str:
    c, s = result.compiled, result.statistics
    rows = []
    for roller in c.line.rollers:
        speed = result.speed(roller.name)
        rows.append((roller.name, roller.kind, "speed [FPM]", float(speed.min()) / FPM, float(speed.max()) / FPM,
                     float(speed[-1]) / FPM))
    for span in c.line.spans:
        tension = result.tension(span.name)
        rows.append((span.name, "span", "tension [lbf]", float(tension.min()) / LBF, float(tension.max()) / LBF,
                     float(tension[-1]) / LBF))
    body = table(("element", "kind", "quantity", "min", "max", "final"), rows)
    states = ", ".join(f"{owner}: {quantity}" for owner, quantity in c.state_names)
    body += (f"<details><summary>{len(c.state_names)} states</summary><p>{escape(states)}</p></details>"
             f"<p>{escape(f'{s.steps} steps of {s.dt:.3g} s, engine {s.wall_time:.3g} s, {s.status}; ')}"
             f"{escape(f'{s.slip_events} slip event(s). result.to_pandas() has every series.')}</p>")
    title = f"Result of {c.scenario.name!r} on {c.line.name!r}: {len(result.time)} samples, 0 to {result.final_time:g} s"
    return _wrap(title, body)


__all__ = ["line_html", "line_repr", "result_html", "result_repr", "scenario_html", "scenario_repr"]
