"""The ``webline`` command: check, run, draw and audit line files; analyse experiments.

A thin shell over the public API (:mod:`webline.files`, :func:`webline.simulate`,
:mod:`webline.outputs`, :mod:`webline.plots`)::

    webline check examples/ewl/line.toml          # the line as a table, stable step
    webline run examples/ewl/startup.toml -o out  # results, summary and plots
    webline draw examples/ewl/line.toml -o line.png
    webline audit examples/ewl/line.toml --speed "400 fpm"   # slip audit (docs/audit.md)
    webline spindown runs.csv --time-column "time [s]" --speed-column "speed [rpm]"
    webline cof readings.csv --tight-column T2 --slack-column T1 --wrap "180 deg"

Every bad input ends with one red ``error:`` line on stderr naming the file, the
field, the value and what is expected, and exit status 1; never a traceback (set
``WEBLINE_DEBUG=1`` to see one for an unexpected internal error). Usage errors
(unknown option, missing argument) exit with status 2.
"""

from __future__ import annotations

import json
import math
import os
import re
import time
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table as RichTable


from .cache import numba_cache_dir, use_numba_cache  # noqa: E402  the one cache (webline.cache)
from .errors import LineDefinitionError, SimulationError, WeblineError, WeblineWarning  # noqa: E402

app = typer.Typer(
    name="webline",
    help="Simulate roll-to-roll web lines described in TOML files (docs/file-formats.md).",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help text as written: rich markup would eat units such as [s] and [lbf]
)
console = Console(soft_wrap=True)
errors = Console(stderr=True, soft_wrap=True)


class _Failed(Exception):
    """Carries a message to print as the one error line."""


def fail(message: str) -> None:
    """Stop the command with one error message and exit status 1."""
    raise _Failed(message)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one yellow line on stderr (not Python's file:line: Category form)."""
    errors.print(f"[yellow]warning[/yellow]: {escape(str(message))}")


@contextmanager
def reported_errors():
    """Turn every expected failure into one red line on stderr and exit status 1."""
    import tomllib
    from concurrent.futures.process import BrokenProcessPool

    from pydantic import ValidationError

    from . import signals

    try:
        with signals.interrupts(), warnings.catch_warnings():
            warnings.showwarning = _show_warning
            warnings.simplefilter("once", WeblineWarning)
            yield
    except typer.Exit:
        raise
    except signals.Interrupted as error:  # SIGINT or SIGTERM: say what the disk holds, exit 130 / 143
        errors.print(f"[bold yellow]{escape(getattr(error, 'message', str(error)))}[/bold yellow]")
        raise typer.Exit(error.exit_status) from None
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
    except BrokenProcessPool as error:  # a worker died where the sweep could not retry it (webline.sweep.runner)
        message = (f"a worker process died ({error}); the finished chunks are stored: continue with --resume, "
                   "and check the machine's memory (the out-of-memory killer is the usual cause)")
    except MemoryError:  # a fault of the environment, not a bug: the size guards (webline.guards) let it through
        message = ("out of memory: the machine could not give this command the memory it needs; make it smaller "
                   "(a larger output_interval, a shorter duration, a coarser sweep grid) or free memory")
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
        motor = roller.motor.reflected_inertia if roller.motor is not None else 0.0
        return roller.core_inertia + motor + wound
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
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace the results of an earlier run in OUTPUT."),
    max_memory: Optional[str] = typer.Option(None, "--max-memory", help="Allow the saved samples this much memory, e.g. '8 GB' (default 2 GB)."),
) -> None:
    """Simulate a scenario; write result.parquet, summary.json and plots to OUTPUT (one set, docs/outputs.md)."""
    with reported_errors():
        from .files.load import LoadedScenario, explain
        from .outputs import write_outputs
        from .simulate import simulate
        from .stability import StepAccuracyWarning
        from .units import to_si

        duration_si = to_si(duration, "time", "--duration") if duration is not None else None
        loaded = _read(file, duration_si)
        if not isinstance(loaded, LoadedScenario):
            fail(f"{file}: is a line file; run a scenario file, which names its line (line = \"{file.name}\"), "
                 "or use 'webline check' on the line")
        from . import signals
        from .guards import parse_size
        from .outputset import check_target, read_manifest

        memory = parse_size(max_memory, "--max-memory") if max_memory is not None else None
        check_target(output, overwrite=overwrite)  # refuse now, not after the run
        signals.note("nothing written" + (f"; {output} keeps its previous results" if read_manifest(output) else ""))
        started = time.perf_counter()
        # The engine is one compiled call: there is no progress to report, only what it does
        # (compiling only when numba has no compiled version for this line in memory or on disk).
        running = f"simulating {escape(loaded.scenario.name)} ({loaded.scenario.duration:g} s)"
        stages = {
            "compiling": f"{running}: compiling the engine for this line (once; a minute or two, then cached)",
            "loading": f"{running}: loading the compiled engine",
            "compiling or loading": f"{running}: compiling or loading the engine",
            "running": running,
        }
        with console.status(running, spinner="dots") as status:
            try:
                with warnings.catch_warnings():  # the accuracy warning is printed from the statistics
                    warnings.simplefilter("ignore", StepAccuracyWarning)
                    result = signals.interruptible(simulate, loaded.line.line, loaded.scenario, max_memory=memory,
                                                   on_stage=lambda stage: status.update(stages[stage]))
            except LineDefinitionError as error:
                raise explain(error, loaded) from None
            except SimulationError as error:
                if error.partial is not None:
                    for warning in error.partial.statistics.warnings:
                        console.print(f"[yellow]warning[/yellow]: {escape(warning)}")
                    written = write_outputs(error.partial, output, csv=csv, plots=plots, overwrite=overwrite)
                    fail(f"{file}: {error} (results up to the failure written to {written['table'].parent})")
                raise
        elapsed = time.perf_counter() - started
        written = write_outputs(result, output, csv=csv, plots=plots, overwrite=overwrite)
        stats = result.statistics
        if stats.compile_time > 0:
            console.print(f"compiled the engine in {stats.compile_time:.3g} s (cached for the next runs)")
        console.print(f"[green]done[/green]: {stats.steps} steps of {stats.dt:.3g} s in {stats.wall_time:.3g} s "
                      f"of engine time ({elapsed:.3g} s in all)")
        for warning in stats.warnings:
            console.print(f"[yellow]warning[/yellow]: {escape(warning)}")
        console.print(_step_limit_line(stats))
        _print_slip(result)
        for name, path in written.items():
            console.print(f"  {name:18s} {escape(str(path))}")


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


def _print_slip(result) -> None:
    """The run's slip in a few lines: each slipping roller's figures, or the smallest margin."""
    from .outputs import SLIP_MODE_NAMES, slip_summary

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
        from .files.load import LoadedScenario
        from .outputset import atomic_file
        from .plots import draw_line

        loaded = _read(file)
        loaded_line = loaded.line if isinstance(loaded, LoadedScenario) else loaded
        with atomic_file(output) as staged:
            _, to_scale = draw_line(loaded_line, staged)
        path = output
        note = "to scale" if to_scale else "schematic: the file has no roller positions, rollers drawn in a row"
        console.print(f"wrote {escape(str(path))} ({note})")


# -- shared by the analysis commands ----------------------------------------------------

def _say(as_json: bool) -> Console:
    """Where messages go: stdout, or stderr when stdout carries the JSON."""
    return errors if as_json else console


def _print_json(document: Any) -> None:
    typer.echo(json.dumps(_json_ready(document), indent=2, allow_nan=False))


def _csv_header(path: Path) -> list[str]:
    """The column names of a CSV file (its first row), with the file errors of _csv_table."""
    return list(_csv_table(path, [], rows=0).columns)


def _two_column_defaults(path: Path, first: str | None, second: list[str] | None, first_flag: str,
                         second_flag: str) -> tuple[str, str]:
    """The columns of a two-column file, for the flags not given; any other file needs the flags."""
    header = _csv_header(path)
    if len(header) != 2:
        fail(f"{path}: has {len(header)} columns ({', '.join(repr(c) for c in header)}); "
             f"name them with {first_flag} and {second_flag} (only a two-column file is read without them)")
    return first or header[0], second[0] if second else header[1]


def _csv_table(path: Path, numeric_columns: list[str], rows: int | None = None):
    """A CSV table, its named columns checked numeric (one clear error otherwise)."""
    import pandas as pd

    if not path.exists():
        fail(f"{path}: no such file")
    if path.is_dir():
        fail(f"{path}: is a folder, not a CSV file")
    try:
        table = pd.read_csv(path, nrows=rows)
    except pd.errors.EmptyDataError:
        fail(f"{path}: the file is empty; expected a CSV table with a header row")
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as error:
        fail(f"{path}: not a readable CSV table ({str(error).strip().splitlines()[0]})")
    for column in numeric_columns:
        if column not in table.columns:
            continue  # the analysis reports a missing column with suggestions
        values = pd.to_numeric(table[column], errors="coerce")
        bad = values.isna() & table[column].notna()
        if bad.any():
            row = int(bad.to_numpy().argmax())
            fail(f"{path}: column {column!r}, row {row + 1}: {table[column].iloc[row]!r} is not a number")
        table[column] = values
    return table


# -- audit -------------------------------------------------------------------------------

_LEADING_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def _speed_range(text: str) -> tuple[float, float, float]:
    """``"100 fpm:1500 fpm:50"`` -> (start, stop, step) [m/s]; a bare part takes the others' unit."""
    from .units import to_si

    parts = [part.strip() for part in text.split(":")]
    if len(parts) != 3 or not all(parts):
        fail(f"--speed-range: {text!r} must be START:STOP:STEP, e.g. '100 fpm:1500 fpm:50'")
    units = [part[match.end():].strip() for part in parts if (match := _LEADING_NUMBER.match(part))]
    unit = next((u for u in units if u), "")
    values = []
    for name, part in zip(("start", "stop", "step"), parts):
        match = _LEADING_NUMBER.match(part)
        if match is not None and not part[match.end():].strip() and unit:
            part = f"{part} {unit}"
        values.append(to_si(part, "speed", f"--speed-range {name}"))
    return values[0], values[1], values[2]


def _applied_torques(items: list[str]) -> dict[str, float]:
    from .units import to_si

    torques = {}
    for item in items:
        name, separator, value = item.rpartition("=")
        if not separator or not name.strip():
            fail(f"--torque: {item!r} must be ROLLER=TORQUE, e.g. 'idler 9=-0.5 N m' (positive drives the roller)")
        torques[name.strip()] = to_si(value.strip(), "torque", f"--torque {name.strip()!r}")
    return torques


def _speed_text(value: float | None) -> str:
    from .units import FPM

    if value is None:
        return "-"
    if math.isinf(value):
        return "never"
    return f"{value / FPM:.3g}"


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


def _print_point(point, air: bool) -> None:
    from .units import DEG, FPM

    title = f"{point.speed / FPM:.4g} FPM ({point.speed:.4g} m/s), acceleration {point.acceleration:g} m/s^2"
    if point.reference_tension is not None:
        title += f", reference tension {point.reference_tension:.4g} N"
    # Two tables, so that each fits an 80-column terminal: the traction balance, then the limits.
    traction = RichTable(title=title, title_justify="left")
    for column in ("roller", "status", "t in [N]", "t out [N]", "wrap [deg]", "mu (eff)", "capacity [N m]",
                   "drag [N m]", "safety"):
        traction.add_column(escape(column), justify="left" if column in ("roller", "status") else "right",
                            no_wrap=column == "roller")
    limits = RichTable(title="limits: critical line speeds (other conditions held) and accelerations",
                       title_justify="left")
    for column in ("roller", "h0 [um]", "h0/sigma", "v crit bearing [FPM]", "v crit air [FPM]",
                   "max accel [m/s^2]", "max decel [m/s^2]"):
        limits.add_column(escape(column), justify="left" if column == "roller" else "right", no_wrap=column == "roller")
    drags = RichTable(title="drag the web must supply: bearing + inertia - applied torque [N m]",
                      title_justify="left")
    for column in ("roller", "bearing viscous", "bearing coulomb", "inertia J a/R", "applied", "drag"):
        drags.add_column(escape(column), justify="left" if column == "roller" else "right", no_wrap=column == "roller")
    for r in point.rollers:
        mu = _fmt(r.cof, 3)
        if r.air_assessed and r.effective_cof is not None and r.cof is not None and r.effective_cof != r.cof:
            mu += f" ({r.effective_cof:.3g})"
        traction.add_row(
            escape(r.name), r.status, _fmt(r.tension_in), _fmt(r.tension_out),
            _fmt(None if r.wrap is None else r.wrap / DEG, 3), mu, _fmt(r.traction_capacity, 3), _fmt(r.drag, 3),
            _safety_text(r.safety_factor))
        if r.audited:
            limits.add_row(
                escape(r.name), _fmt(None if r.film_height is None else r.film_height * 1e6, 3),
                _fmt(r.film_ratio, 3), _speed_text(r.critical_speed_bearing), _speed_text(r.critical_speed_air),
                _limit_text(r.max_acceleration), _limit_text(r.max_deceleration))
            drags.add_row(escape(r.name), _fmt(r.drag_viscous, 3), _fmt(r.drag_coulomb, 3), _fmt(r.drag_inertia, 3),
                          _fmt(r.applied_torque, 3), _fmt(r.drag, 3))
    console.print(traction)
    console.print(limits)
    console.print(drags)


def _print_audit_summary(result) -> None:
    from .units import FPM

    table = RichTable(title=f"{len(result.points)} operating points: each roller's worst case",
                      title_justify="left")
    for column in ("roller", "lowest safety", "at [FPM]", "points slipping", "v crit bearing [FPM]",
                   "v crit air [FPM]"):
        table.add_column(escape(column), justify="left" if column == "roller" else "right")
    for index, name in enumerate(result.roller_names):
        rows = [(point, point.rollers[index]) for point in result.points]
        if not rows[0][1].audited:
            continue
        worst_point, worst = min(rows, key=lambda pr: pr[1].safety_factor)
        slipping = sum(1 for _, r in rows if r.status in ("slips", "slack"))
        # (none for a driven roller: the audit gives its safety factor only)
        critical = [r.critical_speed_bearing for _, r in rows if r.critical_speed_bearing is not None]
        critical_air = [r.critical_speed_air for _, r in rows if r.critical_speed_air is not None]
        table.add_row(escape(name), _safety_text(worst.safety_factor), f"{worst_point.speed / FPM:.4g}",
                      str(slipping), _speed_text(min(critical)) if critical else "-",
                      _speed_text(min(critical_air)) if critical_air else "-")
    console.print(table)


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
) -> None:
    """Slip audit: traction capacity, drag, safety factor and critical speeds of every idler (docs/audit.md)."""
    with reported_errors():
        import numpy as np

        from .audit import audit, audit_speed_range, plot_safety_against_speed, plot_safety_along_line
        from .elements import Dancer
        from .files.load import LoadedScenario
        from .outputset import atomic_file, check_target, output_set
        from .units import FPM, to_si

        loaded = _read(file)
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

        say = _say(as_json)
        if as_json:
            _print_json(result.to_dict())
        else:
            if len(result.points) <= 3:
                for point in result.points:
                    _print_point(point, air)
            else:
                _print_audit_summary(result)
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


# -- experiments -------------------------------------------------------------------------

@app.command()
def spindown(
    data: Path = typer.Argument(..., help="CSV file of the spin-down runs, with a header row."),
    time_column: Optional[str] = typer.Option(None, "--time-column", help="Column of sample times, e.g. 'time [s]' (default: the first column of a two-column file)."),
    speed_column: Optional[list[str]] = typer.Option(None, "--speed-column", help="Column of roller speed; repeat for one column per run (wide layout; default: the second column of a two-column file)."),
    time_unit: Optional[str] = typer.Option(None, "--time-unit", help="s, ms or min (default: from the column name, 'time [s]')."),
    speed_unit: Optional[str] = typer.Option(None, "--speed-unit", help="rpm, rad/s, rev/s, fpm, ft/min, m/s, ... (default: from the column name)."),
    radius: Optional[str] = typer.Option(None, "--radius", help="Roller radius, e.g. '1.5 in'; needed for surface speeds (fpm, m/s)."),
    inertia: Optional[str] = typer.Option(None, "--inertia", help="Roller inertia, e.g. '3.5e-3 kg m^2'; gives B and M_c besides B/J and M_c/J."),
    run_column: Optional[str] = typer.Option(None, "--run-column", help="Column naming the run of each row (long layout)."),
    stop_threshold: Optional[float] = typer.Option(None, "--stop-threshold", help="Speed (in the speed unit) at which the roller counts as stopped (default 1 % of each run's peak)."),
    criterion: str = typer.Option("bic", "--criterion", help="Model selection: bic (default) or aic."),
    as_json: bool = typer.Option(False, "--json", help="Print the fits as JSON (only JSON on stdout)."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Write the data against the fits (PNG, like the paper's Figure 12)."),
) -> None:
    """Fit viscous, Coulomb and combined bearing friction to spin-down runs (docs/experiments.md)."""
    with reported_errors():
        from .experiments import fit_spindown_table, plot_spindown
        from .units import to_si

        radius_si = to_si(radius, "length", "--radius") if radius is not None else None
        inertia_si = to_si(inertia, "inertia", "--inertia") if inertia is not None else None
        if time_column is None or not speed_column:
            time_column, speed = _two_column_defaults(data, time_column, speed_column, "--time-column", "--speed-column")
            speed_column = [speed]
        table = _csv_table(data, [time_column, *speed_column])
        result = fit_spindown_table(
            table, time_column=time_column, speed_column=speed_column if len(speed_column) > 1 else speed_column[0],
            time_unit=time_unit, speed_unit=speed_unit, run_column=run_column, radius=radius_si, radius_unit="m",
            inertia=inertia_si, stop_threshold=stop_threshold, criterion=criterion)
        if as_json:
            _print_json({"file": str(data), **result.to_dict()})
        else:
            _print_spindown(result, data)
        if plot is not None:
            from .outputset import atomic_file

            with atomic_file(plot) as staged:
                plot_spindown(result, staged)
            _say(as_json).print(f"wrote {escape(str(plot))}")


def _print_spindown(result, data: Path) -> None:
    score = (lambda fit: fit.bic) if result.criterion == "BIC" else (lambda fit: fit.aic)
    table = RichTable(title=f"spin-down fits: {escape(str(data))}, {len(result.runs)} run(s), "
                            f"{result.best.n_points} samples", title_justify="left")
    for column in ("model", "parameters (+/- standard error)", "rms [rad/s]", result.criterion, ""):
        table.add_column(escape(column), justify="left" if column in ("model", "parameters (+/- standard error)", "") else "right")
    for name, fit in result.models.items():
        values = "\n".join(f"{key} = {value:.4g} +/- {fit.stderr[key]:.2g}" for key, value in fit.parameters.items())
        mark = "[green]best[/green]" if name == result.best_model else ""
        if fit.at_bound:
            mark += (" " if mark else "") + f"(at bound 0: {', '.join(fit.at_bound)})"
        table.add_row(name, escape(values), f"{fit.residual_rms:.3g}", f"{score(fit):.1f}", mark)
    console.print(table)
    ranked = sorted(result.models.values(), key=score)
    gap = score(ranked[1]) - score(ranked[0])
    console.print(f"better model by {result.criterion} (lowest {result.criterion} = N ln(RSS/N) + "
                  f"{'k ln N' if result.criterion == 'BIC' else '2k'}): [bold]{result.best_model}[/bold], "
                  f"{gap:.1f} below the next ({ranked[1].model})")
    if result.inertia is None:
        console.print("note: without --inertia only the ratios B/J and M_c/J are identified")


@app.command()
def cof(
    data: Path = typer.Argument(..., help="CSV file of capstan readings, one row per reading."),
    tight_column: Optional[str] = typer.Option(None, "--tight-column", help="Column of the tight-side tension T2 (default: of a file with two tension columns, the one larger in every row)."),
    slack_column: Optional[str] = typer.Option(None, "--slack-column", help="Column of the slack-side tension T1 (same unit; default: the other one)."),
    wrap_column: Optional[str] = typer.Option(None, "--wrap-column", help="Column of wrap angles (unit from --wrap-unit or the name, 'wrap [deg]')."),
    wrap: Optional[str] = typer.Option(None, "--wrap", help="One wrap for every reading, e.g. '180 deg'."),
    wrap_unit: Optional[str] = typer.Option(None, "--wrap-unit", help="deg or rad, for --wrap-column (default: from the column name, else rad)."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON (only JSON on stdout)."),
) -> None:
    """Web-roller coefficient of friction from capstan readings, mu = ln(T2/T1)/theta (docs/experiments.md)."""
    with reported_errors():
        from .experiments import capstan_friction_table
        from .units import DEG, to_si

        if (wrap_column is None) == (wrap is None):
            fail("give the wrap angle: --wrap-column COLUMN or --wrap '180 deg' (exactly one of them)")
        unit = "rad"
        wrap_si = None
        if wrap is not None:
            if wrap_unit is not None:
                fail("--wrap-unit is for --wrap-column; write the unit in --wrap, e.g. '180 deg'")
            wrap_si = to_si(wrap, "angle", "--wrap")
        else:
            named = re.search(r"\[([^\]]+)\]\s*$", wrap_column)
            unit = wrap_unit or (named.group(1).strip() if named else "rad")
        if (tight_column is None) != (slack_column is None):
            fail("give both --tight-column and --slack-column, or neither (a file with two tension columns)")
        if tight_column is None:
            tight_column, slack_column = _tight_and_slack(data, wrap_column)
        table = _csv_table(data, [tight_column, slack_column] + ([wrap_column] if wrap_column else []))
        result = capstan_friction_table(table, tight_column=tight_column, slack_column=slack_column,
                                        wrap_column=wrap_column, wrap=wrap_si, wrap_unit=unit)
        if as_json:
            _print_json({"file": str(data), **result.to_dict()})
            return
        readings = RichTable(title=f"capstan readings: {escape(str(data))}", title_justify="left")
        for column in ("#", "wrap [deg]", "T2/T1", "mu"):
            readings.add_column(escape(column), justify="right")
        for k, (w, ratio, mu) in enumerate(zip(result.wraps, result.tension_ratios, result.coefficients), start=1):
            readings.add_row(str(k), f"{w / DEG:.4g}", f"{ratio:.4g}", f"{mu:.4g}")
        console.print(readings)
        console.print(escape(result.summary()))


def _tight_and_slack(path: Path, wrap_column: str | None) -> tuple[str, str]:
    """The two tension columns of a capstan file, tight side first: on a roller that
    holds (or slips) the tight-side tension exceeds the slack side's in every reading
    (T2 = T1 e^{mu theta}, mu theta > 0)."""
    tensions = [c for c in _csv_header(path) if c != wrap_column]
    if len(tensions) != 2:
        fail(f"{path}: has {len(tensions)} tension columns ({', '.join(repr(c) for c in tensions)}); "
             "name them with --tight-column and --slack-column")
    table = _csv_table(path, tensions)
    first, second = table[tensions[0]], table[tensions[1]]
    if (first > second).all():
        return tensions[0], tensions[1]
    if (second > first).all():
        return tensions[1], tensions[0]
    fail(f"{path}: neither of {tensions[0]!r} and {tensions[1]!r} is the larger in every row, so the tight "
         "side is not clear; name it with --tight-column and --slack-column")


from .sweep.cli import register as _register_sweep; _register_sweep(app)  # noqa: E402,E702 - webline sweep, sweep-plot
from .linear.command import register as _register_linearize; _register_linearize(app)  # noqa: E402,E702 - webline linearize
from .fmu.command import register as _register_fmu; _register_fmu(app)  # noqa: E402,E702 - webline fmu


# -- the parasitic-torque experiment and calibration (docs/experiments.md) -----------------------------

experiment_app = typer.Typer(help="Run the paper's experiments on a line (docs/experiments.md).", no_args_is_help=True,
                            rich_markup_mode=None)
app.add_typer(experiment_app, name="experiment")


def _quantity_list(text: str, dimension: str, where: str) -> list[float]:
    """'0, 1.745, 2.245 lbf': bare numbers take the unit of the items that have one (SI if none)."""
    from .units import to_si

    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        fail(f"{where}: give a comma-separated list, e.g. '0, 1.745, 2.245 lbf'")
    units = {m.group(1).strip() for item in items if (m := re.match(r"^[-+0-9.eE]+\s*(.*)$", item)) and m.group(1).strip()}
    if len(units) > 1:
        fail(f"{where}: give every item in one unit, or the unit on each item ({', '.join(sorted(units))})")
    unit = units.pop() if units else ""
    return [to_si(item if not re.fullmatch(r"[-+0-9.eE]+", item) or not unit else f"{item} {unit}", dimension, where)
            for item in items]


def _path_value(text: str, where: str, *, bounds: bool = False) -> tuple[str, list[float]]:
    """'idler 9.roughness=1 um:0.3 um:6 um' -> (path, [SI values])."""
    from .units import parse_quantity

    path, sep, rest = text.partition("=")
    if not sep or not path.strip() or "." not in path:
        fail(f"{where}: write PATH=VALUE{':LOWER:UPPER' if bounds else ''}, e.g. 'idler 9.band_brake.cof=0.4"
             f"{':0.05:1.5' if bounds else ''}', got {text!r}")
    parts = rest.split(":")
    if len(parts) != (3 if bounds else 1):
        fail(f"{where}: {'give start, lower and upper values, INITIAL:LOWER:UPPER' if bounds else 'give one value'}, got {text!r}")
    values = []
    for part in parts:
        value, _ = parse_quantity(part.strip())
        values.append(float(value))
    return path.strip(), values


@experiment_app.command("parasitic")
def parasitic_command(
    file: Path = typer.Argument(..., help="Scenario file of the start-up, e.g. examples/ewl/startup.toml."),
    weights: Optional[str] = typer.Option(None, "--weights", help="Hanging weights, e.g. '0, 1.745, 2.245, 2.569, 3.379 lbf' (the default)."),
    models: str = typer.Option("whitworth,sfdr,stick_slip", "--models", help="Slip models of the braked roller, comma-separated."),
    roller: str = typer.Option("idler 9", "--roller", help="The idler that carries the cloth."),
    cloth_cof: Optional[float] = typer.Option(None, "--cloth-cof", help="Cloth-roller COF mu_c (default 0.5016, calibrated on the rusty roller)."),
    cloth_wrap: Optional[str] = typer.Option(None, "--cloth-wrap", help="Cloth wrap theta_c (default '180 deg', assumed)."),
    roughness: Optional[str] = typer.Option(None, "--roughness", help="Roller face Rq for air entrainment (default '1.39 um', calibrated; '0 um' turns air off)."),
    cof: Optional[float] = typer.Option(None, "--cof", help="Web-roller COF of the roller (default the line's; 0.12 for the cleaned EWL roller)."),
    dt: Optional[str] = typer.Option(None, "--dt", help="Fixed step for the whole run, to study the step (default: the engine's, half the stability limit "
                                    "and, for whitworth/sfdr, the accuracy limit while idler 9 slips; the file's dt is not used)."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Folder for parasitic_<model>.png, parasitic_table.csv, parasitic_traces.csv."),
    as_json: bool = typer.Option(False, "--json", help="Print the table and thresholds as JSON (only JSON on stdout)."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace the files of an earlier experiment in OUTPUT."),
) -> None:
    """Sweep hanging weights on a roller through the start-up, for each slip model (paper Figures 9-15)."""
    with reported_errors():
        from .experiments import parasitic as P
        from .files.load import load_scenario
        from .units import FPM, LBF, to_si

        line, scenario = load_scenario(file)
        if output is not None:
            from .outputset import check_target, output_set

            check_target(output, overwrite=overwrite)  # refuse now, not after the runs
        weight_list = _quantity_list(weights, "force", "--weights") if weights else None
        model_list = [m.strip() for m in models.split(",") if m.strip()]
        sweep = P.parasitic_sweep(
            line, scenario, weights=weight_list, models=model_list, roller=roller, cloth_cof=cloth_cof,
            cloth_wrap=to_si(cloth_wrap, "angle", "--cloth-wrap") if cloth_wrap else None,
            roughness=to_si(roughness, "length", "--roughness") if roughness else None, cof=cof,
            dt=to_si(dt, "time", "--dt") if dt else None)
        say = _say(as_json)
        if output is not None:
            with output_set(output, "experiment", name=f"parasitic {roller}", overwrite=overwrite) as staged:
                plots = P.plot_sweep(sweep, staged.staging)
                sweep.to_pandas().to_csv(staged.staging / "parasitic_table.csv", index=False)
                P.write_traces(sweep, staged.staging / "parasitic_traces.csv")
            say.print(f"wrote {escape(str(output))}: {', '.join(p.name for p in plots)}, parasitic_table.csv, parasitic_traces.csv")
        if as_json:
            _print_json({"file": str(file), **sweep.to_dict()})
            return
        table = RichTable(title=f"parasitic torque on {escape(roller)}: {escape(str(file))}", title_justify="left")
        for column in ("model", "weight [lbf]", "slips", "first slip [s]", "stops", "quasi-steady [FPM]", "meter [lbf]"):
            table.add_column(escape(column), justify="left" if column == "model" else "right")
        for run in sweep.runs:
            table.add_row(run.model, f"{run.weight / LBF:.3f}", "yes" if run.slipped else "no",
                          "" if run.first_slip is None else f"{run.first_slip:.2f}", "yes" if run.stopped else "no",
                          f"{run.quasi_steady_speed / FPM:.1f}", f"{run.meter / LBF:.3f}")
        console.print(table)
        for model, events in sweep.thresholds().items():
            parts = []
            for event, bracket in events.items():
                if bracket is None:
                    parts.append(f"no {event} in the sweep")
                elif bracket[0] is None:
                    parts.append(f"{event} already at {bracket[1] / LBF:.3f} lbf")
                else:
                    parts.append(f"{event} between {bracket[0] / LBF:.3f} and {bracket[1] / LBF:.3f} lbf")
            steady = sweep.steady.get(model)
            if steady is not None:
                stop = "" if steady.stop_weight is None else f", stop {steady.stop_weight / LBF:.3f} lbf"
                parts.append(f"steady balance: slip {steady.slip_weight / LBF:.3f} lbf{stop}")
            console.print(escape(f"{model}: " + "; ".join(parts)))


@app.command("calibrate")
def calibrate_command(
    file: Path = typer.Argument(..., help="Scenario file, e.g. examples/ewl/startup.toml."),
    fit: list[str] = typer.Option(..., "--fit", help="PATH=INITIAL:LOWER:UPPER, e.g. 'idler 9.band_brake.cof=0.4:0.05:1.5'; repeat."),
    roller: str = typer.Option("idler 9", "--roller", help="The observed roller; it gets the cloth."),
    slip_between: Optional[str] = typer.Option(None, "--slip-between", help="Weights without and with slip, e.g. '1.745 lbf:2.245 lbf'."),
    stop_between: Optional[str] = typer.Option(None, "--stop-between", help="Weights without and with a stop, e.g. '2.245 lbf:2.569 lbf'."),
    trace: Optional[Path] = typer.Option(None, "--trace", help="CSV of a measured speed trace of the roller to fit."),
    time_column: str = typer.Option("time [s]", "--time-column", help="Time column of --trace."),
    speed_column: str = typer.Option("speed [FPM]", "--speed-column", help="Speed column of --trace (unit in the name)."),
    trace_weight: Optional[str] = typer.Option(None, "--trace-weight", help="Hanging weight of the trace, e.g. '2.245 lbf'."),
    trace_sigma: str = typer.Option("2 fpm", "--trace-sigma", help="Noise of the trace's speeds."),
    setting: list[str] = typer.Option([], "--set", help="PATH=VALUE fixed before fitting, e.g. 'idler 9.wrap=90 deg'; repeat."),
    cloth_cof: float = typer.Option(0.4, "--cloth-cof", help="Cloth COF to start from (fit it with --fit)."),
    cloth_wrap: str = typer.Option("180 deg", "--cloth-wrap", help="Cloth wrap (assumed 180 deg)."),
    roughness: Optional[str] = typer.Option(None, "--roughness", help="Roller face Rq to start from (air entrainment in stick_slip)."),
    cof: Optional[float] = typer.Option(None, "--cof", help="Web-roller COF of the roller (measured: 0.24 rusty EWL)."),
    model: str = typer.Option("stick_slip", "--model", help="Slip model of the roller."),
    method: str = typer.Option("steady", "--method", help="steady (capstan balance, fast) or simulate (bisection on full runs)."),
    predict: list[str] = typer.Option([], "--predict", help="PATH=VALUE changed after the fit to predict the thresholds, e.g. 'idler 9.cof=0.12'."),
    observed_slip: Optional[str] = typer.Option(None, "--observed-slip", help="Measured slip weight of the predicted case, to report the error."),
    observed_stop: Optional[str] = typer.Option(None, "--observed-stop", help="Measured stop weight of the predicted case."),
    validate: bool = typer.Option(False, "--validate", help="Check the fitted thresholds by bisection on full simulations."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON (only JSON on stdout)."),
) -> None:
    """Fit parameters of a line to measured slip thresholds or speed traces (docs/experiments.md)."""
    with reported_errors():
        from .experiments import calibrate as C
        from .experiments import parasitic as P
        from .files.load import load_scenario
        from .units import LBF, to_si

        line, scenario = load_scenario(file)
        line = P.with_band_brake(line, roller, 0.0, cloth_cof=cloth_cof, cloth_wrap=to_si(cloth_wrap, "angle", "--cloth-wrap"),
                                 cof=cof, roughness=to_si(roughness, "length", "--roughness") if roughness else None)
        for item in setting:
            path, (value,) = _path_value(item, "--set")
            line = C.set_parameter(line, path, value)
        parameters = []
        for item in fit:
            path, (initial, lower, upper) = _path_value(item, "--fit", bounds=True)
            parameters.append(C.FitParameter(path, initial, lower, upper))
        observations = []
        for event, text in (("slip", slip_between), ("stop", stop_between)):
            if text:
                below, _, above = text.partition(":")
                observations.append(C.ThresholdObservation(event, roller, to_si(below.strip(), "force", f"--{event}-between"),
                                                           to_si(above.strip(), "force", f"--{event}-between")))
        if trace is not None:
            table = _csv_table(trace, [time_column, speed_column])
            named = re.search(r"\[([^\]]+)\]\s*$", speed_column)
            factor = to_si(f"1 {named.group(1)}", "speed", "--speed-column") if named else 1.0
            settings = {f"{roller}.band_brake.weight": to_si(trace_weight, "force", "--trace-weight")} if trace_weight else {}
            observations.append(C.TraceObservation(roller, table[time_column].to_numpy(), table[speed_column].to_numpy() * factor,
                                                   to_si(trace_sigma, "speed", "--trace-sigma"), settings))
        if not observations:
            fail("give what to fit to: --slip-between, --stop-between and/or --trace")
        result = C.calibrate(line, scenario, parameters, observations, model=model, method=method)
        document: dict[str, Any] = {"file": str(file), **result.to_dict()}
        if predict:
            changes = {path: value for path, (value,) in (_path_value(item, "--predict") for item in predict)}
            events = [("slip", roller)] + ([("stop", roller)] if model == "stick_slip" else [])
            predictions = result.predict(changes, events)
            for p in predictions:
                observed = observed_slip if p["event"] == "slip" else observed_stop
                if observed:
                    p["observed"] = to_si(observed, "force", f"--observed-{p['event']}")
                    p["relative error"] = p["value"] / p["observed"] - 1.0
            document["prediction"] = {"changes": changes, "thresholds": predictions}
        if validate:
            predictor = C.Predictor(scenario=scenario, model=model, method="simulate")
            document["validation"] = [
                {"event": t["event"], "steady": t["predicted"],
                 "simulated between": list(predictor.bracket(result.line, t["event"], roller))}
                for t in result.thresholds]
        if as_json:
            _print_json(document)
            return
        table = RichTable(title=f"calibration: {escape(str(file))} ({method}, {model})", title_justify="left")
        for column in ("parameter", "fitted", "stderr", "feasible bracket"):
            table.add_column(column, justify="left" if column == "parameter" else "right")
        for path, value in result.parameters.items():
            bracket = result.brackets.get(path)
            table.add_row(escape(path), f"{value:.5g}", "-" if result.stderr[path] is None else f"{result.stderr[path]:.2g}",
                          "-" if bracket is None else f"{bracket[0]:.4g} .. {bracket[1]:.4g}")
        console.print(table)
        for t in result.thresholds:
            console.print(escape(f"{t['event']}: measured between {t['below'] / LBF:.3f} and {t['above'] / LBF:.3f} lbf, "
                                 f"fitted {t['predicted'] / LBF:.3f} lbf ({'inside' if t['inside'] else 'OUTSIDE'})"))
        console.print(escape(f"chi2 = {result.chi2:.3g} on {result.dof} degree(s) of freedom"))
        for p in document.get("prediction", {}).get("thresholds", []):
            line_text = f"predicted {p['event']}: {p['value'] / LBF:.3f} lbf"
            if p["stderr"] is not None:
                line_text += f" +/- {p['stderr'] / LBF:.3f}"
            if p["feasible range"]:
                line_text += f" (feasible {p['feasible range'][0] / LBF:.3f} .. {p['feasible range'][1] / LBF:.3f})"
            if "observed" in p:
                line_text += f"; measured {p['observed'] / LBF:.3f} lbf, error {100 * p['relative error']:+.1f} %"
            console.print(escape(line_text))
        for v in document.get("validation", []):
            console.print(escape(f"validation, {v['event']}: steady {v['steady'] / LBF:.4f} lbf, full runs between "
                                 f"{v['simulated between'][0] / LBF:.4f} and {v['simulated between'][1] / LBF:.4f} lbf"))
        console.print(escape("note: " + C.UNCERTAINTY_NOTE))


def main() -> None:  # pragma: no cover - console entry point alias
    """Run the command line (same as ``webline``)."""
    app()


__all__ = ["app", "audit_command", "calibrate_command", "check", "cof", "draw", "line_report", "main",
           "numba_cache_dir", "parasitic_command", "run", "spindown", "use_numba_cache"]
