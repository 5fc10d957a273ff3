"""The declaration types: what a machine element kind, a shared part of one, a controller
and a slip model say about themselves, once.

Everything that used to be written per kind in many places (the file table and its
dimensions, the kind maps, the kernel's column numbers, the result columns, the
controllers a kind allows) is derived from these declarations by :mod:`webline.kinds`.

This module is the bottom layer of webline: it imports the standard library only, so
the kernel, the file layer and the command may all import it.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
from dataclasses import dataclass
from typing import Any, Callable

#: A declared field without a default (the dataclass requires it).
REQUIRED = dataclasses.MISSING


def quantity(dimension: str, default: Any = REQUIRED, *, file_optional: bool = False, doc: str = ""):
    """A dataclass field holding a physical quantity of ``dimension`` (SI inside).

    ``dimension`` is a name :func:`webline.units.to_si` knows ("length", "torque", ...):
    a file may give the value as a unit string. ``file_optional`` marks a field the object
    requires but a file may leave out because the loader computes it (a dancer's
    ``arm_length`` from the roller positions). ``doc`` overrides the one-line meaning
    otherwise read from the class docstring's Parameters section.
    """
    metadata = {"dimension": dimension, "file_optional": file_optional, "doc": doc}
    return dataclasses.field(default=default, metadata=metadata)


def part(cls: type, *, default_factory: Callable[[], Any] | None = None, doc: str = ""):
    """A dataclass field holding a sub-table (a bearing, a motor, a brake): ``None`` by
    default, or ``default_factory()``."""
    metadata = {"part": cls, "doc": doc}
    if default_factory is not None:
        return dataclasses.field(default_factory=default_factory, metadata=metadata)
    return dataclasses.field(default=None, metadata=metadata)


def profile(level_dimension: str, *, doc: str = ""):
    """A dataclass field holding a profile, pairs (time, level of ``level_dimension``)."""
    return dataclasses.field(default=None, metadata={"points": level_dimension, "doc": doc})


def text(default: Any = REQUIRED, *, doc: str = ""):
    """A dataclass field holding a text (a name)."""
    return dataclasses.field(default=default, metadata={"text": True, "doc": doc})


@dataclass(frozen=True)
class Field:
    """One field of a declared dataclass, as files, sweeps and docs see it.

    Attributes
    ----------
    name : str
        The field's name, in the object and in files.
    dimension : str or None
        Its physical dimension ("length"); None for a text, a part or a profile.
    default : object
        Its default; :data:`REQUIRED` if the object requires it.
    doc : str
        One line: what it means.
    part : type or None
        The dataclass of a sub-table field (``Bearing`` for ``bearing``).
    points : str or None
        For a profile field: the dimension of its levels.
    file_optional : bool
        Required by the object, but a file may leave it out (the loader computes it).
    """

    name: str
    dimension: str | None
    default: Any
    doc: str
    part: type | None = None
    points: str | None = None
    file_optional: bool = False

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


def _parameter_docs(cls: type) -> dict[str, str]:
    """Field name -> the first sentence of its entry in the numpydoc Parameters sections
    of ``cls`` and its bases (a class's own entry wins over its base's)."""
    out: dict[str, str] = {}
    for klass in cls.__mro__:
        doc = inspect.cleandoc(klass.__dict__.get("__doc__") or "")
        section = re.search(r"^Parameters\n-+\n(.*?)(?=^\S.*\n-+\n|\Z)", doc, re.S | re.M)
        if not section:
            continue
        entries: dict[str, list[str]] = {}
        names: list[str] = []
        for line in section.group(1).splitlines():
            if line and not line[0].isspace():  # "name : type" or "a, b : type"
                names = [name.strip() for name in line.split(":")[0].split(",")]
                for name in names:
                    entries.setdefault(name, [])
            elif line.strip():
                for name in names:
                    entries[name].append(line.strip())
        for name, lines in entries.items():
            out.setdefault(name, " ".join(lines).split(". ")[0].rstrip("."))
    return out


def fields_of(cls: type) -> tuple[Field, ...]:
    """The declared fields of dataclass ``cls``, in the dataclass's order."""
    docs = _parameter_docs(cls)
    out = []
    for f in dataclasses.fields(cls):
        meta = f.metadata
        default = f.default
        if f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        out.append(Field(
            name=f.name, dimension=meta.get("dimension"), default=default,
            doc=meta.get("doc") or docs.get(f.name, ""), part=meta.get("part"),
            points=meta.get("points"), file_optional=meta.get("file_optional", False)))
    return tuple(out)


@dataclass(frozen=True)
class Slot:
    """One column of the kernel's flat arrays: its constant's name and what it holds.

    ``name`` starts with the array's prefix: ``RI_`` (roller integers), ``RP_`` (roller
    floats) or ``RO_`` (roller outputs recorded at each save).
    """

    name: str
    doc: str

    @property
    def array(self) -> str:
        return self.name.split("_", 1)[0]


def slots(*pairs: tuple[str, str]) -> tuple[Slot, ...]:
    """Slots from ``(name, doc)`` pairs."""
    return tuple(Slot(name, doc) for name, doc in pairs)


@dataclass(frozen=True)
class Row:
    """What a result-column condition sees of one compiled roller: its ``ri`` and ``rp``
    rows read by column name, its index and the number of rollers."""

    ri_row: Any
    rp_row: Any
    index: int
    count: int
    columns: dict[str, int]

    def ri(self, name: str) -> int:
        return int(self.ri_row[self.columns[name]])

    def rp(self, name: str) -> float:
        return float(self.rp_row[self.columns[name]])

    @property
    def interior(self) -> bool:
        """Spans on both sides (not the first or the last roller)."""
        return 0 < self.index < self.count - 1


def _always(row: Row) -> bool:
    return True


@dataclass(frozen=True)
class ResultColumn:
    """A series of :meth:`webline.Result.columns`: ``"<quantity> <roller> [<unit>]"``.

    ``source`` names where it is read: an output column (``"RO_SPEED"``), a state whose
    index a roller column holds (``"state:RI_GAMMA"``), a ratio of two output columns
    (``"RO_SPEED/RO_RADIUS"``), or a function of the roller's series (it is given an
    object with ``ro(name)``, ``rp(name)``, ``state(name)`` and ``element``). ``when``
    says for which compiled rollers it exists.
    """

    quantity: str
    unit: str
    source: str | Callable[[Any], Any]
    when: Callable[[Row], bool] = _always

    def label(self, element: str) -> str:
        return f"{self.quantity} {element} [{self.unit}]"


@dataclass(frozen=True)
class Part:
    """What several kinds share (the roller's common core, a bearing, a motor, a brake, the
    web contact): the kernel columns it uses and the result columns it adds."""

    name: str
    doc: str
    ri: tuple[Slot, ...] = ()
    rp: tuple[Slot, ...] = ()
    ro: tuple[Slot, ...] = ()
    results: tuple[ResultColumn, ...] = ()
    element: type | None = None  # the part's own dataclass, if it has one (Bearing)

    @property
    def slots(self) -> tuple[Slot, ...]:
        return self.ri + self.rp + self.ro


@dataclass(frozen=True)
class Kind:
    """An element kind: everything webline knows about it, in one declaration.

    Attributes
    ----------
    name : str
        ``kind = "<name>"`` in files; ``element.kind`` in Python.
    element : type
        The dataclass (its fields, dimensions and defaults: :func:`fields_of`).
    code : int or None
        The kernel's kind code (``KIND_*``); None for a span (not a roller).
    kernel : str
        Name of the kernel constant of that code (``"KIND_IDLER"``). A kind built from an
        existing kernel behaviour shares its code (and constant) with it.
    article : str
        How messages name one ("an idler").
    parts : tuple of Part
        The shared parts it has, in the order their result columns come.
    states : tuple of str
        Its states (``"angular speed"``, ``"radius"``, ...), the names of
        :attr:`webline.compile.CompiledLine.state_names`.
    ri, rp, ro : tuple of Slot
        Kernel columns of its own (beyond its parts').
    results : tuple of ResultColumn
        Result columns of its own, after its parts'.
    controllers : tuple of str
        The controllers (file ``type`` names) it may be given; none: undriven.
    file_fields : dict of str to str
        Fields only files have (placement, alternatives), name -> dimension or a
        type tag ("position", "wrap_side"); the loader turns them into fields.
    """

    name: str
    element: type
    code: int | None
    kernel: str
    article: str
    parts: tuple[Part, ...] = ()
    states: tuple[str, ...] = ()
    ri: tuple[Slot, ...] = ()
    rp: tuple[Slot, ...] = ()
    ro: tuple[Slot, ...] = ()
    results: tuple[ResultColumn, ...] = ()
    controllers: tuple[str, ...] = ()
    file_fields: tuple[tuple[str, str], ...] = ()

    @property
    def fields(self) -> tuple[Field, ...]:
        return fields_of(self.element)

    @property
    def table(self) -> str:
        """Name of its file table class (``IdlerTable``)."""
        return self.element.__name__.removesuffix("Roller") + "Table"

    @property
    def slots(self) -> tuple[Slot, ...]:
        return tuple(s for p in self.parts for s in p.slots) + self.ri + self.rp + self.ro

    @property
    def result_columns(self) -> tuple[ResultColumn, ...]:
        """Its parts' result columns, in order, then its own."""
        return tuple(c for p in self.parts for c in p.results) + self.results


@dataclass(frozen=True)
class Controller:
    """A roller control: its file ``type``, its class in :mod:`webline.control`, its kernel
    code (``CTRL_*``), the kernel columns and states it uses and what it needs of a motor."""

    name: str
    class_name: str
    code: int
    kernel: str
    doc: str
    ri: tuple[Slot, ...] = ()
    rp: tuple[Slot, ...] = ()
    states: tuple[str, ...] = ()
    motor_fields: tuple[str, ...] = ()

    @property
    def slots(self) -> tuple[Slot, ...]:
        return self.ri + self.rp


@dataclass(frozen=True)
class SlipModel:
    """A web-roller slip model: its scenario name, kernel code (``SLIP_*``), the kernel
    columns and states it uses."""

    name: str
    code: int
    kernel: str
    doc: str
    ri: tuple[Slot, ...] = ()
    rp: tuple[Slot, ...] = ()
    ro: tuple[Slot, ...] = ()
    states: tuple[str, ...] = ()

    @property
    def slots(self) -> tuple[Slot, ...]:
        return self.ri + self.rp + self.ro
