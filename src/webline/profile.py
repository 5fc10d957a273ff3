"""The line-speed profile a master roller follows: ramps, holds and stops."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .errors import LineDefinitionError
from .kernel.profile_shape import profile_speed_accel  # the engine's formula in plain Python: no numba to load


@dataclass(frozen=True)
class SpeedProfile:
    """Piecewise-linear line speed with rounded (jerk-limited) corners.

    Parameters
    ----------
    points : sequence of (time [s], speed [m/s])
        Corner points of the underlying linear profile, times strictly increasing.
        Speed is held at the first value before the first point and at the last
        value after the last point. A negative speed runs the line backwards (the
        kernel upwinds its strain transport, physics-notes 9); a profile may pass
        through zero to reverse it.
    rounding : float
        Duration tau [s] of each rounded corner, centred on its point; the
        acceleration changes linearly over tau (constant jerk). 0 gives sharp corners.

    Examples
    --------
    The industrial ramp 0 to 400 FPM in 20 s, hold 80 s, stop in 18 s:

    >>> fpm = 0.00508
    >>> SpeedProfile([(1, 0), (21, 400 * fpm), (101, 400 * fpm), (119, 0)], rounding=2.0)
    ... # doctest: +ELLIPSIS
    SpeedProfile(...)
    """

    points: Sequence[tuple[float, float]]
    rounding: float = 0.0

    def __post_init__(self) -> None:
        points = tuple((float(t), float(v)) for t, v in self.points)
        object.__setattr__(self, "points", points)
        if not points:
            raise LineDefinitionError("profile", "points", "needs at least one (time, speed) point")
        if not (math.isfinite(self.rounding) and self.rounding >= 0):
            raise LineDefinitionError("profile", "rounding", "must be a duration >= 0 s", self.rounding)
        for i, (t, v) in enumerate(points):
            if not (math.isfinite(t) and math.isfinite(v)):
                raise LineDefinitionError("profile", f"points[{i}]", "must be finite", (t, v))
            if i and t <= points[i - 1][0]:
                raise LineDefinitionError(
                    "profile", f"points[{i}]", "times must increase strictly", t
                )
        for i in range(len(points) - 1):
            duration = points[i + 1][0] - points[i][0]
            if self.rounding > duration:
                raise LineDefinitionError(
                    "profile", "rounding",
                    f"must not exceed the shortest segment ({duration} s between points {i} and {i + 1}),"
                    " or neighbouring corners overlap", self.rounding,
                )
        if len(points) > 1 and points[1][1] != points[0][1] and points[0][0] < 0.5 * self.rounding:
            raise LineDefinitionError(
                "profile", "points[0]",
                f"the first ramp's rounded corner would start before t = 0; start with a hold, "
                f"e.g. a first point at t >= {0.5 * self.rounding} s", points[0][0],
            )

    @property
    def knot_times(self) -> np.ndarray:
        """Corner times [s]."""
        return np.array([p[0] for p in self.points], dtype=np.float64)

    @property
    def knot_speeds(self) -> np.ndarray:
        """Corner speeds [m/s]."""
        return np.array([p[1] for p in self.points], dtype=np.float64)

    @property
    def top_speed(self) -> float:
        """Largest speed magnitude of the profile [m/s]."""
        return max(abs(v) for _, v in self.points)

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """Speed [m/s] at time(s) ``t``."""
        return self.speed_and_acceleration(t)[0]

    def speed_and_acceleration(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Speed [m/s] and acceleration [m/s^2] at time(s) ``t``."""
        times = np.atleast_1d(np.asarray(t, dtype=np.float64))
        kt, kv = self.knot_times, self.knot_speeds
        out = np.array([profile_speed_accel(x, kt, kv, float(self.rounding)) for x in times])
        return out[:, 0], out[:, 1]

    @property
    def max_acceleration(self) -> float:
        """Largest acceleration magnitude [m/s^2] (the straight ramps' slopes)."""
        pts = self.points
        return max(
            (abs((pts[i + 1][1] - pts[i][1]) / (pts[i + 1][0] - pts[i][0])) for i in range(len(pts) - 1)),
            default=0.0,
        )

    @classmethod
    def ramp_hold_stop(
        cls, top_speed: float, ramp_time: float, hold_time: float, stop_time: float | None = None,
        rounding: float = 0.0, start: float | None = None,
    ) -> "SpeedProfile":
        """The start-up ramp, a hold at ``top_speed`` and a ramp down to rest.

        ``start`` (default ``rounding / 2``) is when the ramp's straight part would
        begin, so that the rounded corner starts exactly at rest.
        """
        start = 0.5 * rounding if start is None else start
        stop_time = ramp_time if stop_time is None else stop_time
        t1 = start + ramp_time
        t2 = t1 + hold_time
        t3 = t2 + stop_time
        return cls([(start, 0.0), (t1, top_speed), (t2, top_speed), (t3, 0.0)], rounding=rounding)
