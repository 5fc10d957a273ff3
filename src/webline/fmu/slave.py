"""The FMI 2.0 co-simulation slave: a line and its scenario behind pythonfmu's interface.

The FMU carries the line and the scenario (``model.pickle`` in its resources) and runs
them on :class:`webline.fmu.stepper.LineStepper` in the Python that loads it: the FMU's
binary embeds the Python interpreter found at run time, which must have webline (and
its numba) installed (docs/fmu.md).
"""

from __future__ import annotations

import pickle
from pathlib import Path

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from . import variables

#: The file in the FMU's resources that holds (line, scenario).
MODEL_FILE = "model.pickle"


class LineSlave(Fmi2Slave):
    """A webline line as an FMI 2.0 co-simulation slave (see docs/fmu.md for its variables)."""

    author = "webline"
    description = "Roll-to-roll web line: span tensions, roller speeds, dancer angle and slip (webline)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        with open(Path(self.resources) / MODEL_FILE, "rb") as handle:
            self.line, self.scenario = pickle.load(handle)
        self.stepper = None
        self.follow_profile = True
        self.values: dict[str, float] = {}
        for parameter in variables.parameters(self.line, self.scenario):
            self.values[parameter.name] = parameter.value
            self.register_variable(Real(
                parameter.name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"{parameter.description} [{parameter.unit}]" if parameter.unit else parameter.description,
                getter=self._value_getter(parameter.name), setter=self._value_setter(parameter.name)))
        self.register_variable(Boolean(
            "follow_profile", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
            description="true: the line speed follows the scenario's profile; false: line_speed_command",
            getter=lambda: self.follow_profile, setter=self._set_follow_profile))
        self.inputs = variables.inputs(self.line, self.scenario)
        for signal in self.inputs:
            self.values[signal.name] = self._input_start(signal)
            self.register_variable(Real(
                signal.name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                description=f"{signal.description} [{signal.unit}]",
                getter=self._value_getter(signal.name), setter=self._value_setter(signal.name)))
        for signal in variables.outputs(self.line, self.scenario):
            kind = Integer if signal.kind == "slip mode" else Real
            self.register_variable(kind(
                signal.name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous
                if kind is Real else Fmi2Variability.discrete,
                description=f"{signal.description} [{signal.unit}]", getter=self._output_getter(signal)))

    # -- variables ----------------------------------------------------------------------
    def _value_getter(self, name: str):
        return lambda: self.values[name]

    def _value_setter(self, name: str):
        def setter(value):
            self.values[name] = float(value)
        return setter

    def _set_follow_profile(self, value) -> None:
        self.follow_profile = bool(value)

    def _input_start(self, signal: variables.Signal) -> float:
        controller = self.scenario.control.get(self.line.rollers[signal.index].name) if signal.index >= 0 else None
        if signal.kind == "line speed":
            return float(self.scenario.profile(0.0)[0])
        if signal.kind == "speed ratio":
            return float(getattr(controller, "speed_ratio", 1.0))
        if signal.kind == "command":
            for attribute in ("tension", "torque", "current"):
                if hasattr(controller, attribute):
                    return float(getattr(controller, attribute))
        return 0.0

    def _output_getter(self, signal: variables.Signal):
        from ..kernel import layout as K

        def value():
            stepper = self._ready()
            if signal.kind == "tension":
                return stepper.tension(signal.index)
            if signal.kind == "angle":
                return stepper.dancer_angle(signal.index)
            if signal.kind == "slip mode":
                return int(stepper.slip_mode[signal.index])
            if stepper.step_count == 0:  # before the first step: the initial surface speed
                omega = stepper.y[stepper.compiled.ri[signal.index, K.RI_OMEGA]]
                return float(omega * stepper.compiled.rp[signal.index, K.RP_RADIUS])
            return stepper.roller_output(signal.index, K.RO_SPEED)
        return value

    # -- FMI ----------------------------------------------------------------------------
    def _ready(self):
        if self.stepper is None:
            from .stepper import LineStepper

            line, scenario = variables.apply_parameters(self.line, self.scenario, self.values)
            self.stepper = LineStepper(line, scenario)
        return self.stepper

    def exit_initialization_mode(self):
        self._ready()

    def do_step(self, current_time: float, step_size: float) -> bool:
        stepper = self._ready()
        for signal in self.inputs:
            value = self.values[signal.name]
            if signal.kind == "line speed":
                if not self.follow_profile:
                    stepper.set_line_speed(value)
            elif signal.kind == "speed ratio":
                stepper.set_speed_ratio(signal.index, value)
            elif signal.kind == "command":
                stepper.set_command(signal.index, value)
            else:
                stepper.set_disturbance(signal.index, value)
        if abs(current_time - stepper.time) > 1e-9 * max(1.0, abs(current_time)):
            self.log(f"do_step at t = {current_time} s, but the line is at {stepper.time} s", Fmi2Status.error)
            return False
        stepper.advance(step_size)
        return True
