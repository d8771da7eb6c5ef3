"""Arms and studies pickle, so that they go to multiprocessing, concurrent.futures or a
cluster, and come back equal."""

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import nullspace
from conftest import EXAMPLES, configurations, five_r_limits


def test_arms_pickle_to_equal_arms_that_evaluate_alike():
    named = nullspace.Arm(
        joints=[nullspace.revolute(1.2), nullspace.prismatic("d", theta=0.4, limits=(0.1, 0.9)), nullspace.revolute(0.8), nullspace.revolute(0.5)],
        task="position",
        criterion="inverse_condition",
        parameters={"d": 0.6},
        name="Rprr",
    )
    for arm in [named, five_r_limits(), nullspace.Arm.from_toml(EXAMPLES / "four_r.toml")]:
        again = pickle.loads(pickle.dumps(arm))
        assert again == arm and hash(again) == hash(arm)
        assert (again.name, again.joints, again.parameters, again.criterion) == (arm.name, arm.joints, arm.parameters, arm.criterion)
        q = configurations(arm, 20)
        a, b = arm.evaluate(q), again.evaluate(q)
        for k in a:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    # equality can fail: another link length is another arm
    other = nullspace.Arm(joints=[nullspace.revolute(1.2)] * 3)
    assert other != nullspace.Arm(joints=[nullspace.revolute(1.3)] * 3) and other != "arm"


def test_a_study_pickles_with_its_results_and_writes_after(tmp_path):
    arm = five_r_limits()
    study = arm.analyze(target=(2.0, 0.5), circle=(0.3, 2.0), grid=16)
    again = pickle.loads(pickle.dumps(study))
    assert again == study
    assert again.to_dict() == study.to_dict() and again.tables() == study.tables()
    assert [p.h for p in again.critical_points] == [p.h for p in study.critical_points]
    # the figures come from the analysis run again: the same study, other timings
    names = again.write(tmp_path, report=False)
    assert "fig3_sfs" in names and (tmp_path / "study.json").stat().st_size > 0
    import json

    written = json.loads((tmp_path / "study.json").read_text())
    assert written["critical_points"] == study.to_dict()["critical_points"]
    assert written["tracking"] == study.to_dict()["tracking"]


def _evaluate_in_a_worker(arm: nullspace.Arm) -> float:
    return float(arm.evaluate(np.full(arm.n, 0.3))["manipulability"])


def test_an_arm_goes_to_another_process():
    arms = [nullspace.Arm(joints=[nullspace.revolute(a), nullspace.revolute(1.0), nullspace.revolute(0.7)]) for a in (0.8, 1.5)]
    # spawn: a fresh interpreter, so the arm crosses as its pickle (and no rayon pool is forked)
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as pool:
        there = list(pool.map(_evaluate_in_a_worker, arms))
    assert there == [_evaluate_in_a_worker(a) for a in arms]
