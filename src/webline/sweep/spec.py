"""Sweep files: a base scenario, the parameters to vary, the key figures to keep.

A sweep file (TOML, docs/sweeps.md) names a base scenario file and lists parameters
by element name and field (``"idler 9.cof"``, ``"idler 9.bearing.coulomb"``,
``"idler 9.band_brake.weight"``, ``"profile.top_speed"``, ``"scenario.duration"``,
``"lead 10.control.kp"``, ``"disturbance[1].torque"``, ``"web.modulus"``) with values as
lists, ranges, or random samples; values are unit strings as in line files. Grid
parameters combine as all combinations (or in step, ``combine = "zip"``); random
parameters are drawn ``samples`` times (plain or Latin hypercube, seeded) for every
grid point.

:func:`read_sweep` turns a file into a :class:`SweepPlan`: the base line and
scenario, the table of parameter values (one row per scenario) and what to keep.
``SweepPlan.build(i)`` makes scenario ``i``'s line and scenario objects. Every
problem in the file raises :class:`~webline.files.FileFormatError` naming the file,
the entry, the value given and what is expected, with close matches for unknown
element and field names.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..control import ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TorqueControl
from ..control import TensionTrim, WinderTension
from ..errors import LineDefinitionError
from ..files.errors import FileFormatError, field_dimension, suggest
from ..kinds import field_dimension as declared_dimension
from ..files.load import read_scenario, read_toml
from ..files.schema import (
    CONTROLLER_TABLES, ELEMENT_TABLES, BearingTable, DisturbanceTable, MotorTable, ProfileTable,
    ScenarioFileTable, WebTable,
)
from ..guards import MAX_SWEEP_SCENARIOS, SWEEP_BYTES_PER_VALUE, SizeLimitError, check_count
from ..line import Line
from ..paths import path_owner
from ..scenario import SLIP_MODELS, STICK_SLIP_TORQUES, Scenario, TorqueDisturbance
from ..units import UnitError, describe, to_si
from .plan import (  # noqa: F401  re-exported: a plan is what this module reads
    every_field, fingerprint,
    FIGURES, ROLLER_FIGURES, SPAN_FIGURES, Axis, Keep, SweepPlan, Target, apply_values, sample_table,
)


#: Scenario fields a sweep may set, with their dimensions (``None``: a text value).
SCENARIO_FIELDS = {
    "duration": "time", "dt": "time", "output_interval": "time", "exit_tension": "tension",
    "initial_tension": "tension", "slip_model": None, "stick_slip_torque": None,
}
PROFILE_FIELDS = ("top_speed", "ramp_time", "hold_time", "stop_time", "rounding", "start")
_CONTROLLER_TABLE_OF = {SpeedLoop: "speed_loop", IdealSpeed: "ideal", DancerTrim: "dancer_trim",
                        TorqueControl: "torque", ShaftTorque: "shaft_torque", ConstantCurrent: "current",
                        TensionTrim: "tension_trim", WinderTension: "winder_tension"}
_TOP_KEYS = ("name", "description", "scenario", "set", "parameter", "combine", "samples", "sampling",
             "seed", "keep", "chunk_size", "disturbance")


# -- addresses --------------------------------------------------------------------

def _element_dimension(element, path: tuple[str, ...]) -> str | None:
    table = ELEMENT_TABLES.get(element.kind)
    dimension = field_dimension(table, path) if table is not None else None
    if dimension is None and len(path) == 2:
        sub = {"bearing": BearingTable, "motor": MotorTable}.get(path[0])
        if sub is not None:
            dimension = field_dimension(sub, path[1:])
    return dimension or declared_dimension(type(element), path)  # the field's declaration (webline.kinds)


def _numeric_fields(obj) -> list[str]:
    return [f.name for f in dataclasses.fields(obj) if f.name != "name"]


def resolve(address: str, line: Line, scenario: Scenario, profile_fields, file: str, entry: str) -> Target:
    """The :class:`Target` of a parameter name, or a clear error with close matches."""
    def bad(message: str):
        raise FileFormatError(file, [(entry, message)])

    if not isinstance(address, str) or not address.strip():
        bad("needs name = \"<element>.<field>\", e.g. \"idler 9.cof\" or \"profile.top_speed\"")
    names = [e.name for e in line.elements]
    owner = path_owner(address, names)
    if owner is not None:
        element = line.element(owner)
        path = tuple(address[len(owner) + 1:].split("."))
        if path[0] == "control":
            controller = scenario.control.get(owner)
            if controller is None:
                bad(f"'{owner}' has no controller in the base scenario")
            if len(path) != 2 or path[1] not in _numeric_fields(controller):
                fields = [f for f in _numeric_fields(controller) if f not in ("dancer", "inertia_feedforward")]
                given = ".".join(path[1:])
                bad(f"unknown controller field {given!r} of '{owner}'{suggest(given, fields)} (fields: {', '.join(fields)})")
            table = CONTROLLER_TABLES[_CONTROLLER_TABLE_OF[type(controller)]]
            return Target(address, "control", owner, path[1:], field_dimension(table, path[1:]))
        current = element
        for depth, part in enumerate(path):
            fields = _numeric_fields(current) if dataclasses.is_dataclass(current) else []
            if part not in fields:
                where = f"'{owner}'" + "".join(f".{p}" for p in path[:depth])
                bad(f"unknown field {part!r} of {where} ({type(current).__name__}){suggest(part, fields)} "
                    f"(fields: {', '.join(fields)})")
            value = getattr(current, part)
            if depth < len(path) - 1:
                if value is None:
                    bad(f"'{owner}' has no {part} in the base line: give it one to sweep its fields")
                current = value
            elif dataclasses.is_dataclass(value):
                bad(f"{part!r} is a table; name one of its fields, e.g. '{owner}.{part}.{_numeric_fields(value)[0]}'")
        return Target(address, "element", owner, path, _element_dimension(element, path))
    head, _, rest = address.partition(".")
    if head == "profile":
        if rest not in PROFILE_FIELDS:
            bad(f"unknown profile field {rest!r}{suggest(rest, PROFILE_FIELDS)} (fields: {', '.join(PROFILE_FIELDS)})")
        if profile_fields is None:
            bad("the base scenario's profile is given by points; profile fields can be swept only for the "
                "ramp shorthand (top_speed, ramp_time, hold_time, ...)")
        return Target(address, "profile", None, (rest,), field_dimension(ProfileTable, (rest,)))
    if head == "scenario":
        if rest not in SCENARIO_FIELDS:
            bad(f"unknown scenario field {rest!r}{suggest(rest, list(SCENARIO_FIELDS))} "
                f"(fields: {', '.join(SCENARIO_FIELDS)})")
        return Target(address, "scenario", None, (rest,), SCENARIO_FIELDS[rest])
    if head == "web":
        fields = _numeric_fields(line.web)
        if rest not in fields:
            bad(f"unknown web field {rest!r}{suggest(rest, fields)} (fields: {', '.join(fields)})")
        return Target(address, "web", None, (rest,), field_dimension(WebTable, (rest,)))
    match = re.fullmatch(r"disturbance\[(\d+)\]", head)
    if match:
        index = int(match.group(1))
        if not 1 <= index <= len(scenario.disturbances):
            bad(f"the base scenario has {len(scenario.disturbances)} disturbance(s); disturbance[{index}] does not exist")
        fields = ["torque", "start", "end", "rate"]
        if rest not in fields:
            bad(f"unknown disturbance field {rest!r}{suggest(rest, fields)} (fields: {', '.join(fields)})")
        return Target(address, "disturbance", str(index), (rest,), field_dimension(DisturbanceTable, (rest,)))
    given = address.split(".")[0]
    candidates = names + ["profile", "scenario", "web"]
    close = suggest(given, candidates)
    if not close and "." in address:
        # an element name with a dot inside, or a missing field: try the whole name
        close = suggest(address.rsplit(".", 1)[0], candidates)
    if "." not in address:
        bad(f"{address!r} names no field: write '<element>.<field>', e.g. 'idler 9.cof'{close}")
    bad(f"no element or table called {given!r}{close} (elements: {', '.join(names)}; "
        "or profile, scenario, web, disturbance[n], '<roller>.control')")


def convert(value: Any, target: Target, width: float, where: str, file: str):
    """A file value as the SI float (or text) the target takes."""
    if target.dimension is None:
        if target.path[-1] in ("slip_model", "stick_slip_torque"):
            allowed = SLIP_MODELS if target.path[-1] == "slip_model" else STICK_SLIP_TORQUES
            if not isinstance(value, str) or value not in allowed:
                raise FileFormatError(file, [(where, f"must be one of {', '.join(allowed)}"
                                              f"{suggest(str(value), allowed)}; got {value!r}")])
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FileFormatError(file, [(where, f"must be a bare number in SI units (this field declares no "
                                          f"unit); got {value!r}")])
        return float(value)
    try:
        return to_si(value, target.dimension, width=width)
    except UnitError as error:
        raise FileFormatError(file, [(where, error.reason)]) from None


def _add_part(line: Line, address: str, raw: dict, file: str, where: str) -> Line:
    """``[set] "idler 9.band_brake" = { weight = ..., ... }``: give an element a part it lacks."""
    import typing

    names = [e.name for e in line.elements]
    owner = path_owner(address, names)
    part = address[len(owner) + 1:] if owner else ""
    if owner is None or "." in part:
        raise FileFormatError(file, [(where, "a table value sets a part of an element, e.g. "
                                      "\"idler 9.band_brake\" = { weight = \"1 lbf\", wrap = \"180 deg\", cof = 0.3 }")])
    element = line.element(owner)
    hints = typing.get_type_hints(type(element))
    if part not in hints:
        fields = [f for f, h in hints.items() if any(dataclasses.is_dataclass(a) for a in typing.get_args(h))]
        raise FileFormatError(file, [(where, f"unknown part {part!r} of '{owner}'{suggest(part, fields)} "
                                      f"(parts: {', '.join(fields)})")])
    classes = [a for a in (typing.get_args(hints[part]) or (hints[part],)) if dataclasses.is_dataclass(a)]
    if not classes:
        raise FileFormatError(file, [(where, f"{part!r} of '{owner}' is a value, not a table")])
    cls = classes[0]
    fields = [f.name for f in dataclasses.fields(cls)]
    kwargs = {}
    for key, value in raw.items():
        if key not in fields:
            raise FileFormatError(file, [(f"{where}.{key}", f"unknown field{suggest(key, fields)} of {cls.__name__} "
                                          f"(fields: {', '.join(fields)})")])
        target = Target(f"{address}.{key}", "element", owner, (part, key), declared_dimension(cls, (key,)))
        kwargs[key] = convert(value, target, line.web.width, f"{where}.{key}", file)
    try:
        built = cls(**kwargs)
        elements = [dataclasses.replace(e, **{part: built}) if e.name == owner else e for e in line.elements]
    except (LineDefinitionError, TypeError) as error:
        raise FileFormatError(file, [(where, str(error))]) from None
    return Line(web=line.web, elements=elements, name=line.name)


# -- reading the file ---------------------------------------------------------------

def _number(value: Any, file: str, where: str, *, minimum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or (minimum is not None and value < minimum):
        floor = f" >= {minimum}" if minimum is not None else ""
        raise FileFormatError(file, [(where, f"must be a whole number{floor}; got {value!r}")])
    return value


def _check_size(where: str, count: float, limit: int, file: str, columns: int, *, coarser: str = "fewer values") -> None:
    """Refuse a sweep (or one of its axes) of more than ``limit`` scenarios before building its table."""
    try:
        check_count("sweep", where, count, limit, what="scenarios",
                    reduce=f"use {coarser} (a coarser grid) or fewer random samples, or split the sweep in parts",
                    flag=f"--max-scenarios {int(min(count, 1e18)):d} (Python: read_sweep(..., max_scenarios=...))",
                    bytes_each=SWEEP_BYTES_PER_VALUE * columns)
    except SizeLimitError as error:
        raise FileFormatError(file, [(where, error.expected)]) from None


def _axis(index: int, raw: Any, line, scenario, profile_fields, file: str,
          max_scenarios: int = MAX_SWEEP_SCENARIOS, columns: int = 2) -> Axis:
    if not isinstance(raw, dict):
        raise FileFormatError(file, [(f"parameter[{index}]", f"must be a table with a name; got {raw!r}")])
    name = raw.get("name")
    entry = f"parameter[{index}] {name!r}" if isinstance(name, str) else f"parameter[{index}]"
    forms = [k for k in ("values", "range", "uniform", "normal") if k in raw]
    unknown = [k for k in raw if k not in ("name", "values", "range", "uniform", "normal", "description")]
    if unknown:
        allowed = ["name", "values", "range", "uniform", "normal"]
        raise FileFormatError(file, [(entry, f"unknown key {unknown[0]!r}{suggest(unknown[0], allowed)} "
                                      f"(keys: {', '.join(allowed)})")])
    target = resolve(name, line, scenario, profile_fields, file, entry)
    if len(forms) != 1:
        raise FileFormatError(file, [(entry, "give exactly one of values = [...], range = {start, stop, num} "
                                      "(or step), uniform = {low, high} or normal = {mean, std}"
                                      + (f"; found {', '.join(forms)}" if forms else ""))])
    form = forms[0]
    width = line.web.width
    spec = raw[form]
    expected = describe(target.dimension) if target.dimension else "a value"
    if form == "values":
        if not isinstance(spec, list) or not spec:
            raise FileFormatError(file, [(f"{entry}.values", f"must be a non-empty array of {expected}; got {spec!r}")])
        values = tuple(convert(v, target, width, f"{entry}.values[{k}]", file) for k, v in enumerate(spec, start=1))
        return Axis(target, entry, form, values)
    if not isinstance(spec, dict):
        raise FileFormatError(file, [(f"{entry}.{form}", f"must be a table {{ ... }}; got {spec!r}")])
    if target.dimension is None and target.path[-1] in ("slip_model", "stick_slip_torque"):
        raise FileFormatError(file, [(f"{entry}.{form}", "a text field takes values = [...] only")])
    keys = {"range": ("start", "stop", "num", "step"), "uniform": ("low", "high"), "normal": ("mean", "std")}[form]
    for key in spec:
        if key not in keys:
            raise FileFormatError(file, [(f"{entry}.{form}", f"unknown key {key!r}{suggest(key, keys)} (keys: {', '.join(keys)})")])

    def get(key: str) -> float:
        if key not in spec:
            raise FileFormatError(file, [(f"{entry}.{form}", f"missing {key!r} ({expected})")])
        return convert(spec[key], target, width, f"{entry}.{form}.{key}", file)

    if form == "range":
        start, stop = get("start"), get("stop")
        if ("num" in spec) == ("step" in spec):
            raise FileFormatError(file, [(f"{entry}.range", "give exactly one of num (how many values, ends "
                                          "included) or step")])
        if "num" in spec:
            num = _number(spec["num"], file, f"{entry}.range.num")
            if num < 1:
                raise FileFormatError(file, [(f"{entry}.range.num", f"the range is empty: num must be >= 1; got {num}")])
            if num == 1 and start != stop:
                raise FileFormatError(file, [(f"{entry}.range.num", "num = 1 takes start = stop; use num >= 2")])
            _check_size(f"{entry}.range.num", num, max_scenarios, file, columns)
            values = tuple(float(v) for v in np.linspace(start, stop, num))
        else:
            step = get("step")
            if not step > 0 or not math.isfinite(step):
                raise FileFormatError(file, [(f"{entry}.range.step", f"must be > 0; got {spec['step']!r}")])
            if stop < start:
                raise FileFormatError(file, [(f"{entry}.range", f"the range is empty: stop ({spec['stop']!r}) is "
                                              f"below start ({spec['start']!r})")])
            count_exact = math.floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1
            _check_size(f"{entry}.range.step", count_exact, max_scenarios, file, columns, coarser="a larger step")
            count = int(count_exact)
            values = tuple(float(start + k * step) for k in range(count))
        return Axis(target, entry, "values", values)
    if form == "uniform":
        low, high = get("low"), get("high")
        if not high > low:
            raise FileFormatError(file, [(f"{entry}.uniform", f"the range is empty: high ({spec['high']!r}) must "
                                          f"exceed low ({spec['low']!r})")])
        return Axis(target, entry, form, (), low, high)
    mean, std = get("mean"), get("std")
    if not std > 0:
        raise FileFormatError(file, [(f"{entry}.normal.std", f"must be > 0; got {spec['std']!r}")])
    return Axis(target, entry, form, (), mean, std)


def _keep(raw: Any, line: Line, file: str) -> Keep:
    raw = {} if raw is None else raw
    if not isinstance(raw, dict):
        raise FileFormatError(file, [("keep", f"must be a table; got {raw!r}")])
    allowed = ("figures", "rollers", "spans", "traces")
    for key in raw:
        if key not in allowed:
            raise FileFormatError(file, [("keep", f"unknown key {key!r}{suggest(key, allowed)} (keys: {', '.join(allowed)})")])
    figures = raw.get("figures", list(FIGURES))
    if not isinstance(figures, list):
        raise FileFormatError(file, [("keep.figures", f"must be an array of names; got {figures!r}")])
    for k, name in enumerate(figures, start=1):
        if name not in FIGURES:
            raise FileFormatError(file, [(f"keep.figures[{k}]", f"unknown key figure {name!r}"
                                          f"{suggest(str(name), list(FIGURES))} (figures: {', '.join(FIGURES)})")])
    roller_names = [r.name for r in line.rollers]
    rollers_default = [r.name for n, r in enumerate(line.rollers) if r.cof is not None and 0 < n < len(line.rollers) - 1]
    rollers = raw.get("rollers", rollers_default)
    spans = raw.get("spans", [s.name for s in line.spans])
    for key, names, known in (("rollers", rollers, roller_names), ("spans", spans, [s.name for s in line.spans])):
        if not isinstance(names, list):
            raise FileFormatError(file, [(f"keep.{key}", f"must be an array of names; got {names!r}")])
        for k, name in enumerate(names, start=1):
            if name not in known:
                raise FileFormatError(file, [(f"keep.{key}[{k}]", f"no {key[:-1]} called {name!r}"
                                              f"{suggest(str(name), known)}")])
    traces = raw.get("traces", [])
    if not isinstance(traces, list):
        raise FileFormatError(file, [("keep.traces", f"must be an array of scenario numbers; got {traces!r}")])
    for k, value in enumerate(traces, start=1):
        _number(value, file, f"keep.traces[{k}]", minimum=0)
    return Keep(tuple(figures), tuple(rollers), tuple(spans), tuple(traces))


def _base_profile(scenario_file: Path) -> dict[str, float] | None:
    data = read_toml(scenario_file)
    table = ScenarioFileTable.model_validate(data, context={"web_width": 1.0})
    profile = table.profile
    if profile.points is not None:
        return None
    fields = {k: getattr(profile, k) for k in PROFILE_FIELDS}
    fields["rounding"] = fields["rounding"] or 0.0
    return {k: v for k, v in fields.items() if v is not None}


def read_sweep(path: str | Path, *, max_scenarios: int = MAX_SWEEP_SCENARIOS) -> SweepPlan:
    """Read a sweep file (docs/sweeps.md) into a :class:`SweepPlan`.

    ``max_scenarios`` (default :data:`webline.guards.MAX_SWEEP_SCENARIOS`) is the most
    scenarios the file may define: a larger grid, range or sample count is refused
    before its table is built.

    Raises
    ------
    FileNotFoundError
        If the sweep file or its base scenario does not exist.
    FileFormatError
        For any problem in the file, naming the entry, the value and what is expected.
    """
    path = Path(path)
    file = str(path)
    data = read_toml(path)
    for key in data:
        if key not in _TOP_KEYS:
            raise FileFormatError(file, [(key, f"unknown key{suggest(key, _TOP_KEYS)} (keys: {', '.join(_TOP_KEYS)})")])
    reference = data.get("scenario")
    if not isinstance(reference, str):
        raise FileFormatError(file, [("scenario", "missing or not a path: the base scenario file, relative to "
                                      f"this file, e.g. scenario = \"startup.toml\"; got {reference!r}")])
    scenario_file = path.parent / reference
    if not scenario_file.is_file():
        raise FileFormatError(file, [("scenario", f"the scenario file {reference!r} was not found (looked for {scenario_file})")])
    loaded = read_scenario(scenario_file)
    line, scenario = loaded.line.line, loaded.scenario
    profile_fields = _base_profile(scenario_file)
    width = line.web.width

    extra = data.get("disturbance", [])
    if not isinstance(extra, list):
        raise FileFormatError(file, [("disturbance", "must be an array of tables [[disturbance]]")])
    added = []
    for k, raw in enumerate(extra, start=1):
        where = f"disturbance[{k}]"
        from pydantic import ValidationError

        from ..files.errors import validation_problems

        try:
            table = DisturbanceTable.model_validate(raw, context={"web_width": width})
        except ValidationError as error:
            raise FileFormatError(file, validation_problems(error, DisturbanceTable, where)) from None
        try:
            line.element(table.element)
            added.append(TorqueDisturbance(**{k2: v for k2, v in table.model_dump().items()
                                              if v is not None and k2 != "sources"}))
        except LineDefinitionError as error:
            raise FileFormatError(file, [(where, str(error.expected))]) from None
    if added:
        scenario = dataclasses.replace(scenario, disturbances=list(scenario.disturbances) + added)

    fixed = data.get("set", {})
    if not isinstance(fixed, dict):
        raise FileFormatError(file, [("set", f"must be a table of \"<element>.<field>\" = value; got {fixed!r}")])
    fixed_values = {}
    for address, value in fixed.items():
        where = f'set."{address}"'
        if isinstance(value, dict):
            line = _add_part(line, address, value, file, where)
            continue
        target = resolve(address, line, scenario, profile_fields, file, where)
        fixed_values[target] = convert(value, target, width, where, file)
    try:
        line, scenario = apply_values(line, scenario, profile_fields, fixed_values)
    except LineDefinitionError as error:
        raise FileFormatError(file, [("set", str(error))]) from None
    for target, value in fixed_values.items():
        if target.kind == "profile":
            profile_fields[target.path[0]] = value

    raw_axes = data.get("parameter", [])
    if not isinstance(raw_axes, list) or not raw_axes:
        raise FileFormatError(file, [("parameter", "needs at least one [[parameter]] with a name and values, "
                                      "range, uniform or normal")])
    columns = len(raw_axes) + 1  # the parameters and the scenario number
    axes = [_axis(k, raw, line, scenario, profile_fields, file, max_scenarios, columns)
            for k, raw in enumerate(raw_axes, start=1)]
    seen: dict[str, str] = {}
    for axis in axes:
        if axis.target.address in seen:
            raise FileFormatError(file, [(axis.entry, f"is already swept by {seen[axis.target.address]}")])
        seen[axis.target.address] = axis.entry
    # the size, before the values are checked one by one (that takes milliseconds each)
    grid = [len(a.values) for a in axes if not a.random]
    grid_size = min(grid) if data.get("combine") == "zip" and grid else math.prod(grid)
    draws = data.get("samples", 1) if any(a.random for a in axes) else 1
    draws = draws if isinstance(draws, int) and not isinstance(draws, bool) and draws > 0 else 1
    _check_size("samples" if grid_size * draws > max_scenarios >= grid_size else "parameter",
                grid_size * draws, max_scenarios, file, columns)
    # each listed value must make a valid line and scenario on its own (ranges, units)
    for axis in axes:
        for k, value in enumerate(axis.values, start=1):
            try:
                apply_values(line, scenario, profile_fields, {axis.target: value})
            except LineDefinitionError as error:
                raise FileFormatError(file, [(f"{axis.entry}.values[{k}]", f"{error.expected}; got {value!r} "
                                              f"({axis.target.column})")]) from None

    combine = data.get("combine", "grid")
    if combine not in ("grid", "zip"):
        raise FileFormatError(file, [("combine", f"must be 'grid' (all combinations) or 'zip' (in step)"
                                      f"{suggest(str(combine), ['grid', 'zip'])}; got {combine!r}")])
    if combine == "zip":
        lengths = {a.entry: len(a.values) for a in axes if not a.random}
        if len(set(lengths.values())) > 1:
            raise FileFormatError(file, [("combine", "'zip' needs lists of one length; got "
                                          + ", ".join(f"{e}: {n}" for e, n in lengths.items()))])
    random_axes = [a for a in axes if a.random]
    samples = data.get("samples")
    if random_axes and samples is None:
        raise FileFormatError(file, [("samples", f"{random_axes[0].entry} is random: give samples = N")])
    samples = _number(samples if samples is not None else 1, file, "samples", minimum=1)
    sampling = data.get("sampling", "random")
    if sampling not in ("random", "latin_hypercube"):
        raise FileFormatError(file, [("sampling", f"must be 'random' or 'latin_hypercube'"
                                      f"{suggest(str(sampling), ['random', 'latin_hypercube'])}; got {sampling!r}")])
    seed = data.get("seed")
    if seed is not None:
        seed = _number(seed, file, "seed", minimum=0)
    chunk_size = _number(data.get("chunk_size", 16), file, "chunk_size", minimum=1)
    table = sample_table(axes, combine, samples, sampling, seed)
    keep = _keep(data.get("keep"), line, file)
    for k, number in enumerate(keep.traces, start=1):
        if number >= len(table["scenario"]):
            raise FileFormatError(file, [(f"keep.traces[{k}]", f"scenario {number} does not exist: the sweep has "
                                          f"{len(table['scenario'])} (numbered from 0)")])
    return SweepPlan(
        name=str(data.get("name", path.stem)), file=file, line=line, scenario=scenario,
        profile_fields=profile_fields, axes=axes, table=table, keep=keep, chunk_size=chunk_size,
        fingerprint=fingerprint(path.read_bytes(), line, scenario, table),
    )


__all__ = [
    "Axis", "FIGURES", "Keep", "ROLLER_FIGURES", "SPAN_FIGURES", "SweepPlan", "Target", "apply_values",
    "every_field", "read_sweep", "resolve", "sample_table",
]
