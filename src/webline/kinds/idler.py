"""The idler: an undriven roller turned by the web (paper {6})."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _positive
from .parts import BandBrake
from .roller import Roller, roller_parts
from .spec import Kind, part, quantity


@dataclass(frozen=True, kw_only=True)
class Idler(Roller):
    """An undriven roller (paper {6}) with a bearing.

    Parameters
    ----------
    inertia : float
        Rotational inertia J about the shaft [kg m^2].
    band_brake : BandBrake, optional
        A hanging-weight cloth brake on the roller (the paper's parasitic torque).
    """

    inertia: float = quantity("inertia")
    band_brake: BandBrake | None = part(BandBrake)

    kind = "idler"

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self.name, "inertia", self.inertia)
        if self.band_brake is not None and not isinstance(self.band_brake, BandBrake):
            raise LineDefinitionError(self.name, "band_brake", "must be a BandBrake", self.band_brake)



IDLER = Kind(
    name="idler", element=Idler, code=1, kernel="KIND_IDLER", article="an idler",
    parts=roller_parts(band_brake=True),
    states=("angular speed",),
)
