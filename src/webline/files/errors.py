"""Errors in line and scenario files, said in the file's own terms.

Every problem names the file, the field path as the user wrote it
(``element[3] 'idler 3'.bearing.coulomb``, ``control."lead 10".kp``,
``profile.points[2]``; arrays count from 1), the value given and what is expected.
pydantic's validation errors and the core's :class:`~webline.errors.LineDefinitionError`
are both turned into this form.
"""

from __future__ import annotations

import difflib
import types
import typing
from pathlib import Path
from typing import Any, Sequence

from pydantic import BaseModel, ValidationError

from ..errors import WeblineError
from ..units import UnitError, describe
from .schema import Dim


class FileFormatError(WeblineError, ValueError):
    """A line or scenario file is malformed or inconsistent.

    Parameters
    ----------
    file : str or Path
        The file at fault.
    problems : sequence of (path, message)
        Field paths (empty for the whole file) and what is wrong there.
    """

    def __init__(self, file: str | Path | None, problems: Sequence[tuple[str, str]]):
        self.file = str(file) if file is not None else "<input>"
        self.problems = list(problems)
        lines = [f"{path}: {message}" if path else message for path, message in self.problems]
        if len(lines) == 1:
            text = f"{self.file}: {lines[0]}"
        else:
            text = f"{self.file}: {len(lines)} problems:\n" + "\n".join(f"  - {line}" for line in lines)
        super().__init__(text)


def suggest(name: str, candidates: Sequence[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest candidate, or ``""``."""
    close = difflib.get_close_matches(name, list(candidates), n=2, cutoff=0.6)
    if not close:
        return ""
    return "; did you mean " + " or ".join(repr(c) for c in close) + "?"


def join_path(prefix: str, loc: Sequence[Any]) -> str:
    """A field path from a prefix and a pydantic location (integers count from 1).

    Names that are not identifiers (element names such as ``lead 10``) are quoted,
    as TOML writes them: ``control."lead 10".kp``.
    """
    path = prefix
    for part in loc:
        if isinstance(part, int):
            path += f"[{part + 1}]"
        elif " " in str(part) or not str(part).isidentifier():
            path += f'."{part}"' if path else f'"{part}"'
        else:
            path += f".{part}" if path else str(part)
    return path


def _unwrap(annotation: Any) -> list[Any]:
    """The member types of an annotation (Optional / Union / Annotated peeled off)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(annotation):
            out += _unwrap(arg)
        return out
    return [annotation]


def model_at(model: type[BaseModel], loc: Sequence[Any]) -> type[BaseModel] | None:
    """The model class that holds the field at ``loc`` (None if it is not a model)."""
    current: Any = model
    for part in loc:
        if isinstance(part, int) or not (isinstance(current, type) and issubclass(current, BaseModel)):
            return None
        info = current.model_fields.get(part)
        if info is None:
            return None
        models = [t for t in _unwrap(info.annotation) if isinstance(t, type) and issubclass(t, BaseModel)]
        current = models[0] if models else None
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def field_dimension(model: type[BaseModel], loc: Sequence[Any]) -> str | None:
    """The declared dimension of the field at ``loc``, if it is a quantity."""
    holder = model_at(model, loc[:-1]) if loc else None
    if holder is None or not isinstance(loc[-1], str):
        return None
    info = holder.model_fields.get(loc[-1])
    if info is None:
        return None
    for meta in info.metadata:
        if isinstance(meta, Dim):
            return meta.name
    return None


def _given(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def validation_problems(
    error: ValidationError, model: type[BaseModel], prefix: str = "",
    rename: dict[tuple, str] | None = None,
) -> list[tuple[str, str]]:
    """pydantic errors as (field path, message) pairs in the file's terms.

    Parameters
    ----------
    error : ValidationError
    model : type of BaseModel
        The model that was validated (to suggest field names and state dimensions).
    prefix : str
        Path of the validated table in the file.
    rename : dict of location prefix to path, optional
        Locations whose values came from elsewhere (``[defaults.idler]``), and the
        path to report them at.
    """
    problems = []
    for item in error.errors():
        loc = tuple(item["loc"])
        path = join_path(prefix, loc)
        for origin, new_prefix in (rename or {}).items():
            if loc[: len(origin)] == origin:
                path = join_path(new_prefix, loc[len(origin):])
        kind = item["type"]
        if kind == "extra_forbidden":
            holder = model_at(model, loc[:-1])
            fields = [f for f in holder.model_fields] if holder else []
            message = f"unknown field {loc[-1]!r}{suggest(str(loc[-1]), fields)}"
            if not suggest(str(loc[-1]), fields) and fields:
                message += f" (allowed: {', '.join(fields)})"
            path = join_path(prefix, loc[:-1]) if len(loc) > 1 else prefix
            for origin, new_prefix in (rename or {}).items():
                if loc[: len(origin)] == origin:
                    path = join_path(new_prefix, loc[len(origin):-1])
        elif kind == "missing" and isinstance(loc[-1], int):
            path = join_path(prefix, loc[:-1])
            message = f"the array is too short: item {loc[-1] + 1} is missing"
        elif kind == "missing":
            dimension = field_dimension(model, loc)
            what = f" ({describe(dimension)})" if dimension else ""
            path = join_path(prefix, loc[:-1]) if len(loc) > 1 else prefix
            message = f"missing required field {loc[-1]!r}{what}"
        elif kind == "value_error" and isinstance(item.get("ctx", {}).get("error"), UnitError):
            message = item["ctx"]["error"].reason
        elif kind in ("value_error", "assertion_error"):
            message = str(item.get("ctx", {}).get("error", item["msg"]))
        elif kind == "literal_error":
            message = f"{item['msg'].replace('Input should be', 'must be')}; got {_given(item['input'])}"
        elif kind in ("dict_type", "model_type"):
            message = f"must be a table ([...] or {{ ... }}); got {_given(item['input'])}"
        elif kind in ("list_type", "tuple_type"):
            message = f"must be an array [...]; got {_given(item['input'])}"
        elif kind.startswith("too_") or kind in ("string_type", "bool_type"):
            message = f"{item['msg'].replace('Input should be', 'must be')}; got {_given(item['input'])}"
        else:
            message = f"{item['msg']}; got {_given(item.get('input'))}"
        problems.append((path, message))
    return problems


__all__ = ["FileFormatError", "field_dimension", "join_path", "model_at", "suggest", "validation_problems"]
