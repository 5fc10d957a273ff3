"""``webline fmu``: export a line and scenario as an FMI 2.0 co-simulation FMU."""

from __future__ import annotations

from pathlib import Path

import typer


def fmu_command(
    files: list[Path] = typer.Argument(..., help="SCENARIO, or LINE SCENARIO (TOML files)."),
    output: Path = typer.Option(..., "-o", "--output", help="The FMU file to write, e.g. line.fmu."),
) -> None:
    """Build an FMI 2.0 co-simulation FMU of the line run as the scenario (docs/fmu.md); it needs webline installed where it runs."""
    from .console import console, reported_errors

    with reported_errors():
        from .linear import read_line_and_scenario
        from ..fmu import variables
        from ..fmu.build import build_fmu

        line, scenario = read_line_and_scenario(files)
        path = build_fmu(line, scenario, output)
        n_in, n_out = len(variables.inputs(line, scenario)), len(variables.outputs(line, scenario))
        n_par = len(variables.parameters(line, scenario)) + 1
        console.print(f"wrote {path}: FMI 2.0 co-simulation, {n_in} inputs, {n_out} outputs, {n_par} parameters")


def register(app: typer.Typer) -> None:
    """Add ``webline fmu`` to the command line."""
    app.command("fmu")(fmu_command)
