"""The scheduled part of a linear dancer's actuator force: the rows of the load table
(di/df) of kind ``LOAD_ACTUATOR_FORCE``, a cylinder's pressure profile times its piston
area, one row per linear piece (compile.py). Like :func:`webline.kernel.friction.scheduled_loads`,
which leaves these rows alone."""

from __future__ import annotations

from .jit import numba

from .friction import in_window, window_level
from .layout import DF_END, DF_RATE, DF_START, DF_TORQUE, DI_KIND, DI_ROLLER, LOAD_ACTUATOR_FORCE


@numba.njit(cache=True, error_model="numpy")
def scheduled_actuator_force(i, t, di, df):
    """Roller i's scheduled actuator force at time t [N]: the sum of its rows of kind
    ``LOAD_ACTUATOR_FORCE`` that hold at t (:mod:`webline.kernel.load_window`)."""
    force = 0.0
    for d in range(di.shape[0]):
        if di[d, DI_ROLLER] == i and di[d, DI_KIND] == LOAD_ACTUATOR_FORCE and in_window(t, df[d, DF_START],
                                                                                      df[d, DF_END]):
            force += window_level(t, df[d, DF_START], df[d, DF_TORQUE], df[d, DF_RATE])
    return force
