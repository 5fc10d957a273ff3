"""Small HTML pieces: escaped tables and definition lists.

A leaf module (it imports nothing of webline), so that the core classes' notebook
reprs (``Line._repr_html_``, ``Scenario._repr_html_``, ``Result._repr_html_``) can
use it without loading the report's plotting code.
"""

from __future__ import annotations

import math
from html import escape
from typing import Any, Iterable, Sequence


def number(value: Any, digits: int = 4) -> str:
    """A value as short text: floats to ``digits`` significant figures, None as '-'."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        if math.isnan(value):
            return "-"
        return f"{value:.{digits}g}"
    return str(value)


def cell(value: Any, *, tag: str = "td", css: str | None = None, digits: int = 4) -> str:
    """One table cell; the text escaped (a value already marked up is passed as ``Markup``)."""
    text = value if isinstance(value, Markup) else escape(number(value, digits))
    attribute = f' class="{escape(css)}"' if css else ""
    return f"<{tag}{attribute}>{text}</{tag}>"


class Markup(str):
    """HTML that is inserted as it is (already escaped by its maker)."""


def table(header: Sequence[str] | None, rows: Iterable[Sequence[Any]], *, css: str = "webline-table",
          caption: str | None = None, digits: int = 4) -> str:
    """An HTML table: ``header`` names (None: no header row), ``rows`` of values (or ``(value, css class)`` pairs)."""
    parts = [f'<table class="{escape(css)}">']
    if caption:
        parts.append(f"<caption>{escape(caption)}</caption>")
    if header is not None:
        parts.append("<thead><tr>" + "".join(cell(Markup(escape(h)), tag="th") for h in header) + "</tr></thead>")
    parts.append("<tbody>")
    for row in rows:
        cells = []
        for value in row:
            if isinstance(value, tuple) and len(value) == 2 and isinstance(value[1], str):
                cells.append(cell(value[0], css=value[1], digits=digits))
            else:
                cells.append(cell(value, digits=digits))
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</tbody></table>")
    return "".join(parts)


def pairs(items: Iterable[tuple[str, Any]], *, css: str = "webline-table", caption: str | None = None) -> str:
    """A two-column table of names and values."""
    return table(None, items, css=css, caption=caption)


__all__ = ["Markup", "cell", "escape", "number", "pairs", "table"]
