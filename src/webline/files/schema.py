"""The tables of line and scenario files, as pydantic models.

Each model mirrors a Python object of webline (``WebTable`` -> :class:`webline.Web`,
``IdlerTable`` -> :class:`webline.Idler`, ...), field for field, with three
differences:

- every quantity is read through :func:`webline.units.to_si`, so it may be a unit
  string ("1.5 in", "400 fpm") or a bare SI number; the dimension of each field is
  declared once, here, by its annotation ``Q("length")``;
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

from pydantic import BaseModel, BeforeValidator, ConfigDict, StrictBool, StrictStr, ValidationInfo, model_validator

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


class WebTable(Table):
    """``[web]``: the web material (:class:`webline.Web`)."""

    modulus: Q("modulus")
    width: Q("length")
    thickness: Q("length")
    density: Q("density") = None
    roughness: Q("length") = None


class BearingTable(Table):
    """``bearing``: bearing friction (:class:`webline.Bearing`)."""

    viscous: Q("rotational damping") = None
    coulomb: Q("torque") = None
    static: Q("torque") = None
    stribeck_speed: Q("angular speed") = None


class BandBrakeTable(Table):
    """``band_brake``: a hanging-weight cloth over an idler (:class:`webline.BandBrake`).

    ``weight`` is the hanging weight, a force ("2.245 lbf", not the mass "2.245 lb");
    the cloth's drag at the roller surface is ``W (e^{cof wrap} - 1)`` while it turns.
    The weight hangs in the window ``start`` .. ``end`` (rising at ``rate``), or follows
    ``points`` = [[time, weight], ...] (piecewise linear; :class:`webline.elements.Schedule`).
    """

    weight: Q("force") = None
    wrap: Q("angle")
    cof: Q("dimensionless")
    rate: Q("force rate") = None
    start: Q("time") = None
    end: Q("time") = None
    points: list[tuple[Q("time"), Q("force")]] | None = None


class FrictionBrakeTable(Table):
    """``friction_brake``: a shaft brake on any roller whose torque follows a profile
    (:class:`webline.FrictionBrake`).

    ``torque`` ("2 N m") in the window ``start`` .. ``end``, rising at ``rate``
    ("0.5 N m/s"); or ``points`` = [["0 s", "0 N m"], ["5 s", "3 N m"]], piecewise linear
    (the first torque before the first time, the last after the last). The brake opposes
    motion and holds a stopped roller up to its torque; it never drives one.
    """

    torque: Q("torque") = None
    rate: Q("torque rate") = None
    start: Q("time") = None
    end: Q("time") = None
    points: list[tuple[Q("time"), Q("torque")]] | None = None


class MotorTable(Table):
    """``motor``: a drive motor and gearbox (:class:`webline.Motor`).

    ``torque_constant`` is needed by the controls that command a current (speed loop,
    dancer trim, torque, current); a shaft-torque control does not use it."""

    torque_constant: Q("torque constant") = None
    inertia: Q("inertia") = None
    gear_ratio: Q("dimensionless") = None
    damping: Q("rotational damping") = None
    current_limit: Q("current") = None


class RollerTable(Table):
    """What every roller table has (:class:`webline.elements.Roller`), plus its placement."""

    kind: str
    name: StrictStr
    radius: Q("length")
    wrap: Q("angle") = None
    angle_in: Q("angle") = None
    angle_out: Q("angle") = None
    bearing: BearingTable | None = None
    cof: Q("dimensionless") = None
    kinetic_cof: Q("dimensionless") = None
    cof_decay_speed: Q("speed") = None
    roughness: Q("length") = None
    friction_brake: FrictionBrakeTable | None = None
    # placement (file only): centre position at t = 0 and the sense the web goes round
    position: Position | None = None
    wrap_side: WrapSide | None = None


class IdlerTable(RollerTable):
    """``kind = "idler"`` (:class:`webline.Idler`)."""

    kind: Literal["idler"]
    inertia: Q("inertia")
    band_brake: BandBrakeTable | None = None


class DrivenTable(RollerTable):
    """``kind = "driven"`` (:class:`webline.DrivenRoller`)."""

    kind: Literal["driven"]
    inertia: Q("inertia")
    motor: MotorTable | None = None


class UnwindTable(RollerTable):
    """``kind = "unwind"`` (:class:`webline.Unwind`)."""

    kind: Literal["unwind"]
    core_radius: Q("length")
    core_inertia: Q("inertia")
    motor: MotorTable | None = None
    wound_in_tension: Q("tension") = None


class RewindTable(RollerTable):
    """``kind = "rewind"`` (:class:`webline.Rewind`)."""

    kind: Literal["rewind"]
    core_radius: Q("length")
    core_inertia: Q("inertia")
    motor: MotorTable | None = None


class DancerTable(RollerTable):
    """``kind = "dancer"`` (:class:`webline.Dancer`).

    ``loading_tension`` (file only) is an alternative to ``loading_torque``: the torque
    is the one that holds that tension at gamma = 0, ``(arm_in + arm_out) t``.
    ``pivot`` (file only) places the arm's pivot when rollers are placed by position;
    ``arm_length``, ``arm_in`` and ``arm_out`` then follow from the geometry.
    """

    kind: Literal["dancer"]
    inertia: Q("inertia")
    arm_length: Q("length") = None
    arm_inertia: Q("inertia")
    pivot_damping: Q("rotational damping") = None
    spring: Q("rotational stiffness") = None
    loading_torque: Q("torque") = None
    loading_tension: Q("tension") = None
    mass: Q("mass") = None
    cg_distance: Q("length") = None
    arm_in: Q("length") = None
    arm_out: Q("length") = None
    initial_angle: Q("angle") = None
    angle_limit: Q("angle") = None
    pivot: Position | None = None


class SpanTable(Table):
    """``kind = "span"`` (:class:`webline.Span`). ``length`` is computed when rollers have positions."""

    kind: Literal["span"]
    name: StrictStr
    length: Q("length") = None
    EA: Q("force") = None


#: Element tables by ``kind``.
ELEMENT_TABLES: dict[str, type[Table]] = {
    "unwind": UnwindTable, "idler": IdlerTable, "dancer": DancerTable,
    "driven": DrivenTable, "rewind": RewindTable, "span": SpanTable,
}

#: Fields that only exist in files (placement, alternatives); not passed to the dataclasses.
FILE_ONLY_FIELDS = frozenset({"kind", "type", "sources", "position", "wrap_side", "pivot", "loading_tension"})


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


#: Controller tables by ``type``.
CONTROLLER_TABLES: dict[str, type[Table]] = {
    "speed_loop": SpeedLoopTable, "ideal": IdealSpeedTable,
    "dancer_trim": DancerTrimTable, "torque": TorqueTable,
    "shaft_torque": ShaftTorqueTable, "current": CurrentTable,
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


__all__ = [
    "BandBrakeTable", "BearingTable", "CONTROLLER_TABLES", "ConstantsTable", "ModelTable", "CurrentTable", "FrictionBrakeTable", "ShaftTorqueTable", "DancerTable", "DancerTrimTable", "Dim", "DisturbanceTable",
    "DwivedulaPagillaTable",
    "DrivenTable", "ELEMENT_TABLES", "FILE_ONLY_FIELDS", "IdealSpeedTable", "IdlerTable",
    "LineFileTable", "MotorTable", "ProfileTable", "Q", "RewindTable", "RollerTable",
    "ScenarioFileTable", "SpanTable", "SpeedLoopTable", "Table", "TorqueTable", "UnwindTable",
    "WebTable",
]
