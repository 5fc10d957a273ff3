"""Sweep files: what they produce, and one clear error per kind of mistake."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from sweep_cases import SWEEP, edit, write_sweep
from webline.cli import app
from webline.files import FileFormatError
from webline.sweep import read_sweep
from webline.units import FPM, LBF


def test_grid_of_units_and_ranges(tmp_path):
    plan = read_sweep(write_sweep(tmp_path))
    assert plan.size == 8 and len(plan.chunks()) == 3
    assert plan.parameter_columns == ["idler 9.cof [-]", "profile.top_speed [m/s]", "idler 9.band_brake.weight [N]"]
    assert sorted(set(plan.table["profile.top_speed [m/s]"])) == [200 * FPM, 400 * FPM]
    assert sorted(set(plan.table["idler 9.band_brake.weight [N]"])) == [0.0, 3.4 * LBF]
    line, scenario = plan.build(7)
    assert line.element("idler 9").cof == 0.30 and line.element("idler 9").band_brake.weight == 3.4 * LBF
    assert scenario.profile.top_speed == 400 * FPM and scenario.duration == 2.0
    assert scenario.slip_model == "stick_slip"
    assert line.element("idler 8").cof == 0.24  # untouched elements stay as in the base


def test_zip_step_ranges_and_latin_hypercube(tmp_path):
    text = edit(SWEEP, 'values = ["0 lbf", "3.4 lbf"]', 'uniform = { low = "0 lbf", high = "3.4 lbf" }')
    text = edit(text, 'range = { start = "200 fpm", stop = "400 fpm", num = 2 }',
                'range = { start = "200 fpm", stop = "400 fpm", step = "200 fpm" }')
    text = edit(text, "chunk_size = 3", 'chunk_size = 3\ncombine = "zip"\nsamples = 10\nsampling = "latin_hypercube"\nseed = 1')
    plan = read_sweep(write_sweep(tmp_path, text))
    assert plan.size == 2 * 10  # two zipped grid points, ten draws each
    weights = plan.table["idler 9.band_brake.weight [N]"][:10]
    # Latin hypercube: one draw in each tenth of the range
    assert sorted(int(w / (3.4 * LBF) * 10) for w in weights) == list(range(10))
    assert read_sweep(write_sweep(tmp_path, text)).table == plan.table  # seeded: reproducible


BAD = [
    ('name = "idler 9.cof"', 'name = "idler 99.cof"', "parameter[1] 'idler 99.cof'", "did you mean 'idler 9'"),
    ('name = "idler 9.cof"', 'name = "idler 9.coff"', "parameter[1] 'idler 9.coff'", "did you mean 'cof'"),
    ('name = "profile.top_speed"', 'name = "profile.top_sped"', "parameter[2]", "did you mean 'top_speed'"),
    ('start = "200 fpm"', 'start = "200 lbf"', "parameter[2] 'profile.top_speed'.range.start",
     "'200 lbf' is a force, but this field is a speed"),
    ('num = 2 }', 'num = 0 }', "parameter[2] 'profile.top_speed'.range.num", "the range is empty"),
    ('values = [0.10, 0.30]', 'values = []', "parameter[1] 'idler 9.cof'.values", "non-empty array"),
    ('values = [0.10, 0.30]', 'values = [0.10, -0.30]', "parameter[1] 'idler 9.cof'.values[2]", "-0.3"),
    ('rollers = ["idler 9", "idler 8"]', 'rollers = ["idler 9", "idlr 8"]', "keep.rollers[2]", "did you mean 'idler 8'"),
    ('[keep]', '[keep]\nfigures = ["sliding_distanse"]', "keep.figures[1]", "did you mean 'sliding_distance'"),
    ('chunk_size = 3', 'chunk_size = 3\ncombine = "zipp"', "combine", "did you mean 'zip'"),
    ('values = ["0 lbf", "3.4 lbf"]', 'uniform = { low = "3 lbf", high = "1 lbf" }',
     "parameter[3] 'idler 9.band_brake.weight'.uniform", "the range is empty"),
    ('chunk_size = 3', 'chunk_size = 3\nparameters = 1', "parameters", "did you mean 'parameter'"),
]


@pytest.mark.parametrize(("old", "new", "where", "what"), BAD, ids=[b[2] + ": " + b[3] for b in BAD])
def test_invalid_sweep_files_name_the_entry(tmp_path, old, new, where, what):
    path = write_sweep(tmp_path, edit(SWEEP, old, new))
    with pytest.raises(FileFormatError) as error:
        read_sweep(path)
    message = str(error.value)
    assert message.startswith(str(path)), message
    assert where in message and what in message, message


def test_the_command_reports_a_bad_sweep_file_in_one_line(tmp_path):
    path = write_sweep(tmp_path, edit(SWEEP, 'name = "idler 9.cof"', 'name = "idler 9.cof_"'))
    result = CliRunner().invoke(app, ["sweep", str(path), "-o", str(tmp_path / "out")])
    assert result.exit_code == 1
    assert "parameter[1] 'idler 9.cof_'" in result.output and "did you mean 'cof'" in result.output
    assert not (tmp_path / "out").exists()


def test_sweep_plot_draws_a_line_plot_and_a_heat_map(tmp_path):
    path = write_sweep(tmp_path)
    folder = tmp_path / "out"
    runner = CliRunner()
    assert runner.invoke(app, ["sweep", str(path), "-o", str(folder), "--workers", "0"]).exit_code == 0
    line = runner.invoke(app, ["sweep-plot", str(folder), "--figure", "sliding distance idler 9", "-o",
                               str(tmp_path / "line.png")])
    assert line.exit_code == 0, line.output
    heat = runner.invoke(app, ["sweep-plot", str(folder), "--x", "idler 9.cof", "--y", "idler 9.band_brake.weight",
                               "-o", str(tmp_path / "map.png")])
    assert heat.exit_code == 0, heat.output
    assert (tmp_path / "line.png").stat().st_size > 1000 and (tmp_path / "map.png").stat().st_size > 1000
    wrong = runner.invoke(app, ["sweep-plot", str(folder), "--figure", "slidng distance idler 9"])
    assert wrong.exit_code == 1 and "did you mean" in wrong.output


def test_zip_needs_lists_of_one_length(tmp_path):
    text = edit(SWEEP, 'values = [0.10, 0.30]', 'values = [0.10, 0.20, 0.30]')
    path = write_sweep(tmp_path, edit(text, "chunk_size = 3", 'chunk_size = 3\ncombine = "zip"'))
    with pytest.raises(FileFormatError, match="'zip' needs lists of one length"):
        read_sweep(path)
