"""The largest stable fixed step for RK4, estimated from the line's stiffness.

The equations are linearised (finite-difference Jacobian of the compiled
right-hand side) at rest and at the profile's extreme speeds (the fastest forward
and, for a profile that runs backwards, the fastest reverse one) with every span at
the initial tension. The largest step ``h`` for which every
eigenvalue ``lambda`` of a decaying or oscillating mode keeps ``h lambda`` inside
RK4's stability region ``|1 + z + z^2/2 + z^3/6 + z^4/24| <= 1`` is the estimate.
Physically unstable modes (Re lambda > 0, such as an over-centre dancer) are not
step-size limits and are left out. The stiffest mode is normally an idler rocking
on its two spans, ``omega_n^2 = R^2 (EA/L_{n-1} + EA/L_n) / J`` (physics-notes 7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .compile import CompiledLine
from .kernel import layout as K
from .kernel.rhs import line_rhs

#: Fraction of the stability limit used as the default step: leaves room for the
#: changes of stiffness along a run (span lengths, roll radius, slip modes).
DEFAULT_STEP_FRACTION = 0.5


def rk4_amplification(z: np.ndarray) -> np.ndarray:
    """|R(z)| of classical RK4."""
    return np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)


def operating_state(compiled: CompiledLine, speed: float) -> np.ndarray:
    """State with every roller at surface speed ``speed`` and spans at the initial tension;
    the web on a regularized roller's arc moves with it (no slip)."""
    y = compiled.y0.copy()
    for i, roller in enumerate(compiled.line.rollers):
        surface_speed = compiled.rp[i, K.RP_SPEED_RATIO] * speed
        y[compiled.ri[i, K.RI_OMEGA]] = surface_speed / roller.radius
        if compiled.ri[i, K.RI_WEB_SPEED] >= 0:
            y[compiled.ri[i, K.RI_WEB_SPEED]] = surface_speed
    return y


def jacobian(compiled: CompiledLine, y: np.ndarray, t: float = 0.0) -> np.ndarray:
    """Central finite-difference Jacobian of the line's right-hand side at (t, y)."""
    n = y.shape[0]
    n_r, n_s = compiled.ri.shape[0], compiled.si.shape[0]
    stuck = np.zeros(n_r, dtype=np.int64)
    slip_mode = np.zeros(n_r, dtype=np.int64)  # the adhesion dynamics set the step limit
    direction = np.sign(y[compiled.ri[:, K.RI_OMEGA]]).astype(np.float64)
    ro = np.zeros((n_r, K.N_RO))
    so = np.zeros((n_s, K.N_SO))
    f_plus, f_minus = np.empty(n), np.empty(n)
    jac = np.empty((n, n))
    args = compiled.kernel_args()
    for j in range(n):
        step = 1e-6 * max(1.0, abs(y[j]))
        y_plus, y_minus = y.copy(), y.copy()
        y_plus[j] += step
        y_minus[j] -= step
        line_rhs(t, y_plus, f_plus, *args, stuck, direction, slip_mode, ro, so)
        line_rhs(t, y_minus, f_minus, *args, stuck, direction, slip_mode, ro, so)
        jac[:, j] = (f_plus - f_minus) / (2 * step)
    return jac


def _largest_stable_step(eigenvalues: np.ndarray) -> float:
    relevant = eigenvalues[(eigenvalues.real <= 1e-9 * np.abs(eigenvalues)) & (np.abs(eigenvalues) > 0)]
    if relevant.size == 0:
        return math.inf
    low, high = 0.0, 10.0 / float(np.abs(relevant).max())
    for _ in range(60):
        mid = 0.5 * (low + high)
        if np.all(rk4_amplification(mid * relevant) <= 1.0 + 1e-12):
            low = mid
        else:
            high = mid
    return low


@dataclass(frozen=True)
class StabilityEstimate:
    """Result of :func:`estimate_stable_step`.

    Attributes
    ----------
    max_dt : float
        Largest stable RK4 step [s].
    default_dt : float
        Suggested step: a round number at most ``DEFAULT_STEP_FRACTION * max_dt`` [s].
    fastest_mode : float
        Largest eigenvalue magnitude [rad/s].
    """

    max_dt: float
    default_dt: float
    fastest_mode: float


def _round_down(value: float) -> float:
    exponent = math.floor(math.log10(value))
    for mantissa in (5.0, 2.0, 1.0):
        candidate = mantissa * 10.0**exponent
        if candidate <= value:
            return candidate
    return 10.0**exponent


def estimate_stable_step(compiled: CompiledLine) -> StabilityEstimate:
    """Estimate the largest stable RK4 step from the line's linearised dynamics."""
    limits, fastest = [], 0.0
    # at rest and at the extreme speeds of either sign: the transport terms damp in the
    # direction of travel (physics-notes 9), so a line running backwards is linearised there
    speeds = compiled.scenario.profile.knot_speeds
    for speed in sorted({0.0, float(speeds.max()), float(speeds.min())}):
        eigenvalues = np.linalg.eigvals(jacobian(compiled, operating_state(compiled, speed)))
        limits.append(_largest_stable_step(eigenvalues))
        fastest = max(fastest, float(np.abs(eigenvalues).max()))
    max_dt = min(limits)
    if not math.isfinite(max_dt):
        max_dt = compiled.scenario.duration
    default = min(_round_down(DEFAULT_STEP_FRACTION * max_dt), compiled.scenario.duration)
    return StabilityEstimate(max_dt=max_dt, default_dt=default, fastest_mode=fastest)
