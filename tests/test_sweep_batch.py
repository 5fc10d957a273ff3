"""The batched engine gives each scenario exactly the numbers of its single run.

Each scenario of a batch is integrated by the engine's own compiled loop
(``integrate_rk4``) on the arrays ``compile_line`` built for it, with the step and save
interval ``simulate`` would choose; the key figures are reduced from the same saved
samples and slip events. So the comparison is exact: bit for bit, no tolerance
(NaN where a figure does not exist, e.g. the sliding distance of a roller without a
slip model, on both sides).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sweep_cases import write_sweep
from webline import simulate
from webline.sweep.batch import RF_EVENTS, RF_ONSET_MODE, figures_from_result
from webline.sweep.engine import prepare, run_prepared
from webline.sweep.runner import InlineExecutor, figure_columns, run_chunk
from webline.sweep.spec import read_sweep


@pytest.fixture(scope="module")
def plan(tmp_path_factory):
    return read_sweep(write_sweep(tmp_path_factory.mktemp("sweep")))


@pytest.fixture(scope="module")
def singles(plan):
    return [figures_from_result(simulate(*plan.build(s))) for s in range(plan.size)]


def test_batched_figures_equal_single_runs_bit_for_bit(plan, singles):
    prepared = [prepare(*plan.build(s)) for s in range(plan.size)]
    batched = run_prepared(prepared, threads=2)
    for s, ((rf, sf, outcome), (rf1, sf1, outcome1)) in enumerate(zip(batched, singles)):
        assert np.array_equal(rf, rf1, equal_nan=True), f"scenario {s}: roller figures differ"
        assert np.array_equal(sf, sf1), f"scenario {s}: span figures differ"
        assert outcome[0] == 0 and outcome[1] == outcome1[1] and outcome[3] == outcome1[3]
        assert outcome[4] == outcome1[4], "slip event counts differ"


def test_the_sweep_does_exercise_slip(plan, singles):
    """Idler 9 slips at COF 0.1 with the heavy weight (so onset and events are compared too)."""
    idler9 = [r.name for r in plan.line.rollers].index("idler 9")
    cof = plan.table["idler 9.cof [-]"]
    weight = plan.table["idler 9.band_brake.weight [N]"]
    slipped = [s for s in range(plan.size) if singles[s][0][idler9, RF_ONSET_MODE] != 0]
    assert slipped and all(cof[s] == 0.1 and weight[s] > 0 for s in slipped)
    assert all(singles[s][0][idler9, RF_EVENTS] >= 1 for s in slipped)


def test_a_scenario_alone_equals_the_same_scenario_in_a_batch(plan):
    """Batch composition and thread count do not change a scenario's numbers."""
    prepared = [prepare(*plan.build(s)) for s in range(plan.size)]
    alone = run_prepared([prepared[5]], threads=1)[0]
    together = run_prepared(prepared, threads=2)[5]
    for a, b in zip(alone, together):
        assert np.array_equal(a, b, equal_nan=True)


def test_stored_rows_carry_the_single_run_figures(plan, singles):
    output = run_chunk(plan, 0, list(range(plan.size)), threads=2)
    columns = figure_columns(plan)
    idler9 = [r.name for r in plan.line.rollers].index("idler 9")
    span9 = [s.name for s in plan.line.spans].index("span 9")
    for row, (rf, sf, _) in zip(output.rows, singles):
        assert row["status"] == "finished" and row["message"] == ""
        assert set(columns) <= set(row)
        assert row["min speed idler 9 [m/s]"] == rf[idler9, 0]
        assert row["max tension span 9 [N]"] == sf[span9, 1]
        assert np.array_equal(row["slip onset time idler 9 [s]"], rf[idler9, 4], equal_nan=True)


def test_stacks_of_different_topologies_run_in_separate_batches(plan):
    """A swept slip model changes the state layout: the engine groups by shape."""
    line, scenario = plan.build(0)
    items = [prepare(line, scenario), prepare(line, dataclasses.replace(scenario, slip_model="none"))]
    assert items[0].shape_key != items[1].shape_key
    out = run_prepared(items, threads=2)
    single = figures_from_result(simulate(line, dataclasses.replace(scenario, slip_model="none")))
    assert np.array_equal(out[1][1], single[1])


def test_inline_executor_yields_every_chunk(plan):
    outputs = list(InlineExecutor(2).map(plan, list(enumerate(plan.chunks()))))
    assert sorted(r["scenario"] for o in outputs for r in o.rows) == list(range(plan.size))
