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
    retardation_time : float, optional
        Kelvin-Voigt retardation time d_r [s] of the web material (its viscosity over its
        modulus, eta / E): each span's tension is EA (e + d_r de/dt) (physics-notes 10);
        0 (the default): purely elastic.
    """

    modulus: float = quantity("modulus")
    width: float = quantity("length")
    thickness: float = quantity("length")
    density: float = quantity("density", 1390.0)
    roughness: float | None = quantity("length", None)
    retardation_time: float = quantity("time", 0.0)

    def __post_init__(self) -> None:
        for name in ("modulus", "width", "thickness", "density"):
            _positive("web", name, getattr(self, name))
        if self.roughness is not None:
            _non_negative("web", "roughness", self.roughness)
        _non_negative("web", "retardation_time", self.retardation_time)

    @property
    def EA(self) -> float:
        """Axial stiffness E * width * thickness [N]."""
        return self.modulus * self.width * self.thickness

