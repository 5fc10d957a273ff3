"""webline: simulation of roll-to-roll web lines, with slip between web and rollers.

The specification is "Modeling slip between a web and a roller" (Oklahoma State
University, Euclid Web Line). A line is an ordered path of rollers and spans
(:class:`Line`); a :class:`Scenario` says how it is run; :func:`simulate` runs it
on the compiled fixed-step RK4 engine and returns a :class:`Result`.

>>> from webline.examples.ewl import ewl_line, ewl_startup_scenario
>>> result = simulate(ewl_line(), ewl_startup_scenario())          # doctest: +SKIP
>>> result.to_pandas()["tension span 8 [N]"].describe()             # doctest: +SKIP
"""

from .control import ConstantCurrent, DancerTrim, IdealSpeed, ShaftTorque, SpeedLoop, TorqueControl
from .elements import (
    BandBrake, Bearing, Dancer, DrivenRoller, FrictionBrake, Idler, Motor, Rewind, Span, Unwind, Web,
)
from .errors import LineDefinitionError, SimulationError, WeblineError
from .line import Line
from .profile import SpeedProfile
from .result import Result
from .scenario import DwivedulaPagilla, Scenario, TorqueDisturbance
from .simulate import simulate
from .stability import StepAccuracyWarning
from .adaptive import simulate_adaptive

__version__ = "0.1.0"

__all__ = [
    "BandBrake", "Bearing", "ConstantCurrent", "Dancer", "DwivedulaPagilla", "DancerTrim", "DrivenRoller", "FrictionBrake", "Idler", "IdealSpeed", "Line",
    "LineDefinitionError", "Motor", "Result", "Rewind", "Scenario", "ShaftTorque", "SimulationError",
    "Span", "SpeedLoop", "SpeedProfile", "StepAccuracyWarning", "TorqueControl", "TorqueDisturbance", "Unwind",
    "Web", "WeblineError", "simulate", "simulate_adaptive",
]
