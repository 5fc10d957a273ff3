"""Air entrainment between a web and a roller: film height and the traction it leaves.

A web running onto a roller drags air into the gap. Treated as a perfectly flexible,
impermeable foil over a cylinder (the *foil bearing*), the web floats on a film of
nearly uniform height in the wrap (physics-notes 4)::

    h0 = 0.643 R (12 mu_air U / T_w)^(2/3)        # Knox & Sweeney 1971; Ducotey & Good 1999

with ``R`` the roller radius, ``U`` the mean of the web and roller surface speeds,
``T_w`` the web tension per unit width and ``mu_air`` the viscosity of air. (The same
law is often written ``0.643 R (6 mu (U_web + U_roller) / T_w)^(2/3)``; ``12 mu U`` with
``U`` the mean speed is that form.)

Where the film is thinner than the surfaces are rough, asperities touch and the web
keeps its full coefficient of friction; as the film grows past the roughness the
contact, and with it the traction, fades. The rule used at Oklahoma State University
(physics-notes 4; Ducotey & Good 1999) takes the combined roughness
``sigma = sqrt(Rq_web^2 + Rq_roller^2)`` and::

    mu_eff = mu                            for h0 <= sigma
    mu_eff = mu (3 sigma - h0) / (2 sigma)  for sigma < h0 < 3 sigma
    mu_eff = 0                             for h0 >= 3 sigma

All functions are vectorised (NumPy broadcasting) and take SI values.

References
----------
- Knox, K. L., and Sweeney, T. L., "Fluid Effects Associated with Web Handling",
  Industrial & Engineering Chemistry Process Design and Development, 10(2), 1971,
  pp. 201-205.
- Ducotey, K. S., and Good, J. K., "Predicting Traction in Web Handling", ASME Journal
  of Tribology, 121, 1999, pp. 618-624 (the paper's reference [3]).
"""

from __future__ import annotations

import numpy as np

# film height, in roughnesses, where traction is gone: the kernel's constant (it reads it
# too, and kernel/ imports nothing above it)
from .kernel.contact import TRACTION_LOST_AT

#: Viscosity of dry air at 20 degC and 1 atm [Pa s]. Sutherland's law with
#: mu_0 = 1.716e-5 Pa s at T_0 = 273.15 K and S = 110.4 K (White, *Viscous Fluid Flow*,
#: 3rd ed., 2006, eq. 1-36 and Table 1-2) gives 1.813e-5 Pa s at 293.15 K; physics-notes 7
#: uses 1.81e-5 Pa s.
AIR_VISCOSITY = 1.81e-5

#: The foil-bearing constant of the uniform-gap film height (Knox & Sweeney 1971).
FOIL_BEARING_CONSTANT = 0.643



def mean_surface_speed(web_speed, roller_speed=None):
    """The speed ``U`` that drags air into the gap: the mean of web and roller speeds [m/s].

    Parameters
    ----------
    web_speed : float or array_like
        Web speed onto the roller [m/s].
    roller_speed : float or array_like, optional
        Roller surface speed [m/s]; defaults to ``web_speed`` (no slip).

    Returns
    -------
    ndarray or float
        ``(web_speed + roller_speed) / 2`` [m/s].
    """
    web_speed = np.asarray(web_speed, dtype=float)
    roller_speed = web_speed if roller_speed is None else np.asarray(roller_speed, dtype=float)
    return 0.5 * (web_speed + roller_speed)


def film_height(radius, speed, tension_per_width, *, roller_speed=None, air_viscosity=AIR_VISCOSITY):
    """Foil-bearing air film height between a web and a roller [m].

    ``h0 = 0.643 R (12 mu_air U / T_w)^(2/3)`` (Knox & Sweeney 1971; Ducotey & Good 1999),
    with ``U`` the mean of the web and roller surface speeds.

    Parameters
    ----------
    radius : float or array_like
        Roller radius R [m].
    speed : float or array_like
        Web speed [m/s]. Only its magnitude matters: air is dragged in whichever way
        the surfaces move.
    tension_per_width : float or array_like
        Web tension per unit width T_w [N/m]. A web without tension (``T_w <= 0``) is
        not pressed onto the roller: the film height is then infinite.
    roller_speed : float or array_like, optional
        Roller surface speed [m/s]; defaults to ``speed`` (web and roller together).
    air_viscosity : float
        Dynamic viscosity of air [Pa s]; default :data:`AIR_VISCOSITY`.

    Returns
    -------
    ndarray or float
        Film height h0 [m]; 0 where ``U = 0``.

    Examples
    --------
    >>> round(float(film_height(0.0381, 2.032, 20 * 4.4482216152605 / 0.1524)) * 1e6, 2)
    2.03
    """
    speed_mean = np.abs(mean_surface_speed(speed, roller_speed))
    tension_per_width = np.asarray(tension_per_width, dtype=float)
    radius = np.asarray(radius, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = 12.0 * air_viscosity * speed_mean / tension_per_width
        height = FOIL_BEARING_CONSTANT * radius * np.cbrt(ratio) ** 2  # Knox & Sweeney 1971
    height = np.where(tension_per_width > 0, height, np.inf)
    height = np.where(speed_mean > 0, height, 0.0)
    return height[()] if height.ndim == 0 else height


def speed_for_film_height(height, radius, tension_per_width, *, air_viscosity=AIR_VISCOSITY):
    """The mean surface speed at which the film reaches ``height`` [m/s].

    The inverse of :func:`film_height`: ``U = (h / (0.643 R))^(3/2) T_w / (12 mu_air)``.
    With web and roller at the same speed it is the line speed. The film grows as
    ``U^(2/3)``, so the speed grows as ``h^(3/2)``.

    Parameters
    ----------
    height : float or array_like
        Film height h [m], >= 0.
    radius : float or array_like
        Roller radius R [m].
    tension_per_width : float or array_like
        Web tension per unit width T_w [N/m]; at ``T_w <= 0`` the speed is 0 (any
        motion floats a slack web).
    air_viscosity : float
        Dynamic viscosity of air [Pa s].

    Returns
    -------
    ndarray or float
        Speed U [m/s].
    """
    height = np.asarray(height, dtype=float)
    radius = np.asarray(radius, dtype=float)
    tension_per_width = np.asarray(tension_per_width, dtype=float)
    speed = (height / (FOIL_BEARING_CONSTANT * radius)) ** 1.5 * tension_per_width / (12.0 * air_viscosity)
    speed = np.where(tension_per_width > 0, speed, 0.0)
    return speed[()] if speed.ndim == 0 else speed


def combined_roughness(web_roughness, roller_roughness):
    """Combined RMS roughness of two surfaces in contact, ``sqrt(Rq_web^2 + Rq_roller^2)`` [m].

    A roughness of ``None`` is one not given: with only one surface's given, sigma is
    that one (the other is taken as smooth); with neither, sigma is not known (None),
    and the air film's effect cannot be assessed. ``0`` is a perfectly smooth surface.

    Parameters
    ----------
    web_roughness, roller_roughness : float or array_like or None
        RMS roughness Rq of the web and of the roller face [m].

    Returns
    -------
    ndarray or float or None
        sigma [m] (Ducotey & Good 1999); None if neither is given.
    """
    if web_roughness is None and roller_roughness is None:
        return None
    return np.hypot(0.0 if web_roughness is None else web_roughness,
                    0.0 if roller_roughness is None else roller_roughness)


def traction_fraction(height, roughness):
    """The fraction ``mu_eff / mu`` of the friction left by an air film of ``height``.

    1 for ``h <= sigma``, falling linearly to 0 at ``h = 3 sigma`` (the OSU rule,
    physics-notes 4; Ducotey & Good 1999). A perfectly smooth pair (``sigma = 0``) has
    full traction only without a film (``h = 0``).

    Parameters
    ----------
    height : float or array_like
        Film height h [m].
    roughness : float or array_like
        Combined roughness sigma [m], >= 0.

    Returns
    -------
    ndarray or float
        In [0, 1].
    """
    height = np.asarray(height, dtype=float)
    roughness = np.asarray(roughness, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        # (3 sigma - h) / (2 sigma): 1 at h = sigma, 0 at h = 3 sigma
        linear = (TRACTION_LOST_AT * roughness - height) / ((TRACTION_LOST_AT - 1.0) * roughness)
    smooth = np.where(height > 0, 0.0, 1.0)
    fraction = np.where(roughness > 0, np.clip(linear, 0.0, 1.0), smooth)
    return fraction[()] if fraction.ndim == 0 else fraction


def effective_friction(cof, height, roughness):
    """Effective web-roller coefficient of friction under an air film.

    ``mu_eff = mu`` for ``h <= sigma``, ``mu (3 sigma - h) / (2 sigma)`` up to
    ``h = 3 sigma``, 0 beyond (OSU rule; Ducotey & Good 1999).

    Parameters
    ----------
    cof : float or array_like
        Coefficient of friction mu without air (the capstan-test value).
    height : float or array_like
        Film height h [m], e.g. from :func:`film_height`.
    roughness : float or array_like
        Combined roughness sigma [m], e.g. from :func:`combined_roughness`.

    Returns
    -------
    ndarray or float
        mu_eff.
    """
    return np.asarray(cof, dtype=float) * traction_fraction(height, roughness)


__all__ = [
    "AIR_VISCOSITY", "FOIL_BEARING_CONSTANT", "TRACTION_LOST_AT", "combined_roughness",
    "effective_friction", "film_height", "mean_surface_speed", "speed_for_film_height",
    "traction_fraction",
]
