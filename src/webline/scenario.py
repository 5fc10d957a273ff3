"""A scenario: how the line is run (profile, controllers, disturbances, numerics)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from .control import Controller
from .errors import LineDefinitionError
from .profile import SpeedProfile


@dataclass(frozen=True, kw_only=True)
class TorqueDisturbance:
    """A torque applied to a roller over a time window.

    Parameters
    ----------
    element : str
        Roller name.
    torque : float
        [N m], positive in the direction of web travel (negative brakes the roller).
        It is applied as given, even to a stopped roller.
    start, end : float
        Window [s]; ``end`` defaults to never.
    """

    element: str
    torque: float
    start: float = 0.0
    end: float = math.inf

    def __post_init__(self) -> None:
        if not math.isfinite(self.torque):
            raise LineDefinitionError(self.element, "torque", "must be finite", self.torque)
        if not self.end > self.start:
            raise LineDefinitionError(self.element, "end", f"must be after start ({self.start} s)", self.end)


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """How a line is run.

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
        Fixed step [s]; default: half the largest stable step estimated from the line.
    output_interval : float, optional
        Time between saved samples [s]; default ``max(dt, duration / 2000)``.
    disturbances : sequence of TorqueDisturbance
        Torques applied to rollers over time windows.
    slip_model : str
        ``"none"`` (adhesion). Slip models arrive with the slip issue.
    name : str
        A label for reports.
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
    name: str = "scenario"

    def __post_init__(self) -> None:
        object.__setattr__(self, "disturbances", tuple(self.disturbances))
        object.__setattr__(self, "control", dict(self.control))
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
        if self.slip_model != "none":
            raise LineDefinitionError(
                "scenario", "slip_model", "must be 'none' (slip models are not implemented yet)",
                self.slip_model,
            )
