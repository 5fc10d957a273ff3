"""A roller's equations: shaft torque from the web, inertia of a wound roll, its radius.

Paper {3}, {4}, {6}, {7} (each divided by R), physics-notes 2 (wound rolls).
"""

from __future__ import annotations

from ..jit import numba


@numba.njit(cache=True, error_model="numpy")
def shaft_torque(radius, surface_force, viscous, omega):
    """Torque on the shaft from the force at the roller surface (``t_out - t_in`` while
    the web adheres, and for a massless web on a slipping arc, physics-notes 4; a slip
    model's friction force otherwise) and the viscous drag ``b omega``."""
    return radius * surface_force - viscous * omega


@numba.njit(cache=True, error_model="numpy")
def wound_inertia(radius, wound_coef, constant_inertia, core_radius):
    """J(R) = J_const + (pi/2) rho w (R^4 - R_core^4) (physics-notes 2; ``wound_coef`` =
    (pi/2) rho w, 0 for a roller that winds nothing)."""
    r2 = radius * radius
    c2 = core_radius * core_radius
    return constant_inertia + wound_coef * (r2 * r2 - c2 * c2)


@numba.njit(cache=True, error_model="numpy")
def inverse_inertia(radius, wound_coef, constant_inverse, constant_inertia, core_radius):
    """1 / J(R) (:func:`wound_inertia`); for a roller that winds nothing, its precomputed
    reciprocal ``constant_inverse``."""
    if wound_coef == 0.0:
        return constant_inverse
    return 1.0 / wound_inertia(radius, wound_coef, constant_inertia, core_radius)


@numba.njit(cache=True, error_model="numpy")
def radius_rate(sense, rate_coef, omega):
    """One web thickness per turn: dR/dt = -/+ h omega / (2 pi) (physics-notes 2);
    ``sense`` -1 unwinding, +1 winding."""
    return sense * rate_coef * omega


@numba.njit(cache=True, error_model="numpy")
def angular_acceleration(torque, inverse_inertia):
    """Newton for the roll: d omega/dt = torque / J."""
    return torque * inverse_inertia


@numba.njit(cache=True, error_model="numpy")
def set_speed_acceleration(speed_ratio, line_acceleration, radius):
    """d omega/dt of a speed-set (ideal) roller: its surface follows the line's profile."""
    return speed_ratio * line_acceleration / radius
