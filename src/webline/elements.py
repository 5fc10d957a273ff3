"""The machine elements of a web line, as readable Python objects.

Every quantity is SI (m, kg, s, N, rad). Conversions from shop-floor units happen at
the file boundary (:mod:`webline.units`), never here. Indexing follows the paper
(physics-notes section 1): roller ``n`` has incoming span ``n-1`` and outgoing span
``n``; web travels from the unwind (roller 1) downstream.

Each element validates itself on construction and raises
:class:`~webline.errors.LineDefinitionError` naming the element and the field.

The classes are declared one kind per module in :mod:`webline.kinds` (each with its
fields' dimensions and its kernel columns); this module gathers them under their
established names.
"""

from __future__ import annotations

from .kinds import KINDS
from .kinds.dancer import Dancer
from .kinds.driven import DrivenRoller
from .kinds.idler import Idler
from .kinds.linear_dancer import LinearDancer
from .kinds.load_cell import LoadCellIdler
from .kinds.parts import FOREVER, BandBrake, Bearing, FrictionBrake, Motor, Schedule
from .kinds.rewind import Rewind
from .kinds.roller import Roller, WoundRoll
from .kinds.span import Span
from .kinds.unwind import Unwind
from .kinds.web import Web

STANDARD_GRAVITY = 9.80665  # m/s^2, ISO 80000-3

#: The roller classes by kind name (derived from :data:`webline.kinds.KINDS`).
ROLLER_KINDS = {kind.name: kind.element for kind in KINDS if kind.code is not None}
#: Every element class by kind name.
ELEMENT_KINDS = {kind.name: kind.element for kind in KINDS}

__all__ = [
    "BandBrake", "Bearing", "Dancer", "DrivenRoller", "ELEMENT_KINDS", "FOREVER", "FrictionBrake", "Idler",
    "LoadCellIdler", "Motor", "ROLLER_KINDS", "Rewind", "Roller", "STANDARD_GRAVITY", "Schedule", "Span",
    "Unwind", "Web", "WoundRoll", "LinearDancer",
]
