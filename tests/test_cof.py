"""Coefficient of friction from capstan readings (R. J. Lynch's method, paper [12]).

The paper measured 0.24 on the rusty idler and 0.12 after cleaning. Synthetic
readings put a slack-side weight of 1 lbf (4.448 N) on the web, wrap it 90, 180 or
270 degrees and read the tight side as ``T1 e^{mu theta}``; both tension readings carry
1 % Gaussian noise. Then ``ln(T2/T1)`` has noise ``sqrt(2) * 1 % = 0.0141`` and one
reading's ``mu`` has noise ``0.0141 / theta``, from which the expected standard
errors of the mean and of the fitted ``mu`` follow; estimates are asserted within 4
of those (a 4-sigma miss has probability 6e-5) and within 3 %.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from webline.errors import LineDefinitionError
from webline.experiments import capstan_friction, capstan_friction_table

HANGING_WEIGHT = 4.448  # N, about 1 lbf
RELATIVE_NOISE = 0.01
WRAPS_DEG = (90.0, 180.0, 270.0)


def noisy_readings(mu, seed, n=30):
    """``n`` readings cycling through the wraps, 1 % noise on each tension."""
    rng = np.random.default_rng(seed)
    wraps = np.radians(np.resize(WRAPS_DEG, n))
    slack = HANGING_WEIGHT * (1 + RELATIVE_NOISE * rng.standard_normal(n))
    tight = HANGING_WEIGHT * np.exp(mu * wraps) * (1 + RELATIVE_NOISE * rng.standard_normal(n))
    return tight, slack, wraps


def test_exact_readings_give_mu_exactly():
    """mu = ln(T2/T1)/theta inverts the capstan equation T2 = T1 e^{mu theta} (to round-off, 1e-12).

    Also checks the capacity factors of physics-notes 7: e^{mu theta} - 1 is 0.207
    (mu 0.12) and 0.458 (mu 0.24) at 90 degrees, 0.458 and 1.125 at 180 degrees
    (the notes give three digits).
    """
    for mu in (0.12, 0.24):
        wraps = np.radians([90.0, 180.0])
        tight = HANGING_WEIGHT * np.exp(mu * wraps)
        result = capstan_friction(tight, HANGING_WEIGHT, wraps)
        assert result.coefficients == pytest.approx([mu, mu], rel=1e-12)
        assert result.fitted == pytest.approx(mu, rel=1e-12)
        assert result.std == pytest.approx(0.0, abs=1e-12)
    capacity = {(mu, deg): math.exp(mu * math.radians(deg)) - 1 for mu in (0.12, 0.24) for deg in (90, 180)}
    assert capacity[(0.12, 90)] == pytest.approx(0.207, abs=5e-4)
    assert capacity[(0.24, 90)] == pytest.approx(0.458, abs=5e-4)
    assert capacity[(0.12, 180)] == pytest.approx(0.458, abs=5e-4)
    assert capacity[(0.24, 180)] == pytest.approx(1.125, abs=5e-4)


@pytest.mark.parametrize("mu", [0.24, 0.12])
@pytest.mark.parametrize("seed", range(4))
def test_paper_coefficients_are_recovered_from_noisy_readings(mu, seed):
    """The rusty (0.24) and cleaned (0.12) rollers' mu are recovered from 30 noisy readings.

    Expected SE of the mean: sqrt(sum (0.0141/theta_i)^2) / n ~ 0.0010; of the
    fitted mu: 0.0141 / sqrt(sum theta_i^2) ~ 0.0007. Both estimates within 4 of
    those and within 3 %; the reported SEs within 40 % of the expected ones (a
    standard deviation from 30 samples scatters by about 1/sqrt(2 * 29) = 13 %).
    """
    tight, slack, wraps = noisy_readings(mu, seed)
    result = capstan_friction(tight, slack, wraps)
    noise_log_ratio = math.sqrt(2) * RELATIVE_NOISE
    expected_mean_se = math.sqrt(np.sum((noise_log_ratio / wraps) ** 2)) / wraps.size
    expected_fit_se = noise_log_ratio / math.sqrt(np.sum(wraps ** 2))
    assert abs(result.mean - mu) <= 4 * expected_mean_se and abs(result.mean - mu) <= 0.03 * mu
    assert abs(result.fitted - mu) <= 4 * expected_fit_se and abs(result.fitted - mu) <= 0.03 * mu
    assert result.stderr == pytest.approx(expected_mean_se, rel=0.4)
    assert result.fitted_stderr == pytest.approx(expected_fit_se, rel=0.4)
    assert result.stderr == pytest.approx(result.std / math.sqrt(30), rel=1e-12)
    assert result.n_readings == 30


def test_cleaning_halves_the_coefficient():
    """Figure 10: the rust-free roller's mu is half the rusty one's (0.12 / 0.24), within 3 %."""
    rusty = capstan_friction(*noisy_readings(0.24, seed=7))
    cleaned = capstan_friction(*noisy_readings(0.12, seed=8))
    assert cleaned.mean / rusty.mean == pytest.approx(0.5, rel=0.03)


def test_degrees_and_radians_agree():
    """The wrap unit is a boundary conversion only: the same readings in degrees give the same mu (1e-12)."""
    tight, slack, wraps = noisy_readings(0.24, seed=1, n=6)
    in_rad = capstan_friction(tight, slack, wraps)
    in_deg = capstan_friction(tight, slack, np.degrees(wraps), wrap_unit="deg")
    assert in_deg.coefficients == pytest.approx(in_rad.coefficients, rel=1e-12)


def test_single_reading_and_single_wrap():
    """One reading has a value but no spread; one wrap applies to every reading."""
    one = capstan_friction(HANGING_WEIGHT * math.exp(0.24 * math.pi), HANGING_WEIGHT, 180, wrap_unit="deg")
    assert one.mean == pytest.approx(0.24, rel=1e-12)
    assert one.std is None and one.stderr is None and one.fitted_stderr is None
    json.dumps(one.to_dict(), allow_nan=False)
    shared = capstan_friction([2.0, 2.1, 1.9], [1.0, 1.0, 1.0], math.pi)
    assert shared.wraps == (math.pi,) * 3


def test_table_and_csv(tmp_path):
    """A CSV of readings (wrap column in degrees) gives the same result as the arrays (1e-12)."""
    tight, slack, wraps = noisy_readings(0.12, seed=2, n=9)
    path = tmp_path / "cof.csv"
    pd.DataFrame({"T2 [N]": tight, "T1 [N]": slack, "wrap [deg]": np.degrees(wraps)}).to_csv(path, index=False)
    from_csv = capstan_friction_table(path, tight_column="T2 [N]", slack_column="T1 [N]",
                                      wrap_column="wrap [deg]", wrap_unit="deg")
    direct = capstan_friction(tight, slack, wraps)
    assert from_csv.mean == pytest.approx(direct.mean, rel=1e-12)
    data = json.loads(json.dumps(from_csv.to_dict(), allow_nan=False))
    assert data["readings count"] == 9 and len(data["readings"]) == 9
    frame = pd.DataFrame({"T2": [1.5, 1.6], "T1": [1.0, 1.0]})
    fixed = capstan_friction_table(frame, tight_column="T2", slack_column="T1", wrap=math.pi)
    assert fixed.coefficients[0] == pytest.approx(math.log(1.5) / math.pi, rel=1e-12)
    with pytest.raises(LineDefinitionError, match="exactly one"):
        capstan_friction_table(frame, tight_column="T2", slack_column="T1")
    with pytest.raises(LineDefinitionError, match="did you mean 'T2'"):
        capstan_friction_table(frame, tight_column="T3", slack_column="T1", wrap=1.0)


@pytest.mark.parametrize("tight, slack, wrap, message", [
    ([2.0, -1.0], [1.0, 1.0], 1.0, "positive"),
    ([2.0], [0.0], 1.0, "positive"),
    ([2.0], [float("nan")], 1.0, "positive"),
    ([1.0], [2.0], 1.0, "swapped"),
    ([2.0], [1.0], 0.0, r"\(0, 2 pi\)"),
    ([2.0], [1.0], 2 * math.pi, r"\(0, 2 pi\)"),
    ([2.0], [1.0], -1.0, r"\(0, 2 pi\)"),
    ([2.0, 3.0], [1.0, 1.0, 1.0], 1.0, "one value per reading"),
])
def test_invalid_readings_are_rejected(tight, slack, wrap, message):
    """Tensions must be positive, the tight side at least the slack side, the wrap in (0, 2 pi)."""
    with pytest.raises(LineDefinitionError, match=message):
        capstan_friction(tight, slack, wrap)


def test_unknown_wrap_unit_suggests_deg():
    """A misspelt wrap unit is an error that names the close match."""
    with pytest.raises(LineDefinitionError, match="'deg'"):
        capstan_friction([2.0], [1.0], 90, wrap_unit="degs")
    with pytest.raises(LineDefinitionError, match=r"\(0, 360\) deg"):
        capstan_friction([2.0], [1.0], 400, wrap_unit="deg")
