"""The span: a free length of web between two rollers (paper {5}; {9}, {10} at a dancer)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import LineDefinitionError
from .checks import _positive
from .spec import Kind, quantity, text


@dataclass(frozen=True, kw_only=True)
class Span:
    """A free span of web between two rollers (paper {5}; {9}, {10} at a dancer).

    Parameters
    ----------
    name : str
        Unique element name (``"span 8"``).
    length : float
        Free length L [m] (at dancer angle 0 for a dancer's spans).
    EA : float, optional
        Axial stiffness [N]; defaults to the web's E * width * thickness.
    """

    name: str = text()
    length: float = quantity("length", file_optional=True)
    EA: float | None = quantity("force", None)

    kind = "span"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise LineDefinitionError("span", "name", "must be a non-empty string", self.name)
        _positive(self.name, "length", self.length)
        if self.EA is not None:
            _positive(self.name, "EA", self.EA)



SPAN = Kind(name="span", element=Span, code=None, kernel="", article="a span", states=("tension",))
