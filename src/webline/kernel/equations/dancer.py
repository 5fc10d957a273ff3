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


# --- the linear dancer (kinds/linear_dancer.py) -------------------------------------

@numba.njit(cache=True, error_model="numpy")
def carriage_lengthening(length, length_rate, guide, position, speed):
    """A linear dancer's carriage lengthens its span by ``guide x``, at the rate
    ``guide dx/dt`` (``guide`` = dL/dx, the guide's projection on the span)."""
    return length + guide * position, length_rate + guide * speed


@numba.njit(cache=True, error_model="numpy")
def carriage_acceleration(position, speed, t_in, t_out, actuator, damping, spring, guide_in, guide_out, gravity,
                          mass):
    """d^2 x / dt^2 of a linear dancer's carriage: the actuator's force, the two spans'
    pull ``t dL/dx`` (energy-consistent, physics-notes 2), damping, spring and the
    weight along the guide (docs/models.md, "Linear dancer")."""
    force = actuator - (t_in * guide_in + t_out * guide_out) - damping * speed - spring * position + gravity
    return force / mass
