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

One module per command group, each registering its commands on the shared app of
:mod:`webline.cli.console` (which also holds the console and the error reports): a new
command is a new module imported below. Each command imports what it needs when it
runs, so ``webline --help`` loads none of the engine.
"""

from __future__ import annotations

from ..cache import numba_cache_dir, use_numba_cache  # the one cache (webline.cache)
from .console import app, fail, reported_errors

# the command groups, in the order of ``webline --help``
from .line import check, draw, line_report, run  # noqa: E402  check, run, draw
from .audit import audit_command  # noqa: E402  audit
from .measurements import cof, spindown  # noqa: E402  spindown, cof
from .sweep import sweep_command, sweep_plot_command  # noqa: E402  sweep, sweep-plot
from .experiments import calibrate_command, parasitic_command  # noqa: E402  experiment parasitic, calibrate
from .linear import register as _register_linearize  # noqa: E402  linearize (webline.linear)
from .fmu import register as _register_fmu  # noqa: E402  fmu (webline.fmu)

_register_linearize(app)
_register_fmu(app)


def main() -> None:  # pragma: no cover - console entry point alias
    """Run the command line (same as ``webline``)."""
    app()


__all__ = ["app", "audit_command", "calibrate_command", "check", "cof", "draw", "fail", "line_report", "main",
           "numba_cache_dir", "parasitic_command", "reported_errors", "run", "spindown", "sweep_command",
           "sweep_plot_command", "use_numba_cache"]
