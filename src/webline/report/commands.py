"""What the ``--report`` options of ``webline run``, ``webline audit`` and ``webline sweep-plot`` do.

The command line (:mod:`webline.cli.line`, :mod:`webline.cli.audit`, :mod:`webline.cli.sweep`) keeps one hook line
each; the work is here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

#: The report's file name in a run's output set and in a sweep folder.
REPORT_FILE = "report.html"


def run_report_files(loaded) -> Callable:
    """For :func:`webline.outputs.write_outputs` ``extra``: writes ``report.html`` into the set being staged."""

    def write(result, staging: Path) -> dict[str, Path]:
        from .reports import run_report

        path = Path(staging) / REPORT_FILE
        path.write_text(run_report(result, loaded).html(), encoding="utf-8")
        return {"report": path}

    return write


def audit_report_file(result, loaded, path: Path) -> Path:
    """``webline audit --report FILE``: the audit's report, written whole or not at all."""
    from .reports import audit_report, write_report

    return write_report(audit_report(result, loaded), path)


def sweep_report_file(folder: Path, frame, manifest: dict, *, figure=None, x=None, y=None, reduce="max") -> Path:
    """``webline sweep-plot --report``: FOLDER/report.html."""
    from .reports import sweep_report, write_report

    return write_report(sweep_report(frame, manifest, figure=figure, x=x, y=y, reduce=reduce),
                        Path(folder) / REPORT_FILE)


__all__ = ["REPORT_FILE", "audit_report_file", "run_report_files", "sweep_report_file"]
