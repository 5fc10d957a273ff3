"""The paper's experiments as analysis tools.

* :mod:`~webline.experiments.spindown`: bearing friction from a spin-down test
  (paper "Bearing Friction Experiment", physics-notes 5); its data (traces, CSV tables)
  in :mod:`~webline.experiments.spindown_data`.
* :mod:`~webline.experiments.cof`: web-roller coefficient of friction from capstan
  (belt) readings, R. J. Lynch's method (paper "Determining Coefficient of Friction").
* :mod:`~webline.experiments.parasitic`: the parasitic-torque (hanging weight) sweep
  of the EWL (physics-notes 6); its steady capstan thresholds in
  :mod:`~webline.experiments.steady_balance`.
* :mod:`~webline.experiments.calibrate`: fit line parameters to measured thresholds
  or traces, with uncertainties and feasible brackets
  (:mod:`~webline.experiments.feasible`); parameters named by :mod:`webline.paths`.
* :mod:`~webline.experiments.plots`: the paper's Figure 12 (data against the fits).

Every entry point takes plain arrays or a table (DataFrame or CSV path with column
names and units) and returns a dataclass with ``to_dict()`` for JSON.
"""

from . import calibrate, parasitic
from .cof import CapstanFrictionResult, capstan_friction, capstan_friction_table
from .plots import plot_spindown
from .spindown import (
    SpinDownFit,
    SpinDownResult,
    SpinDownTrace,
    angular_speed_factor,
    fit_spindown,
    fit_spindown_table,
    read_spindown_traces,
)

__all__ = [
    "CapstanFrictionResult", "SpinDownFit", "calibrate", "parasitic", "SpinDownResult", "SpinDownTrace",
    "angular_speed_factor", "capstan_friction", "capstan_friction_table", "fit_spindown",
    "fit_spindown_table", "plot_spindown", "read_spindown_traces",
]
