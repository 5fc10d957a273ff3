"""A run's inputs as the report shows them: every value of the line and scenario files
with its source, and the files themselves.

A value's source is what the file says of it: its ``sources`` table entry
(docs/file-formats.md, "Provenance") or, as the shipped examples write it, the
trailing comment on its line (``radius = "1.5 in"  # paper: 3 inch idlers``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .html import Markup, escape, table

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r'^\s*((?:"[^"]*"|[A-Za-z0-9_\-]+)(?:\s*\.\s*(?:"[^"]*"|[A-Za-z0-9_\-]+))*)\s*=\s*(.*)$')
_NAME = re.compile(r'^\s*name\s*=\s*"([^"]*)"')


@dataclass(frozen=True)
class Entry:
    """One value of an input file: where (table), the key, the value as written, its source."""

    table: str
    key: str
    value: str
    source: str


def _split_comment(text: str) -> tuple[str, str]:
    """``'"1.5 in"  # paper: x'`` -> ('"1.5 in"', 'paper: x'): the first '#' outside quotes."""
    quote = None
    for index, char in enumerate(text):
        if quote:
            if char == "\\" and quote == '"':
                continue
            if char == quote:
                quote = None
        elif char in "\"'":
            quote = char
        elif char == "#":
            return text[:index].rstrip(), text[index + 1:].strip()
    return text.rstrip(), ""


def file_entries(path: str | Path, sources: dict[str, str] | None = None) -> list[Entry]:
    """The one-line ``key = value`` entries of a TOML file, with their sources.

    Multi-line values are listed by their first line. ``sources`` (field path -> text,
    as :class:`webline.files.LoadedLine` keeps them) fills in a source where the line
    has no comment.
    """
    sources = sources or {}
    entries: list[Entry] = []
    where, counts, arrays = "", {}, {}
    for raw in Path(path).read_text().splitlines():
        if not raw.strip() or raw.lstrip().startswith("#"):
            continue
        header = _HEADER.match(raw)
        if header:
            name = header.group(2)
            if header.group(1) == "[[":
                counts[name] = counts.get(name, 0) + 1
                where = f"{name}[{counts[name]}]"
                arrays[name] = where
            else:  # [element.motor] belongs to the last [[element]]
                parent, _, rest = name.partition(".")
                where = f"{arrays[parent]}.{rest}" if rest and parent in arrays else name
            continue
        key = _KEY.match(raw)
        if not key:
            continue
        name = _NAME.match(raw)
        if name and where.endswith("]"):  # the element's name labels it and its sub-tables
            array = where.split("[")[0]
            where = arrays[array] = f"{where} '{name.group(1)}'"
        value, comment = _split_comment(key.group(2))
        keys = [".".join(p for p in (w, key.group(1)) if p) for w in (where, re.sub(r" '[^']*'", "", where))]
        given = next((sources[k] for k in keys if k in sources), "")
        entries.append(Entry(where or "(top level)", key.group(1), value, comment or given))
    return entries


def _source_css(source: str) -> str:
    word = source.split(":", 1)[0].strip().lower()
    return {"paper": "src-paper", "datasheet": "src-datasheet", "computed": "src-computed",
            "assumed": "src-assumed"}.get(word, "")


def inputs_section(loaded) -> str:
    """HTML of the inputs of a loaded scenario (or line): per file a table of values and sources, and the file."""
    from ..files.load import LoadedScenario

    files = []
    if isinstance(loaded, LoadedScenario):
        files.append(("scenario", loaded.file, loaded.sources))
        files.append(("line", loaded.line.file, loaded.line.sources))
    else:
        files.append(("line", loaded.file, loaded.sources))
    parts = []
    for role, file, sources in files:
        path = Path(file)
        try:
            entries = file_entries(path, sources)
            text = path.read_text()
        except OSError as error:
            parts.append(f"<p>{escape(role)} file {escape(str(file))}: not readable ({escape(str(error))})</p>")
            continue
        given = sum(1 for e in entries if e.source)
        parts.append(f"<h3>{escape(role.capitalize())} file: <code>{escape(str(file))}</code></h3>"
                     f"<p>{len(entries)} values, {given} with a stated source.</p>")
        parts.append("<details><summary>every value and its source</summary>" + table(
            ("table", "field", "value", "source"),
            [(e.table, e.key, Markup(f"<code>{escape(e.value)}</code>"), (e.source or "-", _source_css(e.source)))
             for e in entries], css="webline-table inputs") + "</details>")
        parts.append(f"<details><summary>the file as written</summary><pre>{escape(text)}</pre></details>")
    return "".join(parts)


__all__ = ["Entry", "file_entries", "inputs_section"]
