"""The units a table shows: those the input was written in.

SI inside, the user's units at the boundary: a line file that gives its radii in inches,
its tensions in lbf and its speeds in fpm gets tables in in, lbf and FPM. The units are
read off the files (and the command's options) themselves: every string value
``"<number> <unit>"`` is a vote for its unit, per role (a radius, a span length, a
tension, a speed, a torque, an inertia). A role takes the unit its own fields were
written in (``radius = "1.5 in"``), else the most common unit of its dimension in the
input, else SI. Bare numbers are SI and vote for SI.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

#: Units a table may show, by dimension: (how it is written in a file, lower case) -> label.
_SHOWN = {
    "length": {"m": "m", "mm": "mm", "cm": "cm", "in": "in", "inch": "in", "ft": "ft", "mil": "mil", "um": "um"},
    "force": {"n": "N", "kn": "kN", "lbf": "lbf"},
    "speed": {"m/s": "m/s", "m/min": "m/min", "fpm": "FPM", "ft/min": "FPM", "ft/s": "ft/s"},
    "torque": {"n m": "N m", "n*m": "N m", "nm": "N m", "lbf in": "lbf in", "in lbf": "lbf in", "lbf ft": "lbf ft",
               "ft lbf": "lbf ft"},
    "inertia": {"kg m^2": "kg m^2", "kg*m^2": "kg m^2", "lb ft^2": "lb ft^2", "lb in^2": "lb in^2"},
}
#: SI label of each dimension (bare numbers).
_SI = {"length": "m", "force": "N", "speed": "m/s", "torque": "N m", "inertia": "kg m^2"}
#: How each label is written for :func:`webline.units.to_si` (its factor, exact).
_SPELLING = {"FPM": "fpm", "lb ft^2": "lb*ft^2", "lb in^2": "lb*in^2"}
#: The fields whose units decide a role first, by role; their dimension.
_ROLES = {
    "radius": ("length", ("radius", "core_radius")),
    "length": ("length", ("length",)),
    "tension": ("force", ("tension", "loading_tension", "initial_tension", "exit_tension", "entry_tension",
                          "weight", "static_tension")),
    "speed": ("speed", ("top_speed", "speed")),
    "torque": ("torque", ("coulomb", "breakaway", "torque", "loading_torque")),
    "inertia": ("inertia", ("inertia", "core_inertia")),
    "width": ("length", ("width",)),
    "thickness": ("length", ("thickness",)),
}
def _unit_of(text: str) -> tuple[str, str] | None:
    """``"1.5 in"`` -> ("length", "in"); None for text that is no quantity in a shown unit."""
    from ..units import unit_text

    written = unit_text(text)
    if not written:
        return None
    unit = re.sub(r"\s+", " ", written.lower())
    for dimension, table in _SHOWN.items():
        if unit in table:
            return dimension, table[unit]
    return None


def _votes(document: Any, key: str = "") -> Iterable[tuple[str, str, str]]:
    """(key, dimension, label) for every quantity string in a TOML document; bare numbers vote SI."""
    if isinstance(document, dict):
        for name, value in document.items():
            yield from _votes(value, str(name))
    elif isinstance(document, list):
        for value in document:
            yield from _votes(value, key)
    elif isinstance(document, str):
        found = _unit_of(document)
        if found is not None:
            yield key, *found
    elif isinstance(document, (int, float)) and not isinstance(document, bool):
        for role, (dimension, keys) in _ROLES.items():
            if key in keys:
                yield key, dimension, _SI[dimension]


@dataclass
class DisplayUnits:
    """The unit each role is shown in, with its factor (SI per shown unit)."""

    labels: dict[str, str] = field(default_factory=dict)

    @classmethod
    def of(cls, documents: Iterable[Any] = (), options: Iterable[str | None] = ()) -> "DisplayUnits":
        """The units of the given TOML documents and option strings (``"400 fpm"``)."""
        by_key: dict[str, Counter] = {}
        by_dimension: dict[str, Counter] = {}
        for document in documents:
            for key, dimension, label in _votes(document):
                by_key.setdefault(key, Counter())[(dimension, label)] += 1
                by_dimension.setdefault(dimension, Counter())[label] += 1
        for text in options:
            found = _unit_of(text) if isinstance(text, str) else None
            if found is not None:
                by_dimension.setdefault(found[0], Counter())[found[1]] += 10  # the user's own choice now
        labels = {}
        for role, (dimension, keys) in _ROLES.items():
            own = Counter()
            for key in keys:
                for (dim, label), count in by_key.get(key, Counter()).items():
                    if dim == dimension:
                        own[label] += count
            if role == "speed" and dimension in by_dimension:
                own = by_dimension[dimension]  # speeds: the options given now outweigh the files
            chosen = own or by_dimension.get(dimension) or Counter({_SI[dimension]: 1})
            labels[role] = chosen.most_common(1)[0][0]
        return cls(labels)

    @classmethod
    def of_files(cls, paths: Iterable[str | Path], options: Iterable[str | None] = ()) -> "DisplayUnits":
        """The units of the TOML files at ``paths`` (unreadable ones are skipped: they were read before)."""
        import tomllib

        documents = []
        for path in paths:
            try:
                documents.append(tomllib.loads(Path(path).read_text(encoding="utf-8")))
            except (OSError, ValueError):
                continue
        return cls.of(documents, options)

    def label(self, role: str) -> str:
        """The unit label of ``role`` (``"lbf"``), SI when the role is unknown."""
        return self.labels.get(role) or _SI[_ROLES[role][0]]

    def factor(self, role: str) -> float:
        """SI per shown unit of ``role``: divide an SI value by it to show it."""
        from ..units import to_si

        label = self.label(role)
        return to_si(f"1 {_SPELLING.get(label, label)}", _ROLES[role][0])

    def show(self, value: float | None, role: str) -> float | None:
        """``value`` [SI] in the shown unit of ``role``."""
        return None if value is None else value / self.factor(role)


def units_of_input(loaded, options: Iterable[str | None] = ()) -> DisplayUnits:
    """The display units of a loaded line or scenario file (and its line file)."""
    files = [loaded.file]
    line = getattr(loaded, "line", None)
    if line is not None and hasattr(line, "file"):
        files.append(line.file)
    return DisplayUnits.of_files(dict.fromkeys(files), options)


def units_of_scenario_file(path: str | Path, options: Iterable[str | None] = ()) -> DisplayUnits:
    """The display units of a scenario file and the line file it names (``line = "line.toml"``)."""
    import tomllib

    files = [Path(path)]
    try:
        named = tomllib.loads(files[0].read_text(encoding="utf-8")).get("line")
    except (OSError, ValueError):
        named = None
    if isinstance(named, str):
        files.append(files[0].parent / named)
    return DisplayUnits.of_files(files, options)


__all__ = ["DisplayUnits", "units_of_input", "units_of_scenario_file"]
