"""Air entrainment: the foil-bearing film height and the OSU traction rule (physics-notes 4, 7)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webline.air import (
    AIR_VISCOSITY, combined_roughness, effective_friction, film_height, mean_surface_speed,
    speed_for_film_height, traction_fraction,
)

LBF = 4.4482216152605  # N, exact
INCH = 0.0254  # m, exact
FPM = 0.00508  # m/s, exact
RADIUS = 0.0381  # m, the EWL idler (1.5 in)
WIDTH = 6 * INCH  # m
SPEED = 400 * FPM  # m/s


@pytest.mark.parametrize("tension_lbf, expected_um", [(10, 3.2), (20, 2.0), (50, 1.1)])
def test_film_height_matches_physics_notes(tension_lbf, expected_um):
    """h0 at R = 38.1 mm, 6 in web, 400 FPM: 3.2, 2.0 and 1.1 um (physics-notes 7).

    The notes round to 0.1 um, so the tolerance is half of that, 0.05 um. (Unrounded:
    3.227, 2.033 and 1.104 um.)
    """
    height = film_height(RADIUS, SPEED, tension_lbf * LBF / WIDTH)
    assert height * 1e6 == pytest.approx(expected_um, abs=0.05)


def test_film_height_is_the_closed_form():
    """h0 = 0.643 R (12 mu U / T_w)^(2/3), written out independently (Knox & Sweeney 1971).

    Also the Blok-van Rossum form with the speed sum, 0.643 R (6 mu (U_web + U_roller) / T_w)^(2/3),
    for a web at 3 m/s over a roller at 1 m/s. Same arithmetic up to the order of operations: 1e-13.
    """
    tension_per_width = 20 * LBF / WIDTH
    expected = 0.643 * RADIUS * (12 * 1.81e-5 * SPEED / tension_per_width) ** (2 / 3)
    assert film_height(RADIUS, SPEED, tension_per_width) == pytest.approx(expected, rel=1e-13)
    sum_form = 0.643 * RADIUS * (6 * 1.81e-5 * (3.0 + 1.0) / tension_per_width) ** (2 / 3)
    assert film_height(RADIUS, 3.0, tension_per_width, roller_speed=1.0) == pytest.approx(sum_form, rel=1e-13)
    assert mean_surface_speed(3.0, 1.0) == 2.0


def test_film_height_scales_as_R_V_two_thirds_T_minus_two_thirds():
    """h0 scales as R V^(2/3) T_w^(-2/3): doubling R doubles h0, 8x speed gives 4x, 8x tension 1/4.

    Factors 2, 4 and 1/4 are exact in binary and the cube root is correctly rounded, so
    only a few ulps of round-off remain: 1e-13.
    """
    base = film_height(RADIUS, SPEED, 500.0)
    assert film_height(2 * RADIUS, SPEED, 500.0) == pytest.approx(2 * base, rel=1e-13)
    assert film_height(RADIUS, 8 * SPEED, 500.0) == pytest.approx(4 * base, rel=1e-13)
    assert film_height(RADIUS, SPEED, 8 * 500.0) == pytest.approx(base / 4, rel=1e-13)
    # the 10 and 50 lbf values of the notes follow from the 20 lbf one by (20/T)^(2/3)
    h20 = film_height(RADIUS, SPEED, 20 * LBF / WIDTH)
    assert film_height(RADIUS, SPEED, 50 * LBF / WIDTH) == pytest.approx(h20 * (20 / 50) ** (2 / 3), rel=1e-13)


def test_film_height_is_vectorised_and_handles_rest_and_slack():
    """Arrays broadcast; no speed means no film (0); no tension means nothing presses the web down (inf)."""
    heights = film_height(RADIUS, np.array([0.0, SPEED, -SPEED]), np.array([[500.0], [0.0]]))
    assert heights.shape == (2, 3)
    assert heights[0, 0] == 0.0 and heights[0, 1] == heights[0, 2] > 0  # direction does not matter
    assert np.isinf(heights[1, 1])


def test_speed_for_film_height_inverts_the_film_height():
    """U(h) inverts h0(U) (round-off, 1e-12), and grows as h^(3/2): 4x the film needs 8x the speed."""
    speeds = np.array([0.1, 2.032, 25.0])
    heights = film_height(RADIUS, speeds, 300.0)
    assert speed_for_film_height(heights, RADIUS, 300.0) == pytest.approx(speeds, rel=1e-12)
    one = speed_for_film_height(1e-6, RADIUS, 300.0)
    assert speed_for_film_height(4e-6, RADIUS, 300.0) == pytest.approx(8 * one, rel=1e-12)


def test_combined_roughness_adds_in_quadrature():
    """sigma = sqrt(Rq_web^2 + Rq_roller^2): 0.3 and 0.4 um give 0.5 um (exact Pythagorean triple, 1e-15)."""
    assert combined_roughness(0.3e-6, 0.4e-6) == pytest.approx(0.5e-6, rel=1e-15)


def test_traction_rule_values_between_the_corners():
    """mu_eff = mu up to sigma, mu (3 sigma - h) / (2 sigma) up to 3 sigma, 0 beyond (OSU rule).

    At h = 0, sigma, 1.5, 2, 2.5, 3 and 4 sigma with mu = 0.24: 0.24, 0.24, 0.18, 0.12,
    0.06, 0 and 0; the rule is linear arithmetic, so round-off only (1e-15).
    """
    sigma = 0.8e-6
    multiples = np.array([0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0])
    values = effective_friction(0.24, multiples * sigma, sigma)
    assert values == pytest.approx([0.24, 0.24, 0.18, 0.12, 0.06, 0.0, 0.0], abs=1e-15)


def test_traction_rule_is_continuous_and_monotone():
    """No jump at sigma or 3 sigma: a step eps away changes mu_eff by at most the slope mu/(2 sigma) times eps.

    And the friction never rises with a thicker film (checked on 2001 heights to 5 sigma).
    """
    mu, sigma = 0.24, 1e-6
    eps = 1e-6 * sigma
    slope = mu / (2 * sigma)
    for corner in (sigma, 3 * sigma):
        below, above = effective_friction(mu, np.array([corner - eps, corner + eps]), sigma)
        assert abs(below - above) <= slope * 2 * eps * (1 + 1e-6)
    values = effective_friction(mu, np.linspace(0, 5 * sigma, 2001), sigma)
    assert np.all(np.diff(values) <= 0)


def test_traction_without_roughness():
    """A perfectly smooth pair (sigma = 0) keeps its friction only without a film."""
    assert traction_fraction(0.0, 0.0) == 1.0
    assert traction_fraction(1e-9, 0.0) == 0.0


def test_air_viscosity_is_sutherlands_law_at_20_degC():
    """1.81e-5 Pa s is air at 20 degC: Sutherland (mu0 1.716e-5 Pa s at 273.15 K, S 110.4 K) gives 1.813e-5.

    Tolerance 0.5 %: the constant is quoted to three figures.
    """
    temperature = 293.15
    sutherland = 1.716e-5 * (temperature / 273.15) ** 1.5 * (273.15 + 110.4) / (temperature + 110.4)
    assert AIR_VISCOSITY == pytest.approx(sutherland, rel=5e-3)
    assert math.isclose(AIR_VISCOSITY, 1.81e-5)
