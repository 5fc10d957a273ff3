"""A span's equations: strain, length over dancers, web flux, tension rate.

Paper {5}, {9}, {10} in the flux form of physics-notes 7: ``L de/dt = q_out - q_in +
(1 - e) dL/dt`` with ``q`` the unstretched web flux over each roller.
"""

from __future__ import annotations

from ..jit import numba


@numba.njit(cache=True, error_model="numpy")
def span_strain(tension, inverse_ea):
    """Web strain of a span, e = t / EA."""
    return tension * inverse_ea


@numba.njit(cache=True, error_model="numpy")
def dancer_lengthening(length, length_rate, arm, sin_gamma, cos_gamma, gamma_rate):
    """A dancer arm lengthens its span by ``arm sin(gamma)``, at the rate
    ``arm cos(gamma) dgamma/dt`` (paper {9}, {10}; physics-notes 2 for the cos)."""
    return length + arm * sin_gamma, length_rate + arm * cos_gamma * gamma_rate


@numba.njit(cache=True, error_model="numpy")
def upwind_flux(speed, strain_up, strain_down):
    """Unstretched web flux over an adhering roller, upwind in the direction of travel
    (physics-notes 9): ``v (1 - e_up)`` running forward, ``v (1 - e_down)`` backward."""
    return speed * (1.0 - (strain_up if speed >= 0.0 else strain_down))


@numba.njit(cache=True, error_model="numpy")
def tension_rate(ea, flux_in, flux_out, strain, length_rate, inverse_length):
    """dt/dt of a span of fixed length: ``EA (q_out - q_in + (1 - e) L') / L``
    (paper {5} in flux form, physics-notes 7), with the reciprocal length precomputed."""
    return ea * (flux_out - flux_in + (1.0 - strain) * length_rate) * inverse_length


@numba.njit(cache=True, error_model="numpy")
def tension_rate_moving(ea, flux_in, flux_out, strain, length_rate, length):
    """dt/dt of a span a dancer lengthens (paper {9}, {10}): its length changes, so it
    is divided by, not multiplied with a precomputed reciprocal."""
    return ea * (flux_out - flux_in + (1.0 - strain) * length_rate) / length
