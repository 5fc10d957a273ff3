"""Line-speed profile: piecewise linear with parabolic (constant-jerk) corners.

The formula in plain Python, without numba: :class:`webline.SpeedProfile` evaluates it
directly (reading a file or checking a line then loads no compiler), and
:mod:`webline.kernel.profile` compiles this same function for the engine.
"""

from __future__ import annotations


def profile_speed_accel(t, knot_t, knot_v, rounding):
    """Speed and acceleration of a rounded piecewise-linear profile at time ``t``.

    Before the first knot and after the last the speed is constant. Each corner at
    knot ``i`` is replaced over ``[t_i - tau/2, t_i + tau/2]`` by the parabola whose
    acceleration goes linearly from the slope before to the slope after (constant
    jerk ``(s_after - s_before) / tau``): the "industrial ramp". The parabola meets
    both straight lines with equal value and slope, so speed and acceleration are
    continuous.

    Returns
    -------
    (float, float)
        Speed [m/s] and acceleration [m/s^2].
    """
    n = knot_t.shape[0]
    half = 0.5 * rounding
    for i in range(n):
        if rounding > 0.0 and abs(t - knot_t[i]) < half:
            s_before = 0.0
            if i > 0:
                s_before = (knot_v[i] - knot_v[i - 1]) / (knot_t[i] - knot_t[i - 1])
            s_after = 0.0
            if i < n - 1:
                s_after = (knot_v[i + 1] - knot_v[i]) / (knot_t[i + 1] - knot_t[i])
            x = t - knot_t[i]
            y = x + half
            jerk = (s_after - s_before) / rounding
            return knot_v[i] + s_before * x + 0.5 * jerk * y * y, s_before + jerk * y
    if t <= knot_t[0]:
        return knot_v[0], 0.0
    if t >= knot_t[n - 1]:
        return knot_v[n - 1], 0.0
    for i in range(n - 1):
        if t < knot_t[i + 1]:
            slope = (knot_v[i + 1] - knot_v[i]) / (knot_t[i + 1] - knot_t[i])
            return knot_v[i] + slope * (t - knot_t[i]), slope
    return knot_v[n - 1], 0.0
