"""Read line and scenario files (TOML) into :class:`~webline.Line` and :class:`~webline.Scenario`.

The file is read in four steps, each reporting its errors with the file name and the
field path:

1. TOML syntax (``tomllib``; the message carries the line and column);
2. the tables' shape, field names and units (:mod:`webline.files.schema`, pydantic);
   values come out in SI;
3. geometry: span lengths, wraps, span directions and dancer moment arms from roller
   positions, when the rollers are placed by ``position`` (:mod:`webline.geometry`);
4. the physics objects themselves, whose own checks (positive radius, wrap in
   (0, 2 pi), a dt within the stability limit, ...) raise
   :class:`~webline.errors.LineDefinitionError`; those are reported against the field
   of the file the value came from.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..control import ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TorqueControl
from ..control import TensionTrim, WinderTension
from ..elements import Rewind, Unwind, Web
from ..errors import LineDefinitionError
from ..geometry import SENSES, Circle, GeometryError, Layout, solve_layout
from ..guards import check_line_file
from ..kinds import BY_NAME, KINDS, fields_of
from ..kinds.linear_dancer import PressureProfile
from ..line import Line
from ..profile import SpeedProfile
from ..scenario import STICK_SLIP_TORQUES, Scenario, TorqueDisturbance
from .errors import FileFormatError, join_path, suggest, validation_problems
from .schema import (
    CONTROLLER_TABLES, ELEMENT_TABLES, FILE_ONLY_FIELDS, DancerTable, LineFileTable, RollerTable,
    ScenarioFileTable, SpanTable, Table, WebTable,
)
from .schema import LinearDancerTable  # the linear dancer's guide from positions

#: Each kind's dataclass, and how messages name one (webline.kinds).
_DATACLASSES = {kind.name: kind.element for kind in KINDS}
_CONTROLLERS = {
    "speed_loop": SpeedLoop, "ideal": IdealSpeed, "dancer_trim": DancerTrim, "torque": TorqueControl,
    "shaft_torque": ShaftTorque, "current": ConstantCurrent,
    "tension_trim": TensionTrim, "winder_tension": WinderTension,
}
_KIND_NAMES = {kind.name: kind.article for kind in KINDS}
#: An explicit arm_length must agree with the positions to this [m] (a drawing's precision).
ARM_LENGTH_TOLERANCE = 1e-6


@dataclass(frozen=True)
class LoadedLine:
    """A line read from a file, with what the file said beyond the Line object.

    Attributes
    ----------
    line : Line
        The line, SI.
    file : str
        The file it came from (for messages).
    layout : Layout or None
        The web path when rollers were placed by position; None for explicit geometry.
    paths : dict of str to str
        Field path in the file of each element, by element name
        (``"element[3] 'idler 3'"``).
    sources : dict of str to str
        Provenance of values, by field path (from ``sources`` tables).
    """

    line: Line
    file: str
    layout: Layout | None = None
    paths: dict[str, str] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class LoadedScenario:
    """A scenario read from a file, with its line.

    Attributes
    ----------
    line : LoadedLine
    scenario : Scenario
    file : str
    sources : dict of str to str
    """

    line: LoadedLine
    scenario: Scenario
    file: str
    sources: dict[str, str] = field(default_factory=dict)


# -- reading --------------------------------------------------------------------------

def read_toml(path: str | Path) -> dict[str, Any]:
    """The TOML document at ``path`` as a dict.

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    FileFormatError
        For a TOML syntax error (the message gives the line and column).
    """
    path = Path(path)
    with path.open("rb") as handle:
        try:
            return tomllib.load(handle)
        except tomllib.TOMLDecodeError as error:
            raise FileFormatError(path, [("", f"not valid TOML: {error}")]) from None
        except UnicodeDecodeError as error:
            raise FileFormatError(path, [("", f"not a UTF-8 text file ({error.reason})")]) from None


def _validate(model: type[BaseModel], data: Any, file: str, prefix: str, *, context=None, rename=None):
    try:
        return model.model_validate(data, context=context)
    except ValidationError as error:
        raise FileFormatError(file, validation_problems(error, model, prefix, rename)) from None


def _given(raw: Any, name: str, si: Any) -> str:
    """How a core error shows the value: as the file wrote it, and in SI if that differs."""
    if isinstance(raw, dict) and name in raw:
        written = raw[name]
        if isinstance(written, str) and si is not None:
            return f"; got {written!r} (= {si:.6g} in SI)" if isinstance(si, float) else f"; got {written!r}"
        return f"; got {written!r}"
    if si is None:
        return ""
    return f"; got {si:.6g} (computed)" if isinstance(si, float) else f"; got {si!r}"


def _core_problem(error: LineDefinitionError, path: str, raw: Any) -> tuple[str, str]:
    """Where a core error points in the file, and what it says (the value as written)."""
    return _core_path(path, error.field), _core_message(error) + _given(raw, error.field, error.value)


def _core_path(path: str, field_name: str) -> str:
    """A core field appended to a file path; descriptive fields ("next element") are not paths."""
    if not field_name or " " in field_name:
        return path
    return join_path(path, [field_name]) if field_name.isidentifier() else f"{path}.{field_name}" if path else field_name


def _core_message(error: LineDefinitionError) -> str:
    return f"{error.field}: {error.expected}" if " " in (error.field or "") else error.expected


def _build(cls, kwargs: dict, file: str, path: str, raw: Any):
    try:
        return cls(**kwargs)
    except LineDefinitionError as error:
        raise FileFormatError(file, [_core_problem(error, path, raw)]) from None


def _kwargs(table: Table) -> dict[str, Any]:
    """A table's dataclass arguments: file-only fields and unset (None) values left out."""
    return {
        name: getattr(table, name) for name in type(table).model_fields
        if name not in FILE_ONLY_FIELDS and getattr(table, name) is not None
    }


def _collect_sources(table: Any, path: str, out: dict[str, str]) -> None:
    if not isinstance(table, Table):
        return
    for name, text in (table.sources or {}).items():
        out[join_path(path, [name])] = text
    for name in type(table).model_fields:
        value = getattr(table, name)
        if isinstance(value, Table):
            _collect_sources(value, join_path(path, [name]), out)


def _label(index: int, raw: Any) -> str:
    name = raw.get("name") if isinstance(raw, dict) else None
    return f"element[{index}] {name!r}" if isinstance(name, str) else f"element[{index}]"


def _merge_defaults(defaults: dict[str, Any], raw: dict[str, Any], kind: str) -> tuple[dict, dict]:
    """Element table over its kind's defaults (one level deep), and where each default came from."""
    merged = dict(defaults)
    rename: dict[tuple, str] = {}
    for key in defaults:
        if key not in raw:
            rename[(key,)] = f"defaults.{kind}.{key}"
    for key, value in raw.items():
        if isinstance(value, dict) and isinstance(defaults.get(key), dict):
            merged[key] = {**defaults[key], **value}
            for sub in defaults[key]:
                if sub not in value:
                    rename[(key, sub)] = f"defaults.{kind}.{key}.{sub}"
        else:
            merged[key] = value
    return merged, rename


# -- line files -----------------------------------------------------------------------

def line_from_data(data: dict[str, Any], file: str | Path = "<input>", prefix: str = "") -> LoadedLine:
    """Build a line from the (already parsed) contents of a line file.

    Parameters
    ----------
    data : dict
        The TOML document, or a scenario's inline ``[line]`` table.
    file : str or Path
        For messages.
    prefix : str
        Path of the line within the file (``"line"`` for an inline line).

    Returns
    -------
    LoadedLine

    Raises
    ------
    FileFormatError
        For every kind of bad input, naming the file and the field.
    """
    file = str(file)
    at = (lambda rest: f"{prefix}.{rest}" if prefix else rest)
    if not isinstance(data, dict):
        raise FileFormatError(file, [(prefix, "must be a table with [web] and [[element]]")])
    if "web" not in data:
        raise FileFormatError(file, [(prefix, "missing the [web] table (the web material: modulus, width, thickness)")])
    top = _validate(LineFileTable, data, file, prefix)
    sources: dict[str, str] = {}
    _collect_sources(top, prefix, sources)
    web_table = _validate(WebTable, top.web, file, at("web"))
    _collect_sources(web_table, at("web"), sources)
    web = _build(Web, _kwargs(web_table), file, at("web"), top.web)
    context = {"web_width": web.width}

    defaults = top.defaults or {}
    for kind, table in defaults.items():
        if kind not in ELEMENT_TABLES:
            raise FileFormatError(file, [(at(f"defaults.{kind}"), f"unknown element kind {kind!r}"
                                          f"{suggest(kind, list(ELEMENT_TABLES))} (kinds: {', '.join(ELEMENT_TABLES)})")])
        for key in ("kind", "name"):
            if key in table:
                raise FileFormatError(file, [(at(f"defaults.{kind}.{key}"), "cannot be a default; set it on each element")])

    if not top.element:
        raise FileFormatError(file, [(at("element"), "the line has no [[element]] tables")])
    tables: list[tuple[str, Table, dict]] = []
    for index, raw in enumerate(top.element, start=1):
        label = at(_label(index, raw))
        kind = raw.get("kind")
        if kind is None:
            raise FileFormatError(file, [(label, f"missing 'kind' (one of {', '.join(ELEMENT_TABLES)})")])
        if kind not in ELEMENT_TABLES:
            raise FileFormatError(file, [(join_path(label, ["kind"]), f"unknown element kind {kind!r}"
                                          f"{suggest(str(kind), list(ELEMENT_TABLES))} (kinds: {', '.join(ELEMENT_TABLES)})")])
        merged, rename = _merge_defaults(defaults.get(kind, {}), raw, kind)
        rename = {loc: at(path) for loc, path in rename.items()}
        if "band_brake" in merged and "band_brake" not in {f.name for f in BY_NAME[kind].fields}:
            where = rename.get(("band_brake",), join_path(label, ["band_brake"]))
            raise FileFormatError(file, [(where, f"only an idler (kind = \"idler\") can carry a band brake, the "
                                          f"hanging-weight cloth; {raw.get('name', 'this element')!r} is {_KIND_NAMES[kind]} (move the band_brake "
                                          "to an idler or remove it)")])
        table = _validate(ELEMENT_TABLES[kind], merged, file, label, context=context, rename=rename)
        _collect_sources(table, label, sources)
        tables.append((label, table, merged))

    positioned = [t for _, t, _ in tables if isinstance(t, RollerTable) and t.position is not None]
    if positioned:
        placed, layout = _place(tables, file)
    else:
        layout = None
        _check_explicit(tables, file)
        placed = [(label, table, raw, {}) for label, table, raw in tables]

    elements, paths = [], {}
    for label, table, raw, geometry in placed:
        elements.append(_element(table, raw, file, label, geometry))
        paths[table.name] = label
    name = top.name or (Path(file).stem if not prefix else "line")
    paths.setdefault("web", at("web"))  # where a Line-level check of the web (webline.guards) points
    try:
        line = Line(web=web, elements=elements, name=name, sources=sources)
    except LineDefinitionError as error:
        path = paths.get(error.element, at("element"))
        given = f"; got {error.value!r}" if error.value is not None else ""
        if error.element in paths:
            raise FileFormatError(file, [(_core_path(path, error.field), _core_message(error) + given)]) from None
        raise FileFormatError(file, [(path, f"{error.field}: {error.expected}{given}")]) from None
    return LoadedLine(line=line, file=file, layout=layout, paths=paths, sources=sources)


def _check_explicit(tables: list[tuple[str, Table, dict]], file: str) -> None:
    """Explicit geometry: spans need lengths, dancers arm lengths; placement fields are misplaced."""
    for label, table, _raw in tables:
        if isinstance(table, SpanTable) and table.length is None:
            raise FileFormatError(file, [(label, "missing required field 'length' (a length, e.g. '1.2 m'), "
                                          "or place the rollers by 'position'")])
        if isinstance(table, RollerTable):
            for name in ("wrap_side",) + (("pivot",) if isinstance(table, DancerTable) else ()):
                if getattr(table, name) is not None:
                    raise FileFormatError(file, [(join_path(label, [name]), "is only used when rollers are placed "
                                                  "by 'position' (give every roller a position, or remove it)")])
        if isinstance(table, DancerTable) and table.arm_length is None:
            raise FileFormatError(file, [(label, "missing required field 'arm_length' (a length, e.g. '0.3 m'), "
                                          "or place the rollers by 'position' with a 'pivot'")])


def _place(tables: list[tuple[str, Table, dict]], file: str) -> tuple[list, Layout]:
    """Rollers placed by position: insert missing spans, compute lengths, wraps and arms."""
    rollers = [(label, t) for label, t, _ in tables if isinstance(t, RollerTable)]
    for label, table in rollers:
        if table.position is None:
            raise FileFormatError(file, [(label, "missing 'position': when one roller is placed by position, "
                                          "every roller must be (or give span lengths and wraps instead)")])
        if table.wrap_side is None:
            raise FileFormatError(file, [(label, "missing 'wrap_side' (one of 'over', 'under', 'cw', 'ccw'): "
                                          "the sense the web goes round the roller")])
        if isinstance(table, DancerTable) and table.pivot is None:
            raise FileFormatError(file, [(label, "missing 'pivot' = [x, y]: the dancer arm's pivot position")])

    # Spans between consecutive rollers may be left out: they are named "span <n>", n the
    # upstream roller's number, as in the paper.
    completed: list[tuple[str, Table, dict]] = []
    roller_number = 0
    for label, table, raw in tables:
        if isinstance(table, RollerTable):
            if completed and isinstance(completed[-1][1], RollerTable):
                span = SpanTable(kind="span", name=f"span {roller_number}")
                completed.append((f"span {roller_number} (between '{completed[-1][1].name}' and "
                                  f"'{table.name}', added)", span, {}))
            roller_number += 1
        completed.append((label, table, raw))

    circles, pivots = [], {}
    for i, (label, table) in enumerate((l, t) for l, t, _ in completed if isinstance(t, RollerTable)):
        circles.append(Circle(table.name, tuple(table.position), table.radius, SENSES[table.wrap_side]))
        if isinstance(table, DancerTable):
            pivots[i] = tuple(table.pivot)
    try:
        layout = solve_layout(circles, pivots)
    except GeometryError as error:
        raise FileFormatError(file, [("element", str(error))]) from None

    n = len(circles)
    placed: list[tuple[str, Table, dict, dict]] = []
    roller_index = span_index = 0
    for label, table, raw in completed:
        geometry: dict[str, float] = {}
        if isinstance(table, SpanTable):
            geometry["length"] = layout.spans[span_index].length
            span_index += 1
        elif isinstance(table, RollerTable):
            i = roller_index
            for key, values in (("wrap", layout.wraps), ("angle_in", layout.angles_in),
                                ("angle_out", layout.angles_out)):
                if values[i] is not None:
                    geometry[key] = values[i]
            if isinstance(table, DancerTable):
                arm = layout.arms[i]
                if table.arm_length is not None and abs(table.arm_length - arm.arm_length) > ARM_LENGTH_TOLERANCE:
                    raise FileFormatError(file, [(join_path(label, ["arm_length"]),
                                                  f"is {table.arm_length:.6g} m, but the pivot is {arm.arm_length:.6g} m "
                                                  "from the roller's position; remove arm_length or correct it")])
                geometry.update(arm_length=arm.arm_length, arm_in=arm.arm_in, arm_out=arm.arm_out)
            if isinstance(table, LinearDancerTable):
                geometry.update(_guide_projections(table, label, file, layout.angles_in[i], layout.angles_out[i]))
            roller_index += 1
        for name in geometry:
            if name != "arm_length" and getattr(table, name) is not None:
                raise FileFormatError(file, [(join_path(label, [name]), "is computed from the roller positions; "
                                              "remove it (or give no positions)")])
        placed.append((label, table, raw, geometry))
    return placed, layout


def _guide_projections(table, label: str, file: str, angle_in: float, angle_out: float) -> dict[str, float]:
    """A linear dancer placed by position: dL/dx of its spans, the guide's direction g
    projected on their directions of travel, ``g . d_in`` and ``-g . d_out`` (moving the
    roller by dx moves both tangent points with it; kinds/linear_dancer.py)."""
    if table.guide_angle is None:
        raise FileFormatError(file, [(label, "missing 'guide_angle' (e.g. '-90 deg', the carriage's +x pointing "
                                      "down): with roller positions it gives how the carriage lengthens its spans")])
    return {"guide_in": math.cos(table.guide_angle - angle_in), "guide_out": -math.cos(table.guide_angle - angle_out)}


def _element(table: Table, raw: dict, file: str, label: str, geometry: dict[str, float]):
    """The dataclass of one element table, with the values computed from positions."""
    kwargs = {**_kwargs(table), **geometry}
    for sub, cls in ((f.name, f.part) for f in fields_of(_DATACLASSES[table.kind]) if f.part is not None):
        if sub in kwargs:
            sub_kwargs = _kwargs(kwargs[sub])
            if "points" in sub_kwargs:  # a brake's profile: (time, level) pairs
                sub_kwargs["points"] = tuple(tuple(point) for point in sub_kwargs["points"])
            try:
                kwargs[sub] = cls(**sub_kwargs)
            except LineDefinitionError as error:
                # the core counts points from 0, files from 1
                error.field = _index_from_core(error.field)
                raise FileFormatError(file, [_core_problem(error, join_path(label, [sub]), raw.get(sub, {}))]) from None
    if isinstance(table, DancerTable):
        if table.loading_tension is not None and table.loading_torque is not None:
            raise FileFormatError(file, [(label, "give loading_torque or loading_tension, not both")])
        if table.loading_tension is None and table.loading_torque is None:
            raise FileFormatError(file, [(label, "missing 'loading_torque' (a torque, e.g. '12 lbf ft') or "
                                          "'loading_tension' (the tension the dancer holds, e.g. '20 lbf')")])
        if table.loading_tension is not None:
            # f_q = (arm_in + arm_out) t holds tension t at gamma = 0 (physics-notes 7)
            arm_length = kwargs["arm_length"]
            arm_in = kwargs.get("arm_in", arm_length + table.radius)
            arm_out = kwargs.get("arm_out", arm_length - table.radius)
            kwargs["loading_torque"] = table.loading_tension * (arm_in + arm_out)
    return _build(_DATACLASSES[table.kind], kwargs, file, label, raw)


# -- scenario files -------------------------------------------------------------------

def _index_from_core(field_name: str) -> str:
    """Core fields count from 0 ("points[2]"); files count from 1."""
    return re.sub(r"\[(\d+)\]", lambda m: f"[{int(m.group(1)) + 1}]", field_name)


def scenario_from_data(
    data: dict[str, Any], file: str | Path = "<input>", base: Path | None = None, *,
    duration: float | None = None,
) -> LoadedScenario:
    """Build a scenario (and its line) from the parsed contents of a scenario file.

    Parameters
    ----------
    data : dict
        The TOML document.
    file : str or Path
        For messages.
    base : Path, optional
        Folder a ``line = "..."`` path is relative to (the scenario file's folder).
    duration : float, optional
        Replace the file's duration [s] (a shorter run, e.g. from ``webline run --duration``).

    Returns
    -------
    LoadedScenario
    """
    file = str(file)
    base = Path(".") if base is None else base
    if "line" not in data:
        raise FileFormatError(file, [("", "missing 'line': the path of a line file (relative to this file), "
                                      "or an inline [line] table")])
    reference = data["line"]
    if isinstance(reference, str):
        line_path = base / reference
        if not line_path.is_file():
            raise FileFormatError(file, [("line", f"the line file {reference!r} was not found (looked for {line_path})")])
        line_data = read_toml(line_path)
        check_line_file(file, reference, line_path, line_data)  # not itself, not another scenario file
        loaded_line = line_from_data(line_data, line_path)
    elif isinstance(reference, dict):
        loaded_line = line_from_data(reference, file, prefix="line")
    else:
        raise FileFormatError(file, [("line", f"must be a file path or a [line] table; got {reference!r}")])
    line = loaded_line.line

    table = _validate(ScenarioFileTable, data, file, "", context={"web_width": line.web.width})
    sources: dict[str, str] = {}
    _collect_sources(table, "", sources)

    profile_table = table.profile
    try:
        if profile_table.points is not None:
            profile = SpeedProfile(profile_table.points, rounding=profile_table.rounding or 0.0)
        else:
            profile = SpeedProfile.ramp_hold_stop(
                top_speed=profile_table.top_speed, ramp_time=profile_table.ramp_time,
                hold_time=profile_table.hold_time, stop_time=profile_table.stop_time,
                rounding=profile_table.rounding or 0.0, start=profile_table.start,
            )
    except LineDefinitionError as error:
        raise FileFormatError(file, [(f"profile.{_index_from_core(error.field)}",
                                      error.expected + _given({}, "", error.value))]) from None

    control = {}
    for roller, raw in (table.control or {}).items():
        path = join_path("control", [roller])
        if not isinstance(raw, dict):
            raise FileFormatError(file, [(path, "must be a table with a 'type'")])
        kind = raw.get("type")
        if kind not in CONTROLLER_TABLES:
            what = "missing 'type'" if kind is None else f"unknown controller type {kind!r}{suggest(str(kind), list(CONTROLLER_TABLES))}"
            raise FileFormatError(file, [(path, f"{what} (types: {', '.join(CONTROLLER_TABLES)})")])
        _check_name(line, roller, file, path)
        controller_table = _validate(CONTROLLER_TABLES[kind], raw, file, path, context={"web_width": line.web.width})
        _collect_sources(controller_table, path, sources)
        control[roller] = _build(_CONTROLLERS[kind], _kwargs(controller_table), file, path, raw)

    disturbances = []
    for index, item in enumerate(table.disturbance or [], start=1):
        path = f"disturbance[{index}]"
        _check_name(line, item.element, file, join_path(path, ["element"]))
        raw = data["disturbance"][index - 1]
        disturbances.append(_build(TorqueDisturbance, _kwargs(item), file, path, raw))

    pressures = {}
    for name, item in (table.pressure or {}).items():  # linear dancers' pressure profiles
        path = join_path("pressure", [name])
        _check_name(line, name, file, path)
        if line.element(name).kind != "linear_dancer":
            raise FileFormatError(file, [(path, f"'{name}' is {_KIND_NAMES[line.element(name).kind]}: a pressure "
                                          "profile drives the cylinder of a linear dancer")])
        kwargs = {"points": tuple(tuple(point) for point in item.points)} if item.points is not None else {}
        try:
            pressures[name] = PressureProfile(**kwargs)
        except LineDefinitionError as error:
            error.field = _index_from_core(error.field)  # the core counts points from 0, files from 1
            raise FileFormatError(file, [_core_problem(error, path, data["pressure"][name])]) from None

    table, data = _grouped_tables(table, data, file)
    slip_settings = _slip_settings(table, data, line, file)

    settings = {k: getattr(table, k) for k in ("duration", "dt", "output_interval", "exit_tension",
                                               "initial_tension") if getattr(table, k) is not None}
    settings.update(slip_settings)
    if duration is not None:
        settings["duration"] = duration
    settings.update(profile=profile, control=control, disturbances=disturbances,
                    name=table.name or Path(file).stem, sources=sources)
    if pressures:
        settings["pressures"] = pressures
    scenario = _build(Scenario, settings, file, "", data)
    loaded = LoadedScenario(line=loaded_line, scenario=scenario, file=file, sources=sources)
    check_compiles(loaded)
    return loaded


def _grouped_tables(table: ScenarioFileTable, data: dict[str, Any], file: str):
    """The ``[model]`` and ``[constants]`` tables' fields as the scenario's top-level ones
    (one spelling for the checks that follow); a field given both ways is an error."""
    updates: dict[str, Any] = {}
    raw = dict(data)
    for group in ("model", "constants"):
        grouped = getattr(table, group)
        if grouped is None:
            continue
        for name in type(grouped).model_fields:
            value = getattr(grouped, name)
            if name == "sources" or value is None:
                continue
            if getattr(table, name) is not None:
                raise FileFormatError(file, [(f"{group}.{name}", f"is also given at the top level ({name}); "
                                              "give it once")])
            updates[name] = value
            raw[name] = data[group][name]
    if not updates:
        return table, data
    return table.model_copy(update=updates), raw


def _slip_model_problem(model: str) -> str | None:
    """What is wrong with a slip model name (None if the engine runs it), with close matches."""
    from .. import scenario as scenario_module

    models = list(scenario_module.SLIP_MODELS)
    if model in models:
        return None
    return f"unknown slip model {model!r}{suggest(model, models)} (models: {', '.join(models)})"


def _slip_settings(table: ScenarioFileTable, data: dict[str, Any], line: Line, file: str) -> dict[str, Any]:
    """The slip settings, checked against the line: ``slip_model``, ``[slip_models]``,
    ``stick_slip_torque``, ``[dwivedula_pagilla]``, ``regularized_speed``, ``air_entrainment``
    and ``air_viscosity``.

    Problems are reported at the scenario's own fields (``slip_models."idler 9"``), before
    the core would report them against the line file.
    """
    settings: dict[str, Any] = {}
    if table.slip_model is not None:
        problem = _slip_model_problem(table.slip_model)
        if problem:
            raise FileFormatError(file, [("slip_model", problem)])
        settings["slip_model"] = table.slip_model
    overrides: dict[str, str] = {}
    rollers = line.rollers
    for name, model in (table.slip_models or {}).items():
        path = join_path("slip_models", [name])
        try:
            index = line.roller_index(name)
        except LineDefinitionError as error:
            raise FileFormatError(file, [(path, error.expected)]) from None
        problem = _slip_model_problem(model)
        if problem:
            raise FileFormatError(file, [(path, problem)])
        roller = rollers[index]
        if model != "none" and isinstance(roller, (Unwind, Rewind)):
            raise FileFormatError(file, [(path, f"{model!r}: {name!r} is an {roller.kind}, which cannot slip: "
                                          "the web is wound on it (slip belongs on the rollers next to it)")])
        if model not in ("none", "stick_slip") and not 0 < index < len(rollers) - 1:
            raise FileFormatError(file, [(path, f"{model!r} needs spans on both sides of the roller; "
                                          f"{name!r} is the {'first' if index == 0 else 'last'} roller, "
                                          "where only 'stick_slip' slips (against the section boundary's tension)")])
        if model != "none" and roller.cof is None:
            raise FileFormatError(file, [(path, f"{model!r} needs the roller's web-roller friction: give "
                                          f"{name!r} a 'cof' in the line file (e.g. cof = 0.24)")])
        overrides[name] = model
    if overrides:
        settings["slip_models"] = overrides
    if table.stick_slip_torque is not None:
        choices = STICK_SLIP_TORQUES
        if table.stick_slip_torque not in choices:
            raise FileFormatError(file, [("stick_slip_torque", f"must be 'tension' (R (t_out - t_in)) or 'sfdr' "
                                          f"(Ind mu_k F_n R); got {table.stick_slip_torque!r}"
                                          f"{suggest(table.stick_slip_torque, list(choices))}")])
        settings["stick_slip_torque"] = table.stick_slip_torque
    for name in ("regularized_speed", "air_entrainment", "air_viscosity"):
        if getattr(table, name) is not None:
            settings[name] = getattr(table, name)
    models = {settings.get("slip_model", "none"), *overrides.values()}
    if table.dwivedula_pagilla is not None:
        from .. import scenario as scenario_module

        raw = data.get("dwivedula_pagilla", {})
        settings["dwivedula_pagilla"] = _build(scenario_module.DwivedulaPagilla, _kwargs(table.dwivedula_pagilla),
                                               file, "dwivedula_pagilla", raw)
    elif "dwivedula_pagilla" in models:
        raise FileFormatError(file, [("", "the 'dwivedula_pagilla' slip model needs its constants: add "
                                      "[dwivedula_pagilla] with p (a number in [0, 1]) and b (e.g. '2000 N s/m'); "
                                      "no published values exist to default to")])
    return settings


def _check_name(line: Line, name: str, file: str, path: str) -> None:
    try:
        line.element(name)
    except LineDefinitionError as error:
        raise FileFormatError(file, [(path, error.expected)]) from None


def explain(error: LineDefinitionError, loaded: LoadedScenario) -> FileFormatError:
    """A core error raised on a loaded scenario (compiling, choosing dt) in the files' terms."""
    line_paths = loaded.line.paths
    if error.element == "scenario":
        return FileFormatError(loaded.file, [(_core_path("", error.field), _core_message(error) + _given({}, "", error.value))])
    if error.field == "control" or error.field.startswith("control."):
        rest = error.field[len("control."):] if error.field.startswith("control.") else ""
        path = join_path("control", [error.element] + ([rest] if rest else []))
        return FileFormatError(loaded.file, [(path, error.expected + _given({}, "", error.value))])
    if error.element in line_paths:
        path = _core_path(line_paths[error.element], error.field)
        return FileFormatError(loaded.line.file, [(path, _core_message(error) + _given({}, "", error.value))])
    return FileFormatError(loaded.file, [("", str(error))])


def explain_line(error: LineDefinitionError, loaded: LoadedLine) -> FileFormatError:
    """A core error about a loaded line's element, against the line file's field."""
    if error.element in loaded.paths:
        path = _core_path(loaded.paths[error.element], error.field)
        return FileFormatError(loaded.file, [(path, _core_message(error) + _given({}, "", error.value))])
    return FileFormatError(loaded.file, [("", str(error))])


def check_compiles(loaded: LoadedScenario) -> None:
    """Raise the core's consistency errors of line plus scenario (controllers, dancer spans) now."""
    from ..compile import compile_line

    try:
        compile_line(loaded.line.line, loaded.scenario)
    except LineDefinitionError as error:
        raise explain(error, loaded) from None


# -- public entry points --------------------------------------------------------------

def read_line(path: str | Path) -> LoadedLine:
    """Read a line file; see :func:`load_line`."""
    path = Path(path)
    return line_from_data(read_toml(path), path)


def read_scenario(path: str | Path, *, duration: float | None = None) -> LoadedScenario:
    """Read a scenario file and the line it names; see :func:`load_scenario`."""
    path = Path(path)
    return scenario_from_data(read_toml(path), path, path.parent, duration=duration)


def read_any(path: str | Path, *, duration: float | None = None) -> LoadedLine | LoadedScenario:
    """Read a line file or a scenario file, telling them apart by their keys."""
    path = Path(path)
    data = read_toml(path)
    if "line" in data or "profile" in data or "duration" in data:
        return scenario_from_data(data, path, path.parent, duration=duration)
    if "web" in data or "element" in data:
        return line_from_data(data, path)
    raise FileFormatError(path, [("", "is neither a line file ([web] and [[element]] tables) nor a scenario "
                                  "file (line = \"...\", duration and [profile])")])


def load_line(path: str | Path) -> Line:
    """The :class:`~webline.Line` described by a line file.

    Parameters
    ----------
    path : str or Path
        A TOML line file (docs/file-formats.md).

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    FileFormatError
        For any other bad input: the message names the file, the field, the value
        given and what is expected.
    """
    return read_line(path).line


def load_scenario(path: str | Path, *, duration: float | None = None) -> tuple[Line, Scenario]:
    """The line and :class:`~webline.Scenario` described by a scenario file.

    Parameters
    ----------
    path : str or Path
        A TOML scenario file; its ``line`` is a path relative to it, or an inline table.
    duration : float, optional
        Replace the file's duration [s].

    Returns
    -------
    (Line, Scenario)

    Raises
    ------
    FileNotFoundError, FileFormatError
        As :func:`load_line`.
    """
    loaded = read_scenario(path, duration=duration)
    return loaded.line.line, loaded.scenario


__all__ = [
    "LoadedLine", "LoadedScenario", "check_compiles", "explain", "explain_line", "line_from_data", "load_line",
    "load_scenario", "read_any", "read_line", "read_scenario", "read_toml", "scenario_from_data",
]
