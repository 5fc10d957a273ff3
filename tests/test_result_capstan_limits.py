"""Result.capstan_limits and the "capstan limit" columns: the static and kinetic capstan ratios
the run used at each sample (paper {13}, physics-notes 4), constant on a dry roller, moving
with a slip-speed COF or an air film; the tension-ratio plot draws them as they move."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from test_slip import R, braked_idler_line, ratio, run
from webline import TorqueDisturbance, plots, simulate
from webline.elements import Idler
from webline.files import load_scenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_dry_limits_are_the_line_constants_and_columns_only_on_slip_model_rollers():
    """On a dry roller with a constant COF the limits are e^{mu_s theta} and e^{mu_k theta} at
    every sample, exactly (the kernel copies the compiled constants); the columns exist for the
    roller on a slip model and for no roller under adhesion."""
    mu_s, mu_k, theta = 0.24, 0.18, math.pi / 2
    line = braked_idler_line(mu_s, theta, kinetic=mu_k)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.1, end=0.15)],
                 duration=0.3)
    static, kinetic = result.capstan_limits("idler 1")
    assert np.all(static == math.exp(mu_s * theta)) and np.all(kinetic == math.exp(mu_k * theta))
    frame = result.to_pandas()
    np.testing.assert_array_equal(frame["capstan limit static idler 1 [-]"], static)
    np.testing.assert_array_equal(frame["capstan limit kinetic idler 1 [-]"], kinetic)
    assert [c for c in frame.columns if c.startswith("capstan limit")] == [
        "capstan limit static idler 1 [-]", "capstan limit kinetic idler 1 [-]"]
    adhesion = run(line, "none", [], duration=0.05).to_pandas()
    assert not [c for c in adhesion.columns if c.startswith("capstan limit")]


def test_kinetic_limit_follows_the_slip_speed_cof():
    """With cof_decay_speed the kinetic limit is e^{mu(s) theta}, mu(s) = mu_k + (mu_s - mu_k)
    e^{-|s| / v_d}, at the recorded slip velocity s: to 1e-6 relative (the kernel refreshes the
    limit at the step start from the speeds of its last evaluation, which differ from the saved
    state's by round-off and the stage change, measured 6e-7), except on the two samples at slip
    onset, where the limit refreshed in stick is still the static one. It equals the static limit
    in stick, falls towards e^{mu_k theta} in fast slip, and the slipping tension ratio sits on it
    (2e-4, one step's change, as tests/test_slip_models.py)."""
    mu_s, mu_k, theta, decay = 0.24, 0.15, math.pi / 2, 0.2
    base = braked_idler_line(mu_s, theta, kinetic=mu_k)
    idler = next(e for e in base.elements if e.name == "idler 1")
    elements = [Idler(name="idler 1", radius=R, inertia=idler.inertia, wrap=theta, cof=mu_s, kinetic_cof=mu_k,
                      cof_decay_speed=decay, bearing=idler.bearing) if e.name == "idler 1" else e
                for e in base.elements]
    line = type(base)(web=base.web, elements=elements)
    result = run(line, "stick_slip", [TorqueDisturbance(element="idler 1", torque=-2.0, start=0.1)], duration=0.4)
    static, kinetic = result.capstan_limits("idler 1")
    s = result.slip_velocity("idler 1")
    expected = np.exp((mu_k + (mu_s - mu_k) * np.exp(-np.abs(s) / decay)) * theta)
    onset = int(np.argmax(result.slip_mode("idler 1") != 0))
    assert onset > 0
    away = np.ones(len(s), dtype=bool)
    away[onset:onset + 2] = False
    np.testing.assert_allclose(kinetic[away], expected[away], rtol=1e-6)
    assert np.all(static == math.exp(mu_s * theta))
    stick = result.slip_mode("idler 1") == 0
    np.testing.assert_allclose(kinetic[stick], static[stick], rtol=1e-12)
    slipping = np.nonzero(result.slip_mode("idler 1") == 1)[0][5:]
    assert kinetic[slipping].min() < math.exp((mu_k + 0.1 * (mu_s - mu_k)) * theta)
    assert np.max(np.abs(ratio(result)[slipping] / kinetic[slipping] - 1)) < 2e-4


@pytest.fixture(scope="module")
def parasitic_brake():
    """examples/ewl/parasitic-brake.toml: idler 9 with air entrainment, slipping in the hold."""
    line, scenario = load_scenario(EXAMPLES / "ewl" / "parasitic-brake.toml")
    return line, simulate(line, scenario)


def test_air_film_moves_the_limits(parasitic_brake):
    """With air entrainment the static limit is e^{mu_eff theta} with the recorded effective COF
    (1e-12, the same quantity), dry (e^{0.24 x pi/2}) at rest and lower at 400 FPM where the film
    is thicker than the roughness; the slipping idler's tension ratio sits on its kinetic limit
    (1e-4: the limit is refreshed at each 2 ms step start, the ratio follows within a step)."""
    line, result = parasitic_brake
    idler = line.element("idler 9")
    static, kinetic = result.capstan_limits("idler 9")
    np.testing.assert_allclose(static, np.exp(result.effective_cof("idler 9") * idler.wrap), rtol=1e-12)
    dry = math.exp(idler.cof * idler.wrap)
    assert static[0] == pytest.approx(dry, rel=1e-12)
    hold = (result.time > 40) & (result.time < 90)
    assert np.max(static[hold]) < dry * 0.99
    slipping = result.slip_mode("idler 9") == 1
    assert slipping[hold].all()
    t_in, t_out = result.tension("span 8"), result.tension("span 9")
    np.testing.assert_allclose((t_out / t_in)[hold], kinetic[hold], rtol=1e-4)


def test_tension_ratio_plot_draws_the_limits_as_they_move(parasitic_brake, tmp_path, monkeypatch):
    """The plot's static limit lines are the run's capstan limits sample by sample (and their
    inverses), not the line's constant: they vary over the run."""
    _, result = parasitic_brake
    figures = []
    original = plots._figure

    def keep(*args, **kwargs):
        figures.append(original(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(plots, "_figure", keep)
    assert plots.plot_tension_ratio(result, tmp_path / "tension_ratio.png").is_file()
    lines = figures[-1].axes[0].get_lines()
    static, _ = result.capstan_limits("idler 9")
    red = [np.asarray(l.get_ydata()) for l in lines if l.get_color() == "tab:red"]
    assert len(red) == 2
    np.testing.assert_array_equal(red[0], static)
    # 1e-15: the plot draws static ** -1, which may differ from 1 / static in the last bit
    np.testing.assert_allclose(red[1], 1 / static, rtol=1e-15)
    assert np.ptp(red[0]) > 0.01
