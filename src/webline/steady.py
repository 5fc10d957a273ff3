"""A roller in steady motion, in plain Python: what the analyses (the slip audit, the
parasitic-torque experiment, ``webline check``) ask of a roller without simulating.

- the **traction capacity** ``R t_low (e^{mu theta} - 1)``, the largest torque the web
  can exchange with a roller over a wrap ``theta`` without slipping (the capstan limit
  ``t_high / t_low <= e^{mu theta}``, paper {12}, {13}; ``mu`` reduced by the air film);
- the **bearing torque** ``M(omega) + B omega`` (physics-notes 5): Coulomb, or the
  Stribeck curve, plus the viscous part;
- the **air film** and the friction it leaves (physics-notes 4), from :mod:`webline.air`;
- the **rotational inertia** of a roller as the engine sees it at t = 0;
- a **nip's capacity** ``R (G_s + t_low (e^{mu theta} - 1))`` with its grip
  ``G_s = g mu N`` (physics-notes 10, :mod:`webline.kinds.nip`).

The engine keeps its own compiled form of these (``webline.kernel.slip``,
``webline.kernel.friction``): numba cannot call these functions on the kernel's arrays.
tests/test_steady.py checks the two forms agree.
"""

from __future__ import annotations

import math

import numpy as np

from .air import AIR_VISCOSITY, effective_friction, film_height, traction_fraction
from .elements import Bearing, DrivenRoller, WoundRoll
from .kinds.nip import NipRoller


def capacity_factor(cof, wrap):
    """``e^{mu theta} - 1``: the traction capacity per unit of ``R t_low`` (paper {12}, {13}).

    Parameters
    ----------
    cof : float or array_like
        Coefficient of friction mu, the air film's reduction applied [-].
    wrap : float or array_like
        Wrap angle theta [rad].
    """
    return np.expm1(np.multiply(cof, wrap))


def traction_capacity(radius, tension_low, cof, wrap):
    """Largest torque the web transmits to a roller without slipping, ``R t_low (e^{mu theta} - 1)`` [N m].

    Written with the lower of the two span tensions: ``R (t_high - t_low) <= R t_low
    (e^{mu theta} - 1)`` is the capstan limit ``t_high <= t_low e^{mu theta}`` (paper {12}).

    Parameters
    ----------
    radius : float or array_like
        Roller radius R [m].
    tension_low : float or array_like
        The slack-side tension t_low [N].
    cof : float or array_like
        Coefficient of friction mu (the effective one under an air film) [-].
    wrap : float or array_like
        Wrap angle theta [rad].
    """
    return np.multiply(np.multiply(radius, tension_low), capacity_factor(cof, wrap))


def nip_capacity(radius, tension_low, cof, wrap, grip):
    """Largest torque a nip transmits without the web slipping through it [N m]:
    ``R (G_s + t_low (e^{mu theta} - 1))`` (physics-notes 10).

    The nip's grip ``G_s = g mu N`` (g = 2 when both roll faces grip the web, 1 when the
    second roll rides free; :attr:`webline.kinds.nip.NipRoller.grip_static`) plus the
    capstan of the wrap on the first roll with the slack-side tension (0 wrap: the web
    passes straight through). ``grip = 0`` is :func:`traction_capacity`.

    Parameters
    ----------
    radius : float or array_like
        First roll's radius R [m].
    tension_low : float or array_like
        The slack-side tension t_low [N].
    cof : float or array_like
        First roll's static COF mu [-].
    wrap : float or array_like
        Wrap on the first roll theta [rad].
    grip : float or array_like
        The nip's grip G_s [N].
    """
    return np.add(traction_capacity(radius, tension_low, cof, wrap), np.multiply(radius, grip))


def bearing_torque(bearing: Bearing, omega: float, *, at_rest: str = "coulomb") -> float:
    """Bearing friction torque opposing a roller turning at ``omega`` >= 0 [N m]: ``M(omega) + B omega``.

    ``M`` is the running Coulomb torque, or the Stribeck curve
    ``M_c + (M_s - M_c) e^{-(omega / omega_s)^2}`` when the bearing has a Stribeck speed
    (physics-notes 5, as ``webline.kernel.friction.running_friction``).

    Parameters
    ----------
    bearing : Bearing
    omega : float
        Angular speed [rad/s], >= 0.
    at_rest : {"coulomb", "breakaway"}
        The torque at ``omega = 0``: the running Coulomb torque ``M_c`` (the limit of a
        roller coming to rest), or the breakaway torque ``M_s`` that opposes a start.
    """
    if omega <= 0.0:
        if at_rest == "breakaway":
            return bearing.breakaway
        if at_rest != "coulomb":
            raise ValueError(f"at_rest must be 'coulomb' or 'breakaway', got {at_rest!r}")
        return bearing.coulomb
    return bearing.running_torque(omega) + bearing.viscous * omega


def air_film(radius, speed, tension, width, *, air_viscosity: float = AIR_VISCOSITY):
    """Air film height ``h0 = 0.643 R (12 mu_air U / T_w)^(2/3)`` [m] under a web of
    ``tension`` [N] and ``width`` [m] at surface speed ``U`` (physics-notes 4)."""
    return film_height(radius, speed, np.divide(tension, width), air_viscosity=air_viscosity)


def roll_inertia(line, roller) -> float:
    """Rotational inertia of a roller at t = 0 [kg m^2], as the engine sees it.

    A wound roll: its core and motor plus the wound web, a hollow cylinder
    ``pi rho w (R^4 - r_core^4) / 2``; a driven roller: its own and its motor's
    (``total_inertia``); any other roller its ``inertia``.
    """
    if isinstance(roller, WoundRoll):
        wound = 0.5 * math.pi * line.web.density * line.web.width * (roller.radius**4 - roller.core_radius**4)
        motor = roller.motor.reflected_inertia if roller.motor is not None else 0.0
        return roller.core_inertia + motor + wound
    if isinstance(roller, (DrivenRoller, NipRoller)):
        return roller.total_inertia  # a nip: both rolls and the motor, on the first roll's shaft
    return roller.inertia


# -- the paper's {18}: when bearing drag alone makes an idler slip ---------------------------

def critical_speed_from_bearing(radius, tension, cof, wrap, viscous, coulomb=0.0):
    """Line speed at which bearing drag alone makes an idler slip, paper {18} [m/s].

    In steady motion the idler's equation {6} is ``B v = R^2 (t_n - t_{n-1})`` (paper
    {18}); with a Coulomb torque too, ``B v / R + M_c = R (t_n - t_{n-1})``. Slip starts
    when the tension step reaches the capstan limit ``t_{n-1} (e^{mu theta} - 1)``
    (paper {13}), so with the slack-side tension ``t = t_{n-1}`` held fixed::

        v_crit = R (R t (e^{mu theta} - 1) - M_c) / B

    Unlike :func:`webline.audit.audit`, the tension does not change with speed here (the paper's
    reading of {18}).

    Parameters
    ----------
    radius : float or array_like
        Roller radius R [m].
    tension : float or array_like
        Slack-side (incoming) tension t [N].
    cof : float or array_like
        Coefficient of friction mu.
    wrap : float or array_like
        Wrap theta [rad].
    viscous : float or array_like
        Bearing viscous coefficient B [N m s/rad].
    coulomb : float or array_like
        Bearing Coulomb torque M_c [N m].

    Returns
    -------
    ndarray or float
        v_crit [m/s]: inf when ``B = 0`` (a Coulomb torque does not grow with speed:
        it slips at every speed or at none), 0 when the Coulomb torque alone exceeds
        the capacity.
    """
    radius, tension, cof, wrap, viscous, coulomb = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (radius, tension, cof, wrap, viscous, coulomb)))
    spare = traction_capacity(radius, tension, cof, wrap) - coulomb  # torque left for viscous drag [N m]
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(viscous > 0, radius * spare / viscous, np.inf)  # paper {18}
    speed = np.where(spare > 0, speed, 0.0)
    return speed[()] if speed.ndim == 0 else speed


def viscous_coefficient_for_critical_speed(speed, radius, tension, cof, wrap, coulomb=0.0):
    """The bearing viscous coefficient B that puts the paper's {18} critical speed at ``speed``.

    The inverse of :func:`critical_speed_from_bearing`:
    ``B = R (R t (e^{mu theta} - 1) - M_c) / v``.

    Parameters
    ----------
    speed : float or array_like
        The critical speed v [m/s], > 0.
    radius, tension, cof, wrap, coulomb
        As in :func:`critical_speed_from_bearing`.

    Returns
    -------
    ndarray or float
        B [N m s/rad]; negative when the Coulomb torque alone exceeds the capacity.
    """
    speed = np.asarray(speed, dtype=float)
    spare = traction_capacity(np.asarray(radius, dtype=float), np.asarray(tension, dtype=float),
                              np.asarray(cof, dtype=float), np.asarray(wrap, dtype=float)) - np.asarray(coulomb, dtype=float)
    value = np.asarray(radius, dtype=float) * spare / speed
    return value[()] if np.ndim(value) == 0 else value


# -- plots -------------------------------------------------------------------------------


__all__ = ["AIR_VISCOSITY", "air_film", "bearing_torque", "capacity_factor", "critical_speed_from_bearing",
           "effective_friction", "nip_capacity", "roll_inertia", "traction_capacity", "traction_fraction",
           "viscous_coefficient_for_critical_speed"]
