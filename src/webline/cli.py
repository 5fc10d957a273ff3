"""The ``webline`` command: check, run and draw line and scenario files.

A thin shell over the public API (:mod:`webline.files`, :func:`webline.simulate`,
:mod:`webline.outputs`, :mod:`webline.plots`)::

    webline check examples/ewl/line.toml          # the line as a table, stable step
    webline run examples/ewl/startup.toml -o out  # results, summary and plots
    webline draw examples/ewl/line.toml -o line.png

Every bad input ends with one red ``error:`` line on stderr naming the file, the
field, the value and what is expected, and exit status 1; never a traceback (set
``WEBLINE_DEBUG=1`` to see one for an unexpected internal error). Usage errors
(unknown option, missing argument) exit with status 2.
"""

from __future__ import annotations

import json
import math
import os
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table as RichTable

from .errors import LineDefinitionError, SimulationError, WeblineError

app = typer.Typer(
    name="webline",
    help="Simulate roll-to-roll web lines described in TOML files (docs/file-formats.md).",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
console = Console(soft_wrap=True)
errors = Console(stderr=True, soft_wrap=True)


class _Failed(Exception):
    """Carries a message to print as the one error line."""


def fail(message: str) -> None:
    """Stop the command with one error message and exit status 1."""
    raise _Failed(message)


@contextmanager
def reported_errors():
    """Turn every expected failure into one red line on stderr and exit status 1."""
    import tomllib

    from pydantic import ValidationError

    try:
        yield
    except typer.Exit:
        raise
    except _Failed as error:
        message = str(error)
    except WeblineError as error:  # FileFormatError, LineDefinitionError, SimulationError, UnitError, ...
        message = str(error)
    except ValidationError as error:  # not expected: the loaders reformat these
        message = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in error.errors())
    except tomllib.TOMLDecodeError as error:
        message = f"not valid TOML: {error}"
    except FileNotFoundError as error:
        message = f"{error.filename}: no such file"
    except IsADirectoryError as error:
        message = f"{error.filename}: is a folder, not a file"
    except OSError as error:
        message = f"{error.filename or ''}: {error.strerror or error}"
    except Exception as error:  # a bug: say so, without a wall of traceback
        if os.environ.get("WEBLINE_DEBUG"):
            raise
        message = (f"internal error ({type(error).__name__}: {error}); this is a bug in webline, please "
                   "report it with the input file (WEBLINE_DEBUG=1 shows the traceback)")
    else:
        return
    errors.print(f"[bold red]error:[/bold red] {escape(message)}")
    raise typer.Exit(1)


def _read(file: Path, duration: float | None = None):
    from .files.load import read_any

    return read_any(file, duration=duration)


# -- check ---------------------------------------------------------------------------

def _roll_inertia(line, roller) -> float:
    """Rotational inertia of a roller at t = 0 [kg m^2], as the engine sees it."""
    from .elements import DrivenRoller, WoundRoll

    if isinstance(roller, WoundRoll):
        wound = 0.5 * math.pi * line.web.density * line.web.width * (roller.radius**4 - roller.core_radius**4)
        return roller.core_inertia + roller.motor.reflected_inertia + wound
    if isinstance(roller, DrivenRoller):
        return roller.total_inertia
    return roller.inertia


def _provisional_scenario(line, speed: float | None):
    """A scenario to linearise a bare line about: ideal-speed drives, torque-held rolls."""
    from .control import IdealSpeed, TorqueControl
    from .elements import Dancer, DrivenRoller, WoundRoll
    from .profile import SpeedProfile
    from .scenario import Scenario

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
    from .compile import compile_line
    from .files.load import LoadedScenario, explain, explain_line
    from .stability import estimate_stable_step
    from .units import DEG, INCH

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
        inertia = _roll_inertia(line, roller)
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
        estimate = estimate_stable_step(compile_line(line, probe))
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


def _fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def _print_report(report: dict[str, Any]) -> None:
    from .units import FPM

    web = report["web"]
    console.print(f"[bold]{escape(report['line'])}[/bold]  ({escape(report['file'])}; geometry from "
                  f"{report['geometry']})")
    console.print(f"web: E {web['modulus [Pa]'] / 1e9:.4g} GPa, width {web['width [m]'] * 1e3:.4g} mm, "
                  f"thickness {web['thickness [m]'] * 1e6:.4g} um, EA {web['EA [N]']:.4g} N")
    rollers = RichTable(title="Rollers", title_justify="left")
    for column in ("#", "kind", "name", "radius [in]", "wrap [deg]", "inertia [kg m^2]", "f_n [Hz]"):
        rollers.add_column(column, justify="right" if column not in ("kind", "name") else "left")
    for r in report["rollers"]:
        rollers.add_row(str(r["number"]), r["kind"], escape(r["name"]), _fmt(r["radius [in]"]),
                        _fmt(r["wrap [deg]"]), _fmt(r["inertia [kg m^2]"]), _fmt(r.get("natural frequency [Hz]")))
    console.print(rollers)
    speed = report["speed [m/s]"]
    spans = RichTable(title="Spans" + (f" (L/v at {speed / FPM:.4g} FPM)" if speed else ""), title_justify="left")
    for column in ("name", "from", "to", "length [m]", "EA [N]", "L/v [s]"):
        spans.add_column(column, justify="left" if column in ("name", "from", "to") else "right")
    for s in report["spans"]:
        spans.add_row(escape(s["name"]), escape(s["from"]), escape(s["to"]), _fmt(s["length [m]"]),
                      _fmt(s["EA [N]"]), _fmt(s.get("time constant L/v [s]")))
    console.print(spans)
    st = report["stability"]
    console.print(f"largest stable RK4 step: [bold]{st['max stable dt [s]']:.3g} s[/bold] (fastest mode "
                  f"{st['fastest mode [rad/s]']:.4g} rad/s; default dt {st['default dt [s]']:.3g} s; "
                  f"{st['operating point']})")
    if "scenario dt [s]" in st and st["scenario dt [s]"] is not None:
        verdict = "[green]ok[/green]" if st["scenario dt ok"] else "[red]above the limit[/red]"
        console.print(f"scenario dt: {st['scenario dt [s]']:.3g} s, {verdict}")


def _json_ready(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_ready(v) for v in value]
    return value


@app.command()
def check(
    file: Path = typer.Argument(..., help="A line file or a scenario file (TOML)."),
    as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
    speed: Optional[str] = typer.Option(None, help="Line speed for L/v, e.g. '400 fpm' (default: the scenario's top speed)."),
) -> None:
    """Validate a file and print the line: elements, spans, frequencies and the stable step."""
    with reported_errors():
        from .units import to_si

        speed_si = to_si(speed, "speed", "--speed") if speed is not None else None
        report = line_report(_read(file), speed_si)
        if as_json:
            typer.echo(json.dumps(_json_ready(report), indent=2))
        else:
            _print_report(report)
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
) -> None:
    """Simulate a scenario; write result.parquet, summary.json and plots to OUTPUT."""
    with reported_errors():
        from .files.load import LoadedScenario, explain
        from .outputs import write_outputs
        from .simulate import simulate
        from .units import to_si

        duration_si = to_si(duration, "time", "--duration") if duration is not None else None
        loaded = _read(file, duration_si)
        if not isinstance(loaded, LoadedScenario):
            fail(f"{file}: is a line file; run a scenario file, which names its line (line = \"{file.name}\"), "
                 "or use 'webline check' on the line")
        started = time.perf_counter()
        # The engine is one compiled call: there is no progress to report, only that it runs.
        with console.status(f"simulating {escape(loaded.scenario.name)} ({loaded.scenario.duration:g} s; "
                            "the first run compiles the engine, about 30 s)", spinner="dots"):
            try:
                result = simulate(loaded.line.line, loaded.scenario)
            except LineDefinitionError as error:
                raise explain(error, loaded) from None
            except SimulationError as error:
                if error.partial is not None:
                    written = write_outputs(error.partial, output, csv=csv, plots=plots)
                    fail(f"{file}: {error} (results up to the failure written to {written['table'].parent})")
                raise
        elapsed = time.perf_counter() - started
        written = write_outputs(result, output, csv=csv, plots=plots)
        stats = result.statistics
        console.print(f"[green]done[/green]: {stats.steps} steps of {stats.dt:.3g} s in {stats.wall_time:.3g} s "
                      f"of engine time ({elapsed:.3g} s in all)")
        for name, path in written.items():
            console.print(f"  {name:15s} {escape(str(path))}")


# -- draw ----------------------------------------------------------------------------

@app.command()
def draw(
    file: Path = typer.Argument(..., help="A line file or a scenario file (TOML)."),
    output: Path = typer.Option(Path("line.png"), "-o", "--output", help="PNG file to write."),
) -> None:
    """Draw the web path: to scale when rollers have positions, else a schematic."""
    with reported_errors():
        from .files.load import LoadedScenario
        from .plots import draw_line

        loaded = _read(file)
        loaded_line = loaded.line if isinstance(loaded, LoadedScenario) else loaded
        output.parent.mkdir(parents=True, exist_ok=True)
        path, to_scale = draw_line(loaded_line, output)
        note = "to scale" if to_scale else "schematic: the file has no roller positions, rollers drawn in a row"
        console.print(f"wrote {escape(str(path))} ({note})")


def main() -> None:  # pragma: no cover - console entry point alias
    """Run the command line (same as ``webline``)."""
    app()


__all__ = ["app", "check", "draw", "line_report", "main", "run"]
