"""Self-contained HTML reports of runs, audits and sweeps (plotly, its JavaScript embedded).

    webline run examples/ewl/startup.toml -o out/ewl --report   # out/ewl/report.html
    webline audit examples/ewl/line.toml --speed "400 fpm" --report audit.html
    webline sweep-plot out/slip-map --report                     # out/slip-map/report.html

From Python: ``run_report(result, loaded).html()``, or ``write_report(page, path)``.
The report opens without a network: plotly's JavaScript is embedded in the page.
Units follow the input files (:mod:`webline.report.display`).
"""

from __future__ import annotations

from .reports import audit_report, run_report, sweep_report, units_of, write_report

__all__ = ["audit_report", "run_report", "sweep_report", "units_of", "write_report"]
