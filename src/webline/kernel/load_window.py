"""A scheduled load's window, once: where it acts and what it is there.

Plain Python (no numba) that works on scalars and on NumPy arrays alike:
:mod:`webline.kernel.friction` compiles these two functions for the engine
(``scheduled_loads``), and the Python layer evaluates them over a run's saved times
(:func:`webline.run_warnings.applied_torque`) without loading the compiler, so the two
cannot disagree about a window's edges.
"""

from __future__ import annotations


def in_window(t, start, end):
    """A load acts on ``[start, end)``: from its start, up to but not at its end."""
    return (start <= t) & (t < end)


def window_level(t, start, torque, rate):
    """Its level inside the window: ``torque + rate (t - start)`` (a ramp from its start)."""
    return torque + rate * (t - start)
