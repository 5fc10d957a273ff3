"""The web material, uniform along the line (not an element kind: every line has one)."""

from __future__ import annotations

from dataclasses import dataclass

from .checks import _non_negative, _positive
from .spec import quantity


@dataclass(frozen=True, kw_only=True)
class Web:
    """The web material, uniform along the line.

    Parameters
    ----------
    modulus : float
        Young's modulus E [Pa].
    width : float
        Web width [m].
    thickness : float
        Web thickness h [m]; sets the unwind/rewind radius rate (physics-notes 2).
    density : float
        Material density [kg/m^3]; sets the wound roll's inertia.
    roughness : float, optional
        RMS surface roughness Rq [m], used by air entrainment (physics-notes 4).
        ``None`` (the default): not given; ``0``: perfectly smooth.
    """

    modulus: float = quantity("modulus")
    width: float = quantity("length")
    thickness: float = quantity("length")
    density: float = quantity("density", 1390.0)
    roughness: float | None = quantity("length", None)

    def __post_init__(self) -> None:
        for name in ("modulus", "width", "thickness", "density"):
            _positive("web", name, getattr(self, name))
        if self.roughness is not None:
            _non_negative("web", "roughness", self.roughness)

    @property
    def EA(self) -> float:
        """Axial stiffness E * width * thickness [N]."""
        return self.modulus * self.width * self.thickness

