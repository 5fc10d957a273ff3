"""A dancer's arm: paper {8}, each tension's moment arm equal to dL/dgamma (physics-notes 2)."""

from __future__ import annotations

from ..jit import numba


@numba.njit(cache=True, error_model="numpy")
def arm_acceleration(gamma, gamma_rate, t_in, t_out, sin_gamma, cos_gamma,
                     damping, spring, loading, arm_in, arm_out, gravity, arm_inertia):
    """d^2 gamma / dt^2 of the arm: pivot damping, spring, loading torque, the two spans'
    pull through their moment arms ``arm cos(gamma)`` and the weight's ``sin(gamma)``."""
    arm_torque = (
        -damping * gamma_rate
        - spring * gamma
        + loading
        - (t_in * arm_in + t_out * arm_out) * cos_gamma
        + gravity * sin_gamma
    )
    return arm_torque / arm_inertia
