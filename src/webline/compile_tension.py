"""The tension controls' part of compiling a line (issue 15; physics-notes 2 and 10): a
load cell's axis, calibration and filter state, and the columns and states of a draw
control (:class:`~webline.control.TensionTrim`) or a winder tension control
(:class:`~webline.control.WinderTension`). Called by :func:`webline.compile.compile_line`;
their equations are in :mod:`webline.kernel.tension_control`.
"""

from __future__ import annotations

import math

from .control import TensionTrim
from .elements import LoadCellIdler, Unwind
from .errors import LineDefinitionError
from .kernel import layout as K
from .kinds import kind_of
from .kinds.load_cell import calibration_of


def compile_load_cell(i, cell, n_r, ri, rp, new_state, tension0) -> None:
    """A load cell's axis, calibration and (when it filters) its filter state, started at
    the force of the initial tension (kinds/load_cell.py)."""
    bx, by = rp[i, K.RP_BISECTOR_X], rp[i, K.RP_BISECTOR_Y]
    if cell.cell_angle is None:
        nx, ny = bx, by
    else:
        nx, ny = math.cos(cell.cell_angle), math.sin(cell.cell_angle)
    rp[i, K.RP_CELL_AXIS_X], rp[i, K.RP_CELL_AXIS_Y] = nx, ny
    calibration = calibration_of(cell, nx * bx + ny * by if cell.cell_angle is not None else 1.0)
    if not (math.isfinite(calibration) and abs(calibration) > 1e-12):
        raise LineDefinitionError(cell.name, "calibration", "must be given: the cell's axis is perpendicular to "
                                  "the wrap bisector, so the geometry term is 0", calibration)
    rp[i, K.RP_CELL_INV_CALIBRATION] = 1.0 / calibration
    if cell.time_constant is not None:
        if not 0 < i < n_r - 1:
            raise LineDefinitionError(cell.name, "time_constant", "a filtered load cell needs spans on both sides "
                                      "(not the first or last roller)", cell.time_constant)
        rp[i, K.RP_CELL_INV_TAU] = 1.0 / cell.time_constant
        force = tension0 * ((rp[i, K.RP_COS_OUT] - rp[i, K.RP_COS_IN]) * nx
                            + (rp[i, K.RP_SIN_OUT] - rp[i, K.RP_SIN_IN]) * ny)
        ri[i, K.RI_CELL_FILTER] = new_state(cell.name, "load cell filter", force)


#: The columns of a control table (kinds/controllers.py, TABLE_POINTS); the kernel reads
#: them as the slices RP_TABLE_X0:+8 and RP_TABLE_Y0:+8, so they must be consecutive.
_TABLE_X = (K.RP_TABLE_X0, K.RP_TABLE_X1, K.RP_TABLE_X2, K.RP_TABLE_X3, K.RP_TABLE_X4, K.RP_TABLE_X5,
            K.RP_TABLE_X6, K.RP_TABLE_X7)
_TABLE_Y = (K.RP_TABLE_Y0, K.RP_TABLE_Y1, K.RP_TABLE_Y2, K.RP_TABLE_Y3, K.RP_TABLE_Y4, K.RP_TABLE_Y5,
            K.RP_TABLE_Y6, K.RP_TABLE_Y7)
assert _TABLE_X == tuple(range(_TABLE_X[0], _TABLE_X[0] + 8)) and _TABLE_Y == tuple(range(_TABLE_Y[0], _TABLE_Y[0] + 8))


def _table_columns(i, rp, points) -> None:
    rp[i, K.RP_TABLE_N] = len(points)
    for k, (x, value) in enumerate(points):
        rp[i, _TABLE_X[k]] = x
        rp[i, _TABLE_Y[k]] = value


def _tension_cell(roller, controller, line) -> int:
    """The roller index of the load cell a tension control reads (checked)."""
    cell = line.element(controller.load_cell)  # unknown names raise with suggestions
    rollers = line.rollers
    if not isinstance(cell, LoadCellIdler):
        raise LineDefinitionError(roller.name, "control.load_cell", f"must name a load-cell idler (kind "
                                  f"\"load_cell\"), not {kind_of(cell).article}", controller.load_cell)
    j = rollers.index(cell)
    if not 0 < j < len(rollers) - 1:
        raise LineDefinitionError(roller.name, "control.load_cell", "must name a load cell with spans on both "
                                  "sides (not the first or last roller)", controller.load_cell)
    return j


def compile_tension_control(i, roller, controller, line, ri, rp, new_state, holding_torque) -> None:
    """Columns and states of a draw control (TensionTrim) or a winder tension control
    (WinderTension); their equations are in kernel/tension_control.py."""
    rp[i, K.RP_ANTI_WINDUP] = float(controller.anti_windup)
    if isinstance(controller, TensionTrim):
        j = _tension_cell(roller, controller, line)
        ri[i, K.RI_CONTROL] = K.CTRL_TENSION_TRIM
        ri[i, K.RI_TENSION_CELL] = j
        rp[i, K.RP_KP], rp[i, K.RP_KI] = controller.kp, controller.ki
        rp[i, K.RP_FEEDFORWARD] = float(controller.inertia_feedforward)
        rp[i, K.RP_SPEED_RATIO] = controller.speed_ratio
        rp[i, K.RP_TENSION_KP], rp[i, K.RP_TENSION_KI] = controller.kp_tension, controller.ki_tension
        # pulling faster raises the tension downstream of the cell's zone when the roller is after it
        rp[i, K.RP_TENSION_SENSE] = 1.0 if i > j else -1.0
        _table_columns(i, rp, controller.points)
        ri[i, K.RI_SPEED_INT] = new_state(roller.name, "speed loop integrator",
                                          holding_torque / rp[i, K.RP_TORQUE_PER_AMP])
        ri[i, K.RI_TENSION_INT] = new_state(roller.name, "tension trim integrator", 0.0)
        return
    ri[i, K.RI_CONTROL] = K.CTRL_WINDER_TENSION
    if isinstance(roller, Unwind) and (controller.taper != 0.0 or controller.table is not None):
        raise LineDefinitionError(roller.name, "control.taper", "taper tension applies at a rewind; an unwind "
                                  "holds a constant tension (give tension only)", controller.taper)
    rp[i, K.RP_TAPER_TENSION] = controller.tension if controller.tension is not None else 0.0
    rp[i, K.RP_TAPER] = controller.taper
    if controller.table is not None:
        _table_columns(i, rp, controller.table)
    rp[i, K.RP_INERTIA_COMP] = float(controller.inertia_compensation)
    rp[i, K.RP_FRICTION_COMP] = float(controller.friction_compensation)
    rp[i, K.RP_TENSION_SENSE] = -1.0 if isinstance(roller, Unwind) else 1.0
    if controller.diameter == "computed":
        rp[i, K.RP_DIAMETER_INV_TAU] = 1.0 / controller.diameter_time_constant
        rp[i, K.RP_DIAMETER_HOLD] = controller.diameter_hold_speed
        ri[i, K.RI_DIAMETER] = new_state(roller.name, "computed radius", roller.radius)
    if controller.direct:
        ri[i, K.RI_TENSION_CELL] = _tension_cell(roller, controller, line)
        rp[i, K.RP_TENSION_KP], rp[i, K.RP_TENSION_KI] = controller.kp, controller.ki
        ri[i, K.RI_TENSION_INT] = new_state(roller.name, "tension trim integrator", 0.0)
