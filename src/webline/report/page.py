"""One self-contained HTML page: sections of text, tables and plotly figures, with
plotly's JavaScript embedded once in the page (no network needed to open it)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from .html import escape

_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 0 auto; max-width: 1200px;
       padding: 0 1.2em 3em; color: #222; }
header { border-bottom: 2px solid #1f77b4; margin-bottom: 1em; }
nav a { margin-right: 1em; }
h2 { margin-top: 1.6em; border-bottom: 1px solid #ddd; }
.figure { margin: 0.6em 0 1.4em; }
.note { color: #555; font-size: 0.9em; margin: 0.2em 0 0.8em; }
table.webline-table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.88em; }
table.webline-table caption { text-align: left; font-weight: 600; padding: 0.3em 0; }
table.webline-table th, table.webline-table td { border: 1px solid #ddd; padding: 0.2em 0.5em; text-align: right; }
table.webline-table th { background: #f3f6fa; }
table.webline-table td:first-child, table.inputs td { text-align: left; }
td.sf-slips { background: #f8c9c9; color: #8b0000; font-weight: 600; }
td.sf-thin { background: #fde7b0; color: #7a4d00; }
td.sf-ok { background: #cdebd3; color: #14532d; }
td.src-paper { color: #14532d; } td.src-assumed { color: #7a4d00; } td.src-datasheet { color: #1e3a8a; }
td.src-computed { color: #4b5563; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
"""

#: plotly's options for every figure: no logo; a PNG export at twice the size.
FIGURE_CONFIG = {"displaylogo": False, "responsive": True,
                 "toImageButtonOptions": {"format": "png", "scale": 2}}


@dataclass
class Page:
    """A report being assembled: ``add_*`` in reading order, then :meth:`html`."""

    title: str
    subtitle: str = ""
    _sections: list[tuple[str, str, list[str]]] = field(default_factory=list)
    figures: dict[str, object] = field(default_factory=dict)  # the plotly figures by id, as drawn

    def section(self, key: str, heading: str) -> None:
        """Start a section (an entry of the page's contents)."""
        self._sections.append((key, heading, []))

    def add_html(self, html: str) -> None:
        self._sections[-1][2].append(html)

    def add_note(self, text: str) -> None:
        if text:
            self.add_html(f'<p class="note">{escape(text)}</p>')

    def add_figure(self, key: str, figure, note: str = "") -> None:
        """A plotly figure, its data embedded; its div has id ``fig-<key>``."""
        div = figure.to_html(full_html=False, include_plotlyjs=False, div_id=f"fig-{key}", config=FIGURE_CONFIG)
        self.figures[key] = figure
        self.add_html(f'<div class="figure" data-figure="{escape(key)}">{div}</div>')
        self.add_note(note)

    def html(self) -> str:
        from plotly.offline import get_plotlyjs

        from .. import __version__

        contents = " ".join(f'<a href="#{escape(key)}">{escape(heading)}</a>' for key, heading, _ in self._sections)
        body = "".join(f'<section id="{escape(key)}"><h2>{escape(heading)}</h2>{"".join(parts)}</section>'
                       for key, heading, parts in self._sections)
        made = time.strftime("%Y-%m-%d %H:%M:%S %z")
        return (
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{escape(self.title)}</title><style>{_STYLE}</style>"
            f"<script type=\"text/javascript\">{get_plotlyjs()}</script></head><body>"
            f"<header><h1>{escape(self.title)}</h1><p>{escape(self.subtitle)}</p>"
            f"<p class=\"note\">webline {escape(__version__)}, {escape(made)}. Drag to zoom, double-click to reset, "
            f"click a legend entry to hide its trace.</p><nav>{contents}</nav></header>{body}</body></html>\n")


__all__ = ["FIGURE_CONFIG", "Page"]
