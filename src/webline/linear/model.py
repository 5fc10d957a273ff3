"""The line's equations linearised about a steady operating point (docs/linear-models.md).

The Jacobian is taken by central differences of the engine's own right-hand side
(:func:`webline.kernel.rhs.line_rhs`), so the linear model is the engine's model, not a
second formulation that could drift from it. Why central differences:

* complex-step differentiation would need the kernel compiled for complex numbers; it
  is compiled for float64, and its ``abs``, ``min``/``max`` and sign tests (Coulomb
  direction, flow direction, saturation) have no complex-step meaning;
* an analytical Jacobian would be a second copy of every equation of the kernel;
* the equations are polynomial in the states at a fixed operating point (products
  such as ``v t``, ``EA v / L``) apart from a dancer's ``sin``/``cos`` and a wound
  roll's ``1/J(R)``, so the truncation error ``h^2 f''' / 6`` of a relative step
  ``h = 1e-6`` is below 1e-12 relative; rounding gives about ``eps |f| / h``, 1e-10
  relative to the largest term of a rate. docs/linear-models.md gives the measured
  difference between steps ``h`` and ``10 h``.

The model is linearised in adhesion (no roller slipping, none held by stiction), with
every roller's Coulomb friction acting against its running direction (its derivative is
zero while it runs), and with the states that do not feed back left out: the web
paid out and taken up, sliding distance and friction energy, the angular speed of a
speed-prescribed roller (its speed is the input), and a wound roll's radius, which is
frozen at its value in the line (it changes by one web thickness a turn: a parameter
on the time scale of a tension loop).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..compile import CompiledLine, compile_line
from ..errors import WeblineError
from ..kernel import layout as K
from ..line import Line
from ..scenario import Scenario

#: Relative step of the central differences (module docstring).
RELATIVE_STEP = 1e-6

#: States left out of the linear model (they do not feed back): quantity names of compile_line.
_OPEN_LOOP_QUANTITIES = ("radius", "web paid out", "web taken up", "sliding distance", "friction energy")

_SPEED_CONTROLS = (K.CTRL_IDEAL, K.CTRL_SPEED_PI, K.CTRL_DANCER_TRIM)


class LinearModelError(WeblineError, ValueError):
    """The line cannot be linearised as asked (no steady state, a bad input name, ...)."""


@dataclass(frozen=True)
class OperatingPoint:
    """A steady state of the line at constant line speed.

    Attributes
    ----------
    speed : float
        Line speed [m/s].
    state : numpy.ndarray
        The engine's full state vector there (SI).
    state_names : list of str
        Name of each entry of ``state``.
    kept : numpy.ndarray
        Indices of the states that the linear model keeps.
    residual : float
        Largest |dx/dt| of the kept states at ``state``, each divided by its scale
        (the state's magnitude, at least 1) [1/s].
    """

    speed: float
    state: np.ndarray
    state_names: list[str]
    kept: np.ndarray
    residual: float

    def value(self, name: str) -> float:
        """The state called ``name`` (e.g. ``"span 8 tension"``)."""
        return float(self.state[self.state_names.index(name)])


class _Plant:
    """The compiled line held at constant line speed, with its inputs as perturbations of
    the kernel's parameter arrays and its outputs read from the kernel's outputs."""

    def __init__(self, compiled: CompiledLine, speed: float):
        self.compiled = compiled
        self.speed = speed
        ri = compiled.ri
        n_r = ri.shape[0]
        self.gp = compiled.gp.copy()
        self.gp[K.GP_ROUNDING] = 0.0
        self.knot_t = np.array([0.0, 1.0])
        self.knot_v = np.array([speed, speed])
        # one applied-torque row per roller (level 0): the disturbance-torque inputs
        extra_di = np.zeros((n_r, K.N_DI), dtype=np.int64)
        extra_di[:, K.DI_ROLLER] = np.arange(n_r)
        extra_di[:, K.DI_KIND] = K.LOAD_TORQUE
        extra_df = np.zeros((n_r, K.N_DF))
        extra_df[:, K.DF_START] = -1.0
        extra_df[:, K.DF_END] = 1e300
        self.torque_row0 = compiled.di.shape[0]
        self.di = np.vstack([compiled.di, extra_di])
        self.df = np.vstack([compiled.df, extra_df])
        names = [f"{owner} {quantity}" for owner, quantity in compiled.state_names]
        self.state_names = names
        ideal_omegas = {int(ri[i, K.RI_OMEGA]) for i in range(n_r) if ri[i, K.RI_CONTROL] == K.CTRL_IDEAL}
        self.kept = np.array([j for j, (_, quantity) in enumerate(compiled.state_names)
                              if quantity not in _OPEN_LOOP_QUANTITIES and j not in ideal_omegas], dtype=np.int64)
        self.inputs = self._inputs()
        self.outputs = self._outputs()

    # -- inputs and outputs -----------------------------------------------------------------
    def _inputs(self) -> list[tuple[str, str, int]]:
        """(name, kind, roller) of every input."""
        compiled, ri, rp = self.compiled, self.compiled.ri, self.compiled.rp
        inputs = []
        for i, name in enumerate(compiled.roller_names):
            control = ri[i, K.RI_CONTROL]
            if control in _SPEED_CONTROLS:
                inputs.append((f"speed command {name}", "speed", i))
            if control == K.CTRL_TORQUE:
                inputs.append((f"tension command {name}", "tension", i))
            if control == K.CTRL_SHAFT_TORQUE:
                inputs.append((f"torque command {name}", "shaft torque", i))
            if control not in (K.CTRL_NONE, K.CTRL_IDEAL) and rp[i, K.RP_TORQUE_PER_AMP] > 0.0:
                inputs.append((f"current command {name}", "current", i))
            if control != K.CTRL_IDEAL:  # a speed-prescribed roller's speed does not feel a torque
                inputs.append((f"disturbance torque {name}", "torque", i))
        return inputs

    def _outputs(self) -> list[tuple[str, str, int]]:
        compiled, ri, rp = self.compiled, self.compiled.ri, self.compiled.rp
        outputs = [(f"tension {name}", "tension", k) for k, name in enumerate(compiled.span_names)]
        outputs += [(f"speed {name}", "speed", i) for i, name in enumerate(compiled.roller_names)]
        outputs += [(f"current {name}", "current", i) for i, name in enumerate(compiled.roller_names)
                    if ri[i, K.RI_CONTROL] not in (K.CTRL_NONE, K.CTRL_IDEAL) and rp[i, K.RP_TORQUE_PER_AMP] > 0.0]
        outputs += [(f"dancer angle {name}", "angle", i) for i, name in enumerate(compiled.roller_names)
                    if ri[i, K.RI_KIND] == K.KIND_DANCER]
        return outputs

    def _parameters(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """rp and df with the input deviations ``u`` applied."""
        rp, df = self.compiled.rp.copy(), self.df.copy()
        for value, (_, kind, i) in zip(u, self.inputs):
            if kind == "speed":  # reference = speed_ratio * v_line: a speed command deviation is ratio * v
                rp[i, K.RP_SPEED_RATIO] += value / self.speed
            elif kind == "tension":
                rp[i, K.RP_HOLD_TENSION] += value
            elif kind == "shaft torque":
                rp[i, K.RP_SHAFT_TORQUE] += value
            elif kind == "current":
                if self.compiled.ri[i, K.RI_CONTROL] == K.CTRL_CURRENT:  # the drive's own current command
                    rp[i, K.RP_HOLD_TENSION] += value
                else:  # a current added to the controller's command: torque K_m u / GR at the shaft
                    df[self.torque_row0 + i, K.DF_TORQUE] += rp[i, K.RP_TORQUE_PER_AMP] * value
            else:
                df[self.torque_row0 + i, K.DF_TORQUE] += value
        return rp, df

    def evaluate(self, y: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(dy/dt of the full state, outputs) at state ``y`` with input deviations ``u``."""
        from ..kernel.rhs import line_rhs  # numba: imported when a line is linearised

        compiled = self.compiled
        ri, si = compiled.ri, compiled.si
        n_r, n_s = ri.shape[0], si.shape[0]
        rp, df = self._parameters(u)
        stuck = np.zeros(n_r, dtype=np.int64)
        slip_mode = np.zeros(n_r, dtype=np.int64)
        # Coulomb friction against the running direction (the engine's mode while a roller turns)
        direction = np.where(ri[:, K.RI_HAS_COULOMB] != 0, np.sign(self.running_speeds(y)), 0.0)
        ro = np.zeros((n_r, K.N_RO))
        so = np.zeros((n_s, K.N_SO))
        dy = np.empty(y.shape[0])
        line_rhs(0.0, y, dy, ri, rp, si, compiled.sp, self.gp, self.knot_t, self.knot_v, self.di, df,
                 stuck, direction, slip_mode, ro, so)
        out = np.empty(len(self.outputs))
        for n, (_, kind, index) in enumerate(self.outputs):
            if kind == "tension":
                out[n] = y[si[index, K.SI_TENSION]]
            elif kind == "speed":
                out[n] = ro[index, K.RO_SPEED]
            elif kind == "current":
                out[n] = ro[index, K.RO_CURRENT]
            else:
                out[n] = y[ri[index, K.RI_GAMMA]]
        return dy, out

    def running_speeds(self, y: np.ndarray) -> np.ndarray:
        """Each roller's angular speed, for the sign of its Coulomb friction (that of the
        line speed for a speed-prescribed roller)."""
        omegas = y[self.compiled.ri[:, K.RI_OMEGA]].copy()
        ideal = self.compiled.ri[:, K.RI_CONTROL] == K.CTRL_IDEAL
        omegas[ideal] = self.compiled.rp[ideal, K.RP_SPEED_RATIO] * self.speed
        return omegas


def _steps(values: np.ndarray) -> np.ndarray:
    return RELATIVE_STEP * np.maximum(np.abs(values), 1.0)


def _central_jacobian(function, z: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """d function / dz by central differences with steps ``scale * _steps(z)``."""
    steps = scale * _steps(z)
    columns = []
    for j in range(z.shape[0]):
        plus, minus = z.copy(), z.copy()
        plus[j] += steps[j]
        minus[j] -= steps[j]
        columns.append((function(plus) - function(minus)) / (2.0 * steps[j]))
    return np.column_stack(columns)


def _plant(line: Line, scenario: Scenario, at: float | None) -> _Plant:
    speed = scenario.profile.top_speed if at is None else float(at)
    if not math.isfinite(speed) or speed == 0.0:
        raise LinearModelError(
            f"at: the line speed must be a finite number other than 0 m/s (got {speed!r}): at rest every "
            "Coulomb bearing holds its roller by stiction, which has no linearisation; give a running speed")
    compiled = compile_line(line, scenario)
    return _Plant(compiled, speed)


def _solve_steady(plant: _Plant) -> OperatingPoint:
    """Newton's method on the kept states' rates, from every roller at the line speed and
    every span at the initial tension (:func:`webline.stability.operating_state`)."""
    from ..stability import operating_state

    y = operating_state(plant.compiled, plant.speed)
    kept = plant.kept
    no_input = np.zeros(len(plant.inputs))

    def rates(x: np.ndarray) -> np.ndarray:
        full = y.copy()
        full[kept] = x
        return plant.evaluate(full, no_input)[0][kept]

    x = y[kept].copy()
    for _ in range(50):
        jac = _central_jacobian(rates, x)
        f = rates(x)
        step, *_ = np.linalg.lstsq(jac, -f, rcond=None)
        x = x + step
        if np.max(np.abs(step) / np.maximum(np.abs(x), 1.0)) < 1e-13:
            break
    y[kept] = x
    residual = float(np.max(np.abs(rates(x)) / np.maximum(np.abs(x), 1.0))) if kept.size else 0.0
    scale = float(np.max(np.abs(_central_jacobian(rates, x)))) if kept.size else 1.0
    # converged when the remaining rates are rounding-sized against the fastest coupling
    if not np.all(np.isfinite(x)) or residual > 1e-8 * max(scale, 1.0):
        raise LinearModelError(
            f"no steady state found at {plant.speed:.6g} m/s (largest remaining rate {residual:.3g} relative): "
            "the line may have no equilibrium at this speed (a drive at its current limit, a dancer against "
            "its stop, speed loops that fight each other)")
    return OperatingPoint(plant.speed, y, plant.state_names, kept, residual)


def operating_point(line: Line, scenario: Scenario, at: float | None = None) -> OperatingPoint:
    """The steady state of ``line`` run as ``scenario`` at constant line speed ``at``
    [m/s] (default: the profile's top speed), in adhesion."""
    return _solve_steady(_plant(line, scenario, at))


def _linear_matrices(plant: _Plant, point: OperatingPoint, step_scale: float = 1.0):
    kept = plant.kept
    n_x, n_u = kept.size, len(plant.inputs)

    def rates_and_outputs(z: np.ndarray) -> np.ndarray:
        full = point.state.copy()
        full[kept] = z[:n_x]
        dy, out = plant.evaluate(full, z[n_x:])
        return np.concatenate([dy[kept], out])

    z0 = np.concatenate([point.state[kept], np.zeros(n_u)])
    jac = _central_jacobian(rates_and_outputs, z0, step_scale)
    return jac[:n_x, :n_x], jac[:n_x, n_x:], jac[n_x:, :n_x], jac[n_x:, n_x:]


def linearize(line: Line, scenario: Scenario, at: float | None = None, *, step_scale: float = 1.0):
    """The line's small-signal model about its steady state at line speed ``at``.

    Parameters
    ----------
    line, scenario : Line, Scenario
        The scenario gives the controllers, the boundary tensions, the slip settings
        and the loads acting at t = 0; its profile only the default speed.
    at : float, optional
        Line speed [m/s] (default: the profile's top speed); not 0 (stiction at rest).
    step_scale : float
        Multiplies the central differences' relative step (1e-6); a second call with
        another value estimates the Jacobian's error (docs/linear-models.md).

    Returns
    -------
    control.StateSpace
        ``dx/dt = A x + B u``, ``y = C x + D u`` in deviations from the operating point,
        SI throughout. States are named ``"<element> <quantity>"`` (``"span 8 tension"``,
        ``"idler 9 angular speed"``); inputs ``"speed command <roller>"`` [m/s] for
        speed-controlled rollers, ``"current command <roller>"`` [A] for motor drives
        (added to the controller's command), ``"tension command"`` / ``"torque command"``
        for open-loop torque drives, and ``"disturbance torque <roller>"`` [N m] for
        every roller; outputs ``"tension <span>"`` [N], ``"speed <roller>"`` (surface,
        [m/s]), ``"current <roller>"`` [A] and ``"dancer angle <dancer>"`` [rad].

    Raises
    ------
    LinearModelError
        For a speed of 0 or when no steady state exists at that speed.
    """
    try:
        import control  # python-control: the optional extra webline[tools]
    except ImportError:
        raise LinearModelError("linearize needs python-control: pip install 'webline[tools]'") from None

    plant = _plant(line, scenario, at)
    point = _solve_steady(plant)
    a, b, c, d = _linear_matrices(plant, point, step_scale)
    return control.ss(
        a, b, c, d,
        states=[plant.state_names[j] for j in plant.kept],
        inputs=[name for name, _, _ in plant.inputs],
        outputs=[name for name, _, _ in plant.outputs],
        name=f"{line.name or 'line'} at {plant.speed:.6g} m per s".replace(".", "_"),  # python-control: no '.' in names
    )
