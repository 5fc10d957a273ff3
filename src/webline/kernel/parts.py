"""Which optional parts of the general right-hand side a line needs (issue 14's cold
start): plain Python on the layout's tables, so that deciding it loads no numba.

numba prunes a branch on whether an argument is None before it types the function, so
:func:`webline.kernel.rhs.line_rhs_at` given ``parts=None`` is compiled without the code
of the elements below; :data:`ALL_PARTS`, its default, compiles all of it.
"""

from __future__ import annotations

import numpy as np

from .layout import (
    CTRL_TENSION_TRIM, CTRL_WINDER_TENSION, GP_ANY_SLIP, GP_NIP_PROFILE, KIND_LINEAR_DANCER, RI_CELL_FILTER,
    RI_CONTROL, RI_KIND,
)

#: ``parts`` of line_rhs_at with every optional element's code: its default. numba types a
#: left-out argument passed on, and this global given, alike (``Literal[int](1)``), so the
#: general step (which gives it) and the plain callers (which leave it out of line_rhs,
#: refresh_outputs, check_outputs: each passes its own on) share one compile of the whole
#: right-hand side.
ALL_PARTS = 1


def needed_parts(ri, gp):
    """``parts`` for this line's right-hand side: None when the line has none of the
    optional elements (a slip model, a nip's force profile, a linear dancer, a tension
    control, a filtered load cell), else :data:`ALL_PARTS` (callers then leave the
    argument out).

    Leaving their code out makes the first run of a plain line such as the EWL compile
    about a quarter less (the slip fluxes alone take seconds). This is the one place
    that decides it, from the same tables whose entries the pruned branches test, so a
    line that has one of them always gets the code that runs it
    (``tests/test_rhs_parts.py``)."""
    needed = (bool(np.any(gp[..., GP_ANY_SLIP] != 0.0)) or bool(np.any(gp[..., GP_NIP_PROFILE] != 0.0))
              or bool(np.any(ri[..., RI_KIND] == KIND_LINEAR_DANCER))
              or bool(np.any((ri[..., RI_CONTROL] == CTRL_TENSION_TRIM) | (ri[..., RI_CONTROL] == CTRL_WINDER_TENSION)))
              or bool(np.any(ri[..., RI_CELL_FILTER] >= 0)))
    return ALL_PARTS if needed else None
