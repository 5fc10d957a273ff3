"""``webline experiment parasitic`` and ``webline calibrate``: the paper's parasitic-torque
experiment on a line, and parameters fitted to its measured thresholds (docs/experiments.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import typer
from rich.markup import escape
from rich.table import Table as RichTable

from .display import units_of_scenario_file
from .tables import Column, print_table, unit_table
from .console import print_json, messages_to, app, console, fail, reported_errors
from .csv_input import csv_table

experiment_app = typer.Typer(help="Run the paper's experiments on a line (docs/experiments.md).", no_args_is_help=True,
                            rich_markup_mode=None)
app.add_typer(experiment_app, name="experiment")


def _quantity_list(text: str, dimension: str, where: str) -> list[float]:
    """'0, 1.745, 2.245 lbf' -> SI (webline.units.to_si_list)."""
    from ..units import to_si_list

    return to_si_list(text, dimension, where)


def _path_value(text: str, where: str, *, bounds: bool = False) -> tuple[str, list[float]]:
    """'idler 9.roughness=1 um:0.3 um:6 um' -> (path, [SI values]) (webline.paths)."""
    from ..paths import parse_assignment
    from ..units import parse_quantity

    try:
        path, parts = parse_assignment(text, bounds=bounds)
    except ValueError as error:
        fail(f"{where}: {error}")
    return path, [float(parse_quantity(part)[0]) for part in parts]


def print_parasitic_sweep(sweep, title: str, units) -> None:
    """The sweep's runs as a table in the input's units (``units``: a DisplayUnits), then each model's thresholds."""
    force, speed = units.label("tension"), units.label("speed")
    shown = lambda value: f"{units.show(value, 'tension'):.3f}"  # noqa: E731
    columns = [
        Column("model", text=True), Column("weight", force, "hanging weight on the cloth"),
        Column("slips", text=True), Column("first slip", "s", "time of the first slip"),
        Column("stops", text=True),
        Column("v steady", speed, "roller surface speed over the last quarter of the hold (quasi-steady)"),
        Column("meter", force, "mean force-meter reading during the hold"),
    ]
    table = unit_table(escape(title), columns)
    for run in sweep.runs:
        table.add_row(run.model, shown(run.weight), "yes" if run.slipped else "no",
                      "" if run.first_slip is None else f"{run.first_slip:.2f}", "yes" if run.stopped else "no",
                      f"{units.show(run.quasi_steady_speed, 'speed'):.1f}", shown(run.meter))
    print_table(console, table, columns)
    for model, events in sweep.thresholds().items():
        parts = []
        for event, bracket in events.items():
            if bracket is None:
                parts.append(f"no {event} in the sweep")
            elif bracket[0] is None:
                parts.append(f"{event} already at {shown(bracket[1])} {force}")
            else:
                parts.append(f"{event} between {shown(bracket[0])} and {shown(bracket[1])} {force}")
        steady = sweep.steady.get(model)
        if steady is not None:
            stop = "" if steady.stop_weight is None else f", stop {shown(steady.stop_weight)} {force}"
            parts.append(f"steady balance: slip {shown(steady.slip_weight)} {force}{stop}")
        console.print(escape(f"{model}: " + "; ".join(parts)))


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
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar and no compile messages."),
) -> None:
    """Sweep hanging weights on a roller through the start-up, for each slip model (paper Figures 9-15)."""
    with reported_errors():
        from ..experiments import parasitic as P
        from ..files.load import load_scenario
        from ..units import to_si

        line, scenario = load_scenario(file)
        if output is not None:
            from ..outputset import check_target, output_set

            check_target(output, overwrite=overwrite)  # refuse now, not after the runs
        weight_list = _quantity_list(weights, "force", "--weights") if weights else None
        model_list = [m.strip() for m in models.split(",") if m.strip()]
        from ..progress import counting_runs  # runs done, on stderr (webline.progress)

        with counting_runs("runs", quiet=quiet):
            sweep = P.parasitic_sweep(
                line, scenario, weights=weight_list, models=model_list, roller=roller, cloth_cof=cloth_cof,
                cloth_wrap=to_si(cloth_wrap, "angle", "--cloth-wrap") if cloth_wrap else None,
                roughness=to_si(roughness, "length", "--roughness") if roughness else None, cof=cof,
                dt=to_si(dt, "time", "--dt") if dt else None)
        say = messages_to(as_json)
        if output is not None:
            with output_set(output, "experiment", name=f"parasitic {roller}", overwrite=overwrite) as staged:
                plots = P.plot_sweep(sweep, staged.staging)
                sweep.to_pandas().to_csv(staged.staging / "parasitic_table.csv", index=False)
                P.write_traces(sweep, staged.staging / "parasitic_traces.csv")
            say.print(f"wrote {escape(str(output))}: {', '.join(p.name for p in plots)}, parasitic_table.csv, parasitic_traces.csv")
        if as_json:
            print_json({"file": str(file), **sweep.to_dict()})
            return
        units = units_of_scenario_file(file, [*(weights or "").split(","), cloth_wrap, roughness, dt])
        print_parasitic_sweep(sweep, f"parasitic torque on {roller}: {file}", units)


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
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar and no compile messages."),
) -> None:
    """Fit parameters of a line to measured slip thresholds or speed traces (docs/experiments.md)."""
    with reported_errors():
        from ..experiments import calibrate as C
        from ..experiments import parasitic as P
        from ..files.load import load_scenario
        from ..units import LBF, to_si, unit_in_name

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
            table = csv_table(trace, [time_column, speed_column])
            named = unit_in_name(speed_column)
            factor = to_si(f"1 {named}", "speed", "--speed-column") if named else 1.0
            settings = {f"{roller}.band_brake.weight": to_si(trace_weight, "force", "--trace-weight")} if trace_weight else {}
            observations.append(C.TraceObservation(roller, table[time_column].to_numpy(), table[speed_column].to_numpy() * factor,
                                                   to_si(trace_sigma, "speed", "--trace-sigma"), settings))
        if not observations:
            fail("give what to fit to: --slip-between, --stop-between and/or --trace")
        from ..progress import counting_runs  # runs done, on stderr (webline.progress)

        with counting_runs("runs", quiet=quiet):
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
            print_json(document)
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
