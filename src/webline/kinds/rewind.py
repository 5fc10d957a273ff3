"""The rewind roll: the web is wound on it, its radius growing (paper {4})."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import LineDefinitionError
from .roller import WoundRoll, roller_parts
from .spec import Kind


@dataclass(frozen=True, kw_only=True)
class Rewind(WoundRoll):
    """The rewind roll and its motor (paper {4}, radius as a state)."""

    kind = "rewind"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.radius < self.core_radius:
            raise LineDefinitionError(
                self.name, "radius", f"must be >= core_radius ({self.core_radius} m)", self.radius
            )



REWIND = Kind(
    name="rewind", element=Rewind, code=4, kernel="KIND_REWIND", article="a rewind roll",
    parts=roller_parts(wound=True, motor=True),
    states=("angular speed", "radius"),
    controllers=("torque", "speed_loop", "shaft_torque", "current", "tension_trim", "winder_tension"),
)
