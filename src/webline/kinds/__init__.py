"""The declarations of webline's machine elements, controls and slip models, and what is
derived from them.

One module per element kind (:mod:`.unwind`, :mod:`.idler`, :mod:`.dancer`,
:mod:`.driven`, :mod:`.rewind`, :mod:`.span`, :mod:`.load_cell`, :mod:`.linear_dancer`) holds its dataclass and its
:class:`~webline.kinds.spec.Kind` declaration; the parts rollers share are in
:mod:`.roller` and :mod:`.parts`; the controls and the slip models are declared as one
family each (:mod:`.controllers`, :mod:`.slip_models`). This registry lists them once;
the file tables (:mod:`webline.files.schema`), the kind maps, the kernel's column
numbers (:mod:`webline.kernel.layout`), :meth:`webline.Result.columns` and the numba
cache's folder (:mod:`webline.cache`) are derived here or from here.

A bottom layer: it imports the standard library and :mod:`webline.errors` only, so the
kernel may import it (docs/development.md, "Adding an element kind").
"""

from __future__ import annotations

import hashlib
import json

from . import controllers as _controllers
from . import slip_models as _slip_models
from .dancer import DANCER, Dancer
from .driven import DRIVEN, DrivenRoller
from .idler import IDLER, Idler
from .linear_dancer import LINEAR_DANCER, LinearDancer
from .load_cell import LOAD_CELL, LoadCellIdler
from .nip import NIP, NipRoller
from .parts import BAND_BRAKE, BEARING, FOREVER, FRICTION_BRAKE, MOTOR, BandBrake, Bearing, FrictionBrake, Motor, Schedule
from .rewind import REWIND, Rewind
from .roller import AIR, CONTACT, LOAD, SHAFT, WOUND, Roller, WoundRoll
from .span import SPAN, Span
from .spec import Controller, Field, Kind, Part, ResultColumn, Row, SlipModel, Slot, fields_of
from .unwind import UNWIND, Unwind
from .web import Web

#: Every element kind, in the order files and messages list them.
KINDS: tuple[Kind, ...] = (UNWIND, IDLER, DANCER, DRIVEN, REWIND, SPAN, LOAD_CELL, LINEAR_DANCER, NIP)
#: The kinds by name (``kind = "idler"``).
BY_NAME: dict[str, Kind] = {kind.name: kind for kind in KINDS}
#: The roller kinds by name (all but the span).
ROLLER_KINDS: dict[str, Kind] = {kind.name: kind for kind in KINDS if kind.code is not None}
#: The parts rollers share, in the order of their kernel columns.
PARTS: tuple[Part, ...] = (SHAFT, BEARING, WOUND, MOTOR, CONTACT, BAND_BRAKE, FRICTION_BRAKE, AIR, LOAD)
#: The controls by file ``type`` (``"speed_loop"``); ``"none"`` is an undriven roller's.
CONTROLLERS: dict[str, Controller] = {c.name: c for c in _controllers.ALL}
#: The slip models by scenario name (``"stick_slip"``).
SLIP_MODELS: dict[str, SlipModel] = {s.name: s for s in _slip_models.ALL}

#: Version of the derivation below: bump it when the way numbers are assigned changes.
LAYOUT_VERSION = 1


def kind_of(element) -> Kind:
    """The declaration of ``element``'s kind (its ``kind`` attribute names it)."""
    return BY_NAME[element.kind]


def controller_of(controller) -> Controller:
    """The declaration of a control object of :mod:`webline.control` (by its class)."""
    name = type(controller).__name__
    for declared in _controllers.ALL:
        if declared.class_name == name:
            return declared
    raise KeyError(f"no controller is declared for {name}")


def _slot_owners() -> list:
    """Everything that declares kernel columns, in the order the columns are numbered:
    the shared parts, each kind's own, the controls, the slip models."""
    return [*PARTS, *KINDS, *_controllers.ALL, *_slip_models.ALL]


def columns() -> dict[str, int]:
    """The kernel's roller column numbers, ``RI_*``, ``RP_*``, ``RO_*``, and their counts
    ``N_RI``, ``N_RP``, ``N_RO``: each array's columns numbered in the order they are first
    declared (a slot several declarations share, such as ``RP_KP``, gets one column)."""
    out: dict[str, int] = {}
    counts = {"RI": 0, "RP": 0, "RO": 0}
    for owner in _slot_owners():
        own = owner.ri + owner.rp + owner.ro if isinstance(owner, Kind) else owner.slots
        for slot in own:
            if slot.name not in out:
                out[slot.name] = counts[slot.array]
                counts[slot.array] += 1
    out.update({f"N_{array}": n for array, n in counts.items()})
    return out


def codes() -> dict[str, int]:
    """The kernel's codes: ``KIND_*`` of the roller kinds, ``CTRL_*``, ``SLIP_*``. A kind
    built on an existing kernel behaviour names that behaviour's constant and code."""
    out: dict[str, int] = {}
    for declared in [*ROLLER_KINDS.values(), *_controllers.ALL, *_slip_models.ALL]:
        if out.setdefault(declared.kernel, declared.code) != declared.code:
            raise ValueError(f"{declared.name} gives {declared.kernel} the code {declared.code}, "
                             f"another declaration {out[declared.kernel]}")
    return out


def layout() -> dict[str, int]:
    """Every kernel constant derived from the declarations: :func:`columns` and :func:`codes`."""
    return {**columns(), **codes()}


def layout_hash(numbers: dict[str, int] | None = None, generator_version: int | str = "") -> str:
    """A short hash of the derived layout (and the kernel generator's version): compiled
    kernels read the column numbers as constants, so a cache made for another layout must
    not be loaded (:mod:`webline.cache`)."""
    numbers = layout() if numbers is None else numbers
    text = json.dumps([LAYOUT_VERSION, str(generator_version), sorted(numbers.items())])
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def field_dimension(cls: type, path: tuple[str, ...]) -> str | None:
    """The declared dimension of the field at ``path`` in dataclass ``cls``
    (``("band_brake", "rate")`` of an idler: ``"force rate"``); None if not a quantity."""
    for f in fields_of(cls):
        if f.name != path[0]:
            continue
        if len(path) == 1:
            return f.dimension
        return field_dimension(f.part, path[1:]) if f.part is not None else None
    return None


__all__ = [
    "AIR", "BAND_BRAKE", "BEARING", "BY_NAME", "BandBrake", "Bearing", "CONTACT", "CONTROLLERS", "Controller",
    "DANCER", "DRIVEN", "Dancer", "DrivenRoller", "FOREVER", "FRICTION_BRAKE", "Field", "FrictionBrake", "IDLER",
    "Idler", "KINDS", "Kind", "LOAD", "LOAD_CELL", "LoadCellIdler", "MOTOR", "Motor", "NIP", "NipRoller", "PARTS", "Part",
    "REWIND", "ROLLER_KINDS", "ResultColumn", "Rewind", "Roller", "Row", "SHAFT", "SLIP_MODELS", "SPAN",
    "Schedule", "SlipModel", "Slot", "Span", "UNWIND", "Unwind", "WOUND", "Web", "WoundRoll", "codes",
    "columns", "controller_of", "field_dimension", "fields_of", "kind_of", "layout", "layout_hash",
    "LINEAR_DANCER", "LinearDancer",
]
