"""The driven roller: a motor-driven roller such as the lead S-wrap roller (paper {7})."""

from __future__ import annotations

from dataclasses import dataclass

from .checks import _positive
from .parts import Motor
from .roller import Roller, roller_parts
from .spec import Kind, part, quantity


@dataclass(frozen=True, kw_only=True)
class DrivenRoller(Roller):
    """A motor-driven roller such as the lead S-wrap roller (paper {7}).

    Parameters
    ----------
    inertia : float
        Roller shaft inertia J_s [kg m^2] (the motor's is added through its gear).
    motor : Motor
        The drive. A scenario may instead prescribe the speed exactly
        (:class:`~webline.control.IdealSpeed`), then the motor is not used.
    """

    inertia: float = quantity("inertia")
    motor: Motor | None = part(Motor)

    kind = "driven"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)

    @property
    def total_inertia(self) -> float:
        """Shaft inertia plus reflected motor inertia [kg m^2]."""
        return self.inertia + (self.motor.reflected_inertia if self.motor else 0.0)



DRIVEN = Kind(
    name="driven", element=DrivenRoller, code=3, kernel="KIND_DRIVEN", article="a driven roller",
    parts=roller_parts(motor=True),
    states=("angular speed",),
    controllers=("speed_loop", "ideal", "shaft_torque", "current", "tension_trim"),
)
