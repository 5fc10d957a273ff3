"""Measured data read by the experiment commands: CSV tables with numeric columns, one clear
error line for a missing, empty or unreadable file."""

from __future__ import annotations

from pathlib import Path

from .console import fail


def csv_header(path: Path) -> list[str]:
    """The column names of a CSV file (its first row), with the file errors of csv_table."""
    return list(csv_table(path, [], rows=0).columns)


def two_column_defaults(path: Path, first: str | None, second: list[str] | None, first_flag: str,
                         second_flag: str) -> tuple[str, str]:
    """The columns of a two-column file, for the flags not given; any other file needs the flags."""
    header = csv_header(path)
    if len(header) != 2:
        fail(f"{path}: has {len(header)} columns ({', '.join(repr(c) for c in header)}); "
             f"name them with {first_flag} and {second_flag} (only a two-column file is read without them)")
    return first or header[0], second[0] if second else header[1]


def csv_table(path: Path, numeric_columns: list[str], rows: int | None = None):
    """A CSV table, its named columns checked numeric (one clear error otherwise)."""
    import pandas as pd

    if not path.exists():
        fail(f"{path}: no such file")
    if path.is_dir():
        fail(f"{path}: is a folder, not a CSV file")
    try:
        table = pd.read_csv(path, nrows=rows)
    except pd.errors.EmptyDataError:
        fail(f"{path}: the file is empty; expected a CSV table with a header row")
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as error:
        fail(f"{path}: not a readable CSV table ({str(error).strip().splitlines()[0]})")
    for column in numeric_columns:
        if column not in table.columns:
            continue  # the analysis reports a missing column with suggestions
        values = pd.to_numeric(table[column], errors="coerce")
        bad = values.isna() & table[column].notna()
        if bad.any():
            row = int(bad.to_numpy().argmax())
            fail(f"{path}: column {column!r}, row {row + 1}: {table[column].iloc[row]!r} is not a number")
        table[column] = values
    return table
