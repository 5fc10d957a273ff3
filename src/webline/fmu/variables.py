"""The FMU's variables: the line's parameters, the inputs and the outputs, by name.

Names are the element's name with spaces as underscores, a dot, and the quantity
(``span_8.tension``, ``lead_10.speed_ratio``, ``idler_9.disturbance_torque``); SI units.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from ..control import ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TorqueControl
from ..elements import Span
from ..line import Line
from ..scenario import Scenario


def fmu_name(element: str, quantity: str) -> str:
    return f"{element.replace(' ', '_')}.{quantity}"


@dataclass(frozen=True)
class Parameter:
    """A number of the line or scenario, exposed as an FMU parameter."""

    name: str
    value: float
    unit: str
    description: str


def _element_parameters(element) -> list[tuple[str, float, str]]:
    """(attribute path, value, unit) of an element's numbers that an FMU user may change."""
    if isinstance(element, Span):
        return [("length", element.length, "m")]
    found = [("radius", element.radius, "m")]
    for attribute, unit in (("inertia", "kg.m2"), ("core_inertia", "kg.m2"), ("cof", "1")):
        value = getattr(element, attribute, None)
        if value is not None:
            found.append((attribute, float(value), unit))
    found += [("bearing.viscous", element.bearing.viscous, "N.m.s/rad"), ("bearing.coulomb", element.bearing.coulomb, "N.m")]
    return found


_CONTROLLER_GAINS = ("kp", "ki", "kp_trim", "ki_trim", "tension", "torque", "current")


def parameters(line: Line, scenario: Scenario) -> list[Parameter]:
    """Every FMU parameter with its value in ``line`` and ``scenario``."""
    web = line.web
    found = [Parameter(f"web.{name}", float(getattr(web, name)), unit, f"web {name}")
             for name, unit in (("modulus", "Pa"), ("width", "m"), ("thickness", "m"), ("density", "kg/m3"))]
    for element in line.elements:
        for path, value, unit in _element_parameters(element):
            found.append(Parameter(fmu_name(element.name, path), float(value), unit, f"{element.name}: {path}"))
    for roller, controller in scenario.control.items():
        for gain in _CONTROLLER_GAINS:
            if hasattr(controller, gain):
                found.append(Parameter(fmu_name(roller, f"control.{gain}"), float(getattr(controller, gain)), "",
                                       f"{roller}: {type(controller).__name__}.{gain}"))
    found.append(Parameter("scenario.exit_tension", float(scenario.exit_tension), "N", "downstream boundary tension"))
    return found


def _replace_path(obj, path: str, value: float):
    head, _, rest = path.partition(".")
    if rest:
        return dataclasses.replace(obj, **{head: _replace_path(getattr(obj, head), rest, value)})
    return dataclasses.replace(obj, **{head: value})


def apply_parameters(line: Line, scenario: Scenario, values: dict[str, float]) -> tuple[Line, Scenario]:
    """``line`` and ``scenario`` with the FMU parameters ``values`` (name -> SI value) set."""
    web = line.web
    for name in ("modulus", "width", "thickness", "density"):
        key = f"web.{name}"
        if key in values and values[key] != getattr(web, name):
            web = dataclasses.replace(web, **{name: values[key]})
    elements = []
    for element in line.elements:
        for path, value, _ in _element_parameters(element):
            key = fmu_name(element.name, path)
            if key in values and values[key] != value:
                element = _replace_path(element, path, values[key])
        elements.append(element)
    control = dict(scenario.control)
    for roller, controller in scenario.control.items():
        for gain in _CONTROLLER_GAINS:
            key = fmu_name(roller, f"control.{gain}")
            if hasattr(controller, gain) and key in values and values[key] != getattr(controller, gain):
                controller = dataclasses.replace(controller, **{gain: values[key]})
        control[roller] = controller
    exit_tension = values.get("scenario.exit_tension", scenario.exit_tension)
    return (dataclasses.replace(line, web=web, elements=elements),
            dataclasses.replace(scenario, control=control, exit_tension=exit_tension))


@dataclass(frozen=True)
class Signal:
    """An FMU input or output: its name, unit, description and where it lives."""

    name: str
    unit: str
    description: str
    kind: str
    index: int


def inputs(line: Line, scenario: Scenario) -> list[Signal]:
    """The inputs: the line-speed command, each speed-controlled roller's speed ratio,
    each open-loop drive's command and each roller's disturbance torque."""
    found = [Signal("line_speed_command", "m/s",
                    "line speed followed when follow_profile is false (first-order hold over the step)", "line speed", -1)]
    for i, roller in enumerate(line.rollers):
        controller = scenario.control.get(roller.name)
        if isinstance(controller, (IdealSpeed, SpeedLoop, DancerTrim)):
            found.append(Signal(fmu_name(roller.name, "speed_ratio"), "1",
                                "speed command / line speed (draw)", "speed ratio", i))
        elif isinstance(controller, TorqueControl):
            found.append(Signal(fmu_name(roller.name, "tension_command"), "N", "open-loop tension command", "command", i))
        elif isinstance(controller, ShaftTorque):
            found.append(Signal(fmu_name(roller.name, "torque_command"), "N.m", "shaft torque command", "command", i))
        elif isinstance(controller, ConstantCurrent):
            found.append(Signal(fmu_name(roller.name, "current_command"), "A", "motor current command", "command", i))
        if not isinstance(controller, IdealSpeed):
            found.append(Signal(fmu_name(roller.name, "disturbance_torque"), "N.m",
                                "torque added to the scenario's, + in the web direction", "disturbance", i))
    return found


def outputs(line: Line, scenario: Scenario) -> list[Signal]:
    """The outputs: span tensions, roller surface speeds, dancer angles and slip modes."""
    from ..elements import Dancer

    found = [Signal(fmu_name(span.name, "tension"), "N", "span tension", "tension", k)
             for k, span in enumerate(line.spans)]
    found += [Signal(fmu_name(roller.name, "speed"), "m/s", "surface speed", "speed", i)
              for i, roller in enumerate(line.rollers)]
    found += [Signal(fmu_name(roller.name, "angle"), "rad", "dancer arm angle", "angle", i)
              for i, roller in enumerate(line.rollers) if isinstance(roller, Dancer)]
    found += [Signal(fmu_name(roller.name, "slip_mode"), "1", "0 stick, +1 web faster, -1 web slower", "slip mode", i)
              for i, roller in enumerate(line.rollers) if roller.cof is not None]
    return found

