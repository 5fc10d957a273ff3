"""webline: simulation of roll-to-roll web lines, with slip between web and rollers.

The specification is "Modeling slip between a web and a roller" (Oklahoma State
University, Euclid Web Line). A line is an ordered path of rollers and spans
(:class:`Line`); a :class:`Scenario` says how it is run; :func:`simulate` runs it
on the compiled fixed-step RK4 engine and returns a :class:`Result`.

>>> from webline.examples.ewl import ewl_line, ewl_startup_scenario
>>> result = simulate(ewl_line(), ewl_startup_scenario())          # doctest: +SKIP
>>> result.to_pandas()["tension span 8 [N]"].describe()             # doctest: +SKIP

The public names are imported on first use (PEP 562), so that ``import webline`` (and
the ``webline`` command's ``--help``) does not load numba and scipy before a run needs
them; ``from webline import simulate`` works as usual.

Compiled kernels are cached in one per-user folder, :func:`webline.cache.numba_cache_dir`
(``~/.cache/webline/numba`` on Linux), shared by the Python API, the ``webline``
command, ``make`` and a sweep's workers; ``NUMBA_CACHE_DIR`` set before the import
chooses another (docs/development.md, "The numba cache").
"""

from __future__ import annotations

import importlib
import sys
import types

from .cache import use_numba_cache

__version__ = "0.1.0"

use_numba_cache()  # before numba's first import, which reads NUMBA_CACHE_DIR once


#: public name -> the module that defines it
_PUBLIC = {
    "ConstantCurrent": "control", "DancerTrim": "control", "IdealSpeed": "control", "ShaftTorque": "control",
    "SpeedLoop": "control", "TorqueControl": "control",
    "TensionTrim": "control", "WinderTension": "control", "LoadCellIdler": "elements",
    "BandBrake": "elements", "Bearing": "elements", "Dancer": "elements", "DrivenRoller": "elements",
    "FrictionBrake": "elements", "Idler": "elements", "Motor": "elements", "Rewind": "elements",
    "Span": "elements", "Unwind": "elements", "Web": "elements",
    "LineDefinitionError": "errors", "SimulationError": "errors", "WeblineError": "errors",
    "Line": "line",
    "SpeedProfile": "profile",
    "Result": "result",
    "DwivedulaPagilla": "scenario", "Scenario": "scenario", "TorqueDisturbance": "scenario",
    "simulate": "simulate", "simulate_adaptive": "simulate",
    "Adaptive": "solvers", "RK4": "solvers",
    "ModelOptions": "scenario",
    "StepAccuracyWarning": "stability",
    "linearize": "linear",  # webline.linear (docs/linear-models.md)
    "LinearDancer": "elements",  # the linear dancer (kinds/linear_dancer.py)
}

__all__ = sorted(_PUBLIC)


def __getattr__(name: str):
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'webline' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # once imported, an ordinary attribute
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


class _Package(types.ModuleType):
    """The package module, keeping ``webline.simulate`` the function.

    Importing the submodule :mod:`webline.simulate` (as the engine's callers do) binds it
    to the package's attribute of the same name; with the public names imported lazily
    that would shadow the function, so the function of that module is bound instead (as
    the eager ``from .simulate import simulate`` did). The module stays in ``sys.modules``.
    """

    def __setattr__(self, name: str, value) -> None:
        if isinstance(value, types.ModuleType) and _PUBLIC.get(name) == name and hasattr(value, name):
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
