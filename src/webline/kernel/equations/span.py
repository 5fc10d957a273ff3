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


# --- slack spans and the Kelvin-Voigt web (physics-notes 10; docs/models.md "Slack spans
# and the Kelvin-Voigt web") -------------------------------------------------------------
# A span's state is its virtual tension z = EA e, e the strain of the unstretched web it
# holds, L (1 - e) = L + S: z < 0 is a slack span, which carries no tension and holds the
# slack length S = -z L / EA. The flux form of the span equation is the same on both sides
# of zero (its inventory identity d/dt [L (1 - e)] = q_in - q_out needs no sign of e), so
# one state and one equation cover taut and slack web; only what the web carries (its
# tension, and the strain it takes over a roller into the next span) is clamped at zero.

@numba.njit(cache=True, error_model="numpy")
def span_tension(virtual_tension):
    """Tension a span carries, ``max(z, 0)``: a slack web pulls nothing (physics-notes 10)."""
    return 0.0 if virtual_tension < 0.0 else virtual_tension  # z >= 0 (and NaN) pass unchanged


@numba.njit(cache=True, error_model="numpy")
def slack_length(virtual_tension, inverse_ea, length):
    """Slack length ``S = max(-z, 0) L / EA`` [m]: the unstretched web a span holds beyond
    its free length, ``L (1 - z / EA) - L`` (physics-notes 7, 10)."""
    return -virtual_tension * inverse_ea * length if virtual_tension < 0.0 else 0.0


@numba.njit(cache=True, error_model="numpy")
def kelvin_voigt_tension(elastic, elastic_rate, retardation):
    """Tension of a Kelvin-Voigt span, ``t = EA (e + d_r de/dt) = z + d_r dz/dt``
    (physics-notes 10), clamped at zero: a slack span (z <= 0) carries nothing, and a
    taut one whose damper would push (t < 0) goes slack in tension, not in compression."""
    if elastic < 0.0:
        return 0.0
    tension = elastic + retardation * elastic_rate
    return 0.0 if tension < 0.0 else tension
