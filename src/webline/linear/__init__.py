"""Linear models of a line about a steady operating point, for tension-loop design.

:func:`linearize` returns a python-control ``StateSpace`` with named states, inputs and
outputs (docs/linear-models.md); ``webline linearize`` prints its poles and plots Bode
diagrams (:mod:`webline.linear.command`).
"""

from __future__ import annotations

from .model import LinearModelError, OperatingPoint, linearize, operating_point

__all__ = ["LinearModelError", "OperatingPoint", "linearize", "operating_point"]
