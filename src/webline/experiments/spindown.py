"""Spin-down test: identify a roller's bearing friction from its coast-down speed.

The roller is spun up, released, and its speed recorded while it coasts to rest.
With no web on it the only torque is bearing friction, so (physics-notes 5)

    J domega/dt = -M_c sgn(omega) - B omega

and three closed forms are fitted to the measured ``omega(t)``:

* ``"viscous"``   ``omega = omega0 exp(-(B/J) t)``                         # paper {19}
* ``"coulomb"``   ``omega = omega0 - (M_c/J) t`` until it stops at
  ``t_s = J omega0 / M_c`` (the paper's constant-deceleration fit)          # physics-notes 5
* ``"combined"``  ``omega = (omega0 + M_c/B) exp(-B t/J) - M_c/B``, stopping at
  ``t_s = (J/B) ln(1 + B omega0 / M_c)``                                     # physics-notes 5

Fitting is nonlinear least squares on ``omega(t)`` (not on ``ln omega`` or on a
differentiated signal, which would weight the noise differently per model and make
the models' residuals incomparable). Several runs share the friction parameters and
each run has its own ``omega0``. The better model is the one with the lowest Bayesian
information criterion, ``BIC = N ln(RSS/N) + k ln N`` (``k`` counts every fitted
parameter, the ``omega0`` of each run included); see :func:`fit_spindown` for why BIC
rather than AIC. The paper found the EWL idler's friction to be Coulomb.

Typical use::

    from webline.experiments import fit_spindown_table
    result = fit_spindown_table("spindown_cold.csv", time_column="time [s]",
                                speed_column=["run 1 [FPM]", "run 2 [FPM]"],
                                radius=1.5, radius_unit="in", inertia=3.5e-3)
    result.best.model, result.best.parameters
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..errors import LineDefinitionError
from .spindown_data import (  # noqa: F401  re-exported
    DEFAULT_STOP_FRACTION, MIN_POINTS_PER_RUN, SpinDownTrace, angular_speed_factor, read_spindown_traces,
    truncate_at_stop,
)

MODEL_NAMES = ("viscous", "coulomb", "combined")
CRITERIA = ("bic", "aic")


# -- data -----------------------------------------------------------------------------


# -- models ---------------------------------------------------------------------------
def _decay_integral(rate: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``phi = (1 - e^{-b t}) / b`` and ``d phi / d b``, stable as ``b -> 0`` (``phi -> t``)."""
    x = rate * t
    small = np.abs(x) < 1e-4
    safe_rate = rate if rate != 0.0 else 1.0
    decay = np.exp(-x)
    phi = np.where(small, t * (1 - x / 2 + x * x / 6), -np.expm1(-x) / safe_rate)
    dphi = np.where(small, t * t * (-0.5 + x / 3 - x * x / 8), (t * decay - phi) / safe_rate)
    return phi, dphi


def _model_speed(model: str, shape: np.ndarray, omega0: float, t: np.ndarray,
                 with_jacobian: bool = False):
    """Angular speed of one run and, optionally, its derivatives.

    ``shape`` holds the friction parameters in per-inertia form: ``[B/J]`` (viscous),
    ``[M_c/J]`` (Coulomb) or ``[B/J, M_c/J]`` (combined). Returns ``omega`` and, with
    ``with_jacobian``, ``(d omega / d shape, d omega / d omega0)``.
    """
    if model == "viscous":  # paper {19}
        rate = shape[0]
        decay = np.exp(-rate * t)
        omega = omega0 * decay
        if not with_jacobian:
            return omega
        return omega, (-t * omega)[:, None], decay
    if model == "coulomb":  # physics-notes 5: straight line, then at rest
        deceleration = shape[0]
        omega = omega0 - deceleration * t
        moving = omega > 0
        omega = np.where(moving, omega, 0.0)
        if not with_jacobian:
            return omega
        return omega, np.where(moving, -t, 0.0)[:, None], moving.astype(float)
    if model == "combined":  # physics-notes 5, written as omega0 e^{-bt} - c (1 - e^{-bt})/b
        rate, deceleration = shape
        decay = np.exp(-rate * t)
        phi, dphi = _decay_integral(rate, t)
        omega = omega0 * decay - deceleration * phi
        moving = omega > 0
        omega = np.where(moving, omega, 0.0)
        if not with_jacobian:
            return omega
        d_rate = -t * omega0 * decay - deceleration * dphi
        d_shape = np.column_stack([d_rate, -phi]) * moving[:, None]
        return omega, d_shape, decay * moving
    raise ValueError(model)


def _stop_time(model: str, shape: np.ndarray, omega0: float) -> float:
    """Time [s] at which the model roller comes to rest (``inf`` for pure viscous decay)."""
    if model == "viscous":
        return math.inf
    if model == "coulomb":  # physics-notes 5: t_s = J omega0 / M_c
        return omega0 / shape[0] if shape[0] > 0 else math.inf
    rate, deceleration = shape
    if deceleration <= 0:
        return math.inf
    if rate * omega0 / deceleration < 1e-12:
        return omega0 / deceleration
    return math.log1p(rate * omega0 / deceleration) / rate  # physics-notes 5


_SHAPE_NAMES = {"viscous": ("B/J",), "coulomb": ("M_c/J",), "combined": ("B/J", "M_c/J")}
_RATIO_KEYS = {"B/J": "B/J [1/s]", "M_c/J": "M_c/J [rad/s^2]"}
_PHYSICAL_KEYS = {"B/J": "B [N m s/rad]", "M_c/J": "M_c [N m]"}


# -- results --------------------------------------------------------------------------
def _json_number(value: float) -> float | None:
    """JSON has no inf/NaN: report those as null."""
    value = float(value)
    return value if math.isfinite(value) else None


@dataclass(frozen=True)
class SpinDownFit:
    """One friction model fitted to all runs.

    Attributes
    ----------
    model : str
        ``"viscous"``, ``"coulomb"`` or ``"combined"``.
    parameters : dict of str to float
        Friction parameters with units in the key: always the per-inertia ratios
        ``"B/J [1/s]"`` and/or ``"M_c/J [rad/s^2]"``; with the inertia given also
        ``"B [N m s/rad]"`` and/or ``"M_c [N m]"``.
    shape, shape_stderr : tuple of float
        The fitted per-inertia parameters in model order (``B/J``, ``M_c/J``) and
        their standard errors.
    inertia : float or None
        Roller inertia [kg m^2] used for ``B`` and ``M_c``.
    stderr : dict of str to float
        Standard error of each entry of ``parameters`` (same keys), from the
        covariance ``s^2 (J^T J)^-1`` of the linearised least-squares problem with
        ``s^2 = RSS / (N - k)``. The inertia is taken as exact.
    initial_speeds, initial_speed_stderr : tuple of float
        Fitted ``omega0`` [rad/s] of each run (at its first sample) and its standard error.
    stop_times : tuple of float
        When the model says each run comes to rest [s, from the run's first sample];
        ``inf`` for viscous decay.
    residual_rms : float
        ``sqrt(RSS / N)`` [rad/s].
    aic, bic : float
        ``N ln(RSS/N) + 2k`` and ``N ln(RSS/N) + k ln N``.
    n_points, n_parameters : int
        ``N`` samples used and ``k`` parameters fitted (friction + one ``omega0`` per run).
    at_bound : tuple of str
        Friction parameters that ended on their bound 0 (their standard error is
        only indicative there: the model without that term fits as well).
    """

    model: str
    shape: tuple[float, ...]
    shape_stderr: tuple[float, ...]
    inertia: float | None
    initial_speeds: tuple[float, ...]
    initial_speed_stderr: tuple[float, ...]
    residual_rms: float
    aic: float
    bic: float
    n_points: int
    n_parameters: int
    at_bound: tuple[str, ...] = ()
    parameters: dict[str, float] = field(init=False)
    stderr: dict[str, float] = field(init=False)

    def __post_init__(self) -> None:
        parameters, stderr = {}, {}
        for name, value, error in zip(_SHAPE_NAMES[self.model], self.shape, self.shape_stderr):
            parameters[_RATIO_KEYS[name]], stderr[_RATIO_KEYS[name]] = value, error
        if self.inertia is not None:
            for name, value, error in zip(_SHAPE_NAMES[self.model], self.shape, self.shape_stderr):
                key = _PHYSICAL_KEYS[name]
                parameters[key], stderr[key] = value * self.inertia, error * self.inertia
        object.__setattr__(self, "parameters", parameters)
        object.__setattr__(self, "stderr", stderr)

    @property
    def viscous_rate(self) -> float:
        """``B/J`` [1/s] (0 for the Coulomb model)."""
        return self.shape[0] if self.model != "coulomb" else 0.0

    @property
    def coulomb_deceleration(self) -> float:
        """``M_c/J`` [rad/s^2] (0 for the viscous model)."""
        return {"viscous": 0.0, "coulomb": self.shape[0], "combined": self.shape[-1]}[self.model]

    @property
    def viscous_coefficient(self) -> float | None:
        """``B`` [N m s/rad], or None without the inertia."""
        return None if self.inertia is None else self.viscous_rate * self.inertia

    @property
    def coulomb_torque(self) -> float | None:
        """``M_c`` [N m], or None without the inertia."""
        return None if self.inertia is None else self.coulomb_deceleration * self.inertia

    @property
    def stop_times(self) -> tuple[float, ...]:
        return tuple(_stop_time(self.model, np.asarray(self.shape), w0) for w0 in self.initial_speeds)

    def angular_speed(self, time, run: int = 0) -> np.ndarray:
        """Model angular speed [rad/s] of run number ``run`` at ``time`` [s from its first sample]."""
        t = np.asarray(time, dtype=float)
        return _model_speed(self.model, np.asarray(self.shape), self.initial_speeds[run], t)

    def to_dict(self) -> dict:
        """Plain JSON-ready dictionary (inf and NaN become null)."""
        return {
            "model": self.model,
            "parameters": {k: _json_number(v) for k, v in self.parameters.items()},
            "stderr": {k: _json_number(v) for k, v in self.stderr.items()},
            "initial speeds [rad/s]": [_json_number(v) for v in self.initial_speeds],
            "initial speed stderr [rad/s]": [_json_number(v) for v in self.initial_speed_stderr],
            "stop times [s]": [_json_number(v) for v in self.stop_times],
            "residual rms [rad/s]": _json_number(self.residual_rms),
            "aic": _json_number(self.aic),
            "bic": _json_number(self.bic),
            "points": self.n_points,
            "parameters fitted": self.n_parameters,
            "at bound": list(self.at_bound),
        }


@dataclass(frozen=True)
class SpinDownResult:
    """The three friction models fitted to a set of spin-down runs.

    Attributes
    ----------
    models : dict of str to SpinDownFit
        ``"viscous"``, ``"coulomb"`` and ``"combined"``.
    best_model : str
        Name of the model with the lowest information criterion.
    criterion : str
        ``"BIC"`` (default) or ``"AIC"``.
    runs : tuple of SpinDownTrace
        The runs as fitted: times shifted to start at 0, samples after the stop cut.
    dropped_points : tuple of int
        Samples cut from each run at and after the stop.
    inertia : float or None
        Roller inertia [kg m^2] if given.
    """

    models: dict[str, SpinDownFit]
    best_model: str
    criterion: str
    runs: tuple[SpinDownTrace, ...]
    dropped_points: tuple[int, ...]
    inertia: float | None = None

    @property
    def best(self) -> SpinDownFit:
        """The fit of :attr:`best_model`."""
        return self.models[self.best_model]

    def summary(self) -> str:
        """A few lines for a terminal: each model's parameters, rms and criterion."""
        lines = [f"spin-down fit of {len(self.runs)} run(s), {self.best.n_points} samples; "
                 f"best model by {self.criterion}: {self.best_model}"]
        for name, fit in self.models.items():
            values = ", ".join(f"{k} = {v:.4g} +/- {fit.stderr[k]:.2g}" for k, v in fit.parameters.items())
            score = fit.bic if self.criterion == "BIC" else fit.aic
            lines.append(f"  {name:9s} {values}; rms {fit.residual_rms:.3g} rad/s; "
                         f"{self.criterion} {score:.1f}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """Plain JSON-ready dictionary."""
        return {
            "best model": self.best_model,
            "criterion": self.criterion,
            "inertia [kg m^2]": self.inertia,
            "runs": [
                {"label": run.label, "points used": int(run.time.size), "points dropped after stop": dropped,
                 "duration [s]": float(run.time[-1])}
                for run, dropped in zip(self.runs, self.dropped_points)
            ],
            "models": {name: fit.to_dict() for name, fit in self.models.items()},
        }


# -- fitting --------------------------------------------------------------------------
def _line_fits(runs: Sequence[SpinDownTrace]) -> tuple[float, float, list[float], list[float]]:
    """Starting values: Coulomb deceleration from straight lines, viscous rate from ln(omega)."""
    slopes, intercepts, log_slopes, log_intercepts = [], [], [], []
    for run in runs:
        slope, intercept = np.polyfit(run.time, run.angular_speed, 1)
        log_slope, log_intercept = np.polyfit(run.time, np.log(run.angular_speed), 1)
        slopes.append(slope), intercepts.append(intercept)
        log_slopes.append(log_slope), log_intercepts.append(math.exp(log_intercept))
    scale = max(float(np.max(r.angular_speed)) for r in runs)
    duration = max(float(r.time[-1]) for r in runs)
    tiny_rate = 1e-6 / duration
    deceleration = max(-float(np.mean(slopes)), tiny_rate * scale)
    rate = max(-float(np.mean(log_slopes)), tiny_rate)
    return deceleration, rate, [max(i, 1e-9 * scale) for i in intercepts], log_intercepts


def _fit_model(model: str, runs: Sequence[SpinDownTrace], starts: Sequence[np.ndarray],
               inertia: float | None) -> SpinDownFit:
    n_shape = len(_SHAPE_NAMES[model])
    n_runs = len(runs)
    sizes = [r.time.size for r in runs]
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    measured = np.concatenate([r.angular_speed for r in runs])
    n_points = measured.size
    n_parameters = n_shape + n_runs

    def residuals(p):
        return np.concatenate([
            _model_speed(model, p[:n_shape], p[n_shape + k], run.time) for k, run in enumerate(runs)
        ]) - measured

    def jacobian(p):
        jac = np.zeros((n_points, n_parameters))
        for k, run in enumerate(runs):
            rows = slice(offsets[k], offsets[k + 1])
            _, d_shape, d_omega0 = _model_speed(model, p[:n_shape], p[n_shape + k], run.time, True)
            jac[rows, :n_shape] = d_shape
            jac[rows, n_shape + k] = d_omega0
        return jac

    best = None
    for start in starts:
        solution = least_squares(residuals, start, jac=jacobian, bounds=(0.0, np.inf),
                                 x_scale="jac", method="trf", xtol=1e-12, ftol=1e-12, gtol=1e-12)
        if best is None or solution.cost < best.cost:
            best = solution
    p = best.x
    rss = float(np.sum(best.fun ** 2))
    # Exact synthetic data would give ln(0); floor the mean square at round-off level.
    floor = (1e-12 * float(np.max(np.abs(measured)))) ** 2
    mean_square = max(rss / n_points, floor)
    dof = n_points - n_parameters
    jac = jacobian(p)
    covariance = np.linalg.pinv(jac.T @ jac) * (rss / dof if dof > 0 else math.nan)
    errors = np.sqrt(np.clip(np.diag(covariance), 0.0, None))
    # least_squares reports which bounds are active at the optimum.
    at_bound = tuple(name for name, active in zip(_SHAPE_NAMES[model], best.active_mask[:n_shape])
                     if active != 0)
    log_likelihood_term = n_points * math.log(mean_square)
    return SpinDownFit(
        model=model,
        shape=tuple(float(v) for v in p[:n_shape]),
        shape_stderr=tuple(float(v) for v in errors[:n_shape]),
        inertia=inertia,
        initial_speeds=tuple(float(v) for v in p[n_shape:]),
        initial_speed_stderr=tuple(float(v) for v in errors[n_shape:]),
        residual_rms=math.sqrt(rss / n_points),
        aic=log_likelihood_term + 2 * n_parameters,
        bic=log_likelihood_term + n_parameters * math.log(n_points),
        n_points=n_points,
        n_parameters=n_parameters,
        at_bound=at_bound,
    )


def fit_spindown(traces: SpinDownTrace | Sequence[SpinDownTrace], *, inertia: float | None = None,
                 stop_threshold: float | None = None, criterion: str = "bic") -> SpinDownResult:
    """Fit viscous, Coulomb and combined bearing friction to spin-down runs.

    Each run keeps its samples up to (not including) the first one at or below
    ``stop_threshold``, and its time is counted from its first sample. All runs share
    the friction parameters; each has its own initial speed ``omega0``. The models are
    fitted by bounded nonlinear least squares on ``omega(t)`` (friction parameters
    >= 0) and compared by an information criterion.

    Parameters
    ----------
    traces : SpinDownTrace or sequence of SpinDownTrace
        The runs, e.g. the paper's four cold (or four warm) traces.
    inertia : float, optional
        Roller inertia J [kg m^2]. With it the fits also report ``B`` [N m s/rad] and
        ``M_c`` [N m]; without it only ``B/J`` [1/s] and ``M_c/J`` [rad/s^2], which is
        all a spin-down test measures.
    stop_threshold : float, optional
        Speed at or below which the roller counts as stopped, in the unit each trace
        was given in. Default: 1 % of the run's largest speed. Values below
        ``-stop_threshold`` are an error (the roller does not reverse).
    criterion : {"bic", "aic"}
        Model-selection criterion. The default, BIC (``N ln(RSS/N) + k ln N``),
        penalises each extra parameter by ``ln N`` instead of AIC's 2. The combined
        model contains both others, so on data from a pure model it always fits a
        little better by chance; with BIC the chance of then choosing it is below 1 %
        for a few hundred samples (5 to 10 % with AIC in the tests' cases), while a
        friction term that is really there lowers ``N ln(RSS/N)`` far more than ``ln N``.

    Returns
    -------
    SpinDownResult

    Raises
    ------
    LineDefinitionError
        No runs, negative speeds, fewer than three samples above the stop threshold,
        an unknown criterion, or a non-positive inertia.
    """
    element = "spin-down fit"
    runs_in = [traces] if isinstance(traces, SpinDownTrace) else list(traces)
    if not runs_in:
        raise LineDefinitionError(element, "traces", "at least one SpinDownTrace")
    for run in runs_in:
        if not isinstance(run, SpinDownTrace):
            raise LineDefinitionError(element, "traces",
                                      "SpinDownTrace objects (make them with SpinDownTrace.from_arrays)",
                                      type(run).__name__)
    key = str(criterion).strip().lower()
    if key not in CRITERIA:
        raise LineDefinitionError(element, "criterion", "'bic' or 'aic'", criterion)
    if inertia is not None and not (math.isfinite(inertia) and inertia > 0):
        raise LineDefinitionError(element, "inertia", "must be a positive inertia [kg m^2]", inertia)

    truncated = [truncate_at_stop(run, stop_threshold) for run in runs_in]
    runs = [run for run, _ in truncated]
    dropped = tuple(n for _, n in truncated)

    deceleration, rate, line_omega0, log_omega0 = _line_fits(runs)
    starts = {
        "viscous": [np.array([rate, *log_omega0])],
        "coulomb": [np.array([deceleration, *line_omega0])],
        # The combined model's valley is long and curved between its two limits:
        # start from each limit and keep the better optimum.
        "combined": [np.array([rate * 1e-3, deceleration, *line_omega0]),
                     np.array([rate, deceleration * 1e-3, *log_omega0]),
                     np.array([rate / 2, deceleration / 2, *line_omega0])],
    }
    models = {name: _fit_model(name, runs, starts[name], inertia) for name in MODEL_NAMES}
    score = (lambda f: f.bic) if key == "bic" else (lambda f: f.aic)
    # Ties (e.g. exact data) go to the model with fewer parameters.
    best_model = min(MODEL_NAMES, key=lambda name: (score(models[name]), models[name].n_parameters))
    return SpinDownResult(models=models, best_model=best_model, criterion=key.upper(),
                          runs=tuple(runs), dropped_points=dropped, inertia=inertia)


def fit_spindown_table(source, *, time_column: str, speed_column: str | Sequence[str],
                       time_unit: str | None = None, speed_unit: str | None = None,
                       run_column: str | None = None, radius: float | None = None,
                       radius_unit: str = "m", inertia: float | None = None,
                       stop_threshold: float | None = None, criterion: str = "bic") -> SpinDownResult:
    """Read spin-down runs from a CSV file or DataFrame and fit them (the CLI's entry point).

    Parameters
    ----------
    source, time_column, speed_column, time_unit, speed_unit, run_column, radius, radius_unit
        As in :func:`read_spindown_traces`.
    inertia, stop_threshold, criterion
        As in :func:`fit_spindown`; ``stop_threshold`` is in ``speed_unit``.

    Returns
    -------
    SpinDownResult
    """
    traces = read_spindown_traces(source, time_column=time_column, speed_column=speed_column,
                                  time_unit=time_unit, speed_unit=speed_unit, run_column=run_column,
                                  radius=radius, radius_unit=radius_unit)
    return fit_spindown(traces, inertia=inertia, stop_threshold=stop_threshold, criterion=criterion)


__all__ = ["CRITERIA", "DEFAULT_STOP_FRACTION", "MIN_POINTS_PER_RUN", "MODEL_NAMES", "SpinDownFit", "SpinDownResult",
           "SpinDownTrace", "angular_speed_factor", "fit_spindown", "fit_spindown_table", "read_spindown_traces"]
