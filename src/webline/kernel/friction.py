"""Friction on a roller's shaft and surface that is not the web's: the bearing's
Coulomb / Stribeck torque, the friction brake and the band brake (physics-notes 5
and 6).

All three are Coulomb-type: they oppose rotation while the roller turns and hold it,
up to their breakaway torque, while it is stopped (the stiction logic of
integrate.py): none can ever drive a roller. The brakes' levels follow schedules
(rows of the load table di/df, kinds LOAD_FRICTION_BRAKE and LOAD_BAND_WEIGHT):
the right-hand side evaluates them at its time (:func:`scheduled_loads`) and writes
them to ``ro[:, RO_BRAKE_TORQUE]`` and ``ro[:, RO_BAND_WEIGHT]``, where the mode
decisions made at that time read them.
"""

from __future__ import annotations

import math

from .jit import numba

from . import load_window
from .layout import (
    DF_END, DF_RATE, DF_START, DF_TORQUE, DI_KIND, DI_ROLLER, LOAD_BAND_WEIGHT, LOAD_FRICTION_BRAKE, LOAD_TORQUE,
    RI_BAND_BRAKE, RI_FRICTION_BRAKE, RO_BAND_WEIGHT, RO_BRAKE_TORQUE,
    RP_BRAKE_CAPSTAN, RP_COULOMB, RP_RADIUS, RP_STATIC, RP_STRIBECK_SPEED,
)


in_window = numba.njit(cache=True, error_model="numpy")(load_window.in_window)
window_level = numba.njit(cache=True, error_model="numpy")(load_window.window_level)


@numba.njit(cache=True, error_model="numpy", inline="always")
def scheduled_loads(i, t, di, df):
    """Roller i's scheduled loads at time t: (applied torque [N m], friction-brake
    torque level [N m], band-brake weight [N]), each the sum of its rows that hold at t,
    a row contributing ``torque + rate (t - start)`` inside ``[start, end)``
    (:mod:`webline.kernel.load_window`)."""
    applied = 0.0
    brake_torque = 0.0
    band_weight = 0.0
    for d in range(di.shape[0]):
        if di[d, DI_ROLLER] == i and in_window(t, df[d, DF_START], df[d, DF_END]):
            level = window_level(t, df[d, DF_START], df[d, DF_TORQUE], df[d, DF_RATE])
            kind = di[d, DI_KIND]
            if kind == LOAD_TORQUE:
                applied += level
            elif kind == LOAD_FRICTION_BRAKE:
                brake_torque += level
            elif kind == LOAD_BAND_WEIGHT:  # (a linear dancer's actuator rows: kernel/actuator.py; a nip's force rows: slip.nip_forces_now)
                band_weight += level
    return applied, brake_torque, band_weight


@numba.njit(cache=True, error_model="numpy")
def band_drag(capstan, sense, weight):
    """Drag force of the cloth at the roller surface [N] for rotation (or a driving
    torque) of sign ``sense`` under hanging weight ``weight``: W (e^{mu_c theta_c} - 1)
    forward, where the meter side is tight, W (1 - e^{-mu_c theta_c}) backward, where
    the weight is (capstan; ``capstan`` = e^{mu_c theta_c})."""
    if sense > 0.0:
        return weight * (capstan - 1.0)
    return weight * (1.0 - 1.0 / capstan)


@numba.njit(cache=True, error_model="numpy", inline="always")
def band_brake_drag(i, sense, weight, rp):
    """:func:`band_drag` of roller i's band brake."""
    return band_drag(rp[i, RP_BRAKE_CAPSTAN], sense, weight)


@numba.njit(cache=True, error_model="numpy")
def bearing_friction(coulomb, static, stribeck_speed, omega):
    """Magnitude of the bearing's friction torque at ``omega`` [N m]: Coulomb, or the
    Stribeck curve M_c + (M_s - M_c) exp(-(omega / omega_s)^2) (physics-notes 5)."""
    torque = coulomb
    if stribeck_speed > 0.0:
        x = omega / stribeck_speed
        torque += (static - coulomb) * math.exp(-x * x)
    return torque


@numba.njit(cache=True, error_model="numpy")
def running_friction(i, omega, sense, brake_torque, band_weight, ri, rp):
    """Magnitude of the friction torque opposing a roller turning at ``omega`` in
    direction ``sense`` [N m]: the bearing's (:func:`bearing_friction`), plus the
    friction brake's torque level and the band brake's drag times R (levels at the
    evaluation time)."""
    torque = bearing_friction(rp[i, RP_COULOMB], rp[i, RP_STATIC], rp[i, RP_STRIBECK_SPEED], omega)
    if ri[i, RI_FRICTION_BRAKE] != 0:
        torque += brake_torque
    if ri[i, RI_BAND_BRAKE] != 0:
        torque += rp[i, RP_RADIUS] * band_drag(rp[i, RP_BRAKE_CAPSTAN], sense, band_weight)
    return torque


@numba.njit(cache=True, error_model="numpy")
def breakaway(driving_torque, static, friction_brake, brake_torque, band_brake, band_weight, radius, capstan):
    """Largest driving torque a stopped roller resists [N m]: the bearing's static
    torque, plus the friction brake's current torque (``friction_brake`` != 0), plus
    what the cloth of a band brake (``band_brake`` != 0) can hold against a torque of
    that sign."""
    torque = static
    if friction_brake != 0:
        torque += brake_torque
    if band_brake != 0:
        sense = 1.0 if driving_torque > 0.0 else -1.0
        torque += radius * band_drag(capstan, sense, band_weight)
    return torque


@numba.njit(cache=True, error_model="numpy")
def has_dry_friction(static, friction_brake, brake_torque, band_brake, band_weight, radius, capstan):
    """Whether a roller has dry (Coulomb-type) friction now: a breakaway torque in
    either sense (see :func:`dry_friction_acts`)."""
    return (breakaway(1.0, static, friction_brake, brake_torque, band_brake, band_weight, radius, capstan) > 0.0
            or breakaway(-1.0, static, friction_brake, brake_torque, band_brake, band_weight, radius, capstan) > 0.0)


@numba.njit(cache=True, error_model="numpy", inline="always")
def breakaway_from(i, driving_torque, brake_torque, band_weight, ri, rp):
    """:func:`breakaway` of roller i at the given brake levels."""
    return breakaway(driving_torque, rp[i, RP_STATIC], ri[i, RI_FRICTION_BRAKE], brake_torque,
                     ri[i, RI_BAND_BRAKE], band_weight, rp[i, RP_RADIUS], rp[i, RP_BRAKE_CAPSTAN])


@numba.njit(cache=True, error_model="numpy", inline="always")
def breakaway_torque(i, driving_torque, ri, rp, ro):
    """:func:`breakaway_from` with the brake levels of the last right-hand side
    evaluation (``ro``), i.e. at the time the torque ``driving_torque`` was computed."""
    return breakaway_from(i, driving_torque, ro[i, RO_BRAKE_TORQUE], ro[i, RO_BAND_WEIGHT], ri, rp)


@numba.njit(cache=True, error_model="numpy", inline="always")
def dry_friction_acts(i, ri, rp, ro):
    """Whether roller i has dry (Coulomb-type) friction now: a breakaway torque in
    either sense (the bearing's M_s, a friction brake's level, a band brake's weight,
    at the last right-hand side evaluation, ``ro``).

    Stiction and the Coulomb direction are modes of dry friction only. Without it (a
    brake before or after its window on a bearing without Coulomb friction) the
    roller is free: held at a zero breakaway torque, its stiction switching function
    |torque| - 0 sits on zero at rest and fires at every rounding of the torque, and a
    Coulomb direction would make the zero-crossing clamp stop a roller nothing brakes."""
    return dry_friction_from(i, ro[i, RO_BRAKE_TORQUE], ro[i, RO_BAND_WEIGHT], ri, rp)


@numba.njit(cache=True, error_model="numpy", inline="always")
def dry_friction_from(i, brake_torque, band_weight, ri, rp):
    """:func:`dry_friction_acts` at the given brake levels."""
    return has_dry_friction(rp[i, RP_STATIC], ri[i, RI_FRICTION_BRAKE], brake_torque, ri[i, RI_BAND_BRAKE],
                            band_weight, rp[i, RP_RADIUS], rp[i, RP_BRAKE_CAPSTAN])


@numba.njit(cache=True, error_model="numpy", inline="always")
def band_brake_meter(i, omega, stuck, driving_torque, ri, rp, ro):
    """Force meter reading of the band brake [N]: W e^{mu_c theta_c} while the roller
    turns forward, W e^{-mu_c theta_c} backward; on a stopped roller the weight plus
    the force with which the cloth holds it (the cloth is taken to hold first, the
    bearing's stiction the rest: a statically indeterminate split), 0 without weight.
    W is the weight at the last right-hand side evaluation (``ro``)."""
    weight = ro[i, RO_BAND_WEIGHT]
    if ri[i, RI_BAND_BRAKE] == 0 or weight == 0.0:
        return 0.0
    capstan = rp[i, RP_BRAKE_CAPSTAN]
    if stuck == 0 and omega != 0.0:
        return weight * capstan if omega > 0.0 else weight / capstan
    hold = driving_torque / rp[i, RP_RADIUS]
    return weight + min(max(hold, -weight * (1.0 - 1.0 / capstan)), weight * (capstan - 1.0))
