"""Jupyter: the compact reprs of Line, Scenario and Result, and the example notebook
examples/notebook/ewl-startup.ipynb run top to bottom in a fresh kernel (nbclient, ipykernel)."""

from __future__ import annotations

from pathlib import Path

import pytest

from webline.examples.ewl import ewl_line, ewl_startup_scenario

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "notebook" / "ewl-startup.ipynb"
#: A summary line a terminal shows whole (the dataclass repr of the EWL is over 4,000 characters).
SHORT = 300


def test_line_and_scenario_reprs_are_short_and_name_the_elements():
    """repr(Line) is one line under SHORT characters giving the rollers, spans and the path's ends;
    its notebook table has one row per element (10 rollers + 9 spans), names escaped."""
    line, scenario = ewl_line(), ewl_startup_scenario()
    text = repr(line)
    assert len(text) < SHORT and "\n" not in text
    assert "10 rollers, 9 spans" in text and "unwind 1" in text and "lead 10" in text
    html = line._repr_html_()
    assert html.count("<tr>") == 1 + len(line.elements)  # header + one per element
    assert all(f"<td>{element.name}</td>" in html for element in line.elements)
    text = repr(scenario)
    assert len(text) < SHORT and "400 FPM" in text and "SpeedLoop" in text and "DancerTrim" in text
    assert "DancerTrim(" in scenario._repr_html_() and "SpeedLoop(" in scenario._repr_html_()


def test_result_repr_is_short_and_gives_samples_states_and_status():
    """repr(Result) is one line naming the samples, the states and how the run ended; its notebook table
    gives each roller's speed in FPM and each span's tension in lbf (a 0.2 s start-up: all at rest)."""
    from webline import simulate

    result = simulate(ewl_line(), ewl_startup_scenario(duration=0.2))
    text = repr(result)
    assert len(text) < SHORT and "\n" not in text
    assert f"{len(result.time)} samples" in text and f"{len(result.compiled.state_names)} states" in text
    assert "finished" in text
    html = result._repr_html_()
    line = result.compiled.line
    assert html.count("speed [FPM]") == len(line.rollers) and html.count("tension [lbf]") == len(line.spans)


def test_example_notebook_runs_top_to_bottom(tmp_path):
    """Every cell of the example notebook executes without an error in a fresh kernel, from the
    notebook's own folder (as Jupyter runs it); the line, scenario and result cells show the
    compact HTML tables, and the last cell writes the report."""
    nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install '.[test]')")
    nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install '.[test]')")
    pytest.importorskip("ipykernel", reason="ipykernel is not installed (pip install '.[test]')")
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    # run in a copy of the examples' layout, so the report the notebook writes stays out of the checkout
    work = tmp_path / "examples"
    (work / "notebook").mkdir(parents=True)
    (work / "ewl").symlink_to(NOTEBOOK.parents[1] / "ewl")
    client = nbclient.NotebookClient(notebook, timeout=900, kernel_name="python3",
                                     resources={"metadata": {"path": str(work / "notebook")}})
    client.execute()
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    shown = [o["data"]["text/html"] for o in outputs if o.output_type == "execute_result" and "text/html" in o.get("data", {})]
    assert sum("webline-repr" in html for html in shown) == 3  # line, scenario, result
    assert (work / "notebook" / "out" / "ewl-startup-report.html").stat().st_size > 1_000_000


def test_compact_repr_leaves_sweep_fingerprints_seeing_every_value():
    """A sweep's fingerprint (resume refuses a changed sweep) is made from every field of the line and
    the scenario, not from their short repr: two EWL lines differing only in idler 9's cof share a
    repr but not the fingerprint text; the text is the dataclass repr, so fingerprints of sweeps
    stored before the short repr stay valid."""
    from dataclasses import replace

    from webline import Line
    from webline.sweep.spec import every_field

    line = ewl_line()
    elements = [replace(e, cof=0.12) if e.name == "idler 9" else e for e in line.elements]
    changed = Line(web=line.web, elements=elements, name=line.name)
    assert repr(changed) == repr(line)
    assert every_field(changed) != every_field(line) and "cof=0.12" in every_field(changed)
    assert every_field(line) == f"Line(web={line.web!r}, elements={line.elements!r}, name={line.name!r})"
