"""The units a report shows: those the input files use (FPM and lbf, or m/s and N).

SI inside, the user's units at the boundary: a report of a file that gives speeds in
FPM and tensions in lbf draws its axes in FPM and lbf, with SI beside them in the
hover text; a file in SI gets SI axes, with FPM and lbf in the hover text.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from ..units import FPM, LBF

_US_SPEED = re.compile(r"\b(fpm|ft\s*/\s*min|feet\s*/\s*minute|ft\s*/\s*s)\b", re.IGNORECASE)
_SI_SPEED = re.compile(r"\b(m\s*/\s*s|m\s*/\s*min|mpm)\s*$", re.IGNORECASE)
_US_FORCE = re.compile(r"\b(lbf|pli|lb)\b", re.IGNORECASE)
_SI_FORCE = re.compile(r"(\d|\s)(k?N|N/m)\s*$")


@dataclass(frozen=True)
class Unit:
    """A display unit: its name and its size in SI (``value_si / factor`` is the shown number)."""

    name: str
    factor: float


@dataclass(frozen=True)
class DisplayUnits:
    """Speed and tension units of a report: ``speed`` and ``tension`` on the axes, ``*_other`` in the hover."""

    speed: Unit
    speed_other: Unit
    tension: Unit
    tension_other: Unit

    @property
    def note(self) -> str:
        return (f"speeds in {self.speed.name} ({self.speed_other.name} in the hover text), tensions in "
                f"{self.tension.name} ({self.tension_other.name} in the hover text)")


_FPM = Unit("FPM", FPM)
_MPS = Unit("m/s", 1.0)
_LBF = Unit("lbf", LBF)
_NEWTON = Unit("N", 1.0)

#: Without input files (a Result made in Python): the shop-floor units of the PNG plots.
SHOP_FLOOR = DisplayUnits(_FPM, _MPS, _LBF, _NEWTON)


def _strings(value: Any) -> Iterable[str]:
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _strings(item)
    elif isinstance(value, list):
        for item in value:
            yield from _strings(item)


def units_of_files(paths: Iterable[str | Path]) -> DisplayUnits:
    """The units the files write their quantities in: US if any speed is in FPM (any force in lbf or
    pli), SI if they give speeds (forces) in SI only, the shop-floor default where they give none."""
    texts: list[str] = []
    for path in paths:
        try:
            texts.extend(_strings(tomllib.loads(Path(path).read_text())))
        except (OSError, ValueError):
            continue  # a file that cannot be read again: keep the defaults
    speed = _FPM if any(_US_SPEED.search(t) for t in texts) else (
        _MPS if any(_SI_SPEED.search(t) for t in texts) else _FPM)
    tension = _LBF if any(_US_FORCE.search(t) for t in texts) else (
        _NEWTON if any(_SI_FORCE.search(t) for t in texts) else _LBF)
    return DisplayUnits(speed, _MPS if speed is _FPM else _FPM, tension, _NEWTON if tension is _LBF else _LBF)


__all__ = ["DisplayUnits", "SHOP_FLOOR", "Unit", "units_of_files"]
