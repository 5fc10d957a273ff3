"""Shared fixtures: small lines whose behaviour has a closed form."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest

from webline import Bearing, DrivenRoller, IdealSpeed, Idler, Line, Span, Web

#: A 2 mil x 6 in PET web: EA = 4.8e9 * 0.1524 * 50.8e-6 = 37,161 N.
WEB = Web(modulus=4.8e9, width=0.1524, thickness=50.8e-6, density=1390.0)


def ideal_roller(name: str, radius: float = 0.05) -> DrivenRoller:
    """A speed-prescribed roller: boundary of a test section."""
    return DrivenRoller(name=name, radius=radius, inertia=0.01, wrap=1.0)


def idler_section(bearing: Bearing = Bearing(), *, length_in: float = 1.0, length_out: float = 1.5,
                  radius: float = 0.0381, inertia: float = 3.5e-3) -> Line:
    """Ideal roller A -> span a -> idler -> span b -> ideal roller C."""
    return Line(
        web=WEB,
        elements=[
            ideal_roller("roller A"),
            Span(name="span a", length=length_in),
            Idler(name="idler", radius=radius, inertia=inertia, wrap=1.5, bearing=bearing),
            Span(name="span b", length=length_out),
            ideal_roller("roller C"),
        ],
    )


def ideal_control(ratio_a: float = 1.0, ratio_c: float = 1.0) -> dict:
    return {"roller A": IdealSpeed(speed_ratio=ratio_a), "roller C": IdealSpeed(speed_ratio=ratio_c)}


@pytest.fixture
def web() -> Web:
    return WEB
