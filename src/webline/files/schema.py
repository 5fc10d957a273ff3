"""The tables of line and scenario files, as pydantic models.

The tables of the web and the elements are derived from the declarations of
:mod:`webline.kinds` (``WebTable`` <- :class:`webline.Web`, ``IdlerTable`` <-
:class:`webline.Idler`, ...), field for field, with three differences:

- every quantity is read through :func:`webline.units.to_si`, so it may be a unit
  string ("1.5 in", "400 fpm") or a bare SI number; the dimension of each field is
  declared once, on the dataclass (``quantity("length")``), and becomes the
  annotation ``Q("length")`` here;
- a field left out is ``None`` and means "the Python default" (the dataclass owns
  its defaults, the file does not repeat them);
- geometry may be given by roller positions (``position``, ``wrap_side``, a dancer's
  ``pivot``) instead of span lengths and wrap angles; :mod:`webline.files.load` turns
  them into lengths and angles with :mod:`webline.geometry`.

Unknown fields are errors (``extra="forbid"``). The ranges of values (positive
radius, wrap in (0, 2 pi), ...) are checked by the dataclasses themselves, in one
place; the loader reports their errors with the file and field.
"""

import difflib
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, StrictBool, StrictStr, ValidationInfo, create_model, model_validator

from ..kinds import KINDS, BandBrake, Bearing, Field, FrictionBrake, Kind, Motor, Roller, Web, fields_of
from ..kinds.linear_dancer import PressureProfile
from ..units import to_si


class Dim:
    """Annotation marker: the physical dimension of a field (read by error messages and docs)."""

    def __init__(self, name: str):
        self.name = name

    def __repr__(self) -> str:
        return f"Dim({self.name!r})"


def _converter(dimension: str):
    def convert(value: Any, info: ValidationInfo) -> float | None:
        if value is None:
            return None
        width = (info.context or {}).get("web_width")
        return to_si(value, dimension, width=width)

    convert.__name__ = f"to_si_{dimension.replace(' ', '_')}"
    return convert


def Q(dimension: str):  # noqa: N802 - reads as a type in the models below
    """The type of a quantity field of ``dimension``: unit string or bare SI number -> SI float."""
    return Annotated[float | None, BeforeValidator(_converter(dimension)), Dim(dimension)]


Position = tuple[Q("length"), Q("length")]
WrapSide = Literal["over", "under", "cw", "ccw"]


class Table(BaseModel):
    """A table of a webline file: unknown keys are errors; ``sources`` documents values.

    Attributes
    ----------
    sources : dict of str to str
        Provenance of the table's values, by field name: the paper, a datasheet, or
        "assumed" with the reason. Kept with the loaded line; not used by the model.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    sources: dict[StrictStr, StrictStr] | None = None

    @model_validator(mode="after")
    def _sources_name_fields(self):
        if self.sources:
            fields = [f for f in type(self).model_fields if f != "sources"]
            for key in self.sources:
                if key not in fields:
                    close = difflib.get_close_matches(key, fields, n=1)
                    hint = f"; did you mean {close[0]!r}?" if close else ""
                    raise ValueError(f"sources names {key!r}, which is not a field of this table{hint}")
        return self


# -- line files: derived from the element declarations (webline.kinds) -----------------

#: A file-only field's type tag (webline.kinds.spec.Kind.file_fields) -> its annotation.
_FILE_TYPES = {"position": Position, "wrap_side": WrapSide}


def _field_annotation(f: Field) -> tuple[Any, Any]:
    """The pydantic annotation and default of a declared field: a quantity read through
    ``Q(dimension)``, a sub-table, a profile of (time, level) pairs or a text. Left out,
    a field is ``None``: the dataclass's default (the file does not repeat it)."""
    if f.part is not None:
        return PART_TABLES[f.part] | None, None
    if f.points is not None:
        return list[tuple[Q("time"), Q(f.points)]] | None, None
    required = f.required and not f.file_optional
    if f.dimension is None:  # a text: the element's name
        return (StrictStr, ...) if required else (StrictStr | None, None)
    return Q(f.dimension), (... if required else None)


def derive_table(cls: type, base: type[Table], name: str, doc: str, *, skip=(), first=None, extra=None) -> type[Table]:
    """The file table of dataclass ``cls`` over ``base``: ``first`` (name -> (annotation,
    default)), one field per declared field (but ``skip``), then ``extra``."""
    fields = dict(first or {})
    fields.update({f.name: _field_annotation(f) for f in fields_of(cls) if f.name not in skip})
    fields.update(extra or {})
    table = create_model(name, __base__=base, __module__=__name__, __doc__=doc, **fields)
    return table


def _file_fields(kind: Kind) -> dict[str, tuple[Any, Any]]:
    return {name: ((_FILE_TYPES[tag] | None) if tag in _FILE_TYPES else Q(tag), None) for name, tag in kind.file_fields}


#: The tables of the parts a roller carries, by their dataclass.
PART_TABLES: dict[type, type[Table]] = {}
BearingTable = PART_TABLES[Bearing] = derive_table(
    Bearing, Table, "BearingTable", "``bearing``: bearing friction (:class:`webline.Bearing`).")
MotorTable = PART_TABLES[Motor] = derive_table(
    Motor, Table, "MotorTable", "``motor``: a drive motor and gearbox (:class:`webline.Motor`).\n\n"
    "``torque_constant`` is needed by the controls that command a current (speed loop,\n"
    "dancer trim, torque, current); a shaft-torque control does not use it.")
FrictionBrakeTable = PART_TABLES[FrictionBrake] = derive_table(
    FrictionBrake, Table, "FrictionBrakeTable",
    "``friction_brake``: a shaft brake on any roller whose torque follows a profile\n"
    "(:class:`webline.FrictionBrake`): ``torque`` in the window ``start`` .. ``end``, rising at\n"
    "``rate``; or ``points`` = [[\"0 s\", \"0 N m\"], [\"5 s\", \"3 N m\"]], piecewise linear.")
BandBrakeTable = PART_TABLES[BandBrake] = derive_table(
    BandBrake, Table, "BandBrakeTable",
    "``band_brake``: a hanging-weight cloth over an idler (:class:`webline.BandBrake`).\n\n"
    "``weight`` is the hanging weight, a force (\"2.245 lbf\", not the mass \"2.245 lb\"); it\n"
    "hangs in the window ``start`` .. ``end`` (rising at ``rate``), or follows ``points``.")
WebTable = derive_table(Web, Table, "WebTable", "``[web]``: the web material (:class:`webline.Web`).")

#: Placement of a roller (file only): its centre at t = 0 and the sense the web goes round it.
_PLACEMENT = {"position": (Position | None, None), "wrap_side": (WrapSide | None, None)}
RollerTable = derive_table(
    Roller, Table, "RollerTable",
    "What every roller table has (:class:`webline.elements.Roller`), plus its placement.",
    first={"kind": (str, ...)}, extra=_PLACEMENT)
_ROLLER_FIELDS = {f.name for f in fields_of(Roller)}

#: Element tables by ``kind``, one per declared kind (:data:`webline.kinds.KINDS`).
ELEMENT_TABLES: dict[str, type[Table]] = {}
for _kind in KINDS:
    _roller = _kind.code is not None
    _doc = f"``kind = \"{_kind.name}\"`` (:class:`webline.{_kind.element.__name__}`)."
    if _kind.file_fields:
        _doc += " File only: " + ", ".join(name for name, _ in _kind.file_fields) + " (the loader turns them into fields)."
    ELEMENT_TABLES[_kind.name] = derive_table(
        _kind.element, RollerTable if _roller else Table, _kind.table, _doc,
        skip=_ROLLER_FIELDS if _roller else (),
        first={"kind": (Literal[_kind.name], ...)}, extra=_file_fields(_kind))
IdlerTable = ELEMENT_TABLES["idler"]
DrivenTable = ELEMENT_TABLES["driven"]
UnwindTable = ELEMENT_TABLES["unwind"]
RewindTable = ELEMENT_TABLES["rewind"]
DancerTable = ELEMENT_TABLES["dancer"]
SpanTable = ELEMENT_TABLES["span"]
LinearDancerTable = ELEMENT_TABLES["linear_dancer"]
#: A scenario's ``[pressure."<linear dancer>"]``: its cylinder's pressure profile (kinds/linear_dancer.py).
PressureTable = derive_table(
    PressureProfile, Table, "PressureTable",
    "``[pressure.\"<linear dancer>\"]``: the cap-side pressure of a linear dancer's cylinder over the run\n"
    "(:class:`webline.kinds.linear_dancer.PressureProfile`): ``points`` = [[\"0 s\", \"2 bar\"], [\"5 s\", \"2.5 bar\"]],\n"
    "piecewise linear, two points at one time a step; it replaces the element's ``pressure``.",
    skip=("rate", "start", "end"))

#: Fields that only exist in files (placement, alternatives); not passed to the dataclasses.
FILE_ONLY_FIELDS = frozenset({"kind", "type", "sources", *_PLACEMENT}
                             | {name for kind in KINDS for name, _ in kind.file_fields})


class LineFileTable(Table):
    """A line file: ``[web]``, optional ``[defaults.<kind>]`` and ``[[element]]`` in web order."""

    name: StrictStr | None = None
    description: StrictStr | None = None
    web: dict[str, Any]
    defaults: dict[str, dict[str, Any]] | None = None
    element: list[dict[str, Any]]


# -- scenario -----------------------------------------------------------------------

class ProfileTable(Table):
    """``[profile]``: the line speed (:class:`webline.SpeedProfile`).

    Either ``points`` (pairs of time and speed) or the ramp-hold-stop shorthand
    ``top_speed``, ``ramp_time``, ``hold_time`` (``stop_time``, ``start`` optional),
    which maps to :meth:`webline.SpeedProfile.ramp_hold_stop`.
    """

    points: list[tuple[Q("time"), Q("speed")]] | None = None
    rounding: Q("time") = None
    top_speed: Q("speed") = None
    ramp_time: Q("time") = None
    hold_time: Q("time") = None
    stop_time: Q("time") = None
    start: Q("time") = None

    @model_validator(mode="after")
    def _one_form(self):
        shorthand = {k: getattr(self, k) for k in ("top_speed", "ramp_time", "hold_time", "stop_time", "start")}
        given = [k for k, v in shorthand.items() if v is not None]
        if self.points is not None and given:
            raise ValueError(f"give either 'points' or the ramp shorthand, not both (found points and {given[0]!r})")
        if self.points is None:
            missing = [k for k in ("top_speed", "ramp_time", "hold_time") if shorthand[k] is None]
            if missing:
                raise ValueError(
                    "needs 'points' = [[time, speed], ...] or the shorthand top_speed, ramp_time, "
                    f"hold_time (missing: {', '.join(missing)})"
                )
        return self


class SpeedLoopTable(Table):
    """``type = "speed_loop"`` (:class:`webline.SpeedLoop`)."""

    type: Literal["speed_loop"]
    kp: Q("current per speed")
    ki: Q("current per length")
    inertia_feedforward: StrictBool | None = None
    speed_ratio: Q("dimensionless") = None


class IdealSpeedTable(Table):
    """``type = "ideal"`` (:class:`webline.IdealSpeed`)."""

    type: Literal["ideal"]
    speed_ratio: Q("dimensionless") = None


class DancerTrimTable(Table):
    """``type = "dancer_trim"`` (:class:`webline.DancerTrim`)."""

    type: Literal["dancer_trim"]
    dancer: StrictStr
    kp_trim: Q("speed per angle")
    ki_trim: Q("speed per angle time")
    kp: Q("current per speed")
    ki: Q("current per length")
    setpoint: Q("angle") = None
    inertia_feedforward: StrictBool | None = None


class TorqueTable(Table):
    """``type = "torque"`` (:class:`webline.TorqueControl`)."""

    type: Literal["torque"]
    tension: Q("tension")


class ShaftTorqueTable(Table):
    """``type = "shaft_torque"`` (:class:`webline.ShaftTorque`): a constant torque at the
    roller shaft ("-3 N m"), positive in the direction of web travel; needs no motor."""

    type: Literal["shaft_torque"]
    torque: Q("torque")


class CurrentTable(Table):
    """``type = "current"`` (:class:`webline.ConstantCurrent`): a constant motor current
    ("12 A"), clipped at the motor's current_limit; shaft torque K_m u / GR."""

    type: Literal["current"]
    current: Q("current")


class TensionTrimTable(Table):
    """``type = "tension_trim"`` (:class:`webline.TensionTrim`): draw control, a load-cell
    tension PI trimming the roller's speed reference; ``setpoint`` ("100 N") or
    ``setpoint_points`` ([[time, tension], ...], at most 8)."""

    type: Literal["tension_trim"]
    load_cell: StrictStr
    kp_tension: Q("speed per tension")
    ki_tension: Q("speed per tension time")
    kp: Q("current per speed")
    ki: Q("current per length")
    setpoint: Q("tension") = None
    setpoint_points: list[tuple[Q("time"), Q("tension")]] | None = None
    speed_ratio: Q("dimensionless") = None
    inertia_feedforward: StrictBool | None = None
    anti_windup: StrictBool | None = None


class WinderTensionTable(Table):
    """``type = "winder_tension"`` (:class:`webline.WinderTension`): winder torque from the
    diameter with taper and compensations (indirect); with ``load_cell``, ``kp``, ``ki`` a
    PI trim from the cell (direct)."""

    type: Literal["winder_tension"]
    tension: Q("tension") = None
    taper: Q("dimensionless") = None
    taper_points: list[tuple[Q("length"), Q("tension")]] | None = None
    taper_diameter_points: list[tuple[Q("length"), Q("tension")]] | None = None
    inertia_compensation: StrictBool | None = None
    friction_compensation: StrictBool | None = None
    diameter: Literal["ideal", "computed"] | None = None
    diameter_time_constant: Q("time") = None
    diameter_hold_speed: Q("speed") = None
    load_cell: StrictStr | None = None
    kp: Q("current per tension") = None
    ki: Q("current per tension time") = None
    anti_windup: StrictBool | None = None


#: Controller tables by ``type``.
CONTROLLER_TABLES: dict[str, type[Table]] = {
    "speed_loop": SpeedLoopTable, "ideal": IdealSpeedTable,
    "dancer_trim": DancerTrimTable, "torque": TorqueTable,
    "shaft_torque": ShaftTorqueTable, "current": CurrentTable,
    "tension_trim": TensionTrimTable, "winder_tension": WinderTensionTable,
}


class DisturbanceTable(Table):
    """``[[disturbance]]``: a torque on a roller over a window (:class:`webline.TorqueDisturbance`)."""

    element: StrictStr
    torque: Q("torque")
    start: Q("time") = None
    end: Q("time") = None
    rate: Q("torque rate") = None


class DwivedulaPagillaTable(Table):
    """``[dwivedula_pagilla]``: the constants of paper {2} (:class:`webline.scenario.DwivedulaPagilla`).

    No published values exist, so both are required and there is no default.
    """

    p: Q("dimensionless")
    b: Q("force per speed")


class ModelTable(Table):
    """A scenario's ``[model]`` table (:class:`webline.scenario.ModelOptions`): the model
    options grouped, instead of giving them at the scenario's top level (either works;
    not both for one field)."""

    slip_model: StrictStr | None = None
    slip_models: dict[str, StrictStr] | None = None
    stick_slip_torque: StrictStr | None = None
    dwivedula_pagilla: DwivedulaPagillaTable | None = None
    regularized_speed: Q("speed") = None
    air_entrainment: StrictBool | None = None


class ConstantsTable(Table):
    """A scenario's ``[constants]`` table (:class:`webline.scenario.PhysicalConstants`)."""

    air_viscosity: Q("viscosity") = None


class ScenarioFileTable(Table):
    """A scenario file (:class:`webline.Scenario`), with the line it runs.

    ``slip_model`` applies to every roller that can slip (a ``cof`` and spans on both
    sides); ``[slip_models]`` overrides it by roller name. Model names are checked
    against :data:`webline.scenario.SLIP_MODELS` by the loader (which suggests close
    matches), so the list lives in one place.
    """

    line: StrictStr | dict[str, Any]
    name: StrictStr | None = None
    description: StrictStr | None = None
    duration: Q("time")
    dt: Q("time") = None
    output_interval: Q("time") = None
    exit_tension: Q("tension") = None
    initial_tension: Q("tension") = None
    slip_model: StrictStr | None = None
    slip_models: dict[str, StrictStr] | None = None
    stick_slip_torque: StrictStr | None = None
    dwivedula_pagilla: DwivedulaPagillaTable | None = None
    regularized_speed: Q("speed") = None
    air_entrainment: StrictBool | None = None
    air_viscosity: Q("viscosity") = None
    model: ModelTable | None = None
    constants: ConstantsTable | None = None
    profile: ProfileTable
    control: dict[str, dict[str, Any]] | None = None
    disturbance: list[DisturbanceTable] | None = None
    pressure: dict[str, PressureTable] | None = None  # linear dancers' pressure profiles


__all__ = [
    "BandBrakeTable", "BearingTable", "CONTROLLER_TABLES", "ConstantsTable", "ModelTable", "CurrentTable", "FrictionBrakeTable", "ShaftTorqueTable", "DancerTable", "DancerTrimTable", "Dim", "DisturbanceTable",
    "DwivedulaPagillaTable",
    "DrivenTable", "ELEMENT_TABLES", "FILE_ONLY_FIELDS", "IdealSpeedTable", "IdlerTable",
    "LineFileTable", "MotorTable", "ProfileTable", "Q", "RewindTable", "RollerTable",
    "ScenarioFileTable", "SpanTable", "SpeedLoopTable", "Table", "TensionTrimTable", "WinderTensionTable",
    "TorqueTable", "UnwindTable", "WebTable", "LinearDancerTable", "PressureTable",
]
