"""Compiled switching functions for the event-located adaptive integrator.

Every mode switch the fixed-step kernel decides per step (``switching.py``:
``update_stick_slip_modes``, ``update_friction_modes``, ``stop_at_zero_crossing``)
is written here as a scalar function of ``(t, y)`` that is negative while the
current mode holds and reaches zero where the switch happens. Roller ``i`` owns
three slots, so the slot of a switch names its roller and its kind:

- ``EVENT_SLOTS * i + SLOT_SLIP_POSITIVE``: (``stick_slip`` and ``dwivedula_pagilla``) sticking: ``t_out - e^{mu_s theta} t_in``
  (slip+ when it reaches 0); slipping with mode ``m``: ``-m (v_web - v_roller)``
  (re-stick when the slip velocity reaches 0);
- ``EVENT_SLOTS * i + SLOT_SLIP_NEGATIVE``: sticking: ``t_in - e^{mu_s theta} t_out``
  (slip- when it reaches 0);
- ``EVENT_SLOTS * i + SLOT_BEARING``: a Coulomb bearing turning in ``direction``:
  ``-direction omega`` (stops when it reaches 0); held by stiction:
  ``|torque| - breakaway`` (bearing M_s plus a band brake's hold; breaks away when it
  exceeds 0).

Slots that cannot switch hold -1.
"""

from __future__ import annotations

from .jit import numba

from .friction import breakaway_torque
from .outputs import check_state, span_tensions_around
from .layout import (
    CTRL_IDEAL, RI_CONTROL, RI_HAS_COULOMB, RI_OMEGA, RI_SLIP_MODEL, RO_SPEED, RO_TORQUE,
    RO_WEB_SPEED, SLIP_DWIVEDULA_PAGILLA, SLIP_STICK_SLIP,
)
from .rhs import line_rhs
from .slip import capstan_static

EVENT_SLOTS = 3
SLOT_SLIP_POSITIVE = 0
SLOT_SLIP_NEGATIVE = 1
SLOT_BEARING = 2


@numba.njit(cache=True, error_model="numpy")
def switching_functions(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction,
                        slip_mode, ro, so, g):
    """Evaluate the right-hand side at ``(t, y)`` (filling ``dy``, ``ro``, ``so``) and every
    switching function into ``g``; return ``check_state``'s ``(status, element)``."""
    line_rhs(t, y, dy, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so)
    n_r = ri.shape[0]
    for i in range(n_r):
        base = EVENT_SLOTS * i
        g[base + SLOT_SLIP_POSITIVE] = -1.0
        g[base + SLOT_SLIP_NEGATIVE] = -1.0
        g[base + SLOT_BEARING] = -1.0
        model = ri[i, RI_SLIP_MODEL]
        if model == SLIP_STICK_SLIP or model == SLIP_DWIVEDULA_PAGILLA:
            mode = slip_mode[i]
            if mode == 0:
                # the static capstan cone e^{-mu_s theta} <= t_out / t_in <= e^{mu_s theta}
                # (at an end roller against the section boundary's tension)
                limit = capstan_static(i, ri, rp, ro)
                t_in, t_out = span_tensions_around(i, y, si, gp, ri)
                g[base + SLOT_SLIP_POSITIVE] = t_out - limit * t_in
                g[base + SLOT_SLIP_NEGATIVE] = t_in - limit * t_out
            else:
                g[base + SLOT_SLIP_POSITIVE] = -mode * (ro[i, RO_WEB_SPEED] - ro[i, RO_SPEED])
        if ri[i, RI_HAS_COULOMB] != 0 and ri[i, RI_CONTROL] != CTRL_IDEAL:
            if stuck[i] != 0:
                torque = ro[i, RO_TORQUE]
                g[base + SLOT_BEARING] = abs(torque) - breakaway_torque(i, torque, ri, rp, ro)
            elif direction[i] != 0.0:
                g[base + SLOT_BEARING] = -direction[i] * y[ri[i, RI_OMEGA]]
    return check_state(y, ri, rp, si, gp, ro)

