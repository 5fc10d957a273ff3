"""Terminal tables with a unit in every header, readable at 80 columns.

A header is a short name and, on its own line, its unit, ``t in`` over ``[lbf]``; rich
wraps a name at its spaces, and no column is narrower than the longest word of its name or
its unit, so a header is wrapped, never cut to ``capa...``. A short name that does not explain itself has a meaning, printed
as a legend under the table.
"""

from __future__ import annotations

from dataclasses import dataclass

from rich.console import Console
from rich.markup import escape
from rich.table import Table as RichTable


@dataclass(frozen=True)
class Column:
    """One column: its short name, its unit (None for text, ``"-"`` for a pure number) and
    what the name means when it does not say so itself."""

    name: str
    unit: str | None = None
    meaning: str | None = None
    text: bool = False  # a text column: left-aligned, kept on one line

    @property
    def header(self) -> str:
        """The name, and the unit on a line of its own (a unit is never split: ``[N m]``)."""
        return self.name if self.unit is None else f"{self.name}\n[{self.unit}]"


def unit_table(title: str, columns: list[Column]) -> RichTable:
    """An empty table of ``columns`` (add rows with ``add_row``); ``title`` is rich markup."""
    table = RichTable(title=title, title_justify="left")
    for column in columns:
        widest = max([len(word) for word in column.name.split()] + [len(column.unit or "") + 2])
        table.add_column(escape(column.header), justify="left" if column.text else "right", min_width=widest,
                         no_wrap=column.text, overflow="fold")
    return table


def legend(columns: list[Column]) -> str | None:
    """``"cap: traction capacity ...; SF: ..."`` for the columns with a meaning; None without any."""
    parts = [f"{column.name}: {column.meaning}" for column in columns if column.meaning]
    return "; ".join(parts) if parts else None


def print_table(console: Console, table: RichTable, columns: list[Column]) -> None:
    """The table, then its legend (wrapped to the terminal by the console)."""
    console.print(table)
    text = legend(columns)
    if text:
        console.print(escape(text), style="dim", soft_wrap=False)


__all__ = ["Column", "legend", "print_table", "unit_table"]
