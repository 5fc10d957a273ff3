"""Friction on a roller's shaft and surface that is not the web's: the bearing's
Coulomb / Stribeck torque and the band brake (physics-notes 5 and 6).

Both oppose rotation while the roller turns and hold it, up to their breakaway
torque, while it is stopped (the stiction logic of integrate.py): neither can ever
drive a roller.
"""

from __future__ import annotations

import math

import numba

from .layout import (
    RI_BAND_BRAKE, RP_BRAKE_CAPSTAN, RP_BRAKE_END, RP_BRAKE_START, RP_BRAKE_WEIGHT,
    RP_COULOMB, RP_RADIUS, RP_STATIC, RP_STRIBECK_SPEED,
)


@numba.njit(cache=True, error_model="numpy", inline="always")
def band_brake_drag(i, t, sense, ri, rp):
    """Drag force of the cloth at the roller surface [N] for rotation (or a driving
    torque) of sign ``sense``: W (e^{mu_c theta_c} - 1) forward, where the meter side
    is tight, W (1 - e^{-mu_c theta_c}) backward, where the weight is (capstan)."""
    if ri[i, RI_BAND_BRAKE] == 0 or not (rp[i, RP_BRAKE_START] <= t < rp[i, RP_BRAKE_END]):
        return 0.0
    weight = rp[i, RP_BRAKE_WEIGHT]
    capstan = rp[i, RP_BRAKE_CAPSTAN]
    if sense > 0.0:
        return weight * (capstan - 1.0)
    return weight * (1.0 - 1.0 / capstan)


@numba.njit(cache=True, error_model="numpy")
def running_friction(i, t, omega, sense, ri, rp):
    """Magnitude of the friction torque opposing a roller turning at ``omega`` in
    direction ``sense`` [N m]: Coulomb, or the Stribeck curve
    M_c + (M_s - M_c) exp(-(omega / omega_s)^2), plus the band brake's drag times R."""
    torque = rp[i, RP_COULOMB]
    stribeck = rp[i, RP_STRIBECK_SPEED]
    if stribeck > 0.0:
        x = omega / stribeck
        torque += (rp[i, RP_STATIC] - rp[i, RP_COULOMB]) * math.exp(-x * x)
    if ri[i, RI_BAND_BRAKE] != 0:
        torque += rp[i, RP_RADIUS] * band_brake_drag(i, t, sense, ri, rp)
    return torque


@numba.njit(cache=True, error_model="numpy", inline="always")
def breakaway_torque(i, t, driving_torque, ri, rp):
    """Largest driving torque a stopped roller resists [N m]: the bearing's static
    torque plus what the cloth can hold against a torque of that sign."""
    torque = rp[i, RP_STATIC]
    if ri[i, RI_BAND_BRAKE] != 0:
        sense = 1.0 if driving_torque > 0.0 else -1.0
        torque += rp[i, RP_RADIUS] * band_brake_drag(i, t, sense, ri, rp)
    return torque


@numba.njit(cache=True, error_model="numpy", inline="always")
def dry_friction_acts(i, t, ri, rp):
    """Whether roller i has dry (Coulomb-type) friction at time t: a breakaway torque in
    either sense (the bearing's M_s, a band brake inside its window with a weight).

    Stiction and the Coulomb direction are modes of dry friction only. Without it (a
    band brake before or after its window on a bearing without Coulomb friction) the
    roller is free: held at a zero breakaway torque, its stiction switching function
    |torque| - 0 sits on zero at rest and fires at every rounding of the torque, and a
    Coulomb direction would make the zero-crossing clamp stop a roller nothing brakes."""
    return breakaway_torque(i, t, 1.0, ri, rp) > 0.0 or breakaway_torque(i, t, -1.0, ri, rp) > 0.0


@numba.njit(cache=True, error_model="numpy", inline="always")
def band_brake_meter(i, t, omega, stuck, driving_torque, ri, rp):
    """Force meter reading of the band brake [N]: W e^{mu_c theta_c} while the roller
    turns forward, W e^{-mu_c theta_c} backward; on a stopped roller the weight plus
    the force with which the cloth holds it (the cloth is taken to hold first, the
    bearing's stiction the rest: a statically indeterminate split), 0 without weight."""
    if ri[i, RI_BAND_BRAKE] == 0 or not (rp[i, RP_BRAKE_START] <= t < rp[i, RP_BRAKE_END]):
        return 0.0
    weight = rp[i, RP_BRAKE_WEIGHT]
    capstan = rp[i, RP_BRAKE_CAPSTAN]
    if stuck == 0 and omega != 0.0:
        return weight * capstan if omega > 0.0 else weight / capstan
    hold = driving_torque / rp[i, RP_RADIUS]
    return weight + min(max(hold, -weight * (1.0 - 1.0 / capstan)), weight * (capstan - 1.0))
