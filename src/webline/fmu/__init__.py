"""FMI 2.0 co-simulation export of a line and its scenario (docs/fmu.md).

:func:`build_fmu` writes the FMU (pythonfmu); :class:`webline.fmu.stepper.LineStepper`
is the stepping engine it runs on; ``webline fmu`` the command (:mod:`webline.cli.fmu`).
"""

from __future__ import annotations

from .build import build_fmu

__all__ = ["build_fmu"]
