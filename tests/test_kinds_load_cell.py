"""The load-cell idler (webline/kinds/load_cell.py): the worked example of
docs/development.md, a kind added in one module on the kernel's idler behaviour.

Its reading is checked against the force balance on the roller written here
independently: the web pulls the roller with ``t_out d_out - t_in d_in`` (``d`` the
spans' directions of travel); a cell on the wrap bisector then reads the mean of the two
tensions, ``(t_in + t_out) sin(theta/2) / (2 sin(theta/2) / 2)``, and an idler that
turns like the plain idler gives the same run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import WEB, ideal_control, ideal_roller
from file_cases import LINE, write_case
from webline import Bearing, Idler, Line, Scenario, SpeedProfile, Span, simulate
from webline.files import read_line
from webline.kinds import LoadCellIdler

WRAP = 1.5  # rad
#: Relative tolerance of a reading against the tensions: the kernel and the test compute
#: the same few products in another order (rounding only, ~1e-16 per operation).
RTOL = 1e-12


def _line(cell_angle=None, cls=LoadCellIdler) -> Line:
    extra = {"cell_angle": cell_angle} if cls is LoadCellIdler else {}
    return Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span a", length=1.0),
        cls(name="cell", radius=0.0381, inertia=3.5e-3, wrap=WRAP, bearing=Bearing(viscous=2e-4, coulomb=0.02),
            **extra),
        Span(name="span b", length=1.5), ideal_roller("roller C"),
    ])


def _scenario() -> Scenario:
    # a ramp to 2 m/s with 0.2 % draw: the tensions rise, and bearing drag makes t_b > t_a
    return Scenario(profile=SpeedProfile(points=[(0.0, 0.0), (0.5, 2.0)]), duration=1.0,
                    control=ideal_control(1.0, 1.002), exit_tension=50.0, initial_tension=50.0)


@pytest.fixture(scope="module")
def runs():
    scenario = _scenario()
    return {name: simulate(_line(**kw), scenario) for name, kw in
            (("bisector", {}), ("tilted", {"cell_angle": math.pi / 2 + math.radians(20.0)}),
             ("plain", {"cls": Idler}))}


def test_a_cell_on_the_bisector_reads_the_mean_tension(runs):
    result = runs["bisector"]
    columns = result.columns()
    t_a, t_b = result.tension("span a"), result.tension("span b")
    assert np.ptp(t_b - t_a) > 0 and np.max(np.abs(t_b - t_a)) > 0.1  # the bearing makes them differ
    np.testing.assert_allclose(columns["load cell tension cell [N]"], 0.5 * (t_a + t_b), rtol=RTOL)
    np.testing.assert_allclose(columns["load cell force cell [N]"], (t_a + t_b) * math.sin(WRAP / 2), rtol=RTOL)


def test_a_tilted_cell_reads_the_force_along_its_axis(runs):
    """Default span directions: in at -wrap/2, out at +wrap/2 (compile.span_directions),
    so the bisector is +y; the cell's axis is 20 deg off it."""
    result = runs["tilted"]
    t_in, t_out = result.tension("span a"), result.tension("span b")
    d_in = np.array([math.cos(-WRAP / 2), math.sin(-WRAP / 2)])
    d_out = np.array([math.cos(WRAP / 2), math.sin(WRAP / 2)])
    axis = np.array([math.cos(math.pi / 2 + math.radians(20.0)), math.sin(math.pi / 2 + math.radians(20.0))])
    force = np.outer(t_out, d_out) - np.outer(t_in, d_in)
    along = force @ axis
    columns = result.columns()
    np.testing.assert_allclose(columns["load cell force cell [N]"], along, rtol=RTOL)
    expected = along / (2.0 * math.sin(WRAP / 2) * math.cos(math.radians(20.0)))
    np.testing.assert_allclose(columns["load cell tension cell [N]"], expected, rtol=RTOL)


def test_it_turns_exactly_like_an_idler(runs):
    """Built on the kernel's idler behaviour: every series of the plain idler's run is
    bit-identical in the load-cell run, which only adds its two readings."""
    plain, cell = runs["plain"].columns(), runs["bisector"].columns()
    assert set(cell) - set(plain) == {"load cell force cell [N]", "load cell tension cell [N]"}
    for name, values in plain.items():
        assert np.array_equal(values, cell[name]), name


def test_a_line_file_places_a_load_cell(tmp_path):
    text = LINE.replace('kind = "idler"', 'kind = "load_cell"').replace('wrap = "90 deg"', 'wrap = "90 deg"\ncell_angle = "80 deg"')
    line_file, _ = write_case(tmp_path, text, None)
    cell = read_line(line_file).line.elements[2]
    assert type(cell) is LoadCellIdler and cell.kind == "load_cell"
    assert cell.cell_angle == pytest.approx(math.radians(80.0), rel=1e-15)


def test_a_load_cell_needs_its_wrap():
    with pytest.raises(Exception, match="wrap"):
        LoadCellIdler(name="cell", radius=0.04, inertia=1e-3)
