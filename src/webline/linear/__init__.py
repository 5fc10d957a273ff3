"""Linear models of a line about a steady operating point, for tension-loop design.

:func:`linearize` returns a python-control ``StateSpace`` with named states, inputs and
outputs (docs/linear-models.md); ``webline linearize`` prints its poles and plots Bode
diagrams (:mod:`webline.cli.linear`). The names are imported on first use, so that
the command line's start-up loads no engine.
"""

from __future__ import annotations

import importlib

__all__ = ["LinearModelError", "OperatingPoint", "linearize", "operating_point"]


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module 'webline.linear' has no attribute {name!r}")
    return getattr(importlib.import_module(".model", __name__), name)
