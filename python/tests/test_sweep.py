"""Design sweeps from Python: the CLI's CSV row for row, locally and on a Dask cluster of
two worker processes on the loopback interface."""

import subprocess

import pytest

import nullspace
from conftest import cli, peer

GRID = {1: [1.0, 1.2], 3: [0.6, 0.8]}


def _arm():
    # not the paper's: a 4R arm, r = 2 (the SFS fraction is sampled)
    return nullspace.Arm(joints=[nullspace.revolute(a) for a in (1.1, 0.9, 0.7, 0.5)])


def _same(a, b):
    import pandas as pd

    assert list(a.columns) == list(b.columns)
    plain = lambda xs: [None if pd.isna(v) else v for v in xs]
    for c in a.columns:
        assert plain(a[c].tolist()) == plain(b[c].tolist()), c


def test_a_local_sweep_is_the_clis_csv(tmp_path):
    pd = peer("pandas")
    arm = _arm()
    frame = nullspace.sweep(arm, GRID, circle=(0.3, 1.8), grid=16)
    assert list(frame.columns) == ["design", "a1", "a2", "a3", "a4"] + nullspace.SWEEP_COLUMNS
    assert len(frame) == 4 and frame["a1"].tolist() == [1.0, 1.0, 1.2, 1.2] and frame["a3"].tolist() == [0.6, 0.8, 0.6, 0.8]
    assert frame["two_stage_outcome"].dtype == "category" and frame["closed"].dtype == "boolean"
    toml = tmp_path / "arm.toml"
    toml.write_text(arm.to_toml())
    out = tmp_path / "sweep.csv"
    subprocess.run(
        [cli(), "sweep", str(toml), "--link", "1=1.0:1.2:2", "--link", "3=0.6:0.8:2", "--circle", "0.3,1.8", "--grid", "16", "--out", str(out), "--quiet"],
        check=True,
    )
    written = pd.read_csv(out, dtype={"two_stage_outcome": "category", "closed": "boolean", "error": "string"})
    _same(frame, written)


def test_a_dask_sweep_is_the_local_one():
    distributed = peer("distributed")
    arm = _arm()
    local = nullspace.sweep(arm, GRID, circle=(0.3, 1.8), grid=16)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None)
    try:
        with distributed.Client(cluster) as client:
            remote = nullspace.sweep(arm, GRID, circle=(0.3, 1.8), grid=16, client=client)
            # the work ran in the workers' processes
            assert len(client.scheduler_info()["workers"]) == 2
    finally:
        cluster.close()
    _same(local, remote)


def test_bad_designs_are_refused():
    with pytest.raises(nullspace.ArgumentError, match="designs: link 7"):
        nullspace.sweep(_arm(), {7: [1.0]})
    with pytest.raises(nullspace.ArgumentError, match="designs"):
        nullspace.sweep(_arm(), [])
