"""A scenario: how the line is run.

Its jobs, kept apart: the run protocol (profile, controllers, exit tension, disturbances,
duration, samples: :class:`Scenario`), the model options (slip models, air, the
Dwivedula-Pagilla constants: :class:`ModelOptions`, ``scenario.model``), the physical
constants (:class:`PhysicalConstants`, ``scenario.constants``) and the numerics (the
solver, :mod:`webline.solvers`; the scenario's ``dt`` remains the RK4 default step).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, InitVar, dataclass, field, fields
from typing import Mapping, Sequence

import difflib

from .control import Controller
from .errors import LineDefinitionError
from .guards import check_scenario
from .kinds.linear_dancer import PressureProfile
from .profile import SpeedProfile


#: Slip models the engine runs (docs/models.md).
SLIP_MODELS = ("none", "whitworth", "sfdr", "stick_slip", "dwivedula_pagilla", "regularized")
#: Torques on a slipping stick/slip roller: the exact R (t_out - t_in), or SFDR's.
STICK_SLIP_TORQUES = ("tension", "sfdr")


@dataclass(frozen=True, kw_only=True)
class DwivedulaPagilla:
    """Constants of the Dwivedula-Pagilla slip relation, paper {2}:
    ``v_roller = v_web + (t_in / b) [1 - p (1 - e^{-mu theta}) - t_out / t_in]``.

    No published values exist (physics-notes 3): both must be given; webline ships
    no default and presents none as the authors'.

    Parameters
    ----------
    p : float
        Dimensionless, in [0, 1].
    b : float
        [N s/m]: the tension imbalance that gives 1 m/s of slip.
    """

    p: float
    b: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.p) and 0.0 <= self.p <= 1.0):
            raise LineDefinitionError("dwivedula_pagilla", "p", "must be a number in [0, 1]", self.p)
        if not (math.isfinite(self.b) and self.b > 0.0):
            raise LineDefinitionError("dwivedula_pagilla", "b", "must be a positive number [N s/m]", self.b)


@dataclass(frozen=True, kw_only=True)
class ModelOptions:
    """Which model of the machine a run uses: the slip models and their settings.

    The model choice, apart from the run protocol (profile, disturbances, duration) and
    the numerics (the solver, :mod:`webline.solvers`). Give it as ``Scenario(model_options=...)``,
    or give its fields to :class:`Scenario` directly as before (they are the same).

    Parameters
    ----------
    slip_model : str
        Slip model of every roller that has spans on both sides and a ``cof``:
        ``"none"`` (adhesion), ``"whitworth"``, ``"sfdr"``, ``"stick_slip"``,
        ``"dwivedula_pagilla"`` or ``"regularized"`` (docs/models.md). Rollers without
        a ``cof`` always adhere.
    slip_models : mapping of roller name to slip model
        Per-roller overrides of ``slip_model``.
    stick_slip_torque : str
        Torque on a slipping roller in the ``stick_slip`` model: ``"tension"``, the
        exact ``R (t_out - t_in)`` of a massless web, or ``"sfdr"``, the SFDR sliding
        torque ``Ind mu_k F_n R``.
    dwivedula_pagilla : DwivedulaPagilla, optional
        ``p`` and ``b`` of paper {2}; required when a roller uses ``dwivedula_pagilla``.
    regularized_speed : float
        Velocity scale v_s of the ``regularized`` model's tanh [m/s]; the smaller, the
        closer to true stick and the stiffer. Default 0.01 m/s (assumed: a
        cross-check setting, not a material property).
    air_entrainment : bool
        Reduce the ``stick_slip`` model's COF by the air film (physics-notes 4) on
        every ``stick_slip`` roller with a roughness (its own or the web's).
    """

    slip_model: str = "none"
    slip_models: Mapping[str, str] = field(default_factory=dict)
    stick_slip_torque: str = "tension"
    dwivedula_pagilla: DwivedulaPagilla | None = None
    regularized_speed: float = 0.01
    air_entrainment: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "slip_models", dict(self.slip_models))
        for where, model in [("slip_model", self.slip_model)] + [
            (f"slip_models.{name}", model) for name, model in self.slip_models.items()
        ]:
            if model not in SLIP_MODELS:
                close = difflib.get_close_matches(str(model), list(SLIP_MODELS), n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise LineDefinitionError(
                    "scenario", where, f"must be one of {sorted(SLIP_MODELS)}{hint}", model
                )
        models = {self.slip_model, *self.slip_models.values()}
        if "dwivedula_pagilla" in models and not isinstance(self.dwivedula_pagilla, DwivedulaPagilla):
            raise LineDefinitionError(
                "scenario", "dwivedula_pagilla",
                "must give p and b (DwivedulaPagilla(p=..., b=...)) when a roller uses the "
                "'dwivedula_pagilla' model: no published values exist to default to", self.dwivedula_pagilla,
            )
        if not (math.isfinite(self.regularized_speed) and self.regularized_speed > 0):
            raise LineDefinitionError(
                "scenario", "regularized_speed", "must be a positive speed [m/s]", self.regularized_speed
            )
        if self.stick_slip_torque not in STICK_SLIP_TORQUES:
            raise LineDefinitionError(
                "scenario", "stick_slip_torque", "must be 'tension' or 'sfdr'", self.stick_slip_torque
            )


@dataclass(frozen=True, kw_only=True)
class PhysicalConstants:
    """Constants of the surroundings a run assumes (not of the line's parts).

    Parameters
    ----------
    air_viscosity : float
        [Pa s]; default 1.81e-5 (air at 20 degC, physics-notes 7).
    """

    air_viscosity: float = 1.81e-5

    def __post_init__(self) -> None:
        if not (math.isfinite(self.air_viscosity) and self.air_viscosity > 0):
            raise LineDefinitionError("scenario", "air_viscosity", "must be a positive viscosity [Pa s]",
                                      self.air_viscosity)


#: Scenario fields that are the model options (:class:`ModelOptions`) and the constants.
MODEL_FIELDS = ("slip_model", "slip_models", "stick_slip_torque", "dwivedula_pagilla", "regularized_speed",
                "air_entrainment")
CONSTANT_FIELDS = ("air_viscosity",)


@dataclass(frozen=True, kw_only=True)
class TorqueDisturbance:
    """A torque applied to a roller over a time window.

    Parameters
    ----------
    element : str
        Roller name.
    torque : float
        [N m], positive in the direction of web travel (negative brakes the roller).
        It is applied as given, even to a stopped roller, which it turns backwards once
        it exceeds what holds it (the run then carries a warning,
        :func:`webline.run_warnings.reversal_warnings`); a brake that only holds is a
        :class:`~webline.FrictionBrake` on the roller.
    start, end : float
        Window [s]; ``end`` defaults to never.
    rate : float
        [N m/s]: inside the window the torque is ``torque + rate * (t - start)``, a
        slowly rising load for threshold studies.
    """

    element: str
    torque: float
    start: float = 0.0
    end: float = math.inf
    rate: float = 0.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.torque):
            raise LineDefinitionError(self.element, "torque", "must be finite", self.torque)
        if not math.isfinite(self.rate):
            raise LineDefinitionError(self.element, "rate", "must be finite", self.rate)
        if not self.end > self.start:
            raise LineDefinitionError(self.element, "end", f"must be after start ({self.start} s)", self.end)


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """How a line is run: the run protocol, with its model options and constants.

    The model options may be given as ``model_options=ModelOptions(...)`` or, as before,
    as their fields directly (``slip_model=...``); either way ``scenario.model`` holds
    them and the fields read the same. Likewise ``physical_constants=PhysicalConstants(...)``
    (``scenario.constants``) or ``air_viscosity=...``.

    Parameters
    ----------
    profile : SpeedProfile
        Line speed v_line(t) the master follows.
    duration : float
        Simulated time [s].
    control : mapping of roller name to controller
        One controller for each motor-driven roller (unwind, driven rollers, rewind).
    exit_tension : float
        Tension downstream of the last roller [N] (the section boundary), unless
        the line ends in a rewind.
    initial_tension : float, optional
        Tension in every span at t = 0 [N], the line at rest. Defaults to the
        dancer's static tension if the line has a dancer, else ``exit_tension``.
    dt : float, optional
        Fixed step [s] of the default solver (numerics; ``simulate(..., solver=RK4(dt=...))``
        overrides it); default: half the largest stable step estimated from the line.
    output_interval : float, optional
        Time between saved samples [s]; default ``max(dt, duration / 2000)``.
    disturbances : sequence of TorqueDisturbance
        Torques applied to rollers over time windows.
    slip_model : str
        Slip model of every roller that has spans on both sides and a ``cof``:
        ``"none"`` (adhesion), ``"whitworth"``, ``"sfdr"`` or ``"stick_slip"``
        (docs/models.md). Rollers without a ``cof`` always adhere.
    slip_models : mapping of roller name to slip model
        Per-roller overrides of ``slip_model``.
    stick_slip_torque : str
        Torque on a slipping roller in the ``stick_slip`` model: ``"tension"``, the
        exact ``R (t_out - t_in)`` of a massless web, or ``"sfdr"``, the SFDR sliding
        torque ``Ind mu_k F_n R``.
    dwivedula_pagilla : DwivedulaPagilla, optional
        ``p`` and ``b`` of paper {2}; required when a roller uses ``dwivedula_pagilla``.
    regularized_speed : float
        Velocity scale v_s of the ``regularized`` model's tanh [m/s]; the smaller, the
        closer to true stick and the stiffer (the default step shrinks with it).
        Default 0.01 m/s (assumed: a cross-check setting, not a material property).
    air_entrainment : bool
        Reduce the ``stick_slip`` model's COF by the air film (physics-notes 4) on
        every ``stick_slip`` roller with a roughness (its own or the web's); rollers
        with neither stay dry. An error if it reaches no roller.
    air_viscosity : float
        [Pa s]; default 1.81e-5 (air at 20 degC, physics-notes 7).
    name : str
        A label for reports.
    sources : mapping of str to str
        Provenance of values, by field path (a scenario file's ``sources`` tables);
        written to a run's summary.json. Not part of the scenario's equality.
    model_options : ModelOptions, optional
        The model options at once (instead of the fields above); read back as
        ``scenario.model``.
    physical_constants : PhysicalConstants, optional
        The constants at once (instead of ``air_viscosity``); read back as
        ``scenario.constants``.
    pressures : mapping of linear dancer name to PressureProfile
        The cap-side pressure of a linear dancer's cylinder over the run (replacing the
        element's constant ``pressure``); a profile may be given as its (time [s],
        pressure [Pa]) points.

    Attributes
    ----------
    model : ModelOptions
        The model options, whichever way they were given.
    constants : PhysicalConstants
        The physical constants.
    """

    profile: SpeedProfile
    duration: float
    control: Mapping[str, Controller] = field(default_factory=dict)
    exit_tension: float = 0.0
    initial_tension: float | None = None
    dt: float | None = None
    output_interval: float | None = None
    disturbances: Sequence[TorqueDisturbance] = ()
    slip_model: str = "none"
    slip_models: Mapping[str, str] = field(default_factory=dict)
    stick_slip_torque: str = "tension"
    dwivedula_pagilla: DwivedulaPagilla | None = None
    regularized_speed: float = 0.01
    air_entrainment: bool = False
    air_viscosity: float = 1.81e-5
    name: str = "scenario"
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)
    pressures: Mapping[str, PressureProfile] = field(default_factory=dict)
    model_options: InitVar[ModelOptions | None] = None
    physical_constants: InitVar[PhysicalConstants | None] = None
    #: The model options (derived from the fields above; ``dataclasses.replace`` of one
    #: of those fields gives a scenario whose ``model`` has it).
    model: ModelOptions = field(init=False, repr=False, compare=False)
    #: The physical constants (derived likewise).
    constants: PhysicalConstants = field(init=False, repr=False, compare=False)

    def __post_init__(self, model_options: ModelOptions | None, physical_constants: PhysicalConstants | None) -> None:
        object.__setattr__(self, "sources", dict(self.sources))
        object.__setattr__(self, "model", self._grouped(ModelOptions, model_options, MODEL_FIELDS, "model_options"))
        object.__setattr__(self, "constants", self._grouped(PhysicalConstants, physical_constants, CONSTANT_FIELDS,
                                                            "physical_constants"))
        object.__setattr__(self, "disturbances", tuple(self.disturbances))
        object.__setattr__(self, "control", dict(self.control))
        object.__setattr__(self, "pressures", {name: _pressure_profile(name, value)
                                               for name, value in dict(self.pressures).items()})
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise LineDefinitionError("scenario", "duration", "must be a positive time [s]", self.duration)
        if not (math.isfinite(self.exit_tension) and self.exit_tension >= 0):
            raise LineDefinitionError("scenario", "exit_tension", "must be a tension >= 0 N", self.exit_tension)
        if self.initial_tension is not None and not (
            math.isfinite(self.initial_tension) and self.initial_tension >= 0
        ):
            raise LineDefinitionError(
                "scenario", "initial_tension", "must be a tension >= 0 N", self.initial_tension
            )
        if self.dt is not None and not (math.isfinite(self.dt) and 0 < self.dt <= self.duration):
            raise LineDefinitionError("scenario", "dt", "must be a step in (0, duration] s", self.dt)
        if self.output_interval is not None and not (
            math.isfinite(self.output_interval) and self.output_interval > 0
        ):
            raise LineDefinitionError(
                "scenario", "output_interval", "must be a positive time [s]", self.output_interval
            )
        check_scenario(self)  # plausibility bounds, output_interval <= duration (webline.guards)

    def _grouped(self, kind, given, names: tuple[str, ...], argument: str):
        """``given`` (a ModelOptions or PhysicalConstants), or one built from the flat
        fields ``names``; the flat fields are then set from it, so both spellings read
        the same. A field given both ways with two values is an error."""
        defaults = {f.name: (f.default_factory() if f.default_factory is not MISSING else f.default)
                    for f in fields(Scenario) if f.name in names}
        flat = {name: getattr(self, name) for name in names}
        if given is None:
            given = kind(**flat)
        elif not isinstance(given, kind):
            raise LineDefinitionError("scenario", argument, f"must be a {kind.__name__}", type(given).__name__)
        else:
            for name in names:
                if flat[name] != defaults[name] and flat[name] != getattr(given, name):
                    raise LineDefinitionError("scenario", name, f"is given twice, differently: here and in "
                                              f"{argument}={kind.__name__}(...); give it once", flat[name])
        for name in names:
            object.__setattr__(self, name, getattr(given, name))
        return given

    # -- display: a summary line and a notebook table, not the dataclass repr (webline.report.notebook)
    def __repr__(self) -> str:
        from .report.notebook import scenario_repr

        return scenario_repr(self)

    def _repr_html_(self) -> str:
        from .report.notebook import scenario_html

        return scenario_html(self)


def _pressure_profile(name: str, value) -> PressureProfile:
    """A linear dancer's pressure profile, from a :class:`PressureProfile` or its points."""
    if isinstance(value, PressureProfile):
        return value
    try:
        return PressureProfile(points=value)
    except LineDefinitionError as error:
        raise LineDefinitionError(f"scenario pressure '{name}'", error.field, error.expected, error.value) from None
