"""Tension zones (webline.zones): the split of a line into the runs of spans between the
rollers that set the web's speed, and the per-zone tension plot of a run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from webline import Scenario, SpeedProfile, simulate
from webline.examples.ewl import ewl_line
from webline.files import load_line, load_scenario
from webline.plots import plot_zone_tensions, zone_tensions_figure
from webline.zones import sets_speed, tension_zones, what_sets, zone_of_span

from conftest import ideal_control, idler_section

FULL_LINE = Path(__file__).resolve().parents[1] / "examples" / "full-line"


def test_the_ewl_is_one_zone():
    """The EWL section has no driven roller inside it: unwind 1 to lead 10 is one zone of all
    nine spans (the lead roller ends the section; beyond it is the boundary, no span)."""
    line = ewl_line()
    zones = tension_zones(line)
    assert len(zones) == 1
    zone = zones[0]
    assert (zone.upstream.name, zone.downstream.name) == ("unwind 1", "lead 10")
    assert zone.span_names == tuple(f"span {n}" for n in range(1, 10))
    assert [d.name for d in zone.dancers] == ["dancer 4"]
    assert what_sets(zone) == "the loading of dancer 4"


def test_the_full_line_has_four_zones_split_at_its_driven_rollers_and_its_nip():
    """examples/full-line: the S-wrap's two rolls and the nip (a speed-setting kind) split the line into the
    dancer's zone, the S-wrap's inner span, the process zone and the rewind's zone; every span
    is in exactly one zone, in web order."""
    line = load_line(FULL_LINE / "line.toml")
    zones = tension_zones(line)
    assert [(z.upstream.name, z.downstream.name) for z in zones] == [
        ("unwind 1", "pull 5"), ("pull 5", "pull 6"), ("pull 6", "nip 10"), ("nip 10", "rewind 13")]
    assert [z.span_names for z in zones] == [
        ("span 1", "span 2", "span 3", "span 4"), ("span 5",), ("span 6", "span 7", "span 8", "span 9"),
        ("span 10", "span 11", "span 12")]
    assert [s for z in zones for s in z.span_names] == [s.name for s in line.spans]
    assert [r.name for r in zones[2].rollers] == ["idler 7", "load cell 8", "idler 9"]
    assert zone_of_span(line, "span 8").number == 3
    assert zones[2].name == "zone 3: pull 6 to nip 10"
    assert line.element("nip 10").kind == "nip" and sets_speed(line.element("nip 10"))


def test_what_sets_each_zone_of_the_full_line():
    """With the start-up's controllers: the dancer loads zone 1, the draw of the speed-held S-wrap
    rolls sets zone 2, load cell 8's loop on the nip's speed zone 3 (the cell inside the zone),
    the rewind's taper tension zone 4."""
    line, scenario = load_scenario(FULL_LINE / "startup.toml")
    said = [what_sets(z, scenario) for z in tension_zones(line)]
    assert said == ["the loading of dancer 3", "the draw 1 / 1 of pull 6 over pull 5",
                    "the load-cell loop of load cell 8 on nip 10", "the taper tension of rewind 13"]


def test_what_sets_names_a_winder_without_taper_and_a_direct_one():
    """A winder_tension rewind without taper holds its winder tension; with a load cell in its
    zone (direct control) the answer says the cell trims it. A load-cell loop whose cell sits in
    another zone does not set this one."""
    import dataclasses

    from webline.control import WinderTension

    line, scenario = load_scenario(FULL_LINE / "startup.toml")
    zone = tension_zones(line)[3]
    flat = dataclasses.replace(scenario, control={**scenario.control, "rewind 13": WinderTension(tension=70.0)})
    assert what_sets(zone, flat) == "the winder tension of rewind 13"
    direct = dataclasses.replace(scenario, control={**scenario.control, "rewind 13": WinderTension(
        tension=70.0, taper=0.3, load_cell="load cell 8", kp=0.01)})
    assert what_sets(zone, direct) == "the taper tension of rewind 13, trimmed by load cell 8"
    assert what_sets(tension_zones(line)[1], scenario) == "the draw 1 / 1 of pull 6 over pull 5"


def test_a_section_between_two_driven_rollers_is_one_zone():
    """A section that opens and closes at driven rollers (roller A, idler, roller C) is one zone."""
    zones = tension_zones(idler_section())
    assert len(zones) == 1 and zones[0].span_names == ("span a", "span b")
    assert zones[0].upstream.name == "roller A" and zones[0].downstream.name == "roller C"


def test_an_unknown_span_is_an_error_with_close_matches():
    from webline.errors import LineDefinitionError

    with pytest.raises(LineDefinitionError, match="span a"):
        zone_of_span(idler_section(), "span z")


def test_the_zone_plot_draws_each_zones_spans_in_the_given_unit(tmp_path):
    """One axes per zone, each with that zone's spans; the plotted values are the run's tensions
    divided by the unit's factor (here N per lbf: lbf on the left, N on the right axis)."""
    line = idler_section()
    scenario = Scenario(profile=SpeedProfile([(0.0, 1.0)]), duration=0.05, control=ideal_control(1.0, 1.001),
                        initial_tension=90.0, dt=1e-3, output_interval=1e-3)
    result = simulate(line, scenario)
    lbf = 4.4482216152605
    fig = zone_tensions_figure(result, "lbf", lbf)
    primary = [ax for ax in fig.axes if ax.get_ylabel() == "tension [lbf]"]
    assert len(primary) == 1
    lines = {ln.get_label(): ln.get_ydata() for ln in primary[0].get_lines()}
    assert set(lines) == {"span a", "span b"}
    assert np.array_equal(lines["span b"], result.tension("span b") / lbf)
    path = plot_zone_tensions(result, tmp_path / "zones.png", "N", 1.0)
    assert path.stat().st_size > 1000


def test_webline_run_writes_the_zone_plot_in_the_inputs_tension_unit(tmp_path, monkeypatch):
    """`webline run` on the full line writes tension_zones.png as part of its output set, drawn in
    the unit the files give their tensions in (lbf here: the dancer's loading, the set tensions)."""
    import json

    from typer.testing import CliRunner

    import webline.plots
    from webline.cli import app

    units = []
    original = webline.plots.plot_zone_tensions
    monkeypatch.setattr(webline.plots, "plot_zone_tensions",
                        lambda result, path, unit, factor: units.append((unit, factor)) or original(result, path, unit,
                                                                                                    factor))
    out = tmp_path / "run"
    done = CliRunner().invoke(app, ["run", str(FULL_LINE / "startup.toml"), "-o", str(out), "--duration", "1 s",
                                    "-q"], catch_exceptions=False)
    assert done.exit_code == 0, done.output
    assert units == [("lbf", pytest.approx(4.4482216152605, rel=1e-15))]
    assert (out / "tension_zones.png").stat().st_size > 1000
    assert "tension_zones.png" in json.loads((out / "manifest.json").read_text())["files"]
