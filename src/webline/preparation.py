"""Making a run's compiled kernels ready before it is timed, and timing what numba
compiles: the compile time of a run kept apart from its engine time (issue 14).

:class:`Preparation` compiles (or loads from numba's disk cache) each kernel a run
calls, before the timed call, for the exact argument types of that call
(:mod:`webline.kernel.loading`); :class:`CompileTimer` times the compiles a driver still
makes on first call inside its own clock (the adaptive one), from numba's
``"numba:compile"`` event; :func:`adaptive_kernels` lists the kernels the adaptive driver
calls at every step, with arguments of its types.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .compile import CompiledLine
from .kernel import layout as K


class Preparation:
    """The compiled kernels a run needs, made ready before the timed call
    (:mod:`webline.kernel.loading`), and the seconds it took: compiling, or loading from
    numba's disk cache.

    Parameters
    ----------
    on_stage : callable or None
        Told ``"compiling"``, ``"loading"`` or ``"compiling or loading"`` before a kernel
        is made ready (:func:`webline.simulate.simulate`'s ``on_stage``).
    """

    def __init__(self, on_stage: Callable[[str], None] | None):
        self.on_stage = on_stage
        self.compile_time = 0.0
        self.load_time = 0.0

    def make_ready(self, dispatcher, arguments: tuple, generating: float = 0.0) -> None:
        """Compile or load ``dispatcher`` for ``arguments``' types, adding the seconds to
        ``compile_time`` or ``load_time`` (``generating``: seconds spent generating its
        source, part of its compile)."""
        from .kernel import loading

        state = loading.readiness(dispatcher, arguments)
        if state == "in memory":  # compiled earlier in this process: nothing to do, nothing to count
            return
        if self.on_stage is not None:
            self.on_stage({"to compile": "compiling", "cached": "loading"}.get(state, "compiling or loading"))
        seconds, compiled = loading.make_ready(dispatcher, arguments)
        if compiled:
            self.compile_time += seconds + generating  # generating a topology's source is part of its compile
        else:
            self.load_time += seconds + generating


class CompileTimer:
    """numba's compiles inside a block, timed (numba's ``"numba:compile"`` event, outermost
    compiles only): what a driver that compiles its kernels on first call, the adaptive
    one, spent compiling rather than integrating. Loads from the disk cache are not
    compiles and are not counted."""

    def __enter__(self):
        from numba.core import event

        self._listener = event.TimingListener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc) -> None:
        from numba.core import event

        event.unregister("numba:compile", self._listener)

    @property
    def seconds(self) -> float:
        """Seconds numba spent compiling inside the block."""
        return self._listener.duration if self._listener.done else 0.0


def adaptive_kernels(compiled: CompiledLine) -> list[tuple[object, tuple]]:
    """The compiled functions the adaptive driver calls at every step, with arguments of
    the types it calls them with (:class:`webline.adaptive._AdaptiveRun`).

    Parameters
    ----------
    compiled : CompiledLine
        The run's compiled line and scenario.

    Returns
    -------
    list of (dispatcher, tuple)
    """
    from .kernel.events import EVENT_SLOTS, switching_functions
    from .kernel.integrate import record_roller_outputs
    from .kernel.rhs import line_rhs

    args = compiled.kernel_args()
    ri, rp, si, sp, gp = args[:5]
    n_r, n_s, n_y = ri.shape[0], si.shape[0], compiled.y0.shape[0]
    y = compiled.y0.copy()
    stuck, direction, slip_mode = np.zeros(n_r, dtype=np.int64), np.zeros(n_r), np.zeros(n_r, dtype=np.int64)
    ro, so, dy = np.zeros((n_r, K.N_RO)), np.zeros((n_s, K.N_SO)), np.zeros(n_y)
    g = np.zeros(EVENT_SLOTS * n_r)
    return [
        (line_rhs, (0.0, y, dy, *args, stuck, direction, slip_mode, ro, so)),
        (switching_functions, (0.0, y, dy, *args, stuck, direction, slip_mode, ro, so, g)),
        (record_roller_outputs, (0.0, y, ri, rp, si, gp, ro, stuck, slip_mode, so)),
    ]


__all__ = ["CompileTimer", "Preparation", "adaptive_kernels"]
