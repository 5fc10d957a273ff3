"""The solvers :func:`webline.simulate` runs a scenario with: the numerics of a run,
apart from what the run does (the scenario) and what it runs on (the line).

As in diffrax and scipy's ``solve_ivp``, the solver is an argument of the one run call,
``simulate(line, scenario, solver=...)``, with a default that gives converged answers:

- :class:`RK4`, the compiled fixed-step classical Runge-Kutta engine (the paper's
  method: friction and slip modes decided once per step). Without a ``dt`` it takes
  the step below the estimated stability limit, and below the accuracy limit of the
  Whitworth and SFDR models while one of their rollers slips (physics-notes 8):
  :func:`webline.simulate.plan_step`. The default solver.
- :class:`Adaptive`, scipy's embedded Runge-Kutta (or implicit) methods with error
  control, every mode switch located to ``event_tolerance`` and restarted from
  (docs/integrators.md; :mod:`webline.adaptive`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import LineDefinitionError

#: scipy ``solve_ivp`` methods :class:`Adaptive` accepts.
ADAPTIVE_METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")


@dataclass(frozen=True, kw_only=True)
class RK4:
    """The compiled fixed-step classical Runge-Kutta engine.

    Parameters
    ----------
    dt : float, optional
        Fixed step [s]. Default: the scenario's ``dt`` if it gives one, else half the
        estimated largest stable step, with the accuracy-limited sub-steps of the
        Whitworth and SFDR models while they slip (:func:`webline.simulate.plan_step`).
        A step above the stability limit is refused.
    check_stability : bool
        Estimate the stable step (the default dt, and the check of a given one). Turn
        off only to study instability on purpose; ``dt`` must then be given.
    """

    dt: float | None = None
    check_stability: bool = True

    def __post_init__(self) -> None:
        if self.dt is not None and not (isinstance(self.dt, (int, float)) and math.isfinite(self.dt) and self.dt > 0):
            raise LineDefinitionError("RK4", "dt", "must be a positive step [s]", self.dt)

    @property
    def name(self) -> str:
        """``"RK4"``: the solver's name in a run's statistics."""
        return "RK4"


@dataclass(frozen=True, kw_only=True)
class Adaptive:
    """An adaptive integrator (scipy) that locates every mode switch (stick/slip,
    bearing stiction) to ``event_tolerance`` and restarts there (:mod:`webline.adaptive`).

    Parameters
    ----------
    rtol : float
        Relative error tolerance per step.
    atol : float or array_like
        Absolute error tolerance per step (an array: one per state).
    event_tolerance : float
        Width [s] to which each switch time is bracketed; the switch is applied at the
        bracket's right end.
    method : str
        A scipy ``solve_ivp`` method: ``"DOP853"`` (default), ``"RK45"``, ``"RK23"``,
        ``"Radau"``, ``"BDF"`` or ``"LSODA"`` (the implicit ones for a stiff line, e.g.
        the ``regularized`` slip model on a light web arc).
    max_step : float
        Largest step [s]; a switching function that crosses zero and back within one
        step is missed, which a finite ``max_step`` bounds.
    """

    rtol: float = 1e-8
    atol: float | np.ndarray = 1e-9
    event_tolerance: float = 1e-9
    method: str = "DOP853"
    max_step: float = math.inf

    def __post_init__(self) -> None:
        if self.method not in ADAPTIVE_METHODS:
            raise LineDefinitionError("Adaptive", "method", f"must be one of {sorted(ADAPTIVE_METHODS)}", self.method)
        for name in ("rtol", "event_tolerance"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise LineDefinitionError("Adaptive", name, "must be a positive number", value)
        atol = np.asarray(self.atol, dtype=float)
        if atol.size == 0 or not np.all(np.isfinite(atol)) or np.any(atol <= 0):
            raise LineDefinitionError("Adaptive", "atol", "must be positive (a number or one per state)", self.atol)
        if not (self.max_step > 0):
            raise LineDefinitionError("Adaptive", "max_step", "must be a positive time [s]", self.max_step)

    @property
    def name(self) -> str:
        """``"adaptive <method>"``: the solver's name in a run's statistics."""
        return f"adaptive {self.method}"


#: A solver :func:`webline.simulate` accepts.
Solver = RK4 | Adaptive

__all__ = ["ADAPTIVE_METHODS", "Adaptive", "RK4", "Solver"]
