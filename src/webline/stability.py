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

import hashlib
import math
import platform
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .compile import CompiledLine
from .errors import WeblineWarning
from .kernel import layout as K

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


def rhs_arguments(compiled: CompiledLine, y: np.ndarray, t: float = 0.0) -> tuple:
    """The arguments of :func:`webline.kernel.rhs.line_rhs` at (t, y) in adhesion, as
    :func:`jacobian` passes them (:func:`webline.simulate.simulate` compiles it for these
    types before timing the estimate)."""
    n = y.shape[0]
    n_r, n_s = compiled.ri.shape[0], compiled.si.shape[0]
    stuck = np.zeros(n_r, dtype=np.int64)
    slip_mode = np.zeros(n_r, dtype=np.int64)  # the adhesion dynamics set the step limit
    direction = np.sign(y[compiled.ri[:, K.RI_OMEGA]]).astype(np.float64)
    ro = np.zeros((n_r, K.N_RO))
    so = np.zeros((n_s, K.N_SO))
    from .kernel.parts import needed_parts

    # A line without optional elements: None, the right-hand side without their code (the
    # compile a generated kernel's save points share: webline.kernel.specialise). Else the
    # argument is left out, as every other caller leaves it: one compile of all the code.
    parts = () if needed_parts(compiled.ri, compiled.gp) is not None else (None,)
    return (t, y, np.empty(n), *compiled.kernel_args(), stuck, direction, slip_mode, ro, so, *parts)


def jacobian(compiled: CompiledLine, y: np.ndarray, t: float = 0.0) -> np.ndarray:
    """Central finite-difference Jacobian of the line's right-hand side at (t, y)."""
    from .kernel.rhs import line_rhs  # numba: imported when a line's step is estimated

    n = y.shape[0]
    _, _, _, *args = rhs_arguments(compiled, y, t)
    f_plus, f_minus = np.empty(n), np.empty(n)
    jac = np.empty((n, n))
    for j in range(n):
        step = 1e-6 * max(1.0, abs(y[j]))
        y_plus, y_minus = y.copy(), y.copy()
        y_plus[j] += step
        y_minus[j] -= step
        line_rhs(t, y_plus, f_plus, *args)
        line_rhs(t, y_minus, f_minus, *args)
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


def estimate_stable_step(compiled: CompiledLine, *, cached: bool = False) -> StabilityEstimate:
    """Estimate the largest stable RK4 step from the line's linearised dynamics.

    Parameters
    ----------
    compiled : CompiledLine
    cached : bool
        Take the estimate from the disk cache when it holds one for exactly these inputs
        (:func:`estimate_key`; ``webline check`` does, so that it need not load numba).
        Either way a computed estimate is stored there.
    """
    # at rest and at the extreme speeds of either sign: the transport terms damp in the
    # direction of travel (physics-notes 9), so a line running backwards is linearised there
    speeds = compiled.scenario.profile.knot_speeds
    states = [operating_state(compiled, speed) for speed in sorted({0.0, float(speeds.max()), float(speeds.min())})]
    key = estimate_key(compiled, states)
    if cached:
        stored = _stored_estimate(key)
        if stored is not None:
            return stored
    limits, fastest = [], 0.0
    for y in states:
        eigenvalues = np.linalg.eigvals(jacobian(compiled, y))
        limits.append(_largest_stable_step(eigenvalues))
        fastest = max(fastest, float(np.abs(eigenvalues).max()))
    max_dt = min(limits)
    if not math.isfinite(max_dt):
        max_dt = compiled.scenario.duration
    default = min(_round_down(DEFAULT_STEP_FRACTION * max_dt), compiled.scenario.duration)
    estimate = StabilityEstimate(max_dt=max_dt, default_dt=default, fastest_mode=fastest)
    _store_estimate(key, estimate)
    return estimate


# -- the estimate kept on disk (webline check without numba) -----------------------------------
# An estimate is a function of the arrays the compiled right-hand side reads at the operating
# states, of the scenario's duration (its fallback and cap), and of the code that computes it:
# the kernel's equations (kernel/, the declarations in kinds/ it imports, errors.py), this
# module, and numpy, numba and llvmlite. The key hashes all of them, so a changed input or
# edited code gives another key and the estimate is computed again: never a stale answer.

_PACKAGE = Path(__file__).resolve().parent
#: The estimate's code, hashed into every key: the kernel and what it imports of webline
#: (tests/test_stability_cache.py checks this covers every module importing the kernel loads).
_CODE = ("kernel", "kinds", "errors.py", "stability.py")


@lru_cache(maxsize=1)
def code_digest() -> str:
    """sha256 of the estimate's code (:data:`_CODE`), of the compiler's and numpy's versions
    and of the machine (numba compiles for the host's CPU)."""
    import importlib.util

    digest = hashlib.sha256()
    for entry in _CODE:
        path = _PACKAGE / entry
        for file in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            digest.update(str(file.relative_to(_PACKAGE)).encode() + b"\0" + file.read_bytes() + b"\0")
    for package in ("numba", "llvmlite"):  # their version files, read without importing them
        spec = importlib.util.find_spec(package)
        version = Path(spec.origin).parent / "_version.py" if spec and spec.origin else None
        digest.update(version.read_bytes() if version and version.is_file() else b"?")
    from . import __version__

    digest.update(f"{__version__}|{np.__version__}|{sys.version}|{platform.machine()}|{platform.node()}".encode())
    return digest.hexdigest()


def estimate_key(compiled: CompiledLine, states: list[np.ndarray]) -> str:
    """The cache key of the estimate at these operating states: the layout hash (the column
    numbers the kernel bakes in, GENERATOR_VERSION), :func:`code_digest`, and every array the
    right-hand side is called with (dtype, shape, bytes) and the duration."""
    from .kernel.cache_key import kernel_layout_hash

    digest = hashlib.sha256(f"{kernel_layout_hash()}|{code_digest()}|".encode())
    for array in (*states, *compiled.kernel_args()):
        array = np.ascontiguousarray(array)
        digest.update(f"{array.dtype.str}{array.shape}".encode() + array.tobytes())
    digest.update(float(compiled.scenario.duration).hex().encode())
    return digest.hexdigest()


def _stored_estimate(key: str) -> StabilityEstimate | None:
    from .cache import read_entry, stability_cache_dir

    entry = read_entry(stability_cache_dir(), key)
    try:
        return StabilityEstimate(**{name: float.fromhex(entry[name]) for name in _FIELDS})
    except (TypeError, KeyError, ValueError):
        return None


def _store_estimate(key: str, estimate: StabilityEstimate) -> None:
    from .cache import stability_cache_dir, write_entry

    write_entry(stability_cache_dir(), key, {name: float(getattr(estimate, name)).hex() for name in _FIELDS})


_FIELDS = ("max_dt", "default_dt", "fastest_mode")


# -- the accuracy limit of the projected slip models (Whitworth, SFDR) --------------------------

class StepAccuracyWarning(WeblineWarning):
    """A given dt is above the accuracy limit of the Whitworth or SFDR model: the run is
    stable, but its slip results depend on the step (physics-notes 8)."""


#: Largest tension change one adhering step may make at a slipping Whitworth or SFDR
#: roller that turns, as a fraction of its spans' tension (physics-notes 8: "well below
#: the tension (say below 1e-3 of it)"). The roller integrates that error into its
#: speed; measured on a braked idler in gross slip (benchmarks/convergence_projected.py,
#: docs/integrators.md): the gap to the dt -> 0 limit is about 2.6 f of the speed lost,
#: so 1e-3 puts it at 0.26 % and halving the step moves the result by 0.13 %.
ACCURACY_TENSION_FRACTION = 1e-3

#: The same while every slipping Whitworth or SFDR roller is held at rest by stiction
#: (a braked idler that has stopped under a moving web). It does not move, so nothing
#: integrates the error: only its neighbours' tensions carry one, bounded and small.
#: Measured on the EWL with idler 9 held for 118 s (benchmarks/convergence_parasitic.py,
#: docs/validation.md): spans 8 and 9 move by 1.4e-5 of their tension between 1e-2 and
#: 5e-3, and by 1.3e-4 between this fraction (ten times less work) and half of it.
HELD_TENSION_FRACTION = 1e-1


@dataclass(frozen=True)
class AccuracyEstimate:
    """Result of :func:`estimate_accuracy_step`.

    Attributes
    ----------
    max_dt : float
        Largest step whose adhering tension change at the most sensitive slipping
        roller, ``EA |s|_max dt / L``, stays within ``ACCURACY_TENSION_FRACTION`` of
        its spans' tension [s].
    held_dt : float
        The same with ``HELD_TENSION_FRACTION``: the limit while every slipping roller
        of these models is held at rest [s].
    roller : int
        Index of that roller.
    slip_speed : float
        The bound ``|s|_max`` used there [m/s]: the web speed at the top line speed
        (the slip speed of a stopped roller).
    tension : float
        The tension the change is measured against [N]: the smaller initial tension
        of the roller's two spans.
    """

    max_dt: float
    held_dt: float
    roller: int
    slip_speed: float
    tension: float


def estimate_accuracy_step(compiled: CompiledLine) -> AccuracyEstimate | None:
    """The accuracy limit of the Whitworth and SFDR models (physics-notes 8), or None
    when no roller uses them.

    One adhering step at a roller slipping at speed ``s`` moves its spans' tensions by
    about ``EA |s| dt / L`` before the projection puts them back; the error of the run
    is of that order. The bound keeps ``EA |s|_max dt / L <= f T`` at every such roller,
    with ``f = ACCURACY_TENSION_FRACTION``, ``EA / L`` the stiffer of its two spans,
    ``T`` their smaller initial tension (else the scenario's exit tension), and
    ``|s|_max`` the web speed there at the top line speed: a roller the web drags or
    brakes slips at most that fast, reached when it stops.
    """
    ri, rp, sp, si, y0 = compiled.ri, compiled.rp, compiled.sp, compiled.si, compiled.y0
    top_speed = compiled.scenario.profile.top_speed
    best: AccuracyEstimate | None = None
    for i in range(1, ri.shape[0] - 1):
        if ri[i, K.RI_SLIP_MODEL] not in (K.SLIP_WHITWORTH, K.SLIP_SFDR):
            continue
        stiffness = max(sp[i - 1, K.SP_EA] / sp[i - 1, K.SP_LENGTH], sp[i, K.SP_EA] / sp[i, K.SP_LENGTH])
        tension = min(y0[si[i - 1, K.SI_TENSION]], y0[si[i, K.SI_TENSION]])
        if tension <= 0.0:
            tension = compiled.gp[K.GP_EXIT_TENSION]
        slip_speed = abs(rp[i, K.RP_SPEED_RATIO]) * top_speed
        if tension <= 0.0 or slip_speed <= 0.0:
            continue
        dt = ACCURACY_TENSION_FRACTION * tension / (stiffness * slip_speed)
        if best is None or dt < best.max_dt:
            best = AccuracyEstimate(max_dt=dt, held_dt=dt * HELD_TENSION_FRACTION / ACCURACY_TENSION_FRACTION,
                                    roller=i, slip_speed=slip_speed, tension=float(tension))
    return best
