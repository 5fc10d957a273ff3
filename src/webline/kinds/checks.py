"""The range checks the element dataclasses run on construction: each raises
:class:`~webline.errors.LineDefinitionError` naming the element and the field."""

from __future__ import annotations

import math

from ..errors import LineDefinitionError


def _positive(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise LineDefinitionError(owner, name, "must be a positive finite number", value)


def _non_negative(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise LineDefinitionError(owner, name, "must be a finite number >= 0", value)


def _finite(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value)):
        raise LineDefinitionError(owner, name, "must be a finite number", value)
