"""The HTML report (webline.report): one short slipping run with `webline run --report`,
shared by every test here; the page is checked as a file and in headless Chromium.

The browser tests drive Debian's chromium (/usr/bin/chromium, installed by `make browser`,
which .ci/run calls) through playwright, without a browser download of its own; they skip,
saying why, where either is missing. The screenshot is kept as a test artefact in
out/test-artefacts/report.png (WEBLINE_TEST_ARTEFACTS names another folder).
"""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from file_cases import LINE, edit, write_case
from test_cli_slip import OVERLOAD, SLIP_LINE, STICK_SLIP
from webline.cli import app
from webline.report import run_report
from webline.report.display import units_of_files
from webline.report.figures import MAX_POINTS, thin
from webline.units import FPM, LBF

CHROMIUM = os.environ.get("WEBLINE_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
#: Flags of a headless chromium in a closed network: without the background-networking ones
#: it tries to reach its update and sync services, and the sandbox needs privileges CI lacks.
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ARTEFACTS = Path(os.environ.get("WEBLINE_TEST_ARTEFACTS", Path(__file__).resolve().parents[1] / "out" / "test-artefacts"))


@pytest.fixture(scope="module")
def report_run(tmp_path_factory):
    """`webline run run.toml -o out --report` on the slipping idler case of test_cli_slip
    (2 N m for 50 ms on idler 2: stick -> slip+ -> stick); (out folder, report text)."""
    folder = tmp_path_factory.mktemp("report")
    _, path = write_case(folder, SLIP_LINE, STICK_SLIP + OVERLOAD)
    out = folder / "out"
    result = CliRunner().invoke(app, ["run", str(path), "-o", str(out), "--report"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return out, (out / "report.html").read_text()


def test_report_is_part_of_the_run_set(report_run):
    """report.html is one of the run's files in manifest.json, so `--overwrite` replaces or removes it
    with the rest of the set (never a report of an older run beside new results)."""
    out, _ = report_run
    assert "report.html" in json.loads((out / "manifest.json").read_text())["files"]


def test_report_needs_no_network(report_run):
    """Self-contained: plotly's JavaScript is inline and nothing is loaded from elsewhere (no script or
    link with a src/href to another address)."""
    _, html = report_run
    assert "Plotly" in html and len(html) > 1_000_000  # plotly.js alone is several MB
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=", html)


def test_units_follow_the_input_files(tmp_path):
    """The test files give speeds in fpm and tensions in lbf: the report's axes are FPM and lbf; the
    same line written in SI gets m/s and N."""
    us = units_of_files(write_case(tmp_path, SLIP_LINE, STICK_SLIP + OVERLOAD))
    assert (us.speed.name, us.tension.name) == ("FPM", "lbf")
    assert us.speed.factor == FPM and us.tension.factor == LBF
    si_line = LINE.replace(' in"', ' cm"')  # lengths in SI; the units only, not the values, matter here
    si_scenario = (STICK_SLIP.replace('"20 lbf"', '"89 N"').replace('"100 fpm"', '"0.508 m/s"'))
    si_folder = tmp_path / "si"
    si_folder.mkdir()
    si = units_of_files(write_case(si_folder, si_line, si_scenario))
    assert (si.speed.name, si.tension.name) == ("m/s", "N")


def test_thinning_keeps_every_extreme():
    """A long trace is thinned to at most MAX_POINTS points keeping each bucket's minimum and maximum:
    the thinned trace has the series' global extremes, an isolated one-sample spike, and its order."""
    rng = np.random.default_rng(1)
    values = rng.normal(size=100_000)
    values[54_321] = 40.0  # a one-sample spike (a slip onset) must survive
    index = thin(values)
    assert len(index) <= MAX_POINTS + 2
    assert np.all(np.diff(index) > 0)
    assert values[index].max() == values.max() == 40.0 and values[index].min() == values.min()
    assert np.array_equal(thin(values[:100]), np.arange(100))  # a short trace is kept whole


def test_audit_table_colours_the_safety_factors(report_run):
    """The audit cell of idler 2 carries the band of its safety factor (red < 1, amber < 2, green),
    the value being the audit's own at the run's top speed and 20 lbf; the page says that the run's
    2 N m disturbance, which made idler 2 slip, is not in the audit."""
    from webline.audit import audit
    from webline.files import load_scenario
    from webline.report.audit_section import safety_css

    out, html = report_run
    line, scenario = load_scenario(out.parent / "run.toml")
    factor = audit(line, [scenario.profile.top_speed], tension=scenario.initial_tension).points[0].rollers[1].safety_factor
    cells = re.findall(r'<td class="(sf-[a-z]+)">([^<]+)</td>', html)
    assert (safety_css(factor), f"{factor:.4g}") in cells
    assert "Not in this audit, but in the run: the disturbance on idler 2 (-2 N m from 0.2 s)" in html


# -- in the browser ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def page(report_run):
    """The report open in headless chromium; the console's errors and the page's exceptions collected."""
    if not Path(CHROMIUM).is_file():
        pytest.skip(f"no chromium at {CHROMIUM}: install it with `make browser` (apt-get install chromium), "
                    "as .ci/run does")
    playwright_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (pip install '.[test]')")
    out, _ = report_run
    with playwright_api.sync_playwright() as driver:
        browser = driver.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        tab = browser.new_page(viewport={"width": 1300, "height": 900})
        problems: list[str] = []
        tab.on("console", lambda message: problems.append(message.text) if message.type == "error" else None)
        tab.on("pageerror", lambda error: problems.append(str(error)))
        tab.on("requestfailed", lambda request: problems.append(f"request failed: {request.url}"))
        tab.goto((out / "report.html").as_uri(), wait_until="load")
        tab.wait_for_function("document.querySelectorAll('.js-plotly-plot').length === "
                              "document.querySelectorAll('[data-figure]').length")
        yield tab, problems
        browser.close()


def test_page_loads_without_errors(page):
    """No console error, no uncaught exception, no failed request while the page loads and draws."""
    _, problems = page
    assert problems == []


def test_every_figure_renders(page):
    """Each figure is drawn: an SVG with at least one trace whose path has points. Expected: the line,
    speeds, tensions, the drives' currents, slip velocity, slip modes, and the audit's safety factor
    along the line (the test line has no dancer, so no dancer figure)."""
    tab, _ = page
    drawn = tab.evaluate("""() => [...document.querySelectorAll('[data-figure]')].map(box => {
        const paths = [...box.querySelectorAll('.main-svg .trace path, .main-svg .trace .point path')];
        return [box.dataset.figure, paths.filter(p => (p.getAttribute('d') || '').length > 10).length];
    })""")
    names = [name for name, _ in drawn]
    assert names == ["line", "speeds", "tensions", "currents", "slip-velocity", "slip-modes", "audit-along-line"]
    assert all(count > 0 for _, count in drawn), drawn


def test_tension_trace_is_the_run_in_lbf(page, report_run):
    """The tension figure's first trace is span 1's tension from result.parquet divided by the lbf
    (4.4482216152605 N exactly), at the kept samples; float32 in the page (7 digits: 1e-6 relative)."""
    tab, _ = page
    out, _ = report_run
    frame = pd.read_parquet(out / "result.parquet")
    x, y, name, title = tab.evaluate("""() => { const f = document.getElementById('fig-tensions');
        return [Array.from(f.data[0].x), Array.from(f.data[0].y), f.data[0].name, f.layout.yaxis.title.text]; }""")
    assert name == "span 1" and title == "tension [lbf]"
    index = np.searchsorted(frame["time [s]"].to_numpy(), x)
    expected = frame["tension span 1 [N]"].to_numpy()[index] / LBF
    np.testing.assert_allclose(y, expected, rtol=1e-6)


def test_slip_events_are_marked(page, report_run):
    """The slip-mode figure marks each located mode change of summary.json (here idler 2's stick ->
    slip+ and back) at its time and its new mode."""
    tab, _ = page
    out, _ = report_run
    events = json.loads((out / "summary.json").read_text())["slip"]["events"]
    marks = tab.evaluate("""() => { const t = document.getElementById('fig-slip-modes').data
        .find(d => d.name === 'slip events'); return [Array.from(t.x), Array.from(t.y)]; }""")
    assert marks[0] == pytest.approx([e["time [s]"] for e in events], rel=1e-12)
    assert marks[1] == [e["to"] for e in events] == [1, 0]


def test_legend_toggle_hides_a_trace_and_screenshot(page):
    """Clicking a legend entry of the speed figure hides its trace (plotly marks it 'legendonly' and
    draws one line fewer); then the whole page is kept as a screenshot (out/test-artefacts/report.png:
    the tension and slip figures, the speed figure with its first trace hidden)."""
    tab, _ = page
    figure = tab.locator("#fig-speeds")
    count = "() => document.querySelectorAll('#fig-speeds .scatterlayer .trace').length"
    before = tab.evaluate(count)
    figure.locator(".legend .traces .legendtoggle").first.click(force=True)
    tab.wait_for_function("document.getElementById('fig-speeds').data[0].visible === 'legendonly'", timeout=5000)
    assert tab.evaluate(count) == before - 1
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTEFACTS / "report.png"
    tab.screenshot(path=str(shot), full_page=True)
    assert shot.stat().st_size > 10_000 and shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_inputs_give_each_value_its_source(tmp_path):
    """A value's source is its `sources` table entry or its trailing comment (docs/file-formats.md,
    "Provenance"); a '#' inside a quoted value is not a comment; [element.motor] belongs to its element."""
    from webline.files import read_line
    from webline.report.inputs import file_entries

    text = edit(edit(LINE, 'thickness = "2 mil"\n', 'thickness = "2 mil"  # assumed: a common film\n'
                     'sources = { modulus = "datasheet: PET" }\n'),
                'name = "test line"\n', 'name = "test # line"  # paper: the name\n')
    text = edit(text, 'inertia = "0.0035 kg m^2"\n', 'inertia = "0.0035 kg m^2"\n'
                'sources = { inertia = "computed: a steel shell" }\n')
    path, _ = write_case(tmp_path, text, None)
    entries = {(e.table, e.key): e for e in file_entries(path, read_line(path).sources)}
    assert entries[("(top level)", "name")].value == '"test # line"'
    assert entries[("(top level)", "name")].source == "paper: the name"
    assert entries[("web", "thickness")].source == "assumed: a common film"
    assert entries[("web", "modulus")].source == "datasheet: PET"
    assert entries[("element[3] 'idler 2'", "inertia")].source == "computed: a steel shell"


def test_sweep_report_draws_the_key_figure_over_two_parameters(tmp_path):
    """`sweep-plot FOLDER --y weight --report`: FOLDER/report.html, with a heat map whose cell (x, y) is
    the key figure of the scenario run at x and y (the larger of two runs at one point with
    reduce='max'); a failed run is a blank cell. The folder is a sweep store written by hand."""
    from webline.report import sweep_report
    from webline.sweep.store import FORMAT

    rows = []
    for k, (speed, weight) in enumerate([(s, w) for s in (100.0, 200.0, 300.0) for w in (1.0, 2.0)]):
        rows.append({"scenario": k, "status": "finished", "message": "", "speed [FPM]": speed, "weight [lbf]": weight,
                     "max slip velocity idler 9 [m/s]": speed / 100 + 10 * weight})
    rows.append({**rows[0], "scenario": 6, "max slip velocity idler 9 [m/s]": 99.0})  # a second run at (100, 1)
    rows[5]["status"] = "failed"  # (300, 2)
    frame = pd.DataFrame(rows)
    manifest = {"name": "test sweep", "scenarios": 7, "parameters": [
        {"name": "profile.top_speed", "column": "speed [FPM]", "form": "grid"},
        {"name": "idler 9.band_brake.weight", "column": "weight [lbf]", "form": "grid"}]}
    page = sweep_report(frame, manifest, y="weight")
    heat = page.figures["sweep"].data[0]
    assert list(heat.x) == [100.0, 200.0, 300.0] and list(heat.y) == [1.0, 2.0]
    z = np.asarray(heat.z, dtype=float)
    np.testing.assert_array_equal(z[0], [99.0, 12.0, 13.0])
    assert z[1, 0] == 21.0 and z[1, 1] == 22.0 and np.isnan(z[1, 2])
    assert "Plotly" in page.html()
    (tmp_path / "chunks").mkdir()
    frame.to_parquet(tmp_path / "chunks" / "chunk-000000.parquet")
    (tmp_path / "manifest.json").write_text(json.dumps({"format": FORMAT, **manifest}))
    result = CliRunner().invoke(app, ["sweep-plot", str(tmp_path), "--y", "weight", "--report"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "Plotly" in (tmp_path / "report.html").read_text() and (tmp_path / "sweep-plot.png").is_file()


def test_audit_report_colours_every_audited_roller(tmp_path):
    """`webline audit line.toml --speed '400 fpm' --report FILE` on the EWL: one coloured safety-factor
    cell per audited roller, each in the band of the audit's own factor; the line file's values with
    their sources (its comments) are in the page."""
    from webline.audit import audit
    from webline.files import load_line
    from webline.report.audit_section import safety_css
    from webline.units import FPM

    line_file = Path(__file__).resolve().parents[1] / "examples" / "ewl" / "line.toml"
    target = tmp_path / "audit.html"
    result = CliRunner().invoke(app, ["audit", str(line_file), "--speed", "400 fpm", "--report", str(target)],
                                catch_exceptions=False)
    assert result.exit_code == 0, result.output
    html = target.read_text()
    audited = [r for r in audit(load_line(line_file), [400 * FPM]).points[0].rollers if r.audited]
    cells = re.findall(r'<td class="(sf-[a-z]+)">([^<]+)</td>', html)
    assert cells == [(safety_css(r.safety_factor), f"{r.safety_factor:.4g}") for r in audited]
    assert "paper: 3 inch diameter steel sleeved idlers" in html


# -- a whole line: tension zones, a slack span, a nip's drive (issue 15) -----------------------

def whole_line_run():
    """Roller A (ideal, at 0.1 m/s) -> span a -> roller B (ideal, stopped: speed ratio 0) ->
    span b -> a driven nip (speed loop) -> span c -> roller C (ideal): two tension zones
    (A to B, B to C; webline.zones), span a goes slack (A feeds web into it, B takes none)
    after about e0 L / v = 5 ms, span b tightens, the nip's motor carries a current."""
    from conftest import WEB, ideal_roller
    from test_nip import nip
    from webline import IdealSpeed, Line, Motor, Scenario, Span, SpeedLoop, SpeedProfile, simulate

    line = Line(web=WEB, elements=[
        ideal_roller("roller A"), Span(name="span a", length=1.0), ideal_roller("roller B"),
        Span(name="span b", length=1.0), nip(1e6, motor=Motor(torque_constant=0.5)),
        Span(name="span c", length=1.0), ideal_roller("roller C")])
    control = {"roller A": IdealSpeed(), "roller B": IdealSpeed(speed_ratio=0.0),
               "nip": SpeedLoop(kp=200.0, ki=2e4), "roller C": IdealSpeed()}
    scenario = Scenario(name="whole line", profile=SpeedProfile([(0.0, 0.1)]), duration=0.03, control=control,
                        initial_tension=20.0, exit_tension=20.0, dt=1e-4, output_interval=1e-4)
    return simulate(line, scenario)


@pytest.fixture(scope="module")
def whole_line():
    """The run of :func:`whole_line_run` and its report page (no files: the shop-floor units, lbf and in)."""
    result = whole_line_run()
    page = run_report(result)
    return result, page, page.html()


def _figures_on_the_page(html: str) -> list[str]:
    return re.findall(r'data-figure="([^"]+)"', html)


def test_a_line_of_one_zone_and_no_slack_has_neither_figure(report_run):
    """The slipping test line is one zone (pull 1 to pull 3, the tension figure already shows
    it) whose spans stay taut: no tension-zone figure, no slack figure on its page."""
    _, html = report_run
    names = _figures_on_the_page(html)
    assert "tensions" in names
    assert "tension-zones" not in names and "slack" not in names


def test_zone_figure_has_a_panel_per_zone_with_its_spans_in_lbf(whole_line):
    """Three zones (the driven nip bounds one, as a driven roller does: zones.SPEED_SETTING_KINDS),
    each its own panel titled by its bounding rollers; a panel's traces are its
    spans' tensions from the run divided by the lbf (4.4482216152605 N exactly), float32 on
    the page (1e-6 relative)."""
    result, page, html = whole_line
    names = _figures_on_the_page(html)
    assert names.index("tensions") < names.index("tension-zones") < names.index("slack")
    fig = page.figures["tension-zones"]
    titles = [a.text for a in fig.layout.annotations]
    assert len(titles) == 3
    assert titles[0].startswith("zone 1: roller A to roller B") and titles[1].startswith("zone 2: roller B to nip")
    assert titles[2].startswith("zone 3: nip to roller C")
    panels = {trace.name: trace.yaxis for trace in fig.data}
    assert panels == {"span a": "y", "span b": "y2", "span c": "y3"}
    for trace in fig.data:
        index = np.searchsorted(result.time, np.asarray(trace.x))
        np.testing.assert_allclose(trace.y, result.tension(trace.name)[index] / LBF, rtol=1e-6)
    assert fig.layout.yaxis.title.text == fig.layout.yaxis2.title.text == fig.layout.yaxis3.title.text == "tension [lbf]"


def test_slack_figure_shows_the_span_that_went_slack_in_inches(whole_line):
    """Only span a went slack (summary's slack events name it alone); the slack figure has its
    slack length from the run in inches (0.0254 m exactly), float32 (1e-6 relative), and it
    grew (the run ends with A still feeding web into the stopped B's span)."""
    result, page, _ = whole_line
    assert {event["span"] for event in result.slack_events()} == {"span a"}
    fig = page.figures["slack"]
    assert [trace.name for trace in fig.data] == ["span a"]
    trace = fig.data[0]
    index = np.searchsorted(result.time, np.asarray(trace.x))
    np.testing.assert_allclose(trace.y, result.slack_length("span a")[index] / 0.0254, rtol=1e-6)
    assert max(trace.y) > 0.0
    assert fig.layout.yaxis.title.text == "slack [in]"


def test_the_nips_motor_current_is_among_the_currents(whole_line):
    """A driven nip is a drive: its motor current is a trace of the currents figure, beside the
    driven rollers' (the run's series, 1e-6 relative for float32)."""
    result, page, _ = whole_line
    fig = page.figures["currents"]
    traces = {trace.name: trace for trace in fig.data}
    assert "nip" in traces
    index = np.searchsorted(result.time, np.asarray(traces["nip"].x))
    np.testing.assert_allclose(traces["nip"].y, result.current("nip")[index], rtol=1e-6)
    assert np.max(np.abs(result.current("nip"))) > 0.0  # the loop works against span b's rising tension
