"""Advance a compiled line from t to t + h with given inputs: the engine for co-simulation.

:func:`webline.simulate` runs a whole scenario in one compiled call. An FMU (or any
co-simulation master) instead advances the line one communication step at a time and
changes its inputs in between. :class:`LineStepper` does that on the engine's own step,
:func:`webline.kernel.integrate.general_step` (the loop body of the general kernel and
the slow path of the generated ones), in a compiled loop of this module that keeps the
step's friction and slip modes between calls, as the engine keeps them between steps.
Steps are numbered from t = 0 as in :func:`webline.simulate`, so that with the
scenario's own inputs the stepper reproduces ``simulate`` at the communication points
to rounding (the time of each step is ``n dt`` in both).

Inputs between calls (held over the step, zero-order hold, unless said otherwise):

* the line speed: the scenario's profile (``follow_profile=True``, the default), or a
  line-speed command sampled at the communication points and extrapolated linearly over
  the step from the last two samples (first-order hold; exact on a ramp, an error of
  about ``jerk h^2`` in speed at a rounded corner);
* each speed-controlled roller's speed ratio (its speed command divided by the line speed);
* an open-loop drive's tension, shaft-torque or current command;
* a disturbance torque on every roller not prescribed in speed, added to the scenario's.

Not covered: Whitworth and SFDR rollers (their sub-stepped engine,
:func:`webline.kernel.integrate.integrate_rk4_substepped`, keeps no modes between calls).
"""

from __future__ import annotations

import numba
import numpy as np

from ..compile import CompiledLine, compile_line
from ..errors import LineDefinitionError, SimulationError
from ..kernel import layout as K
from ..kernel.integrate import general_step, start_capstan_limits, update_friction_modes
from ..kernel.profile import profile_speed_accel
from ..kernel.rhs import ALL_PARTS, line_rhs_at
from ..line import Line
from ..scenario import Scenario

_SPEED_CONTROLS = (K.CTRL_IDEAL, K.CTRL_SPEED_PI, K.CTRL_DANCER_TRIM)


@numba.njit(cache=True, error_model="numpy")
def start_modes(t, y, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so):
    """The modes at the start of a run, as the engine sets them before its first step."""
    v0, a0 = profile_speed_accel(t, knot_t, knot_v, gp[K.GP_ROUNDING])
    k1 = np.empty(y.shape[0])
    line_rhs_at(t, v0, a0, y, k1, ri, rp, si, sp, gp, di, df, stuck, direction, slip_mode, ro, so, ALL_PARTS)
    update_friction_modes(t, y, ri, rp, ro, stuck, direction)
    start_capstan_limits(ro, rp)


@numba.njit(cache=True, error_model="numpy")
def advance(first, count, dt, y, ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
            out_t, out_y, out_roller, out_span, events, event_count):
    """Steps ``first`` to ``first + count`` of the engine (t = n dt), ``y`` and the modes
    updated in place. Row 0 of ``out_*`` receives the state at step ``first``, row 1 at
    ``first + count`` (with the modes and outputs decided there). Returns (status, step, element)."""
    n_y = y.shape[0]
    stage = np.empty(n_y)
    k1 = np.empty(n_y)
    k2 = np.empty(n_y)
    k3 = np.empty(n_y)
    k4 = np.empty(n_y)
    half = 0.5 * dt
    sixth = dt / 6.0
    last = first + count
    v0, a0 = profile_speed_accel(first * dt, knot_t, knot_v, gp[K.GP_ROUNDING])
    row = 0
    for n in range(first, last + 1):
        save_every = 1 if n == first else last  # row 0 at the first step, row 1 at the last (0 < n < last between)
        status, element, row, v0, a0 = general_step(
            n, last, save_every, 0.0, dt, half, sixth, n * dt, v0, a0, row, y, stage, k1, k2, k3, k4,
            ri, rp, si, sp, gp, knot_t, knot_v, di, df, stuck, direction, slip_mode, ro, so,
            out_t, out_y, out_roller, out_span, events, event_count)
        if status != K.STATUS_OK:
            return status, n, element
    return K.STATUS_OK, last, -1


class LineStepper:
    """A line advanced one communication step at a time (module docstring).

    Parameters
    ----------
    line, scenario : Line, Scenario
    step : float, optional
        The engine's step [s] (default: the step :func:`webline.simulate` chooses).
    """

    def __init__(self, line: Line, scenario: Scenario, step: float | None = None):
        from ..simulate import plan_step

        compiled = compile_line(line, scenario)
        self.compiled = compiled
        ri = compiled.ri
        projected = (ri[:, K.RI_SLIP_MODEL] == K.SLIP_WHITWORTH) | (ri[:, K.RI_SLIP_MODEL] == K.SLIP_SFDR)
        if np.any(projected):
            raise LineDefinitionError(
                compiled.roller_names[int(np.argmax(projected))], "slip model",
                "whitworth and sfdr are not available for stepping (co-simulation, FMU): use stick_slip")
        plan = plan_step(compiled)
        self.dt = plan.dt if step is None else float(step)
        n_r, n_s = ri.shape[0], compiled.si.shape[0]
        self.rp = compiled.rp.copy()
        self.gp = compiled.gp.copy()
        # one applied-torque row per roller: the disturbance-torque inputs
        self.torque_row0 = compiled.di.shape[0]
        extra_di = np.zeros((n_r, K.N_DI), dtype=np.int64)
        extra_di[:, K.DI_ROLLER] = np.arange(n_r)
        extra_di[:, K.DI_KIND] = K.LOAD_TORQUE
        extra_df = np.zeros((n_r, K.N_DF))
        extra_df[:, K.DF_START] = -1.0
        extra_df[:, K.DF_END] = 1e300
        self.di = np.vstack([compiled.di, extra_di])
        self.df = np.vstack([compiled.df, extra_df])
        self.follow_profile = True
        self._speed_samples: list[float] = []
        self.y = compiled.y0.copy()
        self.step_count = 0
        self.stuck = np.zeros(n_r, dtype=np.int64)
        self.direction = np.zeros(n_r)
        self.slip_mode = np.zeros(n_r, dtype=np.int64)
        self.ro = np.zeros((n_r, K.N_RO))
        self.so = np.zeros((n_s, K.N_SO))
        self.out_t = np.zeros(2)
        self.out_y = np.zeros((2, self.y.shape[0]))
        self.out_roller = np.zeros((2, n_r, K.N_RO))
        self.out_span = np.zeros((2, n_s, K.N_SO))
        self.events = np.zeros((1000, 4))
        self.event_count = np.zeros(1, dtype=np.int64)
        self._started = False

    # -- inputs ---------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.step_count * self.dt

    def speed_controlled(self) -> list[int]:
        return [i for i in range(self.compiled.ri.shape[0]) if self.compiled.ri[i, K.RI_CONTROL] in _SPEED_CONTROLS]

    def set_line_speed(self, speed: float) -> None:
        """Follow a line-speed command [m/s] instead of the profile from now on (first-order hold)."""
        self.follow_profile = False
        self._speed_samples = (self._speed_samples + [float(speed)])[-2:]

    def set_speed_ratio(self, roller: int, ratio: float) -> None:
        self.rp[roller, K.RP_SPEED_RATIO] = ratio

    def set_command(self, roller: int, value: float) -> None:
        """An open-loop drive's command: tension [N], shaft torque [N m] or current [A]."""
        control = self.compiled.ri[roller, K.RI_CONTROL]
        column = K.RP_SHAFT_TORQUE if control == K.CTRL_SHAFT_TORQUE else K.RP_HOLD_TENSION
        self.rp[roller, column] = value

    def set_disturbance(self, roller: int, torque: float) -> None:
        self.df[self.torque_row0 + roller, K.DF_TORQUE] = torque

    def _knots(self, start: float, length: float) -> tuple[np.ndarray, np.ndarray]:
        if self.follow_profile:
            return self.compiled.knot_t, self.compiled.knot_v
        samples = self._speed_samples
        now = samples[-1]
        slope = (samples[-1] - samples[-2]) / length if len(samples) == 2 and self._started else 0.0
        # knots a step beyond both ends: at a knot the profile's acceleration is that of
        # the constant speed outside, and the step's first and last stages must see the slope
        return (np.array([start - length, start + 2.0 * length]),
                np.array([now - slope * length, now + 2.0 * slope * length]))

    # -- stepping -------------------------------------------------------------------------
    def advance(self, h: float) -> None:
        """Advance from ``time`` to ``time + h``; ``h`` a whole number of engine steps
        (to 1e-9), else :class:`LineDefinitionError`. Raises :class:`SimulationError`
        where the engine's run would fail."""
        count = int(round(h / self.dt))
        if count < 1 or abs(count * self.dt - h) > 1e-9 * max(h, self.dt):
            raise LineDefinitionError(
                "fmu", "communication step",
                f"must be a whole multiple of the engine's step {self.dt:.6g} s; got {h:.6g} s", h)
        knot_t, knot_v = self._knots(self.time, h)
        gp = self.gp
        if not self.follow_profile:
            gp = self.gp.copy()
            gp[K.GP_ROUNDING] = 0.0
        compiled = self.compiled
        args = (self.y, compiled.ri, self.rp, compiled.si, compiled.sp, gp, knot_t, knot_v, self.di, self.df,
                self.stuck, self.direction, self.slip_mode, self.ro, self.so)
        if not self._started:
            start_modes(self.time, *args)
            self._started = True
        status, step, element = advance(
            self.step_count, count, self.dt, *args,
            self.out_t, self.out_y, self.out_roller, self.out_span, self.events, self.event_count)
        if status != K.STATUS_OK:
            from ..simulate import failure_message

            message = failure_message(compiled, int(status), int(step), int(element), self.dt, None)
            raise SimulationError(message, time=step * self.dt, element=str(element))
        self.step_count += count

    # -- outputs --------------------------------------------------------------------------
    def tension(self, span: int) -> float:
        return max(float(self.y[self.compiled.si[span, K.SI_TENSION]]), 0.0)  # 0 while slack (physics-notes 10)

    def roller_output(self, roller: int, column: int) -> float:
        """An output of the last recorded step (``K.RO_*``: speed, slip mode, current, ...)."""
        return float(self.out_roller[1, roller, column])

    def dancer_angle(self, roller: int) -> float:
        return float(self.y[self.compiled.ri[roller, K.RI_GAMMA]])

