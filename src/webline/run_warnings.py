"""Warnings about what a finished run did that its inputs may not have meant.

A torque disturbance (:class:`~webline.TorqueDisturbance`) is an *applied* torque: it
acts on a stopped roller as on a turning one, so a braking disturbance larger than
what the web and the bearing can resist stops the roller and then drives it
backwards. That is physics for a motor, but a run where it happens is usually a
brake modelled the wrong way (a brake only holds: :class:`~webline.FrictionBrake`),
and nothing else in the results says so. :func:`reversal_warnings` finds it.
"""

from __future__ import annotations

import numpy as np

from .kernel import layout as K
from .kernel.load_window import in_window, window_level
from .units import FPM


def applied_torque(compiled, roller: int, time: np.ndarray) -> np.ndarray:
    """The torque the scenario's disturbances apply to roller ``roller`` at ``time`` [N m]
    (the kernel's rule: each window adds ``torque + rate (t - start)`` on ``[start, end)``).

    Parameters
    ----------
    compiled : CompiledLine
        The run's compiled line and scenario (its disturbance tables).
    roller : int
        Roller index.
    time : ndarray
        Times [s].
    """
    total = np.zeros_like(time, dtype=float)
    for d in range(compiled.di.shape[0]):
        if compiled.di[d, K.DI_ROLLER] != roller or compiled.di[d, K.DI_KIND] != K.LOAD_TORQUE:
            continue
        torque, start, end, rate = (compiled.df[d, c] for c in (K.DF_TORQUE, K.DF_START, K.DF_END, K.DF_RATE))
        total += np.where(in_window(time, start, end), window_level(time, start, torque, rate), 0.0)
    return total


def reversal_warnings(result) -> list[str]:
    """One message per roller that a disturbance drove backwards.

    A roller is driven backwards when, at a saved sample, it turns against the line's
    direction of travel (surface speed of the opposite sign to the line speed
    ``v_line(t)``) while the disturbances on it push it that way. Samples where the
    line stands still have no direction and are not judged.

    Parameters
    ----------
    result : Result
        A finished (or failed) run.

    Returns
    -------
    list of str
    """
    compiled = result.compiled
    time = result.time
    if time.size == 0 or not np.any(compiled.di[:, K.DI_KIND] == K.LOAD_TORQUE):
        return []
    line_speed = np.asarray(compiled.scenario.profile(time), dtype=float).reshape(time.shape)
    direction = np.sign(line_speed)
    messages = []
    for i, name in enumerate(compiled.roller_names):
        if compiled.ri[i, K.RI_CONTROL] == K.CTRL_IDEAL:
            continue
        torque = applied_torque(compiled, i, time)
        speed = result.roller_outputs[:, i, K.RO_SPEED]
        backwards = (speed * direction < 0.0) & (torque * direction < 0.0)
        if not np.any(backwards):
            continue
        first = int(np.argmax(backwards))
        worst = int(np.argmax(np.where(backwards, -speed * direction, -np.inf)))
        messages.append(
            f"'{name}' was driven backwards by a torque disturbance: from t = {time[first]:.4g} s it turns against "
            f"the web (down to {speed[worst] / FPM:.4g} FPM, {speed[worst]:.3g} m/s, at t = {time[worst]:.4g} s, "
            f"applied torque {torque[worst]:.3g} N m). A disturbance is an applied torque and drives a stopped "
            "roller; a brake that only holds is a friction_brake (or a band_brake)")
    return messages
