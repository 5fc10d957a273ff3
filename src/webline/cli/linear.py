"""``webline linearize``: poles, natural frequencies and damping, and Bode diagrams."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import numpy as np
import typer


def read_line_and_scenario(files: list[Path]):
    """(line, scenario) from ``SCENARIO`` or ``LINE SCENARIO`` (the line file then
    replaces the one the scenario names)."""
    from ..files.load import load_line, load_scenario

    if len(files) not in (1, 2):
        _fail("give SCENARIO, or LINE SCENARIO (TOML files)")
    line, scenario = load_scenario(files[-1])
    if len(files) == 2:
        line = load_line(files[0])
    return line, scenario


def modes(system) -> list[dict]:
    """Each pole with its natural frequency [rad/s] and damping ratio, slowest first; a
    complex pair once (positive imaginary part)."""
    poles = np.linalg.eigvals(system.A)
    rows = []
    for pole in sorted(poles, key=lambda p: (abs(p), p.imag)):
        if pole.imag < 0.0:
            continue
        magnitude = abs(pole)
        rows.append({"pole": complex(pole), "natural frequency [rad/s]": magnitude,
                     "natural frequency [Hz]": magnitude / (2.0 * math.pi),
                     "damping ratio": -pole.real / magnitude if magnitude > 0 else math.nan})
    return rows


def _fail(message: str) -> None:
    from .console import fail

    fail(message)


def _pair(text: str, system) -> tuple[str, str]:
    from ..files.errors import suggest

    if ":" not in text:
        _fail(f"--bode {text!r}: write INPUT:OUTPUT, e.g. 'speed command lead 10:tension span 8'")
    source, target = (part.strip() for part in text.split(":", 1))
    for name, names, what in ((source, system.input_labels, "input"), (target, system.output_labels, "output")):
        if name not in names:
            _fail(f"--bode {text!r}: no {what} {name!r}{suggest(name, names)}; "
                                     f"the {what}s are: {', '.join(names)}")
    return source, target


def bode_figure(system, pairs: list[tuple[str, str]], path: Path, title: str = "") -> None:
    """Bode diagrams (gain in SI units per SI unit, phase in degrees) of the pairs, one PNG."""
    import control
    import matplotlib.pyplot as plt

    poles = np.abs(np.linalg.eigvals(system.A))
    poles = poles[poles > 0]
    low = 0.1 * float(poles.min()) if poles.size else 0.1
    high = 10.0 * float(poles.max()) if poles.size else 1e3
    omega = np.logspace(math.log10(low), math.log10(high), 800)
    fig, (gain_axis, phase_axis) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for source, target in pairs:
        response = control.frequency_response(system[target, source], omega)
        gain = np.abs(response.complex).ravel()
        phase = np.degrees(np.unwrap(np.angle(response.complex).ravel()))
        gain_axis.loglog(omega / (2 * math.pi), gain, label=f"{source} -> {target}")
        phase_axis.semilogx(omega / (2 * math.pi), phase)
    gain_axis.set_ylabel("gain [SI output / SI input]")
    gain_axis.legend(fontsize="small")
    gain_axis.grid(True, which="both", alpha=0.3)
    phase_axis.set_ylabel("phase [deg]")
    phase_axis.set_xlabel("frequency [Hz]")
    phase_axis.grid(True, which="both", alpha=0.3)
    fig.suptitle(title or system.name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def linearize_command(
    files: list[Path] = typer.Argument(..., help="SCENARIO, or LINE SCENARIO (TOML files)."),
    at: Optional[str] = typer.Option(None, "--at", help="Line speed of the operating point, e.g. '400 fpm' (default: the profile's top speed)."),
    bode: Optional[list[str]] = typer.Option(None, "--bode", help="INPUT:OUTPUT pair to plot, e.g. 'speed command lead 10:tension span 8' (repeatable)."),
    output: Path = typer.Option(Path("bode.png"), "-o", "--output", help="PNG file for the Bode diagrams."),
) -> None:
    """Linearise the line about its steady state at a line speed: poles, natural frequencies, damping, Bode plots (docs/linear-models.md)."""
    from .console import console, reported_errors

    with reported_errors():
        from rich.table import Table

        from ..units import to_si
        from ..linear.model import linearize

        line, scenario = read_line_and_scenario(files)
        speed = to_si(at, "speed", "--at") if at is not None else None
        system = linearize(line, scenario, speed)
        pairs = [_pair(text, system) for text in bode or []]
        fpm = 0.3048 / 60.0  # m/s per ft/min: the title in the user's unit
        at_speed = scenario.profile.top_speed if speed is None else speed
        table = Table(title=f"{len(system.state_labels)} states at {at_speed / fpm:.6g} fpm ({at_speed:.6g} m/s)")
        for column in ("pole [1/s]", "natural frequency [rad/s]", "[Hz]", "damping ratio"):
            table.add_column(column, justify="right")
        for row in modes(system):
            pole = row["pole"]
            table.add_row(f"{pole.real:.6g}" + (f" ± {pole.imag:.6g}j" if pole.imag > 0 else ""),
                          f"{row['natural frequency [rad/s]']:.6g}", f"{row['natural frequency [Hz]']:.6g}",
                          f"{row['damping ratio']:.4g}")
        console.print(table)
        console.print("inputs: " + ", ".join(system.input_labels))
        console.print("outputs: " + ", ".join(system.output_labels))
        if pairs:
            output.parent.mkdir(parents=True, exist_ok=True)
            bode_figure(system, pairs, output, f"{line.name}: linear model at {at_speed / fpm:.6g} fpm")
            console.print(f"Bode diagrams: {output}")


def register(app: typer.Typer) -> None:
    """Add ``webline linearize`` to the command line."""
    app.command("linearize")(linearize_command)
