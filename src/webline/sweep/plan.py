"""What a sweep is, once read: the parameters it varies (:class:`Axis` on a :class:`Target`),
what it keeps, the table of values (one row per scenario) and how scenario ``i``'s line
and scenario are built from the base (:meth:`SweepPlan.build`). Reading a sweep file
into a plan is :mod:`webline.sweep.spec`'s job."""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..line import Line
from ..paths import replace_field
from ..profile import SpeedProfile
from ..scenario import Scenario
from ..units import si_unit

#: Key figures a sweep can keep (docs/sweeps.md), per roller or per span.
ROLLER_FIGURES = {
    "slip_onset": [("slip onset time", "s"), ("slip onset mode", "-")],
    "slip_events": [("slip events", "-")],
    "min_speed": [("min speed", "m/s")],
    "max_slip_velocity": [("max slip velocity", "m/s")],
    "sliding_distance": [("sliding distance", "m")],
    "friction_energy": [("friction energy", "J")],
    "min_margin": [("min traction margin", "N m")],
}
SPAN_FIGURES = {
    "min_tension": [("min tension", "N")],
    "max_tension": [("max tension", "N")],
    "final_tension": [("final tension", "N")],
}
FIGURES = {**ROLLER_FIGURES, **SPAN_FIGURES}


@dataclass(frozen=True)
class Target:
    """Where a parameter goes: ``kind`` is element, profile, scenario, disturbance or web."""

    address: str
    kind: str
    owner: str | None  # element name or disturbance index
    path: tuple[str, ...]  # field path inside the owner
    dimension: str | None  # None: text (slip_model) or a plain number

    @property
    def column(self) -> str:
        unit = si_unit(self.dimension) if self.dimension else "-"
        return f"{self.address} [{unit}]"


@dataclass(frozen=True)
class Axis:
    """One ``[[parameter]]`` entry."""

    target: Target
    entry: str  # "parameter[2] 'idler 9.cof'"
    form: str  # values | range | uniform | normal
    values: tuple = ()
    low: float = 0.0
    high: float = 0.0

    @property
    def random(self) -> bool:
        return self.form in ("uniform", "normal")


@dataclass(frozen=True)
class Keep:
    """What a sweep keeps of each run."""

    figures: tuple[str, ...]
    rollers: tuple[str, ...]
    spans: tuple[str, ...]
    traces: tuple[int, ...] = ()


@dataclass
class SweepPlan:
    """A sweep: the base, the scenarios' parameter values and what to keep.

    Attributes
    ----------
    name : str
    file : str
        The sweep file.
    line, scenario : Line, Scenario
        The base (with the file's ``[set]`` values applied).
    profile_fields : dict or None
        The base profile's ramp-hold-stop arguments, when it has that form.
    axes : list of Axis
    table : dict of column to list
        One entry per scenario: ``"scenario"`` and one column per parameter (SI).
    keep : Keep
    chunk_size : int
    fingerprint : str
        Hash of everything that decides the results (resume refuses a changed sweep).
    """

    name: str
    file: str
    line: Line
    scenario: Scenario
    profile_fields: dict[str, float] | None
    axes: list[Axis]
    table: dict[str, list]
    keep: Keep
    chunk_size: int = 16
    fingerprint: str = ""
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def size(self) -> int:
        return len(self.table["scenario"])

    @property
    def parameter_columns(self) -> list[str]:
        return [axis.target.column for axis in self.axes]

    def values(self, index: int) -> dict[Target, Any]:
        return {axis.target: self.table[axis.target.column][index] for axis in self.axes}

    def build(self, index: int) -> tuple[Line, Scenario]:
        """Line and scenario of scenario ``index`` (raises LineDefinitionError for a bad value)."""
        return apply_values(self.line, self.scenario, self.profile_fields, self.values(index))

    def chunks(self) -> list[list[int]]:
        n = self.size
        return [list(range(start, min(start + self.chunk_size, n))) for start in range(0, n, self.chunk_size)]


def apply_values(line: Line, scenario: Scenario, profile_fields, values: dict[Target, Any]) -> tuple[Line, Scenario]:
    """Line and scenario with ``values`` set (dataclasses.replace: each object checks itself).

    A NaN value leaves its field at the base file's value.
    """
    elements = {e.name: e for e in line.elements}
    web = line.web
    settings: dict[str, Any] = {}
    profile = dict(profile_fields) if profile_fields is not None else None
    control = dict(scenario.control)
    disturbances = list(scenario.disturbances)
    for target, value in values.items():
        if isinstance(value, float) and math.isnan(value):
            continue
        if target.kind == "element":
            elements[target.owner] = replace_field(elements[target.owner], target.path, value, target.address)
        elif target.kind == "control":
            control[target.owner] = dataclasses.replace(control[target.owner], **{target.path[0]: value})
        elif target.kind == "profile":
            profile[target.path[0]] = value
        elif target.kind == "scenario":
            settings[target.path[0]] = value
        elif target.kind == "web":
            web = dataclasses.replace(web, **{target.path[0]: value})
        elif target.kind == "disturbance":
            k = int(target.owner) - 1
            disturbances[k] = dataclasses.replace(disturbances[k], **{target.path[0]: value})
    new_line = Line(web=web, elements=[elements[e.name] for e in line.elements], name=line.name)
    if profile is not None and profile != profile_fields:
        settings["profile"] = SpeedProfile.ramp_hold_stop(**profile)
    settings.update(control=control, disturbances=disturbances)
    return new_line, dataclasses.replace(scenario, **settings)


def sample_table(axes: list[Axis], combine: str, samples: int, sampling: str, seed: int | None) -> dict[str, list]:
    """One row per scenario: the grid (or zip) of listed values, times the random draws."""
    grid_axes = [a for a in axes if not a.random]
    random_axes = [a for a in axes if a.random]
    if combine == "zip":
        rows = list(zip(*[a.values for a in grid_axes]))
    else:
        rows = list(itertools.product(*[a.values for a in grid_axes]))
    draws: list[tuple] = [()]
    if random_axes:
        rng = np.random.default_rng(seed)
        columns = []
        for axis in random_axes:
            if sampling == "latin_hypercube":
                u = (rng.permutation(samples) + rng.random(samples)) / samples
            else:
                u = rng.random(samples)
            if axis.form == "uniform":
                columns.append(axis.low + u * (axis.high - axis.low))
            else:
                from scipy.special import ndtri

                columns.append(axis.low + axis.high * ndtri(u))
        draws = [tuple(float(c[k]) for c in columns) for k in range(samples)]
    table: dict[str, list] = {"scenario": []}
    for axis in grid_axes + random_axes:
        table[axis.target.column] = []
    n = 0
    for row in rows:
        for draw in draws:
            table["scenario"].append(n)
            for axis, value in zip(grid_axes + random_axes, tuple(row) + draw):
                table[axis.target.column].append(value)
            n += 1
    # columns in the file's order
    return {"scenario": table["scenario"], **{a.target.column: table[a.target.column] for a in axes}}


def every_field(obj) -> str:
    """A dataclass as text with every field, as the generated dataclass repr writes it: what a
    fingerprint must see (Line's and Scenario's own repr is a short summary, webline.report.notebook)."""
    return (f"{type(obj).__qualname__}("
            + ", ".join(f"{f.name}={getattr(obj, f.name)!r}" for f in dataclasses.fields(obj) if f.repr and f.compare)
            + ")")  # not provenance (``sources``, compare=False): where a value came from does not change the run


def fingerprint(file_bytes: bytes, line: Line, scenario: Scenario, table) -> str:
    """What a sweep's resume checks: the sweep file, every field of its line and scenario,
    and its scenario table (16 hex digits of their SHA-256)."""
    digest = hashlib.sha256()
    digest.update(file_bytes)
    digest.update(every_field(line).encode())
    digest.update(every_field(scenario).encode())
    digest.update(repr(table).encode())
    return digest.hexdigest()[:16]


__all__ = ["FIGURES", "ROLLER_FIGURES", "SPAN_FIGURES", "Axis", "Keep", "SweepPlan", "Target", "apply_values", "every_field", "fingerprint",
           "sample_table"]
