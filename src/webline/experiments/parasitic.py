"""The paper's parasitic-torque experiment (physics-notes 6): a cloth over idler 9 of the
EWL with a hanging weight, swept through the 0 to 400 FPM start-up, for each slip model.

The paper ("Parasitic Torque", Figures 9 and 11, and "The SFDR Model with Parasitic
Torque", Figures 13 to 15) loaded roller 9 with hanging weights of 0, 1.745, 2.245,
2.569 and 3.379 lbf and recorded its speed: no slip up to 1.745 lbf, slip at 2.245 lbf
with a quasi-steady speed below the line's, the idler stopping at 2.569 lbf and above.

Two ways to get the thresholds:

* :func:`parasitic_sweep` runs the full start-up (compiled fixed-step RK4, the engine's
  default step: converged, with the accuracy-limited step of Whitworth and SFDR while
  idler 9 slips, physics-notes 8) for every weight and model and reads slip, stops and
  the quasi-steady speed off the idler's trace.
* :func:`steady_thresholds` solves the steady capstan balance at the top speed (no
  simulation): the slip-onset weight, the stop weight and the quasi-steady speed of the
  ``stick_slip`` model with air entrainment. It is what the calibration iterates on;
  :func:`simulated_threshold` (bisection on the weight with full runs) checks it.

The cloth (paper: "a piece of cloth was draped over the roller") has no published
friction or wrap: :data:`CLOTH_DEFAULTS` says where each default comes from.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from ..air import combined_roughness
from ..elements import BandBrake, Idler
from ..errors import LineDefinitionError
from ..line import Line
from ..scenario import Scenario
from ..units import FPM, LBF
from .steady_balance import SteadyThresholds, slack_side_tension, steady_slip_speed, steady_thresholds

#: The paper's hanging weights [lbf] (Figure 9).
PAPER_WEIGHTS_LBF = (0.0, 1.745, 2.245, 2.569, 3.379)
#: Slip models swept by default: the paper's two and webline's model for the whole spectrum.
DEFAULT_MODELS = ("whitworth", "sfdr", "stick_slip")

#: What the paper measured on the EWL (physics-notes 6), weights in lbf. "slip" is the
#: interval that contains the slip-onset weight (no slip at the lower end, slip at the
#: upper), "stop" the one that contains the stop weight.
PAPER_RESULTS = {
    "rusty": {"cof": 0.24, "slip": (1.745, 2.245), "stop": (2.245, 2.569)},
    "cleaned": {"cof": 0.12, "slip": 1.419, "stop": 1.568},
}


@dataclass(frozen=True)
class ClothDefault:
    """A default of the experiment with its unit and its source."""

    value: float
    unit: str
    source: str


#: Defaults of the cloth and of idler 9's surface, SI. The paper gives none of them.
CLOTH_DEFAULTS: dict[str, ClothDefault] = {
    "cloth wrap": ClothDefault(
        math.pi, "rad",
        "assumed: 180 deg, a cloth draped over the top of the roller with the weight hanging on one side "
        "and the meter pulling on the other (paper Figure 8); only mu_c theta_c matters, so the wrap "
        "only fixes how the fitted exponent is split"),
    "cloth cof": ClothDefault(
        0.5016, "-",
        "calibrated: the EWL's rusty-roller thresholds (no slip at 1.745 lbf, slip at 2.245 lbf, stopped "
        "by 2.569 lbf) with the cloth wrap 180 deg, idler 9 at 90 deg and 0.01 N m (the example's "
        "assumptions), `webline calibrate`, docs/validation.md; mu_c theta_c = 1.576"),
    "roller roughness": ClothDefault(
        1.39e-6, "m",
        "calibrated with the cloth cof: combined Rq of web and idler 9 that gives the quasi-steady slip "
        "between the two thresholds through air entrainment (physics-notes 4); the paper gives no roughness"),
}


def default(name: str) -> float:
    """Value of one of :data:`CLOTH_DEFAULTS` (SI)."""
    return CLOTH_DEFAULTS[name].value


# -- the line and the scenario of one run ---------------------------------------------------------

def with_band_brake(line: Line, roller: str, weight: float, *, cloth_cof: float | None = None,
                    cloth_wrap: float | None = None, cof: float | None = None,
                    roughness: float | None = None, start: float = 0.0, end: float = math.inf) -> Line:
    """The line with a hanging-weight cloth on ``roller`` (an :class:`~webline.Idler`).

    Parameters
    ----------
    line : Line
    roller : str
        The idler that carries the cloth ("idler 9" on the EWL).
    weight : float
        Hanging weight W [N].
    cloth_cof, cloth_wrap : float, optional
        mu_c and theta_c [rad]; default :data:`CLOTH_DEFAULTS`. An existing band brake on
        the roller keeps its own unless given.
    cof : float, optional
        Replaces the roller's web-roller COF (0.24 rusty, 0.12 cleaned).
    roughness : float, optional
        Replaces the roller face's Rq [m] (air entrainment).
    start, end : float
        When the weight hangs [s].
    """
    element = line.element(roller)
    if not isinstance(element, Idler):
        raise LineDefinitionError(roller, "band_brake", "the cloth needs an idler (an undriven roller)",
                                  type(element).__name__)
    old = element.band_brake
    mu_c = cloth_cof if cloth_cof is not None else (old.cof if old is not None else default("cloth cof"))
    theta_c = cloth_wrap if cloth_wrap is not None else (old.wrap if old is not None else default("cloth wrap"))
    changes: dict = {"band_brake": BandBrake(weight=weight, wrap=theta_c, cof=mu_c, start=start, end=end)}
    if cof is not None:
        changes["cof"] = cof
        if element.kinetic_cof is not None and element.kinetic_cof > cof:
            changes["kinetic_cof"] = cof
    if roughness is not None:
        changes["roughness"] = roughness
    new = dataclasses.replace(element, **changes)
    return Line(web=line.web, elements=[new if e is element else e for e in line.elements], name=line.name)


def experiment_scenario(scenario: Scenario, roller: str, model: str, *, line: Line | None = None,
                        air: bool | None = None, dt: float | None = None) -> Scenario:
    """The scenario of one run: ``model`` on the braked roller, every other roller adhering.

    The other rollers adhere because their safety factors at 400 FPM are above 90
    (docs/audit.md); letting them slip too changes nothing but needs roughnesses for
    all of them once air entrainment is on. Air entrainment is on for the
    ``stick_slip`` model when the roller (or the web) has a roughness (``air=None``),
    the only model the engine applies it to. ``dt`` None: the engine's default step.
    """
    if air is None:
        air = False
        if model == "stick_slip" and line is not None:
            element = line.element(roller)
            # the experiment's convention: a roughness of 0 (or none) runs without air; the
            # engine itself takes a given 0 as a perfectly smooth face
            sigma = combined_roughness(line.web.roughness, element.roughness)
            air = sigma is not None and sigma > 0
    return dataclasses.replace(scenario, slip_model="none", slip_models={roller: model},
                               air_entrainment=bool(air and model == "stick_slip"), dt=dt)


# -- reading a run --------------------------------------------------------------------------------

#: A roller at most this fast [m/s] during the hold counts as stopped (0.2 FPM; the cloth holds a
#: stopped idler at exactly 0, the threshold only guards against round-off).
STOPPED_SPEED = 1e-3


@dataclass(frozen=True)
class RunSummary:
    """One run of the sweep: what the idler did.

    Attributes
    ----------
    model : str
    weight : float
        Hanging weight [N].
    slipped : bool
        The roller left stick at least once (a slip event).
    first_slip : float or None
        Time of the first slip [s].
    stopped : bool
        The roller stood still (speed <= :data:`STOPPED_SPEED`) during the hold at top speed.
    quasi_steady_speed : float
        Mean roller surface speed over the last quarter of the hold [m/s].
    lowest_hold_speed : float
        Lowest roller speed during the hold [m/s].
    meter : float
        Mean force meter reading during the hold [N].
    line_speed : float
        The line's top speed [m/s].
    """

    model: str
    weight: float
    slipped: bool
    first_slip: float | None
    stopped: bool
    quasi_steady_speed: float
    lowest_hold_speed: float
    meter: float
    line_speed: float

    def to_dict(self) -> dict:
        return {
            "model": self.model, "weight [lbf]": self.weight / LBF, "weight [N]": self.weight,
            "slips": self.slipped, "first slip [s]": self.first_slip, "stops": self.stopped,
            "quasi-steady speed [FPM]": self.quasi_steady_speed / FPM,
            "speed loss [FPM]": (self.line_speed - self.quasi_steady_speed) / FPM,
            "lowest hold speed [FPM]": self.lowest_hold_speed / FPM, "meter [lbf]": self.meter / LBF,
        }


def hold_window(scenario: Scenario, times: np.ndarray) -> np.ndarray:
    """Samples where the line runs at its top speed (within 0.1 %, a margin so that
    round-off in the profile does not cut the hold short; the paper reads its speeds off
    the hold without saying where it begins)."""
    speed = scenario.profile(times)
    return speed >= 0.999 * scenario.profile.top_speed


def summarize_run(result, scenario: Scenario, roller: str, model: str, weight: float) -> RunSummary:
    """Slip, stop and quasi-steady speed of ``roller`` from one run's result."""
    time = result.time
    speed = result.speed(roller)
    hold = hold_window(scenario, time)
    if not np.any(hold):
        raise LineDefinitionError("scenario", "profile", "needs a hold at its top speed for the parasitic experiment")
    hold_times = time[hold]
    last_quarter = hold & (time >= hold_times[0] + 0.75 * (hold_times[-1] - hold_times[0]))
    slips = [e["time [s]"] for e in result.slip_events() if e["roller"] == roller and e["to"] != 0]
    return RunSummary(
        model=model, weight=weight, slipped=bool(slips), first_slip=float(slips[0]) if slips else None,
        stopped=bool(np.any(speed[hold] <= STOPPED_SPEED)),
        quasi_steady_speed=float(np.mean(speed[last_quarter])), lowest_hold_speed=float(np.min(speed[hold])),
        meter=float(np.mean(result.brake_meter(roller)[hold])), line_speed=float(scenario.profile.top_speed),
    )


def run_once(line: Line, scenario: Scenario, roller: str, model: str, weight: float, *,
             cloth_cof: float | None = None, cloth_wrap: float | None = None, cof: float | None = None,
             roughness: float | None = None, dt: float | None = None, air: bool | None = None):
    """One start-up with the cloth: returns (result, :class:`RunSummary`, scenario used)."""
    from ..simulate import simulate

    braked = with_band_brake(line, roller, weight, cloth_cof=cloth_cof, cloth_wrap=cloth_wrap, cof=cof,
                             roughness=roughness)
    run_scenario = experiment_scenario(scenario, roller, model, line=braked, air=air, dt=dt)
    result = simulate(braked, run_scenario)
    return result, summarize_run(result, run_scenario, roller, model, weight), run_scenario


# the steady capstan balance: webline.experiments.steady_balance (re-exported here)


# -- thresholds by simulation ---------------------------------------------------------------------

def simulated_threshold(line: Line, scenario: Scenario, roller: str, event: str, *, model: str = "stick_slip",
                        low: float = 0.0, high: float = 5 * LBF, tolerance: float = 0.002 * LBF,
                        dt: float | None = None, air: bool | None = None) -> tuple[float, float]:
    """The weight bracket ``(no event, event)`` of ``event`` ("slip" or "stop") by bisection
    on full runs of ``scenario`` (each run: the cloth on ``roller`` with the line's cloth).

    Returns the bracket once narrower than ``tolerance`` [N]. Raises if the event does
    not happen at ``high`` or already happens at ``low``.
    """
    if event not in ("slip", "stop"):
        raise LineDefinitionError("threshold", "event", "must be 'slip' or 'stop'", event)

    def happens(weight: float) -> bool:
        _, summary, _ = run_once(line, scenario, roller, model, weight, dt=dt, air=air)
        return summary.slipped if event == "slip" else summary.stopped

    if happens(low):
        raise LineDefinitionError("threshold", "low", f"the roller already {'slips' if event == 'slip' else 'stops'} "
                                  f"at {low / LBF:.4g} lbf: give a lower start", low)
    if not happens(high):
        raise LineDefinitionError("threshold", "high", f"no {event} up to {high / LBF:.4g} lbf: give a higher end", high)
    return narrow_bracket(happens, low, high, tolerance)


def narrow_bracket(happens, low: float, high: float, tolerance: float) -> tuple[float, float]:
    """Bisect ``(low, high)``, the event absent at ``low`` and present at ``high``, until
    narrower than ``tolerance``; ``happens(value)`` runs the experiment at ``value``."""
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        if happens(middle):
            high = middle
        else:
            low = middle
    return low, high


# -- the sweep ------------------------------------------------------------------------------------

@dataclass
class ParasiticSweep:
    """Result of :func:`parasitic_sweep`.

    Attributes
    ----------
    runs : list of RunSummary
        One per (model, weight), in sweep order.
    traces : dict
        ``(model, weight) -> (time [s], roller speed [m/s])``.
    line_speed : tuple of ndarray
        ``(time, line speed)`` of the profile, for the plots.
    steady : dict
        Model -> :class:`SteadyThresholds` (the fast balance), where it applies.
    roller : str
    settings : dict
        The cloth and surface values used (SI) and the step.
    """

    runs: list
    traces: dict
    line_speed: tuple
    steady: dict
    roller: str
    settings: dict = field(default_factory=dict)

    @property
    def models(self) -> list[str]:
        return list(dict.fromkeys(r.model for r in self.runs))

    def thresholds(self) -> dict:
        """Per model: the swept weights that bracket slip onset and stop [N] (None where
        no swept weight shows the event, or the lowest already does)."""
        out = {}
        for model in self.models:
            runs = sorted((r for r in self.runs if r.model == model), key=lambda r: r.weight)
            out[model] = {event: _bracket(runs, event) for event in ("slip", "stop")}
        return out

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame([r.to_dict() for r in self.runs])

    def to_dict(self) -> dict:
        brackets = {}
        for model, events in self.thresholds().items():
            brackets[model] = {
                f"{event} between [lbf]": None if b is None else [None if x is None else x / LBF for x in b]
                for event, b in events.items()}
            if model in self.steady:
                brackets[model]["steady balance"] = self.steady[model].to_dict()
        return {"roller": self.roller, "settings": _json(self.settings), "runs": [r.to_dict() for r in self.runs],
                "thresholds": brackets}


def _bracket(runs: list, event: str):
    attribute = "slipped" if event == "slip" else "stopped"
    previous = None
    for run in runs:
        if getattr(run, attribute):
            return (previous, run.weight)
        previous = run.weight
    return None


def _json(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    return value


def parasitic_sweep(line: Line, scenario: Scenario, *, weights: Iterable[float] | None = None,
                    models: Sequence[str] = DEFAULT_MODELS, roller: str = "idler 9",
                    cloth_cof: float | None = None, cloth_wrap: float | None = None,
                    cof: float | None = None, roughness: float | None = None,
                    dt: float | None = None, trace_interval: float = 0.1) -> ParasiticSweep:
    """Sweep hanging weights through the scenario's start-up for each slip model.

    Parameters
    ----------
    line, scenario : Line, Scenario
        The EWL (``webline.examples.ewl`` or ``examples/ewl/startup.toml``) or any line
        with an idler ``roller``; the scenario's profile must hold at its top speed.
    weights : iterable of float, optional
        Hanging weights [N]; default the paper's :data:`PAPER_WEIGHTS_LBF`.
    models : sequence of str
        Slip models of the braked roller (every other roller adheres).
    cloth_cof, cloth_wrap, roughness : float, optional
        mu_c, theta_c [rad] and the roller face's Rq [m]; default :data:`CLOTH_DEFAULTS`.
        ``roughness=0`` turns air entrainment off.
    cof : float, optional
        The roller's web COF (default the line's: 0.24 on the EWL, the rusty roller).
    dt : float, optional
        Fixed RK4 step [s] for the whole run (a study of the step: above the accuracy
        limit Whitworth and SFDR warn and depend on it); default the engine's, not the
        scenario's: half the estimated stability limit (2 ms on the EWL, 60 000 steps),
        and for Whitworth and SFDR the accuracy-limited step while idler 9 slips
        (physics-notes 8; :func:`webline.simulate.plan_step`), which makes their
        converged runs with slip take 1e6 to 1e7 sub-steps.
    trace_interval : float
        Spacing of the kept speed traces [s].
    """
    weights = [w * LBF for w in PAPER_WEIGHTS_LBF] if weights is None else [float(w) for w in weights]
    for w in weights:
        if not (math.isfinite(w) and w >= 0):
            raise LineDefinitionError("parasitic", "weights", "must be weights >= 0 N", w)
    element = line.element(roller)
    cloth_cof = default("cloth cof") if cloth_cof is None else cloth_cof
    cloth_wrap = default("cloth wrap") if cloth_wrap is None else cloth_wrap
    roughness = default("roller roughness") if roughness is None else roughness
    runs, traces, steady = [], {}, {}
    line_speed = None
    used_dt = slip_dt = held_dt = None
    # The steady balance does not depend on the weight, and its slack-side tension (an
    # audit of the line) not on the model either: walk the line once for all models.
    braked = with_band_brake(line, roller, 0.0, cloth_cof=cloth_cof, cloth_wrap=cloth_wrap, cof=cof,
                             roughness=roughness)
    top_speed = scenario.profile.top_speed
    tension_in = None
    for model in models:
        for weight in weights:
            result, summary, used = run_once(line, scenario, roller, model, weight, cloth_cof=cloth_cof,
                                             cloth_wrap=cloth_wrap, cof=cof, roughness=roughness, dt=dt)
            used_dt = result.statistics.dt
            if result.statistics.step_limit == "accuracy":  # Whitworth, SFDR: the steps while slipping
                slip_dt, held_dt = result.statistics.slip_dt, result.statistics.held_slip_dt
            every = max(1, int(round(trace_interval / max(result.time[1] - result.time[0], 1e-12))))
            traces[(model, weight)] = (result.time[::every].copy(), result.speed(roller)[::every].copy())
            if line_speed is None:
                t = result.time[::every]
                line_speed = (t.copy(), scenario.profile(t))
            runs.append(summary)
        if model in ("whitworth", "sfdr", "stick_slip"):
            if tension_in is None:
                tension_in = slack_side_tension(braked, roller, top_speed, scenario)
            steady[model] = steady_thresholds(braked, roller, top_speed, model=model,
                                              air=roughness > 0 or (line.web.roughness or 0.0) > 0, tension_in=tension_in,
                                              air_viscosity=scenario.air_viscosity)
    settings = {"cloth cof": cloth_cof, "cloth wrap [rad]": cloth_wrap, "roller roughness [m]": roughness,
                "roller cof": element.cof if cof is None else cof, "dt [s]": used_dt,
                "slip dt [s]": slip_dt or None, "held slip dt [s]": held_dt or None,
                "air entrainment": "stick_slip only" if roughness > 0 else "off"}
    return ParasiticSweep(runs=runs, traces=traces, line_speed=line_speed, steady=steady, roller=roller,
                          settings=settings)


# -- outputs --------------------------------------------------------------------------------------

_PAPER_FIGURES = {"whitworth": "paper Figure 13", "sfdr": "paper Figures 14, 15", "stick_slip": "paper Figures 9, 11"}


def plot_sweep(sweep: ParasiticSweep, folder: str | Path, *, dpi: int = 110) -> list[Path]:
    """One PNG per model, ``parasitic_<model>.png``: the roller's speed [FPM] against time
    for every weight, as the paper's Figures 9, 11, 13, 14 and 15."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for model in sweep.models:
        figure = Figure(figsize=(6.4, 4.2), layout="constrained")
        FigureCanvasAgg(figure)
        ax = figure.subplots()
        t, v = sweep.line_speed
        ax.plot(t, v / FPM, color="0.6", linestyle="--", linewidth=1.0, label="line speed")
        for run in (r for r in sweep.runs if r.model == model):
            time, speed = sweep.traces[(model, run.weight)]
            ax.plot(time, speed / FPM, linewidth=1.3, label=f"{run.weight / LBF:.3f} lbf")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{sweep.roller} speed [FPM]")
        ax.set_title(f"{model}: hanging weight on {sweep.roller} ({_PAPER_FIGURES.get(model, 'webline')})",
                     fontsize="medium")
        ax.set_ylim(bottom=-10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="lower center")
        path = folder / f"parasitic_{model}.png"
        figure.savefig(path, dpi=dpi)
        paths.append(path)
    return paths


def write_traces(sweep: ParasiticSweep, path: str | Path) -> Path:
    """The roller speed traces [FPM], one column per model and weight, as CSV."""
    import pandas as pd

    t, v = sweep.line_speed
    columns = {"time [s]": t, "line speed [FPM]": v / FPM}
    for (model, weight), (time, speed) in sweep.traces.items():
        columns[f"speed {sweep.roller} {model} {weight / LBF:.3f} lbf [FPM]"] = np.interp(t, time, speed) / FPM
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(columns).to_csv(path, index=False)
    return path


__all__ = [
    "CLOTH_DEFAULTS", "DEFAULT_MODELS", "PAPER_RESULTS", "PAPER_WEIGHTS_LBF", "ParasiticSweep", "RunSummary",
    "SteadyThresholds", "experiment_scenario", "parasitic_sweep", "plot_sweep", "run_once", "simulated_threshold",
    "slack_side_tension", "steady_slip_speed", "steady_thresholds", "summarize_run", "with_band_brake",
    "write_traces",
]
