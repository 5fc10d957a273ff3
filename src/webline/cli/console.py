"""What every ``webline`` command shares: the app its commands register on, the console,
and the one-line error and warning reports (never a traceback)."""

from __future__ import annotations

import json
import math
import os
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import typer
from rich.console import Console
from rich.markup import escape

from ..errors import WeblineError, WeblineWarning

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

    from .. import signals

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


def read_input(file: Path, duration: float | None = None):
    from ..files.load import read_any

    return read_any(file, duration=duration)



def fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)



def json_ready(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_ready(v) for v in value]
    return value


def messages_to(as_json: bool) -> Console:
    """Where messages go: stdout, or stderr when stdout carries the JSON."""
    return errors if as_json else console


def print_json(document: Any) -> None:
    typer.echo(json.dumps(json_ready(document), indent=2, allow_nan=False))



__all__ = ["app", "console", "errors", "fail", "reported_errors"]
