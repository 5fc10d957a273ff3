"""The linear dancer's part of :mod:`webline.compile` (kinds/linear_dancer.py): its kernel
columns and states, its cylinder's pressure profile as load rows, its spans' shortest
lengths, and the tension it holds at rest (the default initial tension)."""

from __future__ import annotations

from .elements import STANDARD_GRAVITY, LinearDancer
from .errors import LineDefinitionError
from .kernel import layout as K
from .line import Line
from .scenario import Scenario


def linear_dancer_static_tension(dancer: LinearDancer, scenario: Scenario) -> float:
    """The tension the carriage holds at rest at its initial position, with the actuator at
    its force at t = 0 (the scenario's pressure profile, if it has one)."""
    pressures = scenario.pressures.get(dancer.name)
    pressure = None if pressures is None or dancer.bore is None else pressures.pressure_at(0.0)
    load = (dancer.actuator_force(pressure) + dancer.gravity_force(STANDARD_GRAVITY)
            - dancer.spring * dancer.initial_position)
    return load / (dancer.guide_in_rate + dancer.guide_out_rate)


def compile_linear_dancer(i, dancer: LinearDancer, scenario: Scenario, rp, ri, new_state) -> None:
    """The carriage's columns and states: m x'' = F - (guide_in t_in + guide_out t_out) - c x' - k x + m g_x."""
    rp[i, K.RP_GUIDE_IN] = dancer.guide_in_rate
    rp[i, K.RP_GUIDE_OUT] = dancer.guide_out_rate
    rp[i, K.RP_CARRIAGE_MASS] = dancer.carriage_mass
    rp[i, K.RP_CARRIAGE_DAMPING] = dancer.damping
    rp[i, K.RP_CARRIAGE_SPRING] = dancer.spring
    if dancer.name in scenario.pressures:
        # the cap-side pressure follows the scenario's profile: load rows (pressure_rows);
        # the back pressure on the annulus stays constant
        rp[i, K.RP_ACTUATOR_FORCE] = -dancer.back_pressure * dancer.annulus_area
    else:
        rp[i, K.RP_ACTUATOR_FORCE] = dancer.actuator_force()
    rp[i, K.RP_CARRIAGE_GRAVITY] = dancer.gravity_force(STANDARD_GRAVITY)
    rp[i, K.RP_TRAVEL_MIN] = dancer.travel_min
    rp[i, K.RP_TRAVEL_MAX] = dancer.travel_max
    ri[i, K.RI_CARRIAGE] = new_state(dancer.name, "carriage position", dancer.initial_position)
    ri[i, K.RI_CARRIAGE_RATE] = new_state(dancer.name, "carriage speed", 0.0)


def pressure_rows(line: Line, scenario: Scenario) -> list[tuple[int, int, tuple[float, float, float, float]]]:
    """A linear dancer's pressure profile as load rows of its actuator force: each linear
    piece of p(t) times the cylinders' piston area (F = n p A_bore, kinds/linear_dancer.py)."""
    rows = []
    for name, pressures in scenario.pressures.items():
        dancer = line.element(name)  # unknown names raise with suggestions
        if not isinstance(dancer, LinearDancer):
            raise LineDefinitionError(name, "pressure", "a pressure profile needs a linear dancer with a cylinder",
                                      dancer.kind)
        if dancer.bore is None:
            raise LineDefinitionError(name, "bore", "a pressure profile needs the cylinder's bore (this dancer's "
                                      "actuator is given as a force)")
        area = dancer.piston_area
        i = line.roller_index(name)
        rows += [(i, K.LOAD_ACTUATOR_FORCE, (p0 * area, start, end, rate * area))
                 for p0, start, end, rate in pressures.segments()]
    return rows


def check_carriage_travel(span, *rollers) -> None:
    """A span beside a linear dancer must keep a positive length at both of its stops."""
    for roller, guide in ((rollers[0], "guide_out_rate"), (rollers[1], "guide_in_rate")):
        if not isinstance(roller, LinearDancer):
            continue
        rate = getattr(roller, guide)
        shortest = min(span.length + rate * roller.travel_min, span.length + rate * roller.travel_max)
        if shortest <= 0.0:
            raise LineDefinitionError(
                span.name, "length",
                f"is too short for linear dancer '{roller.name}': at one of its stops the span would vanish; "
                "lengthen the span or narrow travel_min / travel_max", span.length)

