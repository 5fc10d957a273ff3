"""Calibration: fit chosen parameters of a line to measured slip thresholds or speed traces.

Parameters are named by a path into the line: ``"idler 9.wrap"``,
``"idler 9.band_brake.cof"``, ``"idler 9.bearing.coulomb"``, ``"idler 9.roughness"``,
``"web.modulus"`` (element name, then dataclass fields; SI values). Observations:

* :class:`ThresholdObservation`: an **interval-censored** threshold, e.g. "no slip at
  1.745 lbf, slip at 2.245 lbf": the threshold lies somewhere in the interval and the
  data say nothing about where.
* :class:`TraceObservation`: a measured roller speed trace with its noise level.

:func:`calibrate` minimises the sum of squared scaled residuals with
``scipy.optimize.least_squares`` (trust region, bounds):

* a threshold's residual is ``(predicted - midpoint) / s`` with ``s = width / sqrt(12)``,
  the standard deviation of a uniform distribution over the interval;
* a trace's residuals are ``(simulated - measured) / sigma`` at the samples.

**What the uncertainties mean.** ``stderr`` comes from the Jacobian of the scaled
residuals, ``cov = (J^T J)^{-1}``. For traces with independent noise it is the usual
least-squares standard error. For thresholds it only says how far a parameter moves when
a predicted threshold moves by about a third of its interval's width: it is *not* a
confidence interval, because an interval-censored observation has no error
distribution to speak of (every value inside fits exactly as well). The honest
statement for thresholds is the **feasible bracket** (:attr:`Calibration.brackets`):
the range of each parameter for which some values of the other fitted parameters (within
their bounds) put every predicted threshold inside its interval: a profile of the 0/1
likelihood of interval-censored data. With as many thresholds as parameters the fit is
exact (zero residual at the midpoints) and the brackets are the whole story.

Thresholds are predicted by the steady capstan balance
(:func:`webline.experiments.parasitic.steady_thresholds`, milliseconds, the default) or by
bisection on full simulations (``method="simulate"``, seconds per threshold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..errors import LineDefinitionError
from ..line import Line
from ..paths import apply, get_parameter, set_parameter
from ..scenario import Scenario
from ..units import LBF
from .feasible import OPEN_END_MARGIN, feasible_brackets  # noqa: F401  OPEN_END_MARGIN re-exported
from . import parasitic as P


# parameter paths: webline.paths (get_parameter, set_parameter, apply; re-exported here)


# -- what is fitted, and to what --------------------------------------------------------------------

@dataclass(frozen=True)
class FitParameter:
    """A parameter to fit: its path, start value and bounds (SI).

    Parameters
    ----------
    path : str
        e.g. ``"idler 9.band_brake.cof"``.
    initial, lower, upper : float
        Start value and bounds, ``lower < initial < upper``.
    """

    path: str
    initial: float
    lower: float
    upper: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lower) and math.isfinite(self.upper) and self.lower < self.upper):
            raise LineDefinitionError(self.path, "bounds", "must be finite with lower < upper",
                                      (self.lower, self.upper))
        if not self.lower <= self.initial <= self.upper:
            raise LineDefinitionError(self.path, "initial", f"must lie in [{self.lower}, {self.upper}]", self.initial)


@dataclass(frozen=True)
class ThresholdObservation:
    """An interval-censored threshold: ``event`` did not happen at ``below`` and did at ``above``.

    Parameters
    ----------
    event : str
        ``"slip"`` (the roller leaves stick) or ``"stop"`` (it stands still during the hold).
    roller : str
    below, above : float
        The largest value without and the smallest with the event (SI; weights in N).
    variable : str, optional
        Path of the swept quantity; default ``"<roller>.band_brake.weight"``.
    """

    event: str
    roller: str
    below: float
    above: float
    variable: str | None = None

    def __post_init__(self) -> None:
        if self.event not in ("slip", "stop"):
            raise LineDefinitionError("threshold", "event", "must be 'slip' or 'stop'", self.event)
        if not (math.isfinite(self.below) and math.isfinite(self.above) and self.below < self.above):
            raise LineDefinitionError("threshold", "above", f"must exceed below ({self.below})", self.above)

    @property
    def path(self) -> str:
        return self.variable or f"{self.roller}.band_brake.weight"

    @property
    def midpoint(self) -> float:
        return 0.5 * (self.below + self.above)

    @property
    def scale(self) -> float:
        """Standard deviation of a uniform distribution over the interval, width / sqrt(12)."""
        return (self.above - self.below) / math.sqrt(12.0)


@dataclass(frozen=True)
class TraceObservation:
    """A measured speed trace of ``roller`` [m/s] at ``time`` [s] with noise ``sigma`` [m/s],
    taken with the line changed by ``settings`` (path -> value, e.g. the hanging weight)."""

    roller: str
    time: np.ndarray
    speed: np.ndarray
    sigma: float
    settings: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "time", np.asarray(self.time, dtype=float))
        object.__setattr__(self, "speed", np.asarray(self.speed, dtype=float))
        if self.time.shape != self.speed.shape or self.time.size < 2:
            raise LineDefinitionError("trace", "speed", "needs as many samples as times (at least 2)")
        if not (math.isfinite(self.sigma) and self.sigma > 0):
            raise LineDefinitionError("trace", "sigma", "must be a positive speed [m/s]", self.sigma)


# -- predictions ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Predictor:
    """How thresholds and traces are computed for a line: the scenario, the slip model of
    the observed roller, and the method ("steady" balance or "simulate" bisection)."""

    scenario: Scenario
    model: str = "stick_slip"
    method: str = "steady"
    search: tuple[float, float] = (0.0, 8.0 * LBF)
    tolerance: float = 0.002 * LBF
    dt: float | None = None

    def __post_init__(self) -> None:
        if self.method not in ("steady", "simulate"):
            raise LineDefinitionError("calibrate", "method", "must be 'steady' or 'simulate'", self.method)

    def threshold(self, line: Line, event: str, roller: str, variable: str | None = None) -> float:
        """The value of ``variable`` at which ``event`` starts (the bracket's midpoint when simulated)."""
        variable = variable or f"{roller}.band_brake.weight"
        if self.method == "steady":
            if variable != f"{roller}.band_brake.weight":
                raise LineDefinitionError("calibrate", "method", "'steady' predicts hanging-weight thresholds only; "
                                          "use method 'simulate' for other variables", variable)
            air = self.model == "stick_slip"
            found = P.steady_thresholds(line, roller, self.scenario.profile.top_speed, model=self.model, air=air,
                                        scenario=self.scenario, air_viscosity=self.scenario.air_viscosity)
            value = found.slip_weight if event == "slip" else found.stop_weight
            if value is None:
                raise LineDefinitionError("calibrate", "model", f"the steady balance of '{self.model}' has no "
                                          "stop law; use model 'stick_slip' or method 'simulate'", self.model)
            return float(value)
        low, high = self._bisect(line, event, roller, variable)
        return 0.5 * (low + high)

    def happens(self, line: Line, event: str, roller: str) -> bool:
        from ..simulate import simulate

        scenario = P.experiment_scenario(self.scenario, roller, self.model, line=line, dt=self.dt)
        summary = P.summarize_run(simulate(line, scenario), scenario, roller, self.model, 0.0)
        return summary.slipped if event == "slip" else summary.stopped

    def _bisect(self, line: Line, event: str, roller: str, variable: str) -> tuple[float, float]:
        low, high = self.search
        if self.happens(set_parameter(line, variable, low), event, roller):
            return low, low
        if not self.happens(set_parameter(line, variable, high), event, roller):
            return high, high
        return P.narrow_bracket(lambda value: self.happens(set_parameter(line, variable, value), event, roller),
                                low, high, self.tolerance)

    def bracket(self, line: Line, event: str, roller: str, variable: str | None = None) -> tuple[float, float]:
        """(no event, event) values by bisection on full runs."""
        return self._bisect(line, event, roller, variable or f"{roller}.band_brake.weight")

    def trace(self, line: Line, observation: TraceObservation) -> np.ndarray:
        from ..simulate import simulate

        changed = apply(line, observation.settings)
        scenario = P.experiment_scenario(self.scenario, observation.roller, self.model, line=changed, dt=self.dt)
        result = simulate(changed, scenario)
        return np.interp(observation.time, result.time, result.speed(observation.roller))


# -- the fit ----------------------------------------------------------------------------------------

@dataclass
class Calibration:
    """Result of :func:`calibrate`.

    Attributes
    ----------
    parameters, stderr : dict
        Fitted value and Jacobian standard error per path (stderr None if not identified).
    correlation : ndarray or None
    brackets : dict
        Path -> (lowest, highest) feasible value for threshold-only fits (see module doc), or None.
    residuals : ndarray
        Scaled residuals at the optimum.
    chi2 : float
        Sum of squared scaled residuals; ``dof`` = observations - parameters.
    thresholds : list of dict
        Each threshold observation with its prediction at the fit.
    line : Line
        The line with the fitted values.
    """

    parameters: dict
    stderr: dict
    correlation: np.ndarray | None
    brackets: dict
    residuals: np.ndarray
    chi2: float
    dof: int
    thresholds: list
    line: Line
    predictor: Predictor
    fit_parameters: list
    observations: list
    feasible_points: list = field(default_factory=list)
    covariance: np.ndarray | None = None
    success: bool = True
    message: str = ""
    evaluations: int = 0

    def predict(self, changes: Mapping[str, float], events: Sequence[tuple[str, str]]) -> list[dict]:
        """Thresholds of the fitted line with ``changes`` applied (e.g. ``{"idler 9.cof": 0.12}``),
        for each ``(event, roller)``: the value at the fit, its delta-method standard error
        from :attr:`covariance`, and its range over the feasible parameter sets found while
        computing the brackets."""
        out = []
        for event, roller in events:
            def at(values):
                return self.predictor.threshold(apply(apply(self.line, values), changes), event, roller)

            best = at(self.parameters)
            stderr = None
            if self.covariance is not None:
                gradient = []
                for p in self.fit_parameters:
                    step = 1e-4 * (p.upper - p.lower)
                    up = dict(self.parameters, **{p.path: self.parameters[p.path] + step})
                    down = dict(self.parameters, **{p.path: self.parameters[p.path] - step})
                    gradient.append((at(up) - at(down)) / (2 * step))
                gradient = np.array(gradient)
                stderr = float(math.sqrt(max(gradient @ self.covariance @ gradient, 0.0)))
            spread = [at(values) for values in self.feasible_points]
            out.append({"event": event, "roller": roller, "value": best, "stderr": stderr,
                        "feasible range": (min(spread), max(spread)) if spread else None})
        return out

    def to_dict(self) -> dict:
        def clean(x):
            return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x

        return {
            "parameters": {k: clean(v) for k, v in self.parameters.items()},
            "stderr": {k: clean(v) for k, v in self.stderr.items()},
            "feasible brackets": {k: None if v is None else [clean(v[0]), clean(v[1])] for k, v in self.brackets.items()},
            "correlation": None if self.correlation is None else self.correlation.tolist(),
            "chi2": self.chi2, "dof": self.dof, "residuals": self.residuals.tolist(),
            "thresholds": self.thresholds, "method": self.predictor.method, "model": self.predictor.model,
            "success": self.success, "message": self.message, "evaluations": self.evaluations,
            "uncertainty note": UNCERTAINTY_NOTE,
        }


UNCERTAINTY_NOTE = (
    "stderr: from the Jacobian of the scaled residuals, (J^T J)^-1, each threshold interval counted as a "
    "uniform error of standard deviation width/sqrt(12); for interval-censored thresholds this is a scale, "
    "not a confidence interval. 'feasible brackets': every value of the parameter for which the other fitted "
    "parameters can put each predicted threshold inside its measured interval.")


def calibrate(line: Line, scenario: Scenario, parameters: Sequence[FitParameter],
              observations: Sequence[ThresholdObservation | TraceObservation], *, model: str = "stick_slip",
              method: str = "steady", brackets: bool = True, bracket_points: int = 21,
              dt: float | None = None, search: tuple[float, float] = (0.0, 8.0 * LBF)) -> Calibration:
    """Fit ``parameters`` of ``line`` to ``observations`` (see the module docstring).

    Parameters
    ----------
    line, scenario : Line, Scenario
        The line (with the band brake on the observed roller for weight thresholds) and
        how it is run (its top speed sets the steady balance).
    parameters : sequence of FitParameter
    observations : sequence of ThresholdObservation or TraceObservation
    model : str
        Slip model of the observed roller.
    method : str
        ``"steady"`` (capstan balance at the top speed) or ``"simulate"`` (bisection on full
        runs, and always for traces).
    brackets : bool
        Compute the feasible brackets (threshold-only fits).
    bracket_points : int
        Grid points per parameter for the brackets (edges then refined by bisection).
    """
    if not parameters:
        raise LineDefinitionError("calibrate", "parameters", "give at least one parameter to fit")
    if not observations:
        raise LineDefinitionError("calibrate", "observations", "give at least one threshold or trace")
    for p in parameters:
        # the path exists (raises with suggestions); its value may be unset (a roughness not given)
        set_parameter(line, p.path, p.initial)
    predictor = Predictor(scenario=scenario, model=model, method=method, dt=dt, search=search)
    lower = np.array([p.lower for p in parameters])
    span = np.array([p.upper - p.lower for p in parameters])
    paths = [p.path for p in parameters]
    calls = [0]

    def values_of(u):
        return {path: float(lo + s * x) for path, lo, s, x in zip(paths, lower, span, u)}

    def predictions(values):
        fitted = apply(line, values)
        calls[0] += 1
        out = []
        for obs in observations:
            if isinstance(obs, ThresholdObservation):
                out.append(np.array([predictor.threshold(fitted, obs.event, obs.roller, obs.variable)]))
            else:
                out.append(predictor.trace(fitted, obs))
        return out

    def residuals(u):
        parts = []
        for obs, pred in zip(observations, predictions(values_of(u))):
            if isinstance(obs, ThresholdObservation):
                parts.append((pred - obs.midpoint) / obs.scale)
            else:
                parts.append((pred - obs.speed) / obs.sigma)
        return np.concatenate(parts)

    from scipy.optimize import least_squares

    u0 = (np.array([p.initial for p in parameters]) - lower) / span
    smooth = method == "steady" and all(isinstance(o, ThresholdObservation) for o in observations)
    diff_step = 1e-6 if smooth else 2e-2
    fit = least_squares(residuals, u0, bounds=(0.0, 1.0), diff_step=diff_step, x_scale=1.0,
                        xtol=1e-12 if smooth else 1e-6, ftol=1e-12 if smooth else 1e-8, gtol=1e-12 if smooth else 1e-8)
    values = values_of(fit.x)
    covariance = correlation = None
    stderr = {path: None for path in paths}
    # identifiability in the normalised coordinates (parameters of very different sizes)
    jtj = fit.jac.T @ fit.jac
    if np.linalg.matrix_rank(fit.jac, tol=1e-8 * max(np.abs(fit.jac).max(), 1e-300)) == len(paths):
        covariance = np.linalg.inv(jtj) * np.outer(span, span)
        sd = np.sqrt(np.diag(covariance))
        stderr = {path: float(s) for path, s in zip(paths, sd)}
        correlation = covariance / np.outer(sd, sd)
    fitted_line = apply(line, values)
    thresholds = []
    for obs, pred in zip(observations, predictions(values)):
        if isinstance(obs, ThresholdObservation):
            thresholds.append({"event": obs.event, "roller": obs.roller, "variable": obs.path,
                               "below": obs.below, "above": obs.above, "predicted": float(pred[0]),
                               "inside": bool(obs.below <= pred[0] <= obs.above)})
    result = Calibration(
        parameters=values, stderr=stderr, correlation=correlation, brackets={}, residuals=fit.fun,
        chi2=float(fit.fun @ fit.fun), dof=int(fit.fun.size - len(paths)), thresholds=thresholds, line=fitted_line,
        predictor=predictor, fit_parameters=list(parameters), observations=list(observations),
        covariance=covariance, success=bool(fit.success), message=str(fit.message),
    )
    if brackets and all(isinstance(o, ThresholdObservation) for o in observations):
        result.brackets, result.feasible_points = feasible_brackets(
            line, parameters, observations, predictor, values, bracket_points)
    result.evaluations = calls[0]
    return result


# -- the EWL application ------------------------------------------------------------------------------

#: Fitted on the rusty roller (start values and bounds, SI): the cloth's mu_c (wrap fixed at
#: 180 deg, so mu_c theta_c is what is fitted) and idler 9's combined roughness.
EWL_FIT = (
    FitParameter("idler 9.band_brake.cof", 0.4, 0.05, 1.5),
    FitParameter("idler 9.roughness", 1.0e-6, 0.3e-6, 6.0e-6),
)


def ewl_observations() -> list[ThresholdObservation]:
    """The rusty-roller thresholds of the paper (physics-notes 6), weights in N."""
    rusty = P.PAPER_RESULTS["rusty"]
    return [ThresholdObservation("slip", "idler 9", rusty["slip"][0] * LBF, rusty["slip"][1] * LBF),
            ThresholdObservation("stop", "idler 9", rusty["stop"][0] * LBF, rusty["stop"][1] * LBF)]


def ewl_calibration_line(line: Line | None = None, *, wrap: float | None = None, coulomb: float | None = None,
                         cloth_wrap: float | None = None) -> Line:
    """The EWL (rusty idler 9, COF 0.24) with the cloth on idler 9 at its start values;
    ``wrap`` and ``coulomb`` change idler 9's wrap and bearing Coulomb torque (the
    assumptions the data cannot fix)."""
    from ..examples.ewl import ewl_line

    line = ewl_line() if line is None else line
    line = P.with_band_brake(line, "idler 9", 0.0, cloth_cof=EWL_FIT[0].initial, cloth_wrap=cloth_wrap,
                             cof=P.PAPER_RESULTS["rusty"]["cof"], roughness=EWL_FIT[1].initial)
    if wrap is not None:
        line = set_parameter(line, "idler 9.wrap", wrap)
        line = set_parameter(line, "idler 9.angle_in", -0.5 * wrap)
        line = set_parameter(line, "idler 9.angle_out", 0.5 * wrap)
    if coulomb is not None:
        line = set_parameter(line, "idler 9.bearing.coulomb", coulomb)
    return line


def calibrate_ewl(line: Line | None = None, scenario: Scenario | None = None, *, wrap: float | None = None,
                  coulomb: float | None = None, brackets: bool = True) -> tuple[Calibration, list[dict]]:
    """Fit the cloth and idler 9's roughness to the rusty thresholds, then predict the cleaned
    roller (COF 0.12, everything else as fitted). Returns (calibration, predictions), each
    prediction with the paper's value and the relative error."""
    from ..examples.ewl import ewl_startup_scenario

    scenario = ewl_startup_scenario() if scenario is None else scenario
    fit_line = ewl_calibration_line(line, wrap=wrap, coulomb=coulomb)
    calibration = calibrate(fit_line, scenario, EWL_FIT, ewl_observations(), brackets=brackets)
    cleaned = P.PAPER_RESULTS["cleaned"]
    predictions = calibration.predict({"idler 9.cof": cleaned["cof"]}, [("slip", "idler 9"), ("stop", "idler 9")])
    for prediction in predictions:
        paper = cleaned[prediction["event"]] * LBF
        prediction["paper"] = paper
        prediction["error"] = prediction["value"] - paper
        prediction["relative error"] = prediction["value"] / paper - 1.0
    return calibration, predictions


__all__ = [
    "Calibration", "EWL_FIT", "FitParameter", "Predictor", "ThresholdObservation", "TraceObservation",
    "UNCERTAINTY_NOTE", "apply", "calibrate", "calibrate_ewl", "ewl_calibration_line", "ewl_observations",
    "get_parameter", "set_parameter",
]
