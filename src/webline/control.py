"""Drive controllers: how each motor-driven roller is commanded.

The paper gives no controllers; these are what a line engineer expects
(physics-notes section 2). Gains are in SI: current per speed error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import LineDefinitionError


def _check(owner: str, **values: float) -> None:
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
            raise LineDefinitionError(owner, name, "must be a finite number >= 0", value)


@dataclass(frozen=True, kw_only=True)
class SpeedLoop:
    """PI speed loop following the line-speed profile (the master / lead roller).

    ``current = kp * e + ki * integral(e) + feed-forward``, ``e = ratio * v_line - v``,
    with conditional-integration anti-windup at the motor's current limit.

    Parameters
    ----------
    kp : float
        Proportional gain [A per m/s].
    ki : float
        Integral gain [A per m].
    inertia_feedforward : bool
        Add the current that accelerates the roller's inertia along the profile.
    speed_ratio : float
        Surface speed reference as a multiple of the line speed (draw).
    """

    kp: float
    ki: float
    inertia_feedforward: bool = True
    speed_ratio: float = 1.0

    def __post_init__(self) -> None:
        _check("speed loop", kp=self.kp, ki=self.ki, speed_ratio=self.speed_ratio)


@dataclass(frozen=True, kw_only=True)
class IdealSpeed:
    """The roller's surface speed follows ``speed_ratio * v_line(t)`` exactly.

    Parameters
    ----------
    speed_ratio : float
        Surface speed over line speed (a draw: 1.001 pulls 0.1 % faster).
    """

    speed_ratio: float = 1.0

    def __post_init__(self) -> None:
        _check("ideal speed", speed_ratio=self.speed_ratio)


@dataclass(frozen=True, kw_only=True)
class DancerTrim:
    """Unwind speed loop whose reference is the line speed plus a dancer trim.

    The unwind surface-speed reference is ``v_line + kp_trim * (g0 - gamma) +
    ki_trim * integral(g0 - gamma)`` (equivalently an angular-speed reference
    ``v_line / R`` that follows the shrinking roll), and a PI speed loop turns it
    into motor current. A dancer below its set point means the web is being pulled
    out of the dancer faster than the unwind pays it out, so the unwind speeds up.

    Parameters
    ----------
    dancer : str
        Name of the dancer whose angle is watched (of a linear dancer: its carriage
        position; then the gains are per m, the set point in m).
    kp_trim : float
        [m/s per rad] ([m/s per m] for a linear dancer).
    ki_trim : float
        [m/s per rad s] ([m/s per m s] for a linear dancer).
    kp, ki : float
        Inner speed-loop gains [A per m/s], [A per m].
    setpoint : float
        Dancer angle set point [rad].
    inertia_feedforward : bool
        Add the current that accelerates the roll's inertia along the profile.
    """

    dancer: str
    kp_trim: float
    ki_trim: float
    kp: float
    ki: float
    setpoint: float = 0.0
    inertia_feedforward: bool = True

    def __post_init__(self) -> None:
        _check("dancer trim", kp_trim=self.kp_trim, ki_trim=self.ki_trim, kp=self.kp, ki=self.ki)


@dataclass(frozen=True, kw_only=True)
class TorqueControl:
    """Open-loop torque that would hold ``tension`` at the current roll radius.

    Motor torque ``tension * R`` braking at an unwind, pulling at a rewind.

    Parameters
    ----------
    tension : float
        The tension to hold [N].
    """

    tension: float

    def __post_init__(self) -> None:
        _check("torque control", tension=self.tension)


@dataclass(frozen=True, kw_only=True)
class ShaftTorque:
    """Open loop: a constant torque at the roller shaft, whatever the speed.

    The net drive torque delivered to the roller (after the gearbox), positive in the
    direction of web travel: a brake on an unwind is negative, a rewind's pull positive.
    No motor constant is used (the torque is given where it acts), so the roller needs
    no motor; a motor's inertia and damping still count if one is given.

    Parameters
    ----------
    torque : float
        [N m] at the roller shaft.
    """

    torque: float

    def __post_init__(self) -> None:
        if not (isinstance(self.torque, (int, float)) and math.isfinite(self.torque)):
            raise LineDefinitionError("shaft torque", "torque", "must be a finite torque [N m]", self.torque)


@dataclass(frozen=True, kw_only=True)
class ConstantCurrent:
    """Open loop: the drive holds a constant motor current.

    Shaft torque ``K_m u / GR`` (paper {3}, {4}, {7}; GR = shaft rotations per motor
    rotation, physics-notes 1), with ``u`` clipped to the motor's current limit.

    Parameters
    ----------
    current : float
        Commanded current u [A], positive driving the roller in the direction of web travel.
    """

    current: float

    def __post_init__(self) -> None:
        if not (isinstance(self.current, (int, float)) and math.isfinite(self.current)):
            raise LineDefinitionError("constant current", "current", "must be a finite current [A]", self.current)


Controller = SpeedLoop | IdealSpeed | DancerTrim | TorqueControl | ShaftTorque | ConstantCurrent
