"""The unwind roll: the web leaves it, its radius shrinking (paper {3})."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _non_negative
from .roller import WoundRoll, roller_parts
from .spec import Kind, quantity


@dataclass(frozen=True, kw_only=True)
class Unwind(WoundRoll):
    """The unwind roll and its motor (paper {3}, radius as a state).

    Parameters
    ----------
    wound_in_tension : float, optional
        Tension the web was wound with [N]; the web leaves the roll at this strain
        (physics-notes 2). Defaults to the initial tension of span 1.
    """

    wound_in_tension: float | None = quantity("tension", None)

    kind = "unwind"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.radius <= self.core_radius:
            raise LineDefinitionError(
                self.name, "radius", f"must exceed core_radius ({self.core_radius} m)", self.radius
            )
        if self.wound_in_tension is not None:
            _non_negative(self.name, "wound_in_tension", self.wound_in_tension)



UNWIND = Kind(
    name="unwind", element=Unwind, code=0, kernel="KIND_UNWIND", article="an unwind roll",
    parts=roller_parts(wound=True, motor=True),
    states=("angular speed", "radius"),
    controllers=("dancer_trim", "torque", "speed_loop", "shaft_torque", "current", "tension_trim", "winder_tension"),
)
