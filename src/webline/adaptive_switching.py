"""The adaptive integrator's modes between located switches (:mod:`webline.adaptive`).

:class:`_AdaptiveRun` holds one run's mode arrays and work arrays, evaluates the
compiled right-hand side and switching functions for the scipy solver, locates a
switch on a step's dense output and applies it with the kernel's own rules
(:mod:`webline.kernel.equations.modes`, ``update_friction_modes``,
``project_slipping_run``), settling cascades, and guards against a run that stops
advancing in time (:class:`_Stall`).
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from .compile import CompiledLine
from .errors import SimulationError
from .kernel import layout as K
from .kernel.equations.modes import cone_exit_with_grip, restick_speed, slip_ends
from .kernel.events import EVENT_SLOTS, SLOT_BEARING, SLOT_SLIP_NEGATIVE, SLOT_SLIP_POSITIVE, switching_functions
from .kernel.friction import breakaway_torque
from .kernel.outputs import record_roller_outputs, span_tensions_around
from .kernel.rhs import line_rhs
from .kernel.slip import nip_grip_static
from .kernel.switching import project_slipping_run, update_friction_modes
from .run_failures import MAX_SLIP_EVENTS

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


class _AdaptiveRun:
    """One run: the mode arrays, the work arrays, and the segment loop."""

    def __init__(self, compiled: CompiledLine, rtol, atol, event_tolerance, solver_class, max_step):
        self.compiled = compiled
        self.solver_class = solver_class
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
        # nips: their static cone is widened by the grip G_s = g mu_s N (physics-notes 10)
        self.nips = [i for i in self.slipping_rollers if self.ri[i, K.RI_KIND] == K.KIND_NIP]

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
        status = switching_functions(min(t, self.t_left), y, self.dy_work, *self.args, self.stuck, self.direction,
                                     self.slip_mode, self.ro, self.so, self.g)
        self.widen_by_grip()
        return status

    def grip(self, i):
        """G_s = g mu_s N of roller ``i`` now (its force from the last right-hand side); 0
        on a roller without a nip (the kernel's ``nip_grip_static``)."""
        return nip_grip_static(i, self.ri, self.rp, self.ro)

    def widen_by_grip(self):
        """The sticking nips' switching functions of the cone widened by the grip,
        ``(t_in - G_s) / e^{mu_s theta} <= t_out <= e^{mu_s theta} t_in + G_s``
        (physics-notes 10; the kernel's ``cone_exit_with_grip``): the compiled functions
        ``t_out - e^{mu_s theta} t_in`` and ``t_in - e^{mu_s theta} t_out`` less G_s.
        Kept here, not in kernel/events.py, so runs without a nip compile and run as they did."""
        for i in self.nips:
            if self.slip_mode[i] == 0:
                grip = self.grip(i)
                self.g[EVENT_SLOTS * i + SLOT_SLIP_POSITIVE] -= grip
                self.g[EVENT_SLOTS * i + SLOT_SLIP_NEGATIVE] -= grip

    def outputs(self, t, y):
        """Per-roller and per-span outputs at a sample (the kernel's recording)."""
        line_rhs(min(t, self.t_left), y, self.dy_work, *self.args, self.stuck, self.direction, self.slip_mode,
                 self.ro, self.so)
        record_roller_outputs(t, y, self.ri, self.rp, self.si, self.gp, self.ro, self.stuck, self.slip_mode, self.so)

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
        grip = " - G_s" if i in self.nips else ""
        if kind == SLOT_SLIP_POSITIVE:
            return f"stick -> slip+ t_out - e^{{mu_s theta}} t_in{grip} (sticking)"
        return f"stick -> slip- t_in - e^{{mu_s theta}} t_out{grip} (sticking)"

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
            y[self.ri[i, K.RI_OMEGA]] = restick_speed(self.ro[i, K.RO_WEB_SPEED], self.ro[i, K.RO_RADIUS])
        self.slip_mode[i] = 0
        self.record(t, i, mode, 0, True)
        t_in, t_out = self.tensions(i, y)
        # the cone with a slack for the integration error of the kinetic ratio the flux
        # holds (with mu_k = mu_s that ratio is on the cone itself); a nip's grip widens
        # it (the kinetic t_out = k t_in + G_k is inside, as mu_k <= mu_s), with the same slack
        widen = 1.0 + self.cone_slack
        limit = self.ro[i, K.RO_CAPSTAN_NOW_STATIC] * widen
        new = int(cone_exit_with_grip(t_in, t_out, limit, self.grip(i) * widen))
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

        The stick/slip loop is not the kernel's ``update_stick_slip_modes``: it differs
        where a located switch needs it (the cone slack and the zero slip velocity under
        ``strict``, and a re-stick that re-checks the cone at once, :meth:`restick`), and
        each switch is recorded per roller. Its rules are the kernel's own functions
        (:mod:`webline.kernel.equations.modes`: ``cone_exit_with_grip``, ``slip_ends``,
        ``restick_speed``), and the projection is the kernel's ``project_slipping_run``. The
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
                    widen = 1.0 + self.cone_slack if strict else 1.0
                    limit = self.ro[i, K.RO_CAPSTAN_NOW_STATIC] * widen
                    new = int(cone_exit_with_grip(t_in, t_out, limit, self.grip(i) * widen))
                    if new:
                        self.slip_mode[i] = new
                        self.record(t, i, 0, new, True)
                        entered.append(i)
                        changed = True
                else:
                    if slip_ends(mode, self.ro[i, K.RO_WEB_SPEED] - self.ro[i, K.RO_SPEED], strict):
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
                    if cone_exit_with_grip(t_in, t_out, self.ro[i, K.RO_CAPSTAN_NOW_STATIC], self.grip(i)) != new:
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
