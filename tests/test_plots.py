"""What the plots say, checked as facts of the figures (units in the axis labels, the
number of axes, the title's words, where the legend sits, label boxes apart), not pixels.

The figures are the ones the commands save (``*_figure`` builds what ``plot_*`` saves).
"""

from __future__ import annotations

import itertools
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from file_cases import LINE, SCENARIO, edit, write_case
from sweep_cases import SWEEP, write_sweep
from webline import plot_style, simulate
from webline.audit import audit
from webline.audit.plots import safety_against_speed_figure, safety_along_line_figure
from webline.drawing import draw_figure
from webline.files.load import load_scenario, read_line
from webline.plots import currents_figure, speeds_figure
from webline.sweep import read_sweep
from webline.units import FPM, LBF

EXAMPLES_DIR = Path(__file__).resolve().parents[1] / "examples"

#: The small test line with a COF on its idler, overloaded for 50 ms so that it slips
#: (the case of test_cli_slip.py: capacity about 1.55 N m against a 2 N m load).
SLIP_LINE = edit(LINE, 'bearing = { coulomb = "0.01 N m" }\n', 'bearing = { coulomb = "0.01 N m" }\ncof = 0.24\n')
SLIPPING = (edit(SCENARIO, 'name = "test run"\n', 'name = "test run"\nslip_model = "stick_slip"\n')
            + '\n[[disturbance]]\nelement = "idler 2"\ntorque = "-2 N m"\nstart = "0.2 s"\nend = "0.25 s"\n')


def _rendered(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _legend_outside_axes(fig, ax) -> bool:
    """The legend's box meets the axes' data area nowhere (drawn layout, display pixels)."""
    renderer = _rendered(fig)
    legend = ax.get_legend()
    assert legend is not None
    return not legend.get_window_extent(renderer).overlaps(ax.get_window_extent(renderer))


@pytest.fixture(scope="module")
def slipping_result(tmp_path_factory):
    _, path = write_case(tmp_path_factory.mktemp("slip"), SLIP_LINE, SLIPPING)
    return simulate(*load_scenario(path))


# -- speeds and currents --------------------------------------------------------------------

def test_speeds_are_the_deviation_from_line_speed_with_the_slipping_idler_highlighted(slipping_result):
    """Two panels: the line speed [FPM], and each roller's surface speed minus it [FPM]; the
    slipping idler is a coloured, labelled, thicker line, the others grey; legends outside."""
    result = slipping_result
    fig = speeds_figure(result)
    top, bottom = fig.axes[:2]
    assert len(fig.axes) == 2  # the SI axes on the right are children of these two
    assert "[FPM]" in top.get_ylabel() and "[FPM]" in bottom.get_ylabel()
    assert "minus line speed" in bottom.get_ylabel()
    lines = {line.get_label(): line for line in bottom.get_lines()}
    assert "idler 2" in lines and lines["idler 2"].get_linewidth() > 1.5
    # the drawn deviation is the idler's speed minus the profile, in FPM (the dip of its slip)
    time = result.time
    expected = (result.to_pandas()["speed idler 2 [m/s]"].to_numpy() - result.compiled.scenario.profile(time)) / FPM
    np.testing.assert_array_equal(lines["idler 2"].get_ydata(), expected)
    assert expected.min() < -1.0  # the slip's dip is more than 1 FPM: visible on this scale
    grey = [line for line in bottom.get_lines() if line.get_color() == "0.65"]
    assert len(grey) == 2  # the two pulls, not highlighted
    assert "slipping rollers in colour" in top.get_title()
    assert _legend_outside_axes(fig, bottom) and _legend_outside_axes(fig, top)
    renderer = _rendered(fig)
    for ax in (top, bottom):  # nor over the SI axis on the right, its ticks and its label
        second = ax.child_axes[0].get_tightbbox(renderer)
        assert not ax.get_legend().get_window_extent(renderer).overlaps(second)


def test_currents_have_one_axes_per_drive(slipping_result):
    """One panel per drive (pull 1, pull 3), each labelled in [A], so a small current is not
    flattened beside a large one."""
    fig = currents_figure(slipping_result)
    assert len(fig.axes) == 2
    assert [ax.get_ylabel() for ax in fig.axes] == ["pull 1\n[A]", "pull 3\n[A]"]
    assert "own scale" in fig.axes[0].get_title()


def test_a_driven_nip_has_its_current_panel():
    """A driven nip is a drive: its motor current gets its own panel beside the driven
    rollers' (test_report's whole line, its nip on a speed loop): the panel plots the run's series."""
    from test_report import whole_line_run

    result = whole_line_run()
    fig = currents_figure(result)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "nip\n[A]" in labels
    panel = fig.axes[labels.index("nip\n[A]")]
    np.testing.assert_array_equal(panel.lines[0].get_ydata(), result.current("nip"))


# -- the sweep plot ---------------------------------------------------------------------

def _sweep_frame(tmp_path):
    """The small sweep's scenario table with a made-up key figure (what is drawn is checked,
    not what the engine computes): sliding distance = weight [N] * 0.01 + top speed [m/s]."""
    path = write_sweep(tmp_path, SWEEP)
    plan = read_sweep(path)
    frame = pd.DataFrame(plan.table)
    weight, speed = frame["idler 9.band_brake.weight [N]"], frame["profile.top_speed [m/s]"]
    frame["sliding distance idler 9 [m]"] = 0.01 * weight + speed
    frame["status"] = "ok"
    manifest = {"name": plan.name, "sweep_file": str(path),
                "parameters": [{"name": a.target.address, "column": a.target.column} for a in plan.axes]}
    return frame, manifest


def test_slip_map_is_in_the_units_of_the_sweep_file_with_readable_labels(tmp_path, monkeypatch):
    """The sweep file gives the weight in lbf and the speed in fpm: the heat map's axes read
    lbf and the figure (a length) in inches; labels are words, not 'idler 9.band_brake.weight [N]'."""
    from webline.sweep.plots import sweep_plot

    frame, manifest = _sweep_frame(tmp_path)
    figures = []
    original = plot_style.figure

    def keep(*args, **kwargs):
        figures.append(original(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(plot_style, "figure", keep)
    sweep_plot(frame, manifest, tmp_path / "map.png", figure="sliding distance idler 9", x="idler 9.cof",
               y="idler 9.band_brake.weight")
    sweep_plot(frame, manifest, tmp_path / "line.png", figure="sliding distance idler 9",
               x="idler 9.band_brake.weight")
    heat, line = figures
    panel = heat.axes[0]
    assert panel.get_xlabel() == "idler 9: COF [-]"
    assert panel.get_ylabel() == "idler 9: band brake weight [lbf]"
    mesh = panel.collections[0]
    # the y cell edges are around 0 and 3.4 lbf (values as written), not 0 and 15.1 N
    ys = mesh.get_coordinates()[:, 0, 1]
    assert ys.min() < 0 < 3.4 < ys.max() < 7
    # two facets, one per top speed, titled in FPM
    titles = sorted(ax.get_title() for ax in heat.axes if ax.get_title())
    assert titles == ["top speed = 200 FPM", "top speed = 400 FPM"]
    # the line plot: the figure in inches, lines per COF, the top speed reduced and said so
    ax = line.axes[0]
    assert ax.get_xlabel() == "idler 9: band brake weight [lbf]"
    assert ax.get_ylabel() == "sliding distance idler 9 [in]"
    assert "largest over top speed (2 values)" in ax.get_title()
    assert [l.get_label() for l in ax.get_lines()] == ["idler 9: COF = 0.1", "idler 9: COF = 0.3"]
    top = frame["profile.top_speed [m/s]"].max()
    expected = (0.01 * frame["idler 9.band_brake.weight [N]"].max() + top) / 0.0254
    assert ax.get_lines()[0].get_ydata()[-1] == pytest.approx(expected, rel=1e-12)  # max over the speeds
    assert _legend_outside_axes(line, ax)


def test_readable_parameter_names():
    assert plot_style.readable_parameter("idler 9.band_brake.weight") == "idler 9: band brake weight"
    assert plot_style.readable_parameter("profile.top_speed") == "top speed"
    assert plot_style.readable_parameter("idler 9.cof") == "idler 9: COF"


# -- the audit plots --------------------------------------------------------------------

def test_audit_plots_say_what_was_assessed_in_lbf_with_legends_outside():
    """The EWL line file gives no roughness: the titles must not claim air entrainment; the
    operating point's tension reads in lbf; legends sit outside the axes; titles fit in the figure."""
    line = read_line(EXAMPLES_DIR / "ewl" / "line.toml").line
    result = audit(line, [200 * FPM, 400 * FPM], tension=20 * LBF)
    assert result.air and not any(r.air_assessed for r in result.points[0].rollers)
    for fig in (safety_along_line_figure(result), safety_against_speed_figure(result)):
        ax = fig.axes[0]
        title = ax.get_title().replace("\n", " ")  # the title wraps
        assert "with air entrainment" not in title and "air entrainment not assessed" in title
        assert _legend_outside_axes(fig, ax)
        renderer = _rendered(fig)
        box, page = ax.title.get_window_extent(renderer), fig.bbox
        assert page.x0 <= box.x0 and box.x1 <= page.x1 and box.y1 <= page.y1, "the title is cut off"
    along = safety_along_line_figure(result).axes[0]
    labels = [t.get_text() for t in along.get_legend().get_texts()]
    assert "200 FPM, a = 0 m/s^2, 20 lbf" in labels and "400 FPM, a = 0 m/s^2, 20 lbf" in labels
    assert all(" N" not in label for label in labels)
    against = safety_against_speed_figure(result).axes[0]
    assert against.get_xlabel() == "line speed [FPM]" and "20 lbf" in against.get_title().replace("\n", " ")


# -- the drawing ------------------------------------------------------------------------

@pytest.mark.parametrize("file", ["dancer-line/line.toml", "ewl/line.toml"])
def test_draw_labels_do_not_overlap(file):
    """No two labels' boxes meet (the dancer line's span 2 and span 3 run side by side 4 in apart)."""
    fig, _ = draw_figure(read_line(EXAMPLES_DIR / file))
    renderer = _rendered(fig)
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in fig.axes[0].texts]
    assert len(boxes) >= 9
    meeting = [(a, b) for (a, p), (b, q) in itertools.combinations(boxes, 2) if p.overlaps(q)]
    assert not meeting


def _by_gid(ax, gid: str):
    return [artist for artist in [*ax.lines, *ax.patches] if artist.get_gid() == gid]


def test_a_nips_second_roll_is_drawn_pressed_on_the_first_where_the_web_enters(tmp_path):
    """The nip of test_nip's file (first roll 2 in, second 1.5 in): its second roll is a circle
    of 1.5 in touching the first roll (centres R1 + R2 apart) at the point where the incoming
    span meets the first roll, so the web runs between the two rolls (thickness neglected)."""
    from test_nip import LINE as NIP_LINE

    path = tmp_path / "line.toml"
    path.write_text(NIP_LINE)
    loaded = read_line(path)
    fig, _ = draw_figure(loaded)
    ax = fig.axes[0]
    (second,) = _by_gid(ax, "second roll nip")
    (first,) = _by_gid(ax, "roller nip")
    r1, r2 = 2 * 0.0254, 1.5 * 0.0254
    assert second.radius == pytest.approx(r2, rel=1e-12)
    c1, c2 = np.array(first.center), np.array(second.center)
    assert np.linalg.norm(c2 - c1) == pytest.approx(r1 + r2, rel=1e-12)  # touching, not overlapping
    contact = c1 + r1 * (c2 - c1) / np.linalg.norm(c2 - c1)
    incoming_end = ax.lines[0].get_xydata()[-1]  # span a: the first line drawn ends on the nip's first roll
    np.testing.assert_allclose(contact, incoming_end, rtol=0, atol=1e-12)  # same float path, rounding only


def test_a_linear_dancers_guide_runs_between_its_stops_along_the_guide_angle():
    """test_linear_dancer's file (guide_angle -90 deg, stops at -40 and +40 mm, the roller
    placed at x = 0): the guide is the segment from the centre + travel_min u to the centre +
    travel_max u with u = (cos, sin)(guide_angle), i.e. vertical here, 80 mm long; each stop
    is a bar across it (perpendicular), a roller diameter long."""
    from test_linear_dancer import _line_data
    from webline.files.load import line_from_data

    loaded = line_from_data(_line_data("-90 deg"), "line.toml")
    fig, _ = draw_figure(loaded)
    ax = fig.axes[0]
    centre = np.array(loaded.layout.circles[1].centre)
    (guide,) = _by_gid(ax, "guide dancer")
    u = np.array([np.cos(-np.pi / 2), np.sin(-np.pi / 2)])
    np.testing.assert_allclose(guide.get_xydata(), [centre - 0.040 * u, centre + 0.040 * u], rtol=0, atol=1e-12)
    stops = _by_gid(ax, "stop dancer")
    assert len(stops) == 2
    radius = 0.0381
    for stop, end in zip(stops, guide.get_xydata()):
        a, b = stop.get_xydata()
        np.testing.assert_allclose(0.5 * (a + b), end, rtol=0, atol=1e-12)  # centred on the guide's end
        assert abs(np.dot(b - a, u)) < 1e-12  # across the guide
        assert np.linalg.norm(b - a) == pytest.approx(2 * radius, rel=1e-9)


def test_a_cjk_element_name_renders_without_missing_glyphs(tmp_path):
    """A roller named in Chinese draws with the fallback font: matplotlib warns of no missing glyph."""
    if plot_style.fallback_font() is None:
        pytest.skip("no CJK font installed (Debian: apt-get install fonts-droid-fallback, as .ci/run does)")
    text = (EXAMPLES_DIR / "dancer-line" / "line.toml").read_text().replace('name = "idler 2"', 'name = "导辊 2"')
    assert "导辊 2" in text
    path = tmp_path / "line.toml"
    path.write_text(text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fig, _ = draw_figure(read_line(path))
        with plot_style.fonts():
            fig.savefig(tmp_path / "line.png")
    missing = [str(w.message) for w in caught if "missing from font" in str(w.message)]
    assert not missing, missing
    assert any(t.get_text().startswith("导辊 2") for t in fig.axes[0].texts)


def test_without_the_fallback_cjk_glyphs_are_missing(tmp_path):
    """The check above can fail: DejaVu Sans alone lacks the glyphs and matplotlib says so."""
    import matplotlib
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    with matplotlib.rc_context({"font.family": ["DejaVu Sans"]}), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fig = Figure()
        FigureCanvasAgg(fig)
        fig.text(0.5, 0.5, "导辊")
        fig.savefig(tmp_path / "x.png")
    assert any("missing from font" in str(w.message) for w in caught)
