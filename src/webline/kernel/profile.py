"""Line-speed profile: piecewise linear with parabolic (constant-jerk) corners, compiled.

The formula is :func:`webline.kernel.profile_shape.profile_speed_accel` (plain Python);
this is the engine's numba-compiled version of that one function.
"""

from __future__ import annotations

from .jit import numba

from . import profile_shape

profile_speed_accel = numba.njit(cache=True, error_model="numpy", inline="always")(profile_shape.profile_speed_accel)
