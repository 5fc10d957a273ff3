"""An adaptive integrator that locates every mode switch (docs/integrators.md).

The fixed-step engine (:func:`webline.simulate`) decides friction and slip modes once
per RK4 step, the paper's method: a switch is placed to within one step. Here the
modes are held fixed while an embedded Runge-Kutta method with error control
(scipy's ``DOP853`` by default) integrates the compiled right-hand side, and every
switch the fixed-step kernel would make is a switching function
(:mod:`webline.kernel.events`) whose zero is found on the step's dense output to
``event_tolerance`` in time. The integration stops there, applies the switch with the
kernel's own rule, and restarts. Known discontinuities in time (profile corners and
disturbance windows) are stepped to exactly and restarted from as well.

Rules mirrored from ``kernel/integrate.py``:

- stick -> slip+/- (``stick_slip``): the tension ratio reaches ``e^{+-mu_s theta}``;
  the tensions of the run of slipping rollers are then put on the kinetic limit
  keeping the spans' combined elongation (``project_slipping_run``; a no-op when
  ``mu_k = mu_s``), and from then on the algebraic web flux holds that limit;
- slip -> stick: the slip velocity reaches zero; the roller takes the web's speed
  (the jump is the location residual) if the static cone holds there, which it
  always does because ``mu_k <= mu_s``; otherwise the roller slips the other way;
- Coulomb bearing: a turning roller whose speed reaches zero is stopped exactly and
  then held while ``|torque| <= M_s``; a held roller breaks away, in the torque's
  direction, when ``|torque|`` exceeds ``M_s``;
- after every switch (and at every restart) the kernel's per-step decisions are
  repeated at the new state until nothing changes, so simultaneous and cascading
  switches (a projection pushing a neighbour out of its cone) are taken at once.

- ``dwivedula_pagilla``: the same stick/slip switches, without the projection and
  without the roller taking the web's speed (the kernel keeps its tensions);
- band brake and Stribeck bearing: the breakaway torque includes the cloth's hold, and
  the brake's window edges are restart points; outside its window a brake on a bearing
  without Coulomb friction leaves the roller free (no stiction, no stop function).

Every located event is watched: events that accumulate (Zeno) or that keep changing no
mode (a switching function re-triggering on a surface the state sits on) stop the run
with a message naming the roller and the function; so do accepted steps that stay far
too short for the run to finish (``STALL_*``, ``STEP_FLOOR``; docs/integrators.md,
"Guards").

Supported slip models: ``none``, ``stick_slip``, ``dwivedula_pagilla`` and
``regularized`` (smooth, no modes; it is stiff for a light web arc, so consider
``method="Radau"``). ``whitworth`` and ``sfdr`` are defined by a projection applied
after each fixed step (the paper's method), not by a continuous-time mode with a
switching surface, and capstan limits that move with the state (air entrainment,
slip-speed dependent COF) are re-projected once per step; both are rejected with a
message. docs/integrators.md explains the choices.
"""

from __future__ import annotations

import math
import time as wallclock
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import DOP853, LSODA, RK23, RK45, BDF, Radau

from .compile import CompiledLine, compile_line
from .errors import LineDefinitionError, SimulationError
from .kernel import layout as K
from .kernel.events import EVENT_SLOTS, SLOT_BEARING, SLOT_SLIP_NEGATIVE, SLOT_SLIP_POSITIVE, switching_functions
from .kernel.friction import breakaway_torque
from .kernel.integrate import (
    project_slipping_run, record_roller_outputs, span_tensions_around, update_friction_modes,
)
from .kernel.rhs import line_rhs
from .line import Line
from .result import Result, RunStatistics
from .scenario import Scenario
from .simulate import _FAILURES, MAX_SLIP_EVENTS, _failure_element

_METHODS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF, "LSODA": LSODA}

#: Slip models the adaptive integrator runs.
ADAPTIVE_SLIP_MODELS = ("none", "stick_slip", "dwivedula_pagilla", "regularized")
_SUPPORTED_CODES = (K.SLIP_NONE, K.SLIP_STICK_SLIP, K.SLIP_DWIVEDULA_PAGILLA, K.SLIP_REGULARIZED)

#: Rounds of the kernel's per-step mode decisions after one switch before giving up.
MAX_CASCADE = 20
#: Stall guard (docs/integrators.md, "Guards"). Between restarts the run advances only by
#: the solver's accepted steps (scipy refuses one below 10 ulp of t: a solver failure) and
#: by located events, each at least ``event_tolerance / 4`` after the start of its step. A run
#: of ``STALL_EVENTS`` located events within ``STALL_WINDOW * event_tolerance`` is an
#: accumulation of switches (Zeno behaviour), and ``STALL_IDLE_EVENTS`` consecutive
#: events that change no mode are a switching function re-triggering on a surface the
#: state sits on; either is reported instead of crawling on by a fraction of a
#: tolerance per event. (A legitimate event changes no mode only when its function is
#: exactly zero at the bracket's end, which the next event then resolves.)
STALL_EVENTS = 50
STALL_WINDOW = 1000.0
STALL_IDLE_EVENTS = 20
#: ... and ``STALL_STEPS`` accepted steps in a row each shorter than ``STEP_FLOOR`` times
#: the run's duration: at that rate the run would need over 1e9 steps (days at tens of
#: microseconds per step), a solver crawling through a right-hand side that switches
#: inside a segment (no switching function for it) rather than a run that will finish.
STEP_FLOOR = 1e-9
STALL_STEPS = 1000


@dataclass
class AdaptiveStatistics(RunStatistics):
    """:class:`RunStatistics` of an adaptive run.

    ``steps`` counts accepted steps and ``dt`` is the mean accepted step [s].

    Attributes
    ----------
    method : str
        scipy solver used.
    rtol, atol : float
        Error tolerances of the solver.
    event_tolerance : float
        Width [s] of the final bracket of every located switch; the switch is applied
        at the bracket's right end, so no switch is taken before its time.
    rhs_calls : int
        Right-hand side evaluations by the solver (excluding event location and output).
    event_calls : int
        Switching-function evaluations (each one right-hand side evaluation).
    mode_switches : int
        All mode changes: slip (also in ``slip_events``) and bearing stiction.
    restarts : int
        Integrations restarted (switches and known discontinuities).
    min_step, max_step : float
        Smallest and largest accepted step [s].
    bearing_events : list of (time [s], roller index, stuck before, stuck after)
        Located stiction changes of Coulomb bearings (stop and hold, breakaway).
    """

    method: str = "DOP853"
    rtol: float = 0.0
    atol: float = 0.0
    event_tolerance: float = 0.0
    rhs_calls: int = 0
    event_calls: int = 0
    mode_switches: int = 0
    restarts: int = 0
    min_step: float = math.inf
    max_step: float = 0.0
    bearing_events: list = field(default_factory=list)


def _slip_model_name(code: int) -> str:
    for name in dir(K):
        if name.startswith("SLIP_") and getattr(K, name) == code:
            return name[len("SLIP_"):].lower()
    return str(code)


def check_adaptive_support(compiled: CompiledLine) -> None:
    """Raise :class:`LineDefinitionError` for features the adaptive integrator does not run."""
    names = compiled.roller_names
    for i, code in enumerate(compiled.ri[:, K.RI_SLIP_MODEL]):
        if code in _SUPPORTED_CODES:
            continue
        model = _slip_model_name(int(code))
        why = ("its slip is a tension projection applied after each fixed step (the paper's method), "
               "not a continuous-time mode with a switching surface to locate"
               if code in (K.SLIP_WHITWORTH, K.SLIP_SFDR) else
               "its switching rules are not mirrored by the adaptive integrator yet")
        raise LineDefinitionError(
            names[i], "slip model",
            f"'{model}' is not supported by simulate_adaptive ({why}); the adaptive integrator supports "
            f"{list(ADAPTIVE_SLIP_MODELS)}; use simulate() for '{model}', or 'stick_slip' (docs/integrators.md)",
            model,
        )
    variable = np.nonzero(compiled.ri[:, K.RI_VARIABLE_COF] == 1)[0]
    if len(variable):
        raise LineDefinitionError(
            names[int(variable[0])], "adaptive",
            "a capstan limit that moves with the state (air entrainment, slip-speed dependent COF) is not "
            "supported by simulate_adaptive: the kernel updates it once per step and re-projects the tensions "
            "onto it, a per-step method; its flux solve holds the limit constant, so there is no continuous-time "
            "model to locate switches in; use simulate() (docs/integrators.md)",
        )


def discontinuity_times(compiled: CompiledLine, duration: float) -> list[float]:
    """Times in (0, duration) where the right-hand side jumps or kinks in time: the
    profile's corners (their parabola ends when rounded) and disturbance window edges."""
    times = set()
    rounding = float(compiled.gp[K.GP_ROUNDING])
    for knot in compiled.knot_t:
        if rounding > 0.0:
            times.update((knot - 0.5 * rounding, knot + 0.5 * rounding))
        else:
            times.add(float(knot))
    for d in range(compiled.df.shape[0]):
        times.update((float(compiled.df[d, K.DF_START]), float(compiled.df[d, K.DF_END])))
    for i in np.nonzero(compiled.ri[:, K.RI_BAND_BRAKE] == 1)[0]:
        times.update((float(compiled.rp[i, K.RP_BRAKE_START]), float(compiled.rp[i, K.RP_BRAKE_END])))
    return sorted(t for t in times if 0.0 < t < duration)


class _AdaptiveRun:
    """One run: the mode arrays, the work arrays, and the segment loop."""

    def __init__(self, compiled: CompiledLine, rtol, atol, event_tolerance, method, max_step):
        self.compiled = compiled
        self.solver_class = _METHODS[method]
        self.rtol, self.atol, self.max_step = rtol, atol, max_step
        self.tol = event_tolerance
        # Relative slack on the static cone when deciding right after a switch: a ratio held
        # on the kinetic limit by the flux (on the static cone itself when mu_k = mu_s)
        # drifts from it by the integration error, of order rtol per step. 100 rtol is a
        # chosen margin over that drift (not derived); the 1e-9 floor keeps it clear of
        # round-off at very tight rtol. docs/integrators.md, "Settling".
        self.cone_slack = max(1e-9, 100.0 * rtol)
        self.args = compiled.kernel_args()
        self.ri, self.rp, self.si, self.sp, self.gp = self.args[:5]
        n_r, n_s, n_y = self.ri.shape[0], self.si.shape[0], compiled.y0.shape[0]
        self.n_r, self.n_y = n_r, n_y
        self.stuck = np.zeros(n_r, dtype=np.int64)
        self.direction = np.zeros(n_r)
        self.slip_mode = np.zeros(n_r, dtype=np.int64)
        self.ro = np.zeros((n_r, K.N_RO))
        self.ro[:, K.RO_CAPSTAN_NOW_STATIC] = self.rp[:, K.RP_CAPSTAN_STATIC]
        self.ro[:, K.RO_CAPSTAN_NOW_KINETIC] = self.rp[:, K.RP_CAPSTAN_KINETIC]
        self.so = np.zeros((n_s, K.N_SO))
        self.dy_work = np.zeros(n_y)
        self.g = np.zeros(EVENT_SLOTS * n_r)
        self.t_left = math.inf  # right-hand side times are clamped to the segment's left limit
        self.events: list[tuple[float, int, int, int]] = []
        self.bearing_events: list[tuple[float, int, int, int]] = []
        self.event_count = 0
        self.mode_switches = 0
        self.event_calls = 0
        self.rhs_calls = 0
        # (time, slot, switching function in words) of the last located events
        self.recent_events: deque[tuple[float, int, str]] = deque(maxlen=STALL_EVENTS)
        self.idle_events = 0  # consecutive located events of one slot that changed no mode
        self.idle_slot = -1
        # rollers with stick / slip+ / slip- modes; only stick_slip ones have the capstan
        # constraint (projection on entry, the roller taking the web's speed on re-stick)
        self.slipping_rollers = [i for i in range(n_r)
                                 if self.ri[i, K.RI_SLIP_MODEL] in (K.SLIP_STICK_SLIP, K.SLIP_DWIVEDULA_PAGILLA)]
        self.constrained = {i for i in self.slipping_rollers if self.ri[i, K.RI_SLIP_MODEL] == K.SLIP_STICK_SLIP}

    # -- compiled calls ------------------------------------------------------------
    def fun(self, t, y):
        """The solver's right-hand side; the fresh ``dy`` is the one allocation per call
        (scipy keeps references to returned arrays), the work arrays are reused."""
        dy = np.empty(self.n_y)
        line_rhs(min(t, self.t_left), y, dy, *self.args, self.stuck, self.direction, self.slip_mode, self.ro, self.so)
        return dy

    def evaluate(self, t, y):
        """Switching functions into ``self.g`` (and ``ro``, ``so``); returns (status, element)."""
        self.event_calls += 1
        return switching_functions(min(t, self.t_left), y, self.dy_work, *self.args, self.stuck, self.direction,
                                   self.slip_mode, self.ro, self.so, self.g)

    def outputs(self, t, y):
        """Per-roller and per-span outputs at a sample (the kernel's recording)."""
        line_rhs(min(t, self.t_left), y, self.dy_work, *self.args, self.stuck, self.direction, self.slip_mode,
                 self.ro, self.so)
        record_roller_outputs(t, y, self.ri, self.rp, self.si, self.gp, self.ro, self.stuck, self.slip_mode)

    # -- switches ------------------------------------------------------------------
    def record(self, t, i, old, new, slip):
        self.mode_switches += 1
        if slip:
            self.event_count += 1
            if len(self.events) < MAX_SLIP_EVENTS:
                self.events.append((t, i, old, new))
        elif len(self.bearing_events) < MAX_SLIP_EVENTS:
            self.bearing_events.append((t, i, old, new))

    def switching_function(self, slot):
        """What switching function ``slot`` is under the current modes, in words."""
        i, kind = divmod(int(slot), EVENT_SLOTS)
        if kind == SLOT_BEARING:
            if self.stuck[i]:
                return "breakaway |torque| - breakaway torque (held by stiction)"
            return "stop -direction * omega (turning against dry friction)"
        mode = int(self.slip_mode[i])
        if mode != 0:
            return f"re-stick -({mode:+d}) (v_web - v_roller) (slipping)"
        if kind == SLOT_SLIP_POSITIVE:
            return "stick -> slip+ t_out - e^{mu_s theta} t_in (sticking)"
        return "stick -> slip- t_in - e^{mu_s theta} t_out (sticking)"

    def take_event(self, t, y, slots, first):
        """Apply the located switches (:meth:`apply`) and check that the run advances.

        ``first`` is the slot whose zero set the event time ``t``. Raises :class:`_Stall`
        when events accumulate or keep changing nothing (module constants ``STALL_*``)."""
        function = self.switching_function(first)
        switches, direction = self.mode_switches, self.direction.copy()
        self.apply(t, y, slots)
        changed = self.mode_switches != switches or not np.array_equal(self.direction, direction)
        if changed:
            self.idle_events = 0
        else:
            self.idle_events = self.idle_events + 1 if first == self.idle_slot else 1
            self.idle_slot = int(first)
        self.recent_events.append((t, int(first), function))
        roller = self.compiled.roller_names[int(first) // EVENT_SLOTS]
        if self.idle_events >= STALL_IDLE_EVENTS:
            span = t - self.recent_events[-STALL_IDLE_EVENTS][0]
            raise _Stall(t, roller, (
                f"time no longer advances: the switching function '{function}' of '{roller}' re-triggered "
                f"{STALL_IDLE_EVENTS} times in a row within {span:.3g} s without changing any mode (the state "
                "sits on its switching surface)"))
        if len(self.recent_events) == STALL_EVENTS and t - self.recent_events[0][0] < STALL_WINDOW * self.tol:
            slots_seen = [slot for _, slot, _ in self.recent_events]
            busiest = max(set(slots_seen), key=slots_seen.count)
            function = next(f for _, slot, f in reversed(self.recent_events) if slot == busiest)
            roller = self.compiled.roller_names[busiest // EVENT_SLOTS]
            raise _Stall(t, roller, (
                f"time no longer advances: {STALL_EVENTS} located switches within {STALL_WINDOW * self.tol:.3g} s, "
                f"{slots_seen.count(busiest)} of them by the switching function '{function}' of '{roller}': "
                "switches accumulate (Zeno behaviour)"))

    def tensions(self, i, y):
        return span_tensions_around(i, y, self.si, self.gp, self.ri)

    def project(self, y, entered):
        """Put each run of adjacent slipping rollers that a roller just entered on its
        kinetic capstan limits (the kernel's ``project_slipping_run``)."""
        done = set()
        for i in sorted(entered):
            if i in done or i not in self.constrained:
                continue
            first = last = i
            while first - 1 in self.constrained and self.slip_mode[first - 1] != 0:
                first -= 1
            while last + 1 in self.constrained and self.slip_mode[last + 1] != 0:
                last += 1
            project_slipping_run(first, last, y, self.ri, self.rp, self.si, self.sp, self.gp, self.so, self.ro,
                                 self.slip_mode)
            done.update(range(first, last + 1))

    def restick(self, t, i, y):
        """Slip velocity at zero: stick (a stick_slip roller takes the web's speed, a jump
        of the location residual). If the static cone does not hold there (never for
        stick_slip, as mu_k <= mu_s; possible for dwivedula_pagilla, whose tensions are
        free) the roller slips on in the direction the cone is left. Returns the roller
        if it (re-)entered slip."""
        mode = int(self.slip_mode[i])
        if i in self.constrained and self.ri[i, K.RI_CONTROL] != K.CTRL_IDEAL:  # a speed-set roller keeps its speed
            y[self.ri[i, K.RI_OMEGA]] = self.ro[i, K.RO_WEB_SPEED] / self.ro[i, K.RO_RADIUS]
        self.slip_mode[i] = 0
        self.record(t, i, mode, 0, True)
        t_in, t_out = self.tensions(i, y)
        # the cone with a slack for the integration error of the kinetic ratio the flux
        # holds (with mu_k = mu_s that ratio is on the cone itself)
        limit = self.ro[i, K.RO_CAPSTAN_NOW_STATIC] * (1.0 + self.cone_slack)
        new = 1 if t_out > limit * t_in else (-1 if t_in > limit * t_out else 0)
        if new == 0:
            return None
        self.slip_mode[i] = new
        self.record(t, i, 0, new, True)
        return i

    def resolve(self, t, y, strict):
        """The kernel's per-step mode decisions at ``(t, y)``, repeated until none changes.

        ``strict``: after a located switch the state sits on a switching surface, so a
        slipping roller re-sticks only if its slip velocity has the wrong sign (not at
        exactly zero, which is where a roller that just entered slip tangentially is).

        The stick/slip part is written out here rather than calling the kernel's
        ``update_stick_slip_modes``, on purpose: it differs where a located switch needs
        it (the cone slack and the zero slip velocity under ``strict``, and a re-stick
        that re-checks the cone at once, :meth:`restick`), and each switch is recorded
        per roller. Entry and re-stick otherwise test the kernel's
        inequalities, and the projection is the kernel's ``project_slipping_run``. The
        Coulomb part is the kernel's ``update_friction_modes`` itself. As in the kernel's
        step, both parts decide from the outputs at ``(t, y)`` before any of this
        round's changes.
        """
        for _ in range(MAX_CASCADE):
            self.outputs(t, y)
            changed = False
            entered = []
            for i in self.slipping_rollers:
                mode = int(self.slip_mode[i])
                if mode == 0:
                    t_in, t_out = self.tensions(i, y)
                    # after a located switch a ratio on the cone within the integration error
                    # stays stuck: its own switching function decides from there
                    limit = self.ro[i, K.RO_CAPSTAN_NOW_STATIC] * (1.0 + self.cone_slack if strict else 1.0)
                    new = 1 if t_out > limit * t_in else (-1 if t_out * limit < t_in else 0)
                    if new:
                        self.slip_mode[i] = new
                        self.record(t, i, 0, new, True)
                        entered.append(i)
                        changed = True
                else:
                    push = mode * (self.ro[i, K.RO_WEB_SPEED] - self.ro[i, K.RO_SPEED])
                    if push < 0.0 or (push == 0.0 and not strict):
                        again = self.restick(t, i, y)
                        if again is not None:
                            entered.append(again)
                        changed = True
            if entered:
                self.project(y, entered)
            # Coulomb stiction and breakaway: the kernel's own rule, on the same arrays; it
            # reports only whether anything changed, so the stiction changes to record are
            # read off the difference of ``stuck``
            stuck_before = self.stuck.copy()
            if update_friction_modes(t, y, self.ri, self.rp, self.ro, self.stuck, self.direction):
                changed = True
                for i in np.nonzero(self.stuck != stuck_before)[0]:
                    self.record(t, int(i), int(stuck_before[i]), int(self.stuck[i]), False)
            if not changed:
                return
        raise SimulationError(
            f"mode switches at t = {t:.9g} s did not settle after {MAX_CASCADE} rounds", time=t, element="line",
        )

    def apply(self, t, y, slots):
        """Apply the located switches of ``slots`` at ``(t, y)``, then settle the rest.

        ``t`` is the right end of the located bracket, so every switch is taken at or
        just after its time, never before. A slot whose function is back below zero there
        is not in ``slots``; one exactly on its surface is skipped below, because the
        kernel's tests are strict."""
        self.outputs(t, y)
        entered = []
        for slot in slots:
            i, kind = divmod(int(slot), EVENT_SLOTS)
            if kind in (SLOT_SLIP_POSITIVE, SLOT_SLIP_NEGATIVE):
                mode = int(self.slip_mode[i])
                if mode == 0:
                    new = 1 if kind == SLOT_SLIP_POSITIVE else -1
                    t_in, t_out = self.tensions(i, y)
                    limit = self.ro[i, K.RO_CAPSTAN_NOW_STATIC]
                    if not (t_out > limit * t_in if new > 0 else t_in > limit * t_out):
                        continue  # exactly on the cone: the kernel's test is strict; slips once past it
                    self.slip_mode[i] = new
                    self.record(t, i, 0, new, True)
                    entered.append(i)
                else:
                    again = self.restick(t, i, y)
                    if again is not None:
                        entered.append(again)
            elif kind == SLOT_BEARING:
                if self.stuck[i]:
                    torque = self.ro[i, K.RO_TORQUE]
                    if abs(torque) <= breakaway_torque(i, torque, self.ri, self.rp, self.ro):
                        continue  # exactly at breakaway: still held (the kernel's test is strict)
                    # breakaway: move off in the torque's direction
                    self.stuck[i] = 0
                    self.direction[i] = 1.0 if self.ro[i, K.RO_TORQUE] > 0.0 else -1.0
                    self.record(t, i, 1, 0, False)
                else:
                    # stopped exactly at zero; resolve() decides stiction or reversal
                    y[self.ri[i, K.RI_OMEGA]] = 0.0
        if entered:
            self.project(y, entered)
        self.resolve(t, y, strict=True)

    def locate(self, dense, t_old, t_new, g_old, slot):
        """Bracket the first zero of switching function ``slot`` in ``[t_old, t_new]`` to
        ``event_tolerance``: regula falsi (Illinois) steps, each followed by a probe one
        tolerance across, so the bracket closes as soon as a step lands near the zero.
        Returns the bracket's right end (the first time known to be past the switch)."""
        def value(s):
            self.evaluate(s, dense(s))
            return self.g[slot]

        a, fa = t_old, g_old
        b, fb = t_new, value(t_new)
        tol = self.tol
        kept = 0  # +1: the last step moved b (a was kept), -1: it moved a
        for _ in range(200):
            if b - a <= tol:
                break
            c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
            c = min(max(c, a + 0.25 * tol), b - 0.25 * tol)
            fc = value(c)
            if fc >= 0.0:
                b, fb = c, fc
                if kept == 1:
                    fa *= 0.5  # Illinois: a kept twice
                kept = 1
                probe = c - 0.9 * tol
            else:
                a, fa = c, fc
                if kept == -1:
                    fb *= 0.5
                kept = -1
                probe = c + 0.9 * tol
            if a < probe < b:
                fp = value(probe)
                if fp >= 0.0:
                    b, fb = probe, fp
                else:
                    a, fa = probe, fp
        return b


class _Stall(Exception):
    """The run stopped advancing in time (:meth:`_AdaptiveRun.take_event`)."""

    def __init__(self, t, roller, message):
        super().__init__(message)
        self.t, self.roller, self.message = t, roller, message


def simulate_adaptive(line: Line, scenario: Scenario, *, rtol: float = 1e-8, atol: float | np.ndarray = 1e-9,
                      event_tolerance: float = 1e-9, method: str = "DOP853",
                      max_step: float = math.inf) -> Result:
    """Simulate ``scenario`` on ``line`` with an adaptive integrator that locates every
    mode switch (stick/slip, bearing stiction) to ``event_tolerance`` and restarts there.

    Parameters
    ----------
    line : Line
    scenario : Scenario
        ``dt`` is ignored; samples are taken every ``output_interval`` (default
        ``duration / 2000``) from the solver's dense output.
    rtol, atol : float
        scipy's error tolerances per step (``atol`` may be an array over the states).
    event_tolerance : float
        Width [s] to which each switch time is bracketed; the switch is applied at the
        bracket's right end. The located time also carries the dense output's error
        divided by the switching function's rate (docs/integrators.md).
    method : str
        A scipy ``solve_ivp`` method: ``"DOP853"`` (default), ``"RK45"``, ``"RK23"``,
        ``"Radau"``, ``"BDF"`` or ``"LSODA"``.
    max_step : float
        Largest step [s]. A switching function that crosses zero and back within one
        step is missed; a finite ``max_step`` bounds that risk.

    Returns
    -------
    Result
        As :func:`webline.simulate`; ``statistics`` is an :class:`AdaptiveStatistics`
        and the slip events carry their located times.

    Raises
    ------
    LineDefinitionError
        For a slip model or feature it does not run (``whitworth``, ``sfdr``: see
        docs/integrators.md) or bad tolerances.
    SimulationError
        When the integration fails (the fixed-step checks: NaN, runaway, slack web,
        empty roll, dancer stop; or the solver's own failure; or a run whose time no
        longer advances: switches that accumulate, or a switching function that keeps
        re-triggering without a switch, the message naming the roller and the
        function, or accepted steps that stay below ``STEP_FLOOR`` of the run);
        ``error.partial`` holds the result so far.
    """
    if method not in _METHODS:
        raise LineDefinitionError("simulate_adaptive", "method", f"must be one of {sorted(_METHODS)}", method)
    for name, value in (("rtol", rtol), ("event_tolerance", event_tolerance)):
        if not (math.isfinite(value) and value > 0):
            raise LineDefinitionError("simulate_adaptive", name, "must be a positive number", value)
    compiled = compile_line(line, scenario)
    check_adaptive_support(compiled)
    run = _AdaptiveRun(compiled, rtol, atol, event_tolerance, method, max_step)
    start = wallclock.perf_counter()
    duration = scenario.duration
    interval = scenario.output_interval or duration / 2000.0
    n_grid = int(math.floor(duration / interval + 1e-9))
    sample_times = np.arange(n_grid + 1) * interval
    if sample_times[-1] < duration * (1 - 1e-12):
        sample_times = np.append(sample_times, duration)
    n_rows = len(sample_times)
    n_r, n_s = compiled.ri.shape[0], compiled.si.shape[0]
    out_y = np.zeros((n_rows + 1, run.n_y))  # one spare row for the state at a failure
    out_roller = np.zeros((n_rows + 1, n_r, K.N_RO))
    out_span = np.zeros((n_rows + 1, n_s, K.N_SO))
    row = 0
    stats = AdaptiveStatistics(steps=0, dt=0.0, wall_time=0.0, method=method, rtol=rtol,
                               atol=float(np.max(atol)), event_tolerance=event_tolerance)

    def save(s, y):
        nonlocal row
        run.outputs(s, y)
        out_y[row] = y
        out_roller[row] = run.ro
        out_span[row] = run.so
        row += 1

    def result(times_written):
        events = np.array(run.events, dtype=float).reshape(-1, 4)
        stats.slip_events = run.event_count
        stats.rhs_calls, stats.event_calls, stats.mode_switches = run.rhs_calls, run.event_calls, run.mode_switches
        stats.bearing_events = list(run.bearing_events)
        stats.wall_time = wallclock.perf_counter() - start
        stats.dt = duration / stats.steps if stats.steps else 0.0
        return Result(compiled=compiled, time=times_written, states=out_y[:len(times_written)],
                      roller_outputs=out_roller[:len(times_written)], span_outputs=out_span[:len(times_written)],
                      statistics=stats, events=events)

    def fail(t, y, message, element):
        nonlocal row
        times = list(sample_times[:row])
        save(t, y)
        times.append(t)
        partial = result(np.array(times))
        stats.status = "failed"
        stats.message = f"simulation stopped at t = {t:.6g} s at '{element}': {message}"
        raise SimulationError(stats.message, time=t, element=element, partial=partial)

    breaks = discontinuity_times(compiled, duration) + [duration]
    step_floor = STEP_FLOOR * duration
    short_steps = 0  # accepted steps in a row below step_floor
    t = 0.0
    y = compiled.y0.copy()
    try:
        run.resolve(t, y, strict=False)
        h_last = None
        while t < duration:
            seg_end = next(b for b in breaks if b > t)
            run.t_left = np.nextafter(seg_end, -math.inf) if seg_end < duration else math.inf
            first = None if h_last is None else min(h_last, seg_end - t)
            solver = run.solver_class(run.fun, t, y, seg_end, rtol=rtol, atol=atol, max_step=max_step,
                                      first_step=first)
            stats.restarts += 1
            run.evaluate(t, y)  # the switching functions at the segment's start
            g_old = run.g.copy()
            # a function on its surface (within the slack resolve() allows) switches as soon
            # as it turns positive
            g_old[g_old > 0.0] = 0.0
            while True:
                message = solver.step()
                if solver.status == "failed":
                    fail(solver.t, solver.y, f"the {method} solver failed ({message}); try a looser rtol, "
                         "or method='Radau' if the line is stiff", "line")
                t_old, t_new = solver.t_old, solver.t
                h = t_new - t_old
                stats.steps += 1
                stats.min_step, stats.max_step = min(stats.min_step, h), max(stats.max_step, h)
                h_last = h
                short_steps = short_steps + 1 if h < step_floor else 0
                if short_steps >= STALL_STEPS:
                    fail(t_new, solver.y, f"time no longer advances: {STALL_STEPS} accepted {method} steps in a row "
                         f"shorter than {step_floor:.3g} s ({STEP_FLOOR:g} of the run; the last {h:.3g} s) with no "
                         "switch located: the right-hand side changes abruptly here without a switching function "
                         "(try method='Radau', looser tolerances, or simulate())"
                         + (f"; max_step = {max_step:g} s alone forces this" if max_step < step_floor else ""), "line")
                status, element = run.evaluate(t_new, solver.y)
                # a function that starts a segment at exactly zero (a state left on a
                # switching surface) switches as soon as it turns positive
                triggered = np.nonzero(((g_old < 0.0) & (run.g >= 0.0)) | ((g_old == 0.0) & (run.g > 0.0)))[0]
                dense = None
                if len(triggered) or (row < n_rows and sample_times[row] < t_new):
                    dense = solver.dense_output()
                if len(triggered):
                    t_event, first = min((run.locate(dense, t_old, t_new, g_old[slot], slot), int(slot))
                                         for slot in triggered)
                    y_event = dense(t_event)
                    run.evaluate(t_event, y_event)
                    slots = [slot for slot in triggered if run.g[slot] >= 0.0]
                    while row < n_rows and sample_times[row] < t_event:
                        save(sample_times[row], dense(sample_times[row]))
                    t, y = t_event, y_event.copy()
                    run.take_event(t, y, slots, first)
                    break
                if status != K.STATUS_OK:
                    element_name = _failure_element(compiled, int(status), int(element))
                    while row < n_rows and sample_times[row] < t_new:
                        save(sample_times[row], dense(sample_times[row]))
                    fail(t_new, solver.y, f"{_FAILURES[int(status)]}; tighten rtol or check this element's "
                         "parameters", element_name)
                last = solver.status == "finished" and seg_end >= duration
                while row < n_rows and (sample_times[row] < t_new or (last and sample_times[row] <= t_new)):
                    save(sample_times[row], dense(sample_times[row]) if dense is not None else solver.y)
                g_old = run.g.copy()
                if solver.status == "finished":
                    t, y = seg_end, solver.y.copy()
                    run.t_left = math.inf
                    if t < duration:
                        # the decisions at a break see the right-hand side after it (the
                        # segment just ended on its left limit)
                        run.resolve(t, y, strict=True)
                    break
            run.rhs_calls += solver.nfev
    except _Stall as stall:
        fail(stall.t, y, f"{stall.message}; the model cannot continue through this; use simulate() (one "
             "switch decision per step)", stall.roller)
    while row < n_rows:  # a sample exactly at the end of the run
        save(sample_times[row], y)
    return result(sample_times)
