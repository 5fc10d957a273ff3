"""``webline check``, ``run`` and ``draw``: a line or scenario file as a table, as a
simulation, as a drawing."""

from __future__ import annotations

import json
import math
import threading
import time
import warnings
from pathlib import Path
from typing import Any, Optional

import typer
from rich.markup import escape

from ..errors import LineDefinitionError, SimulationError
from .console import app, console, fail, fmt, json_ready, read_input, reported_errors
from .display import units_of_input
from .tables import Column, print_table, unit_table


def _provisional_scenario(line, speed: float | None):
    """A scenario to linearise a bare line about: ideal-speed drives, torque-held rolls."""
    from ..control import IdealSpeed, TorqueControl
    from ..elements import Dancer, DrivenRoller, WoundRoll
    from ..profile import SpeedProfile
    from ..scenario import Scenario

    dancers = [r for r in line.rollers if isinstance(r, Dancer)]
    # operating tension: the dancer's, else 0.2 % strain (a typical film set point)
    tension = dancers[0].static_tension if dancers else 0.002 * line.web.EA
    control = {}
    for roller in line.rollers:
        if isinstance(roller, WoundRoll):
            control[roller.name] = TorqueControl(tension=tension)
        elif isinstance(roller, DrivenRoller):
            control[roller.name] = IdealSpeed()
    profile = SpeedProfile([(0.0, speed or 0.0)])
    return Scenario(profile=profile, duration=1.0, control=control, exit_tension=tension,
                    initial_tension=tension, name="operating point for check")


def line_report(loaded, speed: float | None = None) -> dict[str, Any]:
    """What ``webline check`` prints: the line, its time constants, frequencies, stable step.

    Parameters
    ----------
    loaded : LoadedLine or LoadedScenario
    speed : float, optional
        Line speed [m/s] for span time constants L/v; default the scenario's top speed.

    Returns
    -------
    dict
        JSON-ready; keys carry units.
    """
    from ..compile import compile_line
    from ..files.load import LoadedScenario, explain, explain_line
    from ..stability import estimate_stable_step
    from ..steady import roll_inertia
    from ..units import DEG, INCH

    scenario = loaded.scenario if isinstance(loaded, LoadedScenario) else None
    loaded_line = loaded.line if scenario is not None else loaded
    line = loaded_line.line
    if speed is None and scenario is not None:
        speed = scenario.profile.top_speed
    spans = line.spans
    rollers = line.rollers
    report: dict[str, Any] = {
        "file": loaded.file,
        "line": line.name,
        "geometry": "positions" if loaded_line.layout is not None else "span lengths and wraps",
        "web": {
            "modulus [Pa]": line.web.modulus, "width [m]": line.web.width,
            "thickness [m]": line.web.thickness, "EA [N]": line.web.EA, "density [kg/m^3]": line.web.density,
        },
        "speed [m/s]": speed,
        "rollers": [],
        "spans": [],
    }
    for i, roller in enumerate(rollers):
        inertia = roll_inertia(line, roller)
        entry: dict[str, Any] = {
            "number": i + 1, "kind": roller.kind, "name": roller.name,
            "radius [m]": roller.radius, "radius [in]": roller.radius / INCH,
            "wrap [deg]": None if roller.wrap is None else roller.wrap / DEG,
            "inertia [kg m^2]": inertia,
        }
        if 0 < i < len(rollers) - 1:
            # idler rocking on its two spans, omega_n^2 = R^2 (EA/L_{n-1} + EA/L_n) / J (physics-notes 7)
            stiffness = line.span_EA(spans[i - 1]) / spans[i - 1].length + line.span_EA(spans[i]) / spans[i].length
            omega = math.sqrt(roller.radius**2 * stiffness / inertia)
            entry["natural frequency [rad/s]"] = omega
            entry["natural frequency [Hz]"] = omega / (2 * math.pi)
        report["rollers"].append(entry)
    for k, span in enumerate(spans):
        entry = {
            "name": span.name, "from": rollers[k].name, "to": rollers[k + 1].name,
            "length [m]": span.length, "EA [N]": line.span_EA(span),
        }
        if speed:
            entry["time constant L/v [s]"] = span.length / speed  # first-order lag (physics-notes 7)
        report["spans"].append(entry)

    probe = scenario if scenario is not None else _provisional_scenario(line, speed)
    try:
        estimate = estimate_stable_step(compile_line(line, probe), cached=True)  # no numba when it is known
    except LineDefinitionError as error:
        if scenario is not None:
            raise explain(error, loaded) from None
        raise explain_line(error, loaded_line) from None
    stability = {
        "max stable dt [s]": estimate.max_dt,
        "default dt [s]": estimate.default_dt,
        "fastest mode [rad/s]": estimate.fastest_mode,
        "operating point": ("the scenario's controllers, at rest and at its top speed" if scenario is not None
                            else "ideal-speed drives and torque-held rolls (no scenario given), at rest"
                            + (" and at the given speed" if speed else "")),
    }
    if scenario is not None:
        stability["scenario dt [s]"] = scenario.dt
        stability["scenario dt ok"] = scenario.dt is None or scenario.dt <= estimate.max_dt
    report["stability"] = stability
    if scenario is not None:
        report["scenario"] = {"name": scenario.name, "file": loaded.file, "duration [s]": scenario.duration,
                              "top speed [m/s]": scenario.profile.top_speed}
    return report



#: The columns of check's tables; the names of the less obvious ones explained in a legend.
def _roller_columns(units) -> list[Column]:
    return [
        Column("#", text=True), Column("kind", text=True), Column("name", text=True),
        Column("radius", units.label("radius"), "roller radius (a wound roll's at t = 0)"),
        Column("wrap", "deg", "angle the web wraps the roller"),
        Column("J", units.label("inertia"), "rotational inertia as the engine sees it at t = 0 (a roll: core, motor "
                                            "and wound web; a driven roller: roller and motor)"),
        Column("f_n", "Hz", "natural frequency of an idler rocking on its two spans, "
                            "sqrt(R^2 (EA/L_in + EA/L_out) / J) / 2 pi (physics-notes 7)"),
    ]


def _span_columns(units) -> list[Column]:
    return [
        Column("name", text=True), Column("from", text=True), Column("to", text=True),
        Column("L", units.label("length"), "span length"),
        Column("EA", units.label("tension"), "web stiffness of the span, modulus times cross-section"),
        Column("L/v", "s", "the span's time constant, its length over the line speed (physics-notes 7)"),
    ]


def _print_report(report: dict[str, Any], units) -> None:
    web = report["web"]
    console.print(f"[bold]{escape(report['line'])}[/bold]  ({escape(report['file'])}; geometry from "
                  f"{report['geometry']})")
    console.print(f"web: E {web['modulus [Pa]'] / 1e9:.4g} GPa, width {units.show(web['width [m]'], 'width'):.4g} "
                  f"{units.label('width')}, thickness {units.show(web['thickness [m]'], 'thickness'):.4g} "
                  f"{units.label('thickness')}, EA {units.show(web['EA [N]'], 'tension'):.4g} {units.label('tension')}")
    columns = _roller_columns(units)
    rollers = unit_table("Rollers", columns)
    for r in report["rollers"]:
        rollers.add_row(str(r["number"]), r["kind"], escape(r["name"]), fmt(units.show(r["radius [m]"], "radius")),
                        fmt(r["wrap [deg]"]), fmt(units.show(r["inertia [kg m^2]"], "inertia")),
                        fmt(r.get("natural frequency [Hz]")))
    print_table(console, rollers, columns)
    speed = report["speed [m/s]"]
    columns = _span_columns(units)
    at = f" (L/v at {units.show(speed, 'speed'):.4g} {units.label('speed')})" if speed else ""
    spans = unit_table("Spans" + at, columns)
    for s in report["spans"]:
        spans.add_row(escape(s["name"]), escape(s["from"]), escape(s["to"]), fmt(units.show(s["length [m]"], "length")),
                      fmt(units.show(s["EA [N]"], "tension")), fmt(s.get("time constant L/v [s]")))
    print_table(console, spans, columns)
    st = report["stability"]
    console.print(f"largest stable RK4 step: [bold]{st['max stable dt [s]']:.3g} s[/bold] (fastest mode "
                  f"{st['fastest mode [rad/s]']:.4g} rad/s; default dt {st['default dt [s]']:.3g} s; "
                  f"{st['operating point']})")
    if "scenario dt [s]" in st and st["scenario dt [s]"] is not None:
        verdict = "[green]ok[/green]" if st["scenario dt ok"] else "[red]above the limit[/red]"
        console.print(f"scenario dt: {st['scenario dt [s]']:.3g} s, {verdict}")


@app.command()
def check(
    file: Path = typer.Argument(..., help="A line file or a scenario file (TOML)."),
    as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
    speed: Optional[str] = typer.Option(None, help="Line speed for L/v, e.g. '400 fpm' (default: the scenario's top speed)."),
) -> None:
    """Validate a file and print the line: elements, spans, frequencies and the stable step."""
    with reported_errors():
        from ..units import to_si

        speed_si = to_si(speed, "speed", "--speed") if speed is not None else None
        loaded = read_input(file)
        report = line_report(loaded, speed_si)
        if as_json:
            typer.echo(json.dumps(json_ready(report), indent=2))
        else:
            _print_report(report, units_of_input(loaded, [speed]))
        stability = report["stability"]
        if stability.get("scenario dt ok") is False:
            fail(f"{file}: dt: {stability['scenario dt [s]']:.3g} s is above the estimated RK4 stability limit "
                 f"of {stability['max stable dt [s]']:.3g} s; use dt <= {stability['default dt [s]']:.3g} s")


# -- run -----------------------------------------------------------------------------

@app.command()
def run(
    file: Path = typer.Argument(..., help="A scenario file (TOML)."),
    output: Path = typer.Option(..., "-o", "--output", help="Folder for the results (created if needed)."),
    csv: bool = typer.Option(False, "--csv", help="Also write result.csv."),
    duration: Optional[str] = typer.Option(None, help="Run for this long instead, e.g. '2 s'."),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write the PNG plots."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace the results of an earlier run in OUTPUT."),
    max_memory: Optional[str] = typer.Option(None, "--max-memory", help="Allow the saved samples this much memory, e.g. '8 GB' (default 2 GB)."),
    report: bool = typer.Option(False, "--report", help="Also write report.html: interactive traces, slip, audit, statistics and inputs (opens off-line)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar and no compile messages."),
) -> None:
    """Simulate a scenario; write result.parquet, summary.json and plots to OUTPUT (one set, docs/outputs.md)."""
    with reported_errors():
        from ..files.load import LoadedScenario, explain
        from ..outputs import write_outputs
        from ..simulate import simulate
        from ..stability import StepAccuracyWarning
        from ..units import to_si

        duration_si = to_si(duration, "time", "--duration") if duration is not None else None
        loaded = read_input(file, duration_si)
        if not isinstance(loaded, LoadedScenario):
            fail(f"{file}: is a line file; run a scenario file, which names its line (line = \"{file.name}\"), "
                 "or use 'webline check' on the line")
        from .. import signals
        from ..guards import parse_size
        from ..outputset import check_target, read_manifest

        memory = parse_size(max_memory, "--max-memory") if max_memory is not None else None
        extra = None
        if report:
            from ..report.commands import run_report_files  # webline.report

            extra = run_report_files(loaded)
        if plots:
            extra = _with_zone_plot(loaded, extra)  # tension_zones.png, in the input's tension unit (webline.zones)
        check_target(output, overwrite=overwrite)  # refuse now, not after the run
        signals.note("nothing written" + (f"; {output} keeps its previous results" if read_manifest(output) else ""))
        started = time.perf_counter()
        from ..outputs import import_writers
        from ..progress import RunDisplay  # stage and simulated time on stderr (webline.progress)

        # the writers' imports while the engine runs (it releases the GIL; earlier, they would
        # slow the Python work before it), in a thread that is not a daemon: it ends before
        # the process does
        writers = threading.Thread(target=import_writers, args=(plots,), name="webline-import-writers")

        def on_stage(stage: str) -> None:
            if stage == "running" and writers.ident is None:
                writers.start()
            display.on_stage(stage)

        with RunDisplay(escape(loaded.scenario.name), loaded.scenario.duration, quiet=quiet) as display:
            try:
                with warnings.catch_warnings():  # the accuracy warning is printed from the statistics
                    warnings.simplefilter("ignore", StepAccuracyWarning)
                    result = signals.interruptible(simulate, loaded.line.line, loaded.scenario, max_memory=memory,
                                                   on_stage=on_stage, progress=display.progress)
            except LineDefinitionError as error:
                raise explain(error, loaded) from None
            except SimulationError as error:
                if error.partial is not None:
                    for warning in error.partial.statistics.warnings:
                        console.print(f"[yellow]warning[/yellow]: {escape(warning)}")
                    if writers.ident is not None:
                        writers.join()
                    written = write_outputs(error.partial, output, csv=csv, plots=plots, overwrite=overwrite, extra=extra)
                    fail(f"{file}: {error} (results up to the failure written to {written['table'].parent})")
                raise
        elapsed = time.perf_counter() - started
        if writers.ident is not None:
            writers.join()
        written = write_outputs(result, output, csv=csv, plots=plots, overwrite=overwrite, extra=extra)
        stats = result.statistics
        if stats.compile_time > 0 and not quiet:
            console.print(f"compiled the engine in {stats.compile_time:.3g} s (cached for the next runs)")
        console.print(f"[green]done[/green]: {stats.steps} steps of {stats.dt:.3g} s in {stats.wall_time:.3g} s "
                      f"of engine time ({elapsed:.3g} s in all)")
        for warning in stats.warnings:
            console.print(f"[yellow]warning[/yellow]: {escape(warning)}")
        console.print(_step_limit_line(stats))
        _print_slip(result)
        _print_slack(result)
        for name, path in written.items():
            console.print(f"  {name:18s} {escape(str(path))}")


def _with_zone_plot(loaded, extra):
    """``extra`` for write_outputs, also drawing the per-zone tension plot (plots.plot_zone_tensions)."""
    units = units_of_input(loaded)

    def write(result, folder: Path) -> dict[str, Path]:
        from ..plots import plot_zone_tensions

        written = dict(extra(result, folder)) if extra is not None else {}
        written["tension zones plot"] = plot_zone_tensions(result, folder / "tension_zones.png",
                                                           units.label("tension"), units.factor("tension"))
        return written

    return write


def _step_limit_line(stats) -> str:
    """Which limit set the run's step, with both limits (summary.json "statistics")."""
    stability = f"stability limit {stats.max_stable_dt:.3g} s"
    accuracy = f"accuracy limit {stats.accuracy_dt:.3g} s" if stats.accuracy_dt is not None else None
    if stats.step_limit == "accuracy":
        return (f"step limit: accuracy (Whitworth/SFDR, physics-notes 8): {stats.slip_steps} steps of "
                f"{stats.slip_dt:.3g} s ({stats.held_slip_dt:.3g} s while held at rest) while their rollers "
                f"slipped ({accuracy}; elsewhere the {stability})")
    if stats.step_limit == "given":
        return "step: the scenario's dt (" + ", ".join(x for x in (stability, accuracy) if x) + ")"
    return "step limit: stability (" + ", ".join(x for x in (stability, accuracy) if x) + ")"


def _print_slack(result) -> None:
    """Spans that went slack (physics-notes 10): when, until when, how much slack."""
    from ..slack import slack_events

    events = slack_events(result)
    if not events:
        return
    console.print(f"[bold]slack[/bold]: {len(events)} slack interval(s) (summary.json \"slack\")")
    for e in events:
        back = f"taut again at {e['taut at [s]']:.4g} s" if e["taut at [s]"] is not None else "still slack at the end"
        console.print(f"  {escape(e['span'])} slack from {e['slack at [s]']:.4g} s, {back}, "
                      f"max slack {e['max slack [m]'] * 1000:.4g} mm")


def _print_slip(result) -> None:
    """The run's slip in a few lines: each slipping roller's figures, or the smallest margin."""
    from ..slips import SLIP_MODE_NAMES, slip_summary

    slip = slip_summary(result)
    rollers = slip["rollers"]
    if not rollers:
        return
    modelled = {name: r for name, r in rollers.items() if r["model"] != "none"}
    slipped = {name: r for name, r in rollers.items() if r["slipped"]}
    if slipped:
        console.print(f"[bold]slip[/bold]: {len(slipped)} roller(s) slipped, {slip['events total']} mode change(s) "
                      "(summary.json \"slip\"; slip_velocity.png, slip_modes.png, tension_ratio.png)")
        for name, r in slipped.items():
            first = next((e for e in slip["events"] if e["roller"] == name), None)
            onset = f" from {first['time [s]']:.4g} s ({SLIP_MODE_NAMES[first['to']]})" if first is not None else ""
            figures = [f"{r['events']} mode change(s)", f"{r['time slipping [s]']:.3g} s out of stick",
                       f"max slip {r['max |slip velocity| [FPM]']:.4g} FPM ({r['max |slip velocity| [m/s]']:.3g} m/s)"]
            if "sliding distance [m]" in r:
                figures.append(f"sliding {r['sliding distance [m]']:.3g} m")
            if "friction energy [J]" in r:
                figures.append(f"friction energy {r['friction energy [J]']:.3g} J")
            console.print(f"  {escape(name)} ({r['model']}) slipped{onset}: " + ", ".join(figures))
        return
    name, lowest = min(rollers.items(), key=lambda item: item[1]["min traction margin [N m]"])
    margin = (f"smallest traction margin {lowest['min traction margin [N m]']:.3g} N m at {escape(name)}, "
              f"t = {lowest['min traction margin at [s]']:.4g} s")
    if modelled:
        console.print(f"slip: none ({len(modelled)} roller(s) may slip; {margin})")
    elif lowest["min traction margin [N m]"] < 0:
        console.print(f"[yellow]slip: not modelled (slip_model = \"none\"), but the web would slip: {margin}; "
                      "run with a slip model, e.g. slip_model = \"stick_slip\"[/yellow]")
    else:
        console.print(f"slip: not modelled (slip_model = \"none\"); {margin}")


# -- draw ----------------------------------------------------------------------------

@app.command()
def draw(
    file: Path = typer.Argument(..., help="A line file or a scenario file (TOML)."),
    output: Path = typer.Option(Path("line.png"), "-o", "--output", help="PNG file to write."),
) -> None:
    """Draw the web path: to scale when rollers have positions, else a schematic."""
    with reported_errors():
        from ..files.load import LoadedScenario
        from ..outputset import atomic_file
        from ..plots import draw_line

        loaded = read_input(file)
        loaded_line = loaded.line if isinstance(loaded, LoadedScenario) else loaded
        with atomic_file(output) as staged:
            _, to_scale = draw_line(loaded_line, staged)
        path = output
        note = "to scale" if to_scale else "schematic: the file has no roller positions, rollers drawn in a row"
        console.print(f"wrote {escape(str(path))} ({note})")

