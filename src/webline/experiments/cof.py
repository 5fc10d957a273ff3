"""Web-roller coefficient of friction from capstan (belt) readings.

R. J. Lynch's method, used for the paper's "Determining Coefficient of Friction
between Web and Roller" (0.24 on the rusty idler, 0.12 after cleaning): a strip of web
is wrapped over the stationary roller by an angle ``theta``, a known tension ``T1`` hangs
on the slack side and the tension ``T2`` needed to pull the strip over the roller is
read on the tight side. The capstan equation ``T2 = T1 e^{mu theta}`` (the same
relation as the paper's slip criterion {11}) gives per reading

    mu = ln(T2 / T1) / theta                                    # paper [12], {11}

Readings at several wraps are combined two ways: the mean (with standard deviation
and standard error) of the per-reading values, and a least-squares fit of one ``mu``
to ``ln(T2/T1) = mu theta`` through the origin, which weights each reading by its wrap
(a large wrap gives a large, precisely measured tension ratio).

The tensions only enter as a ratio, so they may be in any unit, as long as both sides
use the same one.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

import numpy as np

from ..errors import LineDefinitionError
from ..units import ANGLE_UNITS, unit_factor


def _angle_factor(unit: str, element: str) -> float:
    """Radians per ``unit`` (rad or deg; webline.units.ANGLE_UNITS)."""
    return unit_factor(unit, ANGLE_UNITS, "wrap unit", element)


def _json_number(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


@dataclass(frozen=True)
class CapstanFrictionResult:
    """Coefficient of friction from a set of capstan readings.

    Attributes
    ----------
    coefficients : tuple of float
        ``mu_i = ln(T2_i / T1_i) / theta_i`` of each reading.
    wraps : tuple of float
        Wrap angle of each reading [rad].
    tension_ratios : tuple of float
        ``T2_i / T1_i`` (tight over slack) of each reading.
    mean : float
        Mean of ``coefficients``.
    std : float or None
        Sample standard deviation (``ddof = 1``) of ``coefficients``; None for one reading.
    stderr : float or None
        Standard error of the mean, ``std / sqrt(n)``; None for one reading.
    fitted : float or None
        ``mu`` of the least-squares line ``ln(T2/T1) = mu theta`` through the origin
        (None unless requested).
    fitted_stderr : float or None
        Its standard error, ``sqrt(s^2 / sum theta^2)`` with ``s^2`` the residual
        variance on ``n - 1`` degrees of freedom; None for one reading.
    """

    coefficients: tuple[float, ...]
    wraps: tuple[float, ...]
    tension_ratios: tuple[float, ...]
    mean: float
    std: float | None
    stderr: float | None
    fitted: float | None = None
    fitted_stderr: float | None = None

    @property
    def n_readings(self) -> int:
        return len(self.coefficients)

    def summary(self) -> str:
        """A few lines for a terminal."""
        lines = [f"coefficient of friction from {self.n_readings} capstan reading(s)"]
        spread = "" if self.std is None else f", std {self.std:.3g}, stderr {self.stderr:.2g}"
        lines.append(f"  mean mu = {self.mean:.4g}{spread}")
        if self.fitted is not None:
            error = "" if self.fitted_stderr is None else f" +/- {self.fitted_stderr:.2g}"
            lines.append(f"  fitted mu (ln(T2/T1) = mu theta) = {self.fitted:.4g}{error}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """Plain JSON-ready dictionary."""
        return {
            "readings": [
                {"wrap [rad]": w, "tension ratio": r, "mu": m}
                for w, r, m in zip(self.wraps, self.tension_ratios, self.coefficients)
            ],
            "mean mu": self.mean,
            "std mu": _json_number(self.std),
            "stderr mu": _json_number(self.stderr),
            "fitted mu": _json_number(self.fitted),
            "fitted mu stderr": _json_number(self.fitted_stderr),
            "readings count": self.n_readings,
        }


def _readings(values, name: str, n: int | None) -> np.ndarray:
    element = "capstan readings"
    try:
        array = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise LineDefinitionError(element, name, "must be a number or a sequence of numbers") from None
    if array.ndim != 1:
        raise LineDefinitionError(element, name, "must be one value per reading", f"shape {array.shape}")
    if n is not None and array.size == 1 and n > 1:
        array = np.full(n, array[0])  # one wrap for every reading
    if n is not None and array.size != n:
        raise LineDefinitionError(element, name, f"must have one value per reading ({n})", array.size)
    if array.size == 0:
        raise LineDefinitionError(element, name, "needs at least one reading")
    return array


def capstan_friction(tight_tension, slack_tension, wrap, *, wrap_unit: str = "rad",
                     fit_single: bool = True) -> CapstanFrictionResult:
    """Coefficient of friction from tight- and slack-side tensions over a known wrap.

    Parameters
    ----------
    tight_tension : float or array_like
        Tight-side tension ``T2`` of each reading (the pull that slides the web).
    slack_tension : float or array_like
        Slack-side tension ``T1`` of each reading (the hanging weight), in the same
        unit as ``tight_tension``.
    wrap : float or array_like
        Wrap angle ``theta`` of each reading, or one angle for all, in ``wrap_unit``;
        each must lie in (0, 2 pi) rad.
    wrap_unit : {"rad", "deg"}
        Unit of ``wrap``.
    fit_single : bool
        Also fit one ``mu`` to ``ln(T2/T1) = mu theta`` over all readings.

    Returns
    -------
    CapstanFrictionResult

    Raises
    ------
    LineDefinitionError
        A tension that is not positive and finite, a tight-side tension below the
        slack side, a wrap outside (0, 2 pi), an unknown unit, or mismatched lengths.
    """
    element = "capstan readings"
    tight = _readings(tight_tension, "tight tension", None)
    n = tight.size
    slack = _readings(slack_tension, "slack tension", n)
    theta = _readings(wrap, "wrap", n) * _angle_factor(wrap_unit, element)
    for i in range(n):
        reading = f"capstan reading {i + 1}"
        for name, value in (("tight tension", tight[i]), ("slack tension", slack[i])):
            if not (math.isfinite(value) and value > 0):
                raise LineDefinitionError(reading, name, "must be a positive finite tension", float(value))
        if tight[i] < slack[i]:
            raise LineDefinitionError(
                reading, "tight tension",
                f"must be >= the slack-side tension ({slack[i]:g}); are the two sides swapped?",
                float(tight[i]))
        if not (math.isfinite(theta[i]) and 0 < theta[i] < 2 * math.pi):
            raise LineDefinitionError(reading, "wrap", "must lie in (0, 2 pi) rad, i.e. (0, 360) deg",
                                      float(theta[i]) / _angle_factor(wrap_unit, element))

    log_ratio = np.log(tight / slack)
    mu = log_ratio / theta  # paper [12]: mu = ln(T2/T1) / theta
    mean = float(np.mean(mu))
    std = float(np.std(mu, ddof=1)) if n > 1 else None
    stderr = std / math.sqrt(n) if std is not None else None

    fitted = fitted_stderr = None
    if fit_single:
        # Least squares through the origin: minimise sum (ln(T2/T1) - mu theta)^2.
        sum_theta2 = float(np.sum(theta ** 2))
        fitted = float(np.sum(theta * log_ratio) / sum_theta2)
        if n > 1:
            residual_variance = float(np.sum((log_ratio - fitted * theta) ** 2)) / (n - 1)
            fitted_stderr = math.sqrt(residual_variance / sum_theta2)
    return CapstanFrictionResult(
        coefficients=tuple(float(v) for v in mu),
        wraps=tuple(float(v) for v in theta),
        tension_ratios=tuple(float(v) for v in tight / slack),
        mean=mean, std=std, stderr=stderr, fitted=fitted, fitted_stderr=fitted_stderr,
    )


def capstan_friction_table(source, *, tight_column: str, slack_column: str,
                           wrap_column: str | None = None, wrap: float | None = None,
                           wrap_unit: str = "rad", fit_single: bool = True) -> CapstanFrictionResult:
    """Read capstan readings from a CSV file or DataFrame and analyse them (the CLI's entry point).

    Parameters
    ----------
    source : pandas.DataFrame or str or pathlib.Path
        One row per reading.
    tight_column, slack_column : str
        Columns of tight-side and slack-side tension (same unit).
    wrap_column : str, optional
        Column of wrap angles in ``wrap_unit``; or give one ``wrap`` for all readings.
    wrap : float, optional
        Wrap angle of every reading, in ``wrap_unit``, when there is no wrap column.
    wrap_unit : {"rad", "deg"}
        Unit of the wrap angles.
    fit_single : bool
        As in :func:`capstan_friction`.

    Returns
    -------
    CapstanFrictionResult
    """
    import pandas as pd

    element = "capstan readings"
    if isinstance(source, pd.DataFrame):
        table = source
    elif isinstance(source, (str, bytes)) or hasattr(source, "__fspath__"):
        table = pd.read_csv(source)
    else:
        raise LineDefinitionError(element, "source", "a pandas DataFrame or the path of a CSV file",
                                  type(source).__name__)
    if (wrap_column is None) == (wrap is None):
        raise LineDefinitionError(element, "wrap", "give exactly one of wrap_column=... or wrap=...")
    columns = [tight_column, slack_column] + ([wrap_column] if wrap_column is not None else [])
    names = [str(c) for c in table.columns]
    for column in columns:
        if column not in table.columns:
            close = difflib.get_close_matches(str(column), names, n=3, cutoff=0.4)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            raise LineDefinitionError(element, "column", f"one of the table's columns {names}{hint}", column)
    wraps = table[wrap_column].to_numpy(float) if wrap_column is not None else wrap
    return capstan_friction(table[tight_column].to_numpy(float), table[slack_column].to_numpy(float),
                            wraps, wrap_unit=wrap_unit, fit_single=fit_single)
