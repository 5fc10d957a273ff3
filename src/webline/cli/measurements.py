"""``webline spindown`` and ``webline cof``: bearing friction and web-roller friction
fitted to measured data (docs/experiments.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.markup import escape
from rich.table import Table as RichTable

from .console import print_json, messages_to, app, console, fail, reported_errors
from .csv_input import csv_header, csv_table, two_column_defaults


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
        from ..experiments import fit_spindown_table, plot_spindown
        from ..units import to_si

        radius_si = to_si(radius, "length", "--radius") if radius is not None else None
        inertia_si = to_si(inertia, "inertia", "--inertia") if inertia is not None else None
        if time_column is None or not speed_column:
            time_column, speed = two_column_defaults(data, time_column, speed_column, "--time-column", "--speed-column")
            speed_column = [speed]
        table = csv_table(data, [time_column, *speed_column])
        result = fit_spindown_table(
            table, time_column=time_column, speed_column=speed_column if len(speed_column) > 1 else speed_column[0],
            time_unit=time_unit, speed_unit=speed_unit, run_column=run_column, radius=radius_si, radius_unit="m",
            inertia=inertia_si, stop_threshold=stop_threshold, criterion=criterion)
        if as_json:
            print_json({"file": str(data), **result.to_dict()})
        else:
            _print_spindown(result, data)
        if plot is not None:
            from ..outputset import atomic_file

            with atomic_file(plot) as staged:
                plot_spindown(result, staged)
            messages_to(as_json).print(f"wrote {escape(str(plot))}")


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
        from ..experiments import capstan_friction_table
        from ..units import DEG, to_si, unit_in_name

        if (wrap_column is None) == (wrap is None):
            fail("give the wrap angle: --wrap-column COLUMN or --wrap '180 deg' (exactly one of them)")
        unit = "rad"
        wrap_si = None
        if wrap is not None:
            if wrap_unit is not None:
                fail("--wrap-unit is for --wrap-column; write the unit in --wrap, e.g. '180 deg'")
            wrap_si = to_si(wrap, "angle", "--wrap")
        else:
            unit = wrap_unit or unit_in_name(wrap_column) or "rad"
        if (tight_column is None) != (slack_column is None):
            fail("give both --tight-column and --slack-column, or neither (a file with two tension columns)")
        if tight_column is None:
            tight_column, slack_column = _tight_and_slack(data, wrap_column)
        table = csv_table(data, [tight_column, slack_column] + ([wrap_column] if wrap_column else []))
        result = capstan_friction_table(table, tight_column=tight_column, slack_column=slack_column,
                                        wrap_column=wrap_column, wrap=wrap_si, wrap_unit=unit)
        if as_json:
            print_json({"file": str(data), **result.to_dict()})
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
    tensions = [c for c in csv_header(path) if c != wrap_column]
    if len(tensions) != 2:
        fail(f"{path}: has {len(tensions)} tension columns ({', '.join(repr(c) for c in tensions)}); "
             "name them with --tight-column and --slack-column")
    table = csv_table(path, tensions)
    first, second = table[tensions[0]], table[tensions[1]]
    if (first > second).all():
        return tensions[0], tensions[1]
    if (second > first).all():
        return tensions[1], tensions[0]
    fail(f"{path}: neither of {tensions[0]!r} and {tensions[1]!r} is the larger in every row, so the tight "
         "side is not clear; name it with --tight-column and --slack-column")

