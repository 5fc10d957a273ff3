"""The load-cell idler: an idler whose bearings sit on a load cell, the usual way a line
measures web tension (the worked example of docs/development.md, "Adding an element kind").

It turns like an idler (the kernel's idler behaviour, ``KIND_IDLER``); what it adds is a
reading. The web pulls the roller with ``F = t_out d_out - t_in d_in`` (``d`` the spans'
directions of travel, the kernel's ``RO_LOAD_X``, ``RO_LOAD_Y``). A cell measures the
component of ``F`` along its axis ``n``; with the wrap ``theta`` and the wrap bisector
``b``, ``(d_out - d_in) . n = 2 sin(theta / 2) cos(angle(n, b))``, so a cell calibrated
for the wrap reads the tension

    t_cell = F . n / (2 sin(theta / 2) cos(angle(n, b)))

which is the tension when both spans carry the same, and their mean when the cell's axis
lies on the bisector (then ``F . b = (t_in + t_out) sin(theta / 2)``).

The cell's amplifier filters its force (first order, time constant ``tau``): the filtered
force ``F_f`` is a state, ``tau dF_f/dt = F . n - F_f``, and the tension a drive reads is
``F_f / c``, ``c`` the calibration factor (default the geometry term above,
physics-notes 10). Tension controllers (:class:`webline.TensionTrim`,
:class:`webline.WinderTension`) read that reading inside the kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import LineDefinitionError
from .checks import _finite, _positive
from .idler import IDLER, Idler
from .spec import Kind, ResultColumn, quantity, slots


@dataclass(frozen=True, kw_only=True)
class LoadCellIdler(Idler):
    """An idler on a load cell that reads the web tension.

    Parameters
    ----------
    cell_angle : float, optional
        Direction of the cell's measuring axis [rad], counter-clockwise from the +x axis of
        the line's drawing; defaults to the wrap bisector (the usual mounting).
    time_constant : float, optional
        Time constant of the cell amplifier's first-order filter [s]; left out, the
        reading is the instantaneous force (no filter state).
    calibration : float, optional
        Calibration factor c [-]: the displayed tension is the (filtered) force over c.
        Defaults to the wrap's geometry term ``2 sin(wrap / 2) cos(angle to bisector)``
        (physics-notes 10), so a cell reads the span tension when both spans carry it.
    """

    cell_angle: float | None = quantity("angle", None)
    time_constant: float | None = quantity("time", None)
    calibration: float | None = quantity("dimensionless", None)

    kind = "load_cell"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.wrap is None:
            raise LineDefinitionError(self.name, "wrap", "must be given: the load cell's reading is calibrated "
                                      "for the wrap (2 t sin(wrap / 2))")
        if self.cell_angle is not None:
            _finite(self.name, "cell_angle", self.cell_angle)
        if self.time_constant is not None:
            _positive(self.name, "time_constant", self.time_constant)
        if self.calibration is not None:
            _positive(self.name, "calibration", self.calibration)


def _axis(series) -> tuple[float, float, float]:
    """The cell's axis (x, y) and the cosine of its angle to the wrap bisector."""
    bx, by = series.rp("RP_BISECTOR_X"), series.rp("RP_BISECTOR_Y")
    angle = series.element.cell_angle
    if angle is None:
        return bx, by, 1.0
    nx, ny = math.cos(angle), math.sin(angle)
    return nx, ny, nx * bx + ny * by


def cell_force(series) -> np.ndarray:
    """F . n [N]: the force the cell measures."""
    nx, ny, _ = _axis(series)
    return series.ro("RO_LOAD_X") * nx + series.ro("RO_LOAD_Y") * ny


def geometry_factor(wrap: float, cos_to_bisector: float) -> float:
    """The cell's geometry term ``2 sin(wrap / 2) cos(angle to bisector)``: its force per
    unit tension when both spans carry the same (physics-notes 10)."""
    return 2.0 * math.sin(0.5 * wrap) * cos_to_bisector


def calibration_of(cell: LoadCellIdler, cos_to_bisector: float) -> float:
    """The calibration factor: the given one, else the geometry term."""
    return cell.calibration if cell.calibration is not None else geometry_factor(cell.wrap, cos_to_bisector)


def cell_tension(series) -> np.ndarray:
    """The tension the calibrated cell displays, unfiltered [N] (the module's formula)."""
    _, _, cos_to_bisector = _axis(series)
    return cell_force(series) / calibration_of(series.element, cos_to_bisector)


def cell_reading(series) -> np.ndarray:
    """The filtered reading a drive sees, F_f / c [N]."""
    _, _, cos_to_bisector = _axis(series)
    return series.state("RI_CELL_FILTER") / calibration_of(series.element, cos_to_bisector)


LOAD_CELL = Kind(
    name="load_cell", element=LoadCellIdler, code=IDLER.code, kernel=IDLER.kernel, article="a load-cell idler",
    parts=IDLER.parts, states=IDLER.states + ("load cell filter",),
    ri=slots(("RI_CELL_FILTER", "state index of a load cell's filtered force, else -1 (unfiltered)"),),
    rp=slots(
        ("RP_CELL_AXIS_X", "load cell measuring axis (unit vector), x"),
        ("RP_CELL_AXIS_Y", "load cell measuring axis, y"),
        ("RP_CELL_INV_TAU", "1 / the load cell filter's time constant [1/s]"),
        ("RP_CELL_INV_CALIBRATION", "1 / the load cell's calibration factor"),
    ),
    results=(ResultColumn("load cell force", "N", cell_force, lambda r: r.interior),
             ResultColumn("load cell tension", "N", cell_tension, lambda r: r.interior),
             ResultColumn("load cell reading", "N", cell_reading,
                          lambda r: r.interior and r.ri("RI_CELL_FILTER") >= 0)),
)
