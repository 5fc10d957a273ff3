"""A run's time series, with names and units, and its statistics."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .compile import CompiledLine
from .kernel import layout as K
from .kinds import ResultColumn, Row, kind_of

#: The kernel's column numbers by name (the derived layout), for the result declarations.
_NUMBERS = {name: value for name, value in vars(K).items() if name.isupper() and isinstance(value, int)}

_STATE_COLUMNS = {
    "speed loop integrator": ("speed loop integrator", "A"),
    "dancer trim integrator": ("dancer trim integrator", "m/s"),
    "web paid out": ("web paid out", "m"),
    "web taken up": ("web taken up", "m"),
    "angular speed": ("angular speed", "rad/s"),
}


@dataclass(frozen=True)
class _RollerSeries:
    """One roller's series, as a result column's ``source`` function reads them."""

    roller_outputs: np.ndarray  # (time, column)
    states: np.ndarray
    ri_row: np.ndarray
    rp_row: np.ndarray
    element: object

    def ro(self, name: str) -> np.ndarray:
        return self.roller_outputs[:, _NUMBERS[name]]

    def rp(self, name: str) -> float:
        return float(self.rp_row[_NUMBERS[name]])

    def state(self, name: str) -> np.ndarray:
        return self.states[:, self.ri_row[_NUMBERS[name]]]

    def read(self, column: ResultColumn) -> np.ndarray:
        source = column.source
        if callable(source):
            return source(self)
        if source.startswith("state:"):
            return self.state(source.removeprefix("state:"))
        if "/" in source:
            top, bottom = source.split("/")
            return self.ro(top) / self.ro(bottom)
        return self.ro(source)


@dataclass
class RunStatistics:
    """How a run went: steps taken, step size, the times apart, and how it ended.

    Attributes
    ----------
    steps : int
        Steps taken (RK4: of ``dt``; adaptive: accepted steps).
    dt : float
        The step [s] (adaptive: the mean accepted step).
    wall_time : float
        The engine's own time [s]: the integration alone, without compiling or loading.
    compile_time : float
        What numba spent compiling kernels for this run [s] (0 unless a kernel was
        neither in memory nor in the disk cache: the first run of a line topology).
    load_time : float
        What loading kernels from numba's disk cache took [s].
    status : str
        ``"finished"`` or ``"failed"`` (``simulate(..., throw=False)`` returns a failed
        run's result instead of raising).
    message : str
        A failed run's message: when, where and what to try.
    max_stable_dt : float or None
        The estimated RK4 stability limit [s] (None: not estimated).
    slip_events : int
        Slip mode changes, also those beyond the result's event table.
    warnings : list of str
        What the run did that its inputs may not have meant (:mod:`webline.run_warnings`),
        and a given dt above the accuracy limit.
    step_limit : str
        What set the step (:class:`webline.simulate.StepPlan`): "stability" (the RK4
        stability limit ``max_stable_dt``), "accuracy" (that, and while a Whitworth or
        SFDR roller slips and turns the step ``slip_dt`` below their accuracy limit
        ``accuracy_dt``, physics-notes 8, or ``held_slip_dt`` while those slipping are
        all held at rest), or "given" (the scenario's or the solver's dt).
    accuracy_dt : float or None
        The Whitworth/SFDR accuracy limit [s].
    slip_dt : float or None
        The step while such a roller slips and turns [s].
    held_slip_dt : float or None
        The step while the slipping ones are all held at rest [s].
    slip_steps : int
        Sub-steps taken at ``slip_dt`` or ``held_slip_dt``.
    solver : str
        The solver (:mod:`webline.solvers`): ``"RK4"`` or ``"adaptive <method>"``.
    rhs_calls : int or None
        Right-hand side evaluations: RK4 at least 4 per step (its re-evaluations after
        a mode switch are not counted; None where sub-steps of two sizes make it
        unknown), adaptive the solver's own count.
    """

    steps: int
    dt: float
    wall_time: float
    compile_time: float = 0.0
    load_time: float = 0.0
    status: str = "finished"
    message: str = ""
    max_stable_dt: float | None = None
    slip_events: int = 0
    warnings: list[str] = field(default_factory=list)  # run_warnings: e.g. a roller a disturbance drove backwards
    step_limit: str = "stability"
    accuracy_dt: float | None = None
    slip_dt: float | None = None
    held_slip_dt: float | None = None
    slip_steps: int = 0
    solver: str = "RK4"
    rhs_calls: int | None = 0


@dataclass
class Result:
    """Time series of a simulation.

    Attributes
    ----------
    time : ndarray
        Sample times [s].
    states : ndarray
        Raw state vectors, one row per sample.
    roller_outputs, span_outputs : ndarray
        Per-roller and per-span outputs (layout ``RO_*``, ``SO_*``).
    statistics : RunStatistics
    compiled : CompiledLine
        The line and scenario as the engine ran them (``compiled.line``,
        ``compiled.scenario``).
    events : ndarray
        Slip mode changes, one row ``(time [s], roller index, from mode, to mode)``.
    """

    compiled: CompiledLine
    time: np.ndarray
    states: np.ndarray
    roller_outputs: np.ndarray
    span_outputs: np.ndarray
    statistics: RunStatistics
    events: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    _frame: object = field(default=None, repr=False)

    # -- lookups by element name -------------------------------------------------
    def _roller(self, name: str) -> int:
        return self.compiled.line.roller_index(name)

    def _span(self, name: str) -> int:
        spans = self.compiled.span_names
        if name not in spans:
            self.compiled.line.element(name)  # raises with suggestions if unknown
            raise KeyError(f"{name!r} is not a span")
        return spans.index(name)

    def speed(self, roller: str) -> np.ndarray:
        """Surface speed of a roller [m/s]."""
        return self.roller_outputs[:, self._roller(roller), K.RO_SPEED]

    def web_speed(self, roller: str) -> np.ndarray:
        """Speed of the web arriving on a roller [m/s] (equals ``speed`` under adhesion)."""
        return self.roller_outputs[:, self._roller(roller), K.RO_WEB_SPEED]

    def current(self, roller: str) -> np.ndarray:
        """Motor current [A]."""
        return self.roller_outputs[:, self._roller(roller), K.RO_CURRENT]

    def radius(self, roller: str) -> np.ndarray:
        """Roller or roll radius [m]."""
        return self.roller_outputs[:, self._roller(roller), K.RO_RADIUS]

    def tension(self, span: str) -> np.ndarray:
        """Span tension [N], as the rollers feel it: >= 0 (0 while the span is slack), a
        Kelvin-Voigt span's with its damper (physics-notes 10)."""
        return self.span_outputs[:, self._span(span), K.SO_TENSION]

    def slack_length(self, span: str) -> np.ndarray:
        """Slack length S of a span [m]: unstretched web it holds beyond its free length
        (0 while taut; physics-notes 10)."""
        return self.span_outputs[:, self._span(span), K.SO_SLACK]

    def slack_events(self) -> list[dict]:
        """Each time a span went slack: span, time slack and taut again [s] (None: still
        slack at the end), the largest slack length [m] (:mod:`webline.slack`)."""
        from .slack import slack_events

        return slack_events(self)

    def span_length(self, span: str) -> np.ndarray:
        """Free span length [m]."""
        return self.span_outputs[:, self._span(span), K.SO_LENGTH]

    def dancer_angle(self, dancer: str) -> np.ndarray:
        """Dancer arm angle gamma [rad]."""
        return self.states[:, self.compiled.ri[self._roller(dancer), K.RI_GAMMA]]

    def slip_mode(self, roller: str) -> np.ndarray:
        """Slip mode: -1 web slower than the roller, 0 stick, +1 web faster."""
        return self.roller_outputs[:, self._roller(roller), K.RO_SLIP_MODE]

    def slip_velocity(self, roller: str) -> np.ndarray:
        """Web speed arriving on the roller minus its surface speed [m/s]."""
        return self.roller_outputs[:, self._roller(roller), K.RO_SLIP_VELOCITY]

    def traction_margin(self, roller: str) -> np.ndarray:
        """Traction capacity minus the torque the web transmits [N m]; < 0 means slip."""
        return self.roller_outputs[:, self._roller(roller), K.RO_MARGIN]

    def load_force(self, roller: str) -> np.ndarray:
        """Resultant web force on the roller (load cell), columns x and y [N]."""
        i = self._roller(roller)
        return self.roller_outputs[:, i, [K.RO_LOAD_X, K.RO_LOAD_Y]]

    def brake_meter(self, roller: str) -> np.ndarray:
        """Band-brake force meter reading [N] (0 while no weight hangs)."""
        return self.roller_outputs[:, self._roller(roller), K.RO_BRAKE_METER]

    def film_height(self, roller: str) -> np.ndarray:
        """Air film height h0 over the roller [m] (stick/slip model with air entrainment)."""
        return self.roller_outputs[:, self._roller(roller), K.RO_FILM]

    def effective_cof(self, roller: str) -> np.ndarray:
        """Static COF after air entrainment (variable-COF rollers) [-]."""
        return self.roller_outputs[:, self._roller(roller), K.RO_MU_EFF]

    def capstan_limits(self, roller: str) -> tuple[np.ndarray, np.ndarray]:
        """The roller's current capstan ratios, static and kinetic [-].

        ``(e^{mu_s,eff theta}, e^{mu_k,eff theta})`` at each sample: the tension ratio
        t_out / t_in stays within ``[1 / static, static]`` in stick, and the ``stick_slip``
        model holds it at ``kinetic`` (or its inverse) in slip (paper {13}, physics-notes 4).
        Constant unless air entrainment or ``cof_decay_speed`` moves the COF (refreshed
        at each step start). 0 for a roller that cannot slip (no ``cof``, or the first or
        last roller of the line): no capstan limit applies there.
        """
        i = self._roller(roller)
        return (self.roller_outputs[:, i, K.RO_CAPSTAN_NOW_STATIC],
                self.roller_outputs[:, i, K.RO_CAPSTAN_NOW_KINETIC])

    def slip_events(self) -> list[dict]:
        """Slip-mode changes: time [s], roller, from and to mode."""
        names = self.compiled.roller_names
        return [
            {"time [s]": float(t), "roller": names[int(i)], "from": int(a), "to": int(b)}
            for t, i, a, b in self.events
        ]

    def state(self, element: str, quantity: str) -> np.ndarray:
        """A raw state by owner and quantity, e.g. ``("unwind 1", "web paid out")``."""
        return self.states[:, self.compiled.state_names.index((element, quantity))]

    @property
    def final_time(self) -> float:
        return float(self.time[-1])

    # -- tables ------------------------------------------------------------------
    def columns(self) -> dict[str, np.ndarray]:
        """Every series as ``"<quantity> <element> [<unit>]"`` -> array."""
        c = self.compiled
        out: dict[str, np.ndarray] = {"time [s]": self.time}
        n_r = len(c.line.rollers)
        for i, roller in enumerate(c.line.rollers):
            # the columns each kind declares (webline.kinds), where their condition holds
            row = Row(c.ri[i], c.rp[i], i, n_r, _NUMBERS)
            series = _RollerSeries(self.roller_outputs[:, i, :], self.states, c.ri[i], c.rp[i], roller)
            for column in kind_of(roller).result_columns:
                if column.when(row):
                    out[column.label(roller.name)] = series.read(column)
        for k, span in enumerate(c.line.spans):
            out[f"tension {span.name} [N]"] = self.span_outputs[:, k, K.SO_TENSION]
            out[f"length {span.name} [m]"] = self.span_outputs[:, k, K.SO_LENGTH]
            out[f"slack {span.name} [m]"] = self.span_outputs[:, k, K.SO_SLACK]
        for j, (owner, quantity) in enumerate(c.state_names):
            if quantity == "web speed over roller":
                out[f"arc web speed {owner} [m/s]"] = self.states[:, j]
            if quantity in ("sliding distance", "friction energy"):
                unit = "m" if quantity == "sliding distance" else "J"
                out[f"{quantity} {owner} [{unit}]"] = self.states[:, j]
            if quantity in ("speed loop integrator", "dancer trim integrator", "web paid out", "web taken up"):
                label, unit = _STATE_COLUMNS[quantity]
                out[f"{label} {owner} [{unit}]"] = self.states[:, j]
        return out

    def to_pandas(self):
        """The time series as a pandas DataFrame, one column per series (units in names)."""
        import pandas as pd

        if self._frame is None:
            self._frame = pd.DataFrame(self.columns())
        return self._frame

    # -- display: a summary line and a notebook table, not the dataclass repr (webline.report.notebook)
    def __repr__(self) -> str:
        from .report.notebook import result_repr

        return result_repr(self)

    def _repr_html_(self) -> str:
        from .report.notebook import result_html

        return result_html(self)
