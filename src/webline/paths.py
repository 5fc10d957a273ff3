"""Parameter paths: a field of a line named as text, ``"idler 9.band_brake.cof"``.

A path is an element's name (or ``web``) and then field names joined by dots; an
element's name may itself contain dots (the longest name that prefixes the path wins).
Sweeps (:mod:`webline.sweep.spec`), calibration (:mod:`webline.experiments.calibrate`)
and the command line (``--fit``, ``--set``, ``--predict``) read paths here, so a path
means the same thing everywhere: :func:`get_parameter`, :func:`set_parameter` and
:func:`apply` read and set a line's fields by path.
"""

from __future__ import annotations

import dataclasses
import difflib
from typing import Any, Iterable, Mapping

from .errors import LineDefinitionError
from .line import Line


def path_owner(path: str, names: Iterable[str]) -> str | None:
    """The element name that ``path`` starts with (``"idler 9"`` of ``"idler 9.wrap"``), the
    longest one when several do; None when none does."""
    return next((n for n in sorted(names, key=len, reverse=True) if path.startswith(n + ".")), None)


def split_path(path: str, names: Iterable[str]) -> tuple[str, tuple[str, ...]]:
    """``"idler 9.band_brake.cof"`` -> ``("idler 9", ("band_brake", "cof"))``.

    The owner is the longest element name in ``names`` that prefixes the path, else
    what comes before the first dot (``"web"``, or an unknown name the caller reports).
    """
    owner = path_owner(path, names)
    if owner is None:
        head, *fields = path.split(".")
        return head, tuple(fields)
    rest = path[len(owner) + 1:]
    return owner, tuple(rest.split(".")) if rest else ()


def replace_field(obj: Any, fields: tuple[str, ...] | list[str], value: Any, path: str) -> Any:
    """A copy of the dataclass ``obj`` with the field at ``fields`` set to ``value``
    (``dataclasses.replace`` at each level: each object checks itself).

    Raises LineDefinitionError naming ``path`` for a field the object does not have (with
    the closest field name) or a part that is not set (``band_brake`` of a roller without one).
    """
    name = fields[0]
    if not dataclasses.is_dataclass(obj) or name not in {f.name for f in dataclasses.fields(obj)}:
        known = sorted(f.name for f in dataclasses.fields(obj)) if dataclasses.is_dataclass(obj) else []
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise LineDefinitionError(path, name, f"is not a field of {type(obj).__name__}{hint}; fields: {known}")
    if len(fields) == 1:
        return dataclasses.replace(obj, **{name: value})
    child = getattr(obj, name)
    if child is None:
        raise LineDefinitionError(path, name, f"is not set on this element: add it first (e.g. a {name})")
    return dataclasses.replace(obj, **{name: replace_field(child, fields[1:], value, path)})


def get_field(obj: Any, fields: tuple[str, ...] | list[str], path: str) -> Any:
    """The value at ``fields`` inside ``obj``; LineDefinitionError naming ``path`` if a part is unset."""
    for name in fields:
        obj = getattr(obj, name, None)
        if obj is None:
            raise LineDefinitionError(path, name, "is not set on this element")
    return obj


def parse_assignment(text: str, *, bounds: bool = False) -> tuple[str, list[str]]:
    """``"idler 9.roughness=1 um:0.3 um:6 um"`` -> ``("idler 9.roughness", ["1 um", "0.3 um", "6 um"])``.

    ``PATH=VALUE``, or with ``bounds`` ``PATH=INITIAL:LOWER:UPPER``; the values as text
    (the caller gives them their units). Raises ValueError saying what is expected.
    """
    path, sep, rest = text.partition("=")
    if not sep or not path.strip() or "." not in path:
        raise ValueError(f"write PATH=VALUE{':LOWER:UPPER' if bounds else ''}, e.g. 'idler 9.band_brake.cof=0.4"
                         f"{':0.05:1.5' if bounds else ''}', got {text!r}")
    parts = rest.split(":")
    if len(parts) != (3 if bounds else 1):
        raise ValueError(f"{'give start, lower and upper values, INITIAL:LOWER:UPPER' if bounds else 'give one value'}, "
                         f"got {text!r}")
    return path.strip(), [part.strip() for part in parts]


# -- a line's parameters by path ----------------------------------------------------------------

def get_parameter(line: Line, path: str) -> float:
    """The value at ``path`` (``"idler 9.band_brake.cof"``) in ``line``."""
    head, attrs = split_path(path, (e.name for e in line.elements))
    obj = line.web if head == "web" else line.element(head)
    if not attrs:
        raise LineDefinitionError(path, "path", "must name a field after the element: 'idler 9.wrap'")
    return float(get_field(obj, attrs, path))


def set_parameter(line: Line, path: str, value: float) -> Line:
    """A copy of ``line`` with the field at ``path`` set to ``value`` (SI).

    ``path`` is an element name (or ``web``) and field names joined by dots:
    ``"idler 9.wrap"``, ``"idler 9.band_brake.cof"``, ``"idler 2.bearing.coulomb"``.
    """
    head, attrs = split_path(path, (e.name for e in line.elements))
    if not attrs:
        raise LineDefinitionError(path, "path", "must name a field after the element: 'idler 9.wrap'")
    if head == "web":
        return Line(web=replace_field(line.web, attrs, value, path), elements=line.elements, name=line.name)
    element = line.element(head)
    new = replace_field(element, attrs, value, path)
    return Line(web=line.web, elements=[new if e is element else e for e in line.elements], name=line.name)


def apply(line: Line, values: Mapping[str, float]) -> Line:
    """``line`` with every ``path -> value`` of ``values`` set."""
    for path, value in values.items():
        line = set_parameter(line, path, value)
    return line


__all__ = ["apply", "get_field", "get_parameter", "parse_assignment", "path_owner", "replace_field", "set_parameter",
           "split_path"]
