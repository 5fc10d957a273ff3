"""Dask (a LocalCluster) and the local process pool give the same key figures."""

from __future__ import annotations

import pandas as pd
import pytest

from sweep_cases import write_sweep
from webline.sweep import DaskExecutor, ProcessExecutor, load_results, read_sweep, run_sweep

pytest.importorskip("dask.distributed")


def test_dask_local_cluster_gives_the_process_pool_figures(tmp_path):
    plan = read_sweep(write_sweep(tmp_path))
    pool = ProcessExecutor(workers=1, threads=2)
    try:
        run_sweep(plan, tmp_path / "pool", executor=pool)
    finally:
        pool.close()
    dask = DaskExecutor(local_workers=2, threads=1)
    try:
        report = run_sweep(plan, tmp_path / "dask", executor=dask)
    finally:
        dask.close()
    assert report.chunks_run == len(plan.chunks())
    a = load_results(tmp_path / "pool").drop(columns=["session"])
    b = load_results(tmp_path / "dask").drop(columns=["session"])
    assert (a["status"] == "finished").all()
    # exactly equal: each scenario's numbers do not depend on where it ran
    pd.testing.assert_frame_equal(a, b, check_exact=True)
