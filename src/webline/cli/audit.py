"""``webline audit``: the slip audit of a line at given operating points (docs/audit.md)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer
from rich.markup import escape

from .display import units_of_input
from .tables import Column, print_table, unit_table
from .console import fmt, print_json, read_input, messages_to, app, console, fail, reported_errors

def _speed_range(text: str) -> tuple[float, float, float]:
    """``"100 fpm:1500 fpm:50"`` -> (start, stop, step) [m/s] (webline.units.to_si_range)."""
    from ..units import to_si_range

    return to_si_range(text, "speed", "--speed-range", "100 fpm:1500 fpm:50")


def _applied_torques(items: list[str]) -> dict[str, float]:
    from ..units import to_si

    torques = {}
    for item in items:
        name, separator, value = item.rpartition("=")
        if not separator or not name.strip():
            fail(f"--torque: {item!r} must be ROLLER=TORQUE, e.g. 'idler 9=-0.5 N m' (positive drives the roller)")
        torques[name.strip()] = to_si(value.strip(), "torque", f"--torque {name.strip()!r}")
    return torques


def _speed_text(value: float | None, units) -> str:
    if value is None:
        return "-"
    if math.isinf(value):
        return "never"
    return f"{units.show(value, 'speed'):.3g}"


def _limit_text(value: float | None) -> str:
    if value is None:
        return "-"
    if math.isnan(value):
        return "none"
    if math.isinf(value):
        return "no limit"
    return f"{value:.3g}"


def _safety_text(value: float | None) -> str:
    if value is None:
        return "-"
    if math.isinf(value):
        return "inf"
    style = "red" if value < 1 else ("yellow" if value < 2 else "green")
    return f"[{style}]{value:.3g}[/{style}]"


_SF = "safety factor, capacity / |drag| (below 1 the roller slips)"


def _point_columns(units) -> tuple[list[Column], list[Column], list[Column]]:
    """The audit's three tables at one operating point, each fitting 80 columns."""
    force, torque, speed = units.label("tension"), units.label("torque"), units.label("speed")
    traction = [
        Column("roller", text=True), Column("status", text=True),
        Column("t in", force, "tension of the incoming span"), Column("t out", force, "tension of the outgoing span"),
        Column("wrap", "deg"), Column("mu", "-", "web-roller friction (in brackets: what the air film leaves)"),
        Column("cap", torque, "traction capacity R (g mu N + t_low (e^(mu theta) - 1)), the most torque the web "
               "can give (g mu N: a nip's grip, 0 elsewhere)"),
        Column("drag", torque, "torque the web must supply"), Column("SF", "-", _SF),
    ]
    limits = [
        Column("roller", text=True), Column("h0", "um", "air film height"),
        Column("h0/sigma", "-", "film over the combined roughness (traction falls above 1, is lost at 3)"),
        Column("v bearing", speed, "line speed at which bearing drag alone reaches the capacity"),
        Column("v air", speed, "the same with the air film"),
        Column("max accel", "m/s^2", "line acceleration the roller follows without slipping"),
        Column("max decel", "m/s^2", "the same, slowing down"),
    ]
    drags = [
        Column("roller", text=True), Column("viscous", torque, "bearing B omega"),
        Column("coulomb", torque, "bearing M_c (M_s at rest)"), Column("inertia", torque, "J a / R"),
        Column("applied", torque, "applied torque (positive drives the roller)"),
        Column("drag", torque, "viscous + coulomb + inertia - applied"),
    ]
    return traction, limits, drags


def _print_point(point, air: bool, units) -> None:
    from ..units import DEG

    speed = units.label("speed")
    title = f"{units.show(point.speed, 'speed'):.4g} {speed}"
    if speed != "m/s":
        title += f" ({point.speed:.4g} m/s)"
    title += f", acceleration {point.acceleration:g} m/s^2"
    if point.reference_tension is not None:
        title += f", reference tension {units.show(point.reference_tension, 'tension'):.4g} {units.label('tension')}"
    # Three tables, so that each fits an 80-column terminal: the traction balance, the limits, the drag.
    columns = _point_columns(units)
    traction = unit_table(escape(title), columns[0])
    limits = unit_table("limits: critical line speeds (other conditions held) and accelerations", columns[1])
    drags = unit_table("drag the web must supply: bearing + inertia - applied torque", columns[2])
    torque = lambda value: fmt(units.show(value, "torque"), 3)  # noqa: E731
    tension = lambda value: fmt(units.show(value, "tension"))  # noqa: E731
    for r in point.rollers:
        mu = fmt(r.cof, 3)
        if r.air_assessed and r.effective_cof is not None and r.cof is not None and r.effective_cof != r.cof:
            mu += f" ({r.effective_cof:.3g})"
        traction.add_row(
            escape(r.name), r.status, tension(r.tension_in), tension(r.tension_out),
            fmt(None if r.wrap is None else r.wrap / DEG, 3), mu, torque(r.traction_capacity), torque(r.drag),
            _safety_text(r.safety_factor))
        if r.audited:
            limits.add_row(
                escape(r.name), fmt(None if r.film_height is None else r.film_height * 1e6, 3),
                fmt(r.film_ratio, 3), _speed_text(r.critical_speed_bearing, units),
                _speed_text(r.critical_speed_air, units), _limit_text(r.max_acceleration),
                _limit_text(r.max_deceleration))
            drags.add_row(escape(r.name), torque(r.drag_viscous), torque(r.drag_coulomb), torque(r.drag_inertia),
                          torque(r.applied_torque), torque(r.drag))
    for table, shown in zip((traction, limits, drags), columns):
        print_table(console, table, shown)


def _print_audit_summary(result, units) -> None:
    speed = units.label("speed")
    columns = [
        Column("roller", text=True), Column("lowest SF", "-", _SF), Column("at", speed, "line speed of the lowest SF"),
        Column("slipping", "-", "operating points at which the roller slips or the web is slack"),
        Column("v bearing", speed, "lowest critical speed from bearing drag"),
        Column("v air", speed, "lowest critical speed with the air film"),
    ]
    table = unit_table(f"{len(result.points)} operating points: each roller's worst case", columns)
    for name, worst_point, worst, slipping in result.worst_cases():
        rollers = [point.rollers[result.roller_names.index(name)] for point in result.points]
        # (none for a driven roller: the audit gives its safety factor only)
        critical = [r.critical_speed_bearing for r in rollers if r.critical_speed_bearing is not None]
        critical_air = [r.critical_speed_air for r in rollers if r.critical_speed_air is not None]
        table.add_row(escape(name), _safety_text(worst.safety_factor), f"{units.show(worst_point.speed, 'speed'):.4g}",
                      str(slipping), _speed_text(min(critical), units) if critical else "-",
                      _speed_text(min(critical_air), units) if critical_air else "-")
    print_table(console, table, columns)


@app.command("audit")
def audit_command(
    file: Path = typer.Argument(..., help="A line file or a scenario file (TOML)."),
    speed: Optional[list[str]] = typer.Option(None, "--speed", help="Line speed, e.g. '400 fpm'; repeat for several (default: the scenario's top speed)."),
    speed_range: Optional[str] = typer.Option(None, "--speed-range", help="START:STOP:STEP, e.g. '100 fpm:1500 fpm:50'."),
    tension: Optional[list[str]] = typer.Option(None, "--tension", help="Reference tension, e.g. '20 lbf' or '3 pli'; repeat for several (default: the dancer's loading, or the scenario's tension)."),
    accel: Optional[list[str]] = typer.Option(None, "--accel", help="Line acceleration, e.g. '0.1 m/s^2' or '20 fpm/s'; repeat for several (default 0)."),
    torque: Optional[list[str]] = typer.Option(None, "--torque", help="Applied torque ROLLER=TORQUE, e.g. 'idler 9=-0.5 N m' (negative brakes); repeatable."),
    air: bool = typer.Option(True, "--air/--no-air", help="Include air entrainment (needs roughness in the line file)."),
    csv: Optional[Path] = typer.Option(None, "--csv", help="Write the full table (every column) to this CSV file."),
    as_json: bool = typer.Option(False, "--json", help="Print the audit as JSON (only JSON on stdout)."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Folder for the PNG plots (created if needed)."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace the plots of an earlier audit in the --plot folder."),
    max_points: Optional[int] = typer.Option(None, "--max-points", help="Allow a --speed-range of more speeds (default 100,000)."),
    report: Optional[Path] = typer.Option(None, "--report", help="Write an HTML report (tables with coloured safety factors, plots, inputs) to this file, e.g. audit.html."),
) -> None:
    """Slip audit: traction capacity, drag, safety factor and critical speeds of every idler (docs/audit.md)."""
    with reported_errors():
        import numpy as np

        from ..audit import audit, audit_speed_range, plot_safety_against_speed, plot_safety_along_line
        from ..elements import Dancer
        from ..files.load import LoadedScenario
        from ..outputset import atomic_file, check_target, output_set
        from ..units import FPM, to_si

        loaded = read_input(file)
        scenario = loaded.scenario if isinstance(loaded, LoadedScenario) else None
        line = (loaded.line if scenario is not None else loaded).line
        if speed and speed_range:
            fail("give --speed or --speed-range, not both")
        tensions = [to_si(t, "tension", "--tension", width=line.web.width) for t in tension or []]
        if not tensions and scenario is not None and not any(isinstance(r, Dancer) for r in line.rollers):
            # a line without a dancer runs at the scenario's tension (initial, else exit)
            tensions = [scenario.initial_tension if scenario.initial_tension is not None else scenario.exit_tension]
        accelerations = [to_si(a, "acceleration", "--accel") for a in accel or []] or [0.0]
        options = dict(tension=tensions or None, accel=accelerations, applied_torques=_applied_torques(torque or []),
                       air=air)
        if plot is not None:
            check_target(plot, overwrite=overwrite)  # refuse now, not after the audit
        if speed_range is not None:
            result = audit_speed_range(line, *_speed_range(speed_range), max_points=max_points, **options)
        else:
            speeds = [to_si(v, "speed", "--speed") for v in speed or []]
            if not speeds:
                if scenario is None:
                    fail(f"{file}: is a line file; give the line speed with --speed (e.g. '400 fpm') or --speed-range")
                speeds = [scenario.profile.top_speed]
            result = audit(line, speeds, **options)

        say = messages_to(as_json)
        given = [*(speed or []), *(speed_range or "").split(":"), *(tension or []),
                 *(item.rpartition("=")[2] for item in torque or [])]
        units = units_of_input(loaded, given)
        if as_json:
            print_json(result.to_dict())
        else:
            if len(result.points) <= 3:
                for point in result.points:
                    _print_point(point, air, units)
            else:
                _print_audit_summary(result, units)
            rollers = result.points[0].rollers
            if air and not any(r.air_assessed for r in rollers if r.audited):
                console.print(escape("note: no roughness in the line file (web and rollers), so air entrainment was not "
                                     "assessed; give [web] roughness and roller roughness (docs/audit.md)"))
        if csv is not None:
            with atomic_file(csv) as staged_csv:
                result.to_pandas().to_csv(staged_csv, index=False)
            say.print(f"wrote {escape(str(csv))}")
        if plot is not None:
            sweep = result
            if len({p.speed for p in result.points}) < 2:
                # one speed given: sweep from rest to three times it for the speed plot
                top = max(p.speed for p in result.points) or 400 * FPM
                first = result.points[0]
                sweep = audit(line, np.linspace(top / 20, 3 * top, 60), **{
                    **options, "tension": first.reference_tension if tensions else None,
                    "accel": first.acceleration})
            with output_set(plot, "audit", name=line.name, overwrite=overwrite) as staged:
                along = staged.staging / "safety_along_line.png"
                plot_safety_along_line(result, along)
                against = staged.staging / "safety_against_speed.png"
                plot_safety_against_speed(sweep, against)
            say.print(f"wrote {escape(str(staged.final(along)))} and {escape(str(staged.final(against)))}")
        if report is not None:
            from ..report.commands import audit_report_file

            say.print(f"wrote {escape(str(audit_report_file(result, loaded, report)))}")

