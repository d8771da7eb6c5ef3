"""Arm.optimize: the CLI's optimiser from keywords, on the paper's arm and a 4R arm."""

import pickle

import pytest

import nullspace
from conftest import EXAMPLES


@pytest.fixture(scope="module")
def paper():
    return nullspace.Arm.from_toml(EXAMPLES / "paper.toml")


def test_optimize_returns_the_optimal_arm_and_its_trace(paper):
    best = paper.optimize({"a3": (1.5, 3.0)}, restarts=1, iterations=15)
    assert isinstance(best, nullspace.Optimum)
    a3 = best.values["a3"]
    assert 1.5 <= a3 <= 3.0
    # the optimum is an arm whose third link is the optimal length, and it pickles
    assert best.arm.joints[2].a == pytest.approx(a3)
    assert pickle.loads(pickle.dumps(best.arm)) == best.arm
    assert best.terms["two_stage_margin"] == best.objective > 0
    assert best.terms["sfs_fraction"] is None
    # the best of the trace is the answer
    assert max(o for *_, o in best.trace) == best.objective
    assert all(r == 0 for r, *_ in best.trace)


def test_optimize_is_deterministic_and_the_clis(paper, tmp_path):
    kw = dict(vary={"a2": (2.0, 3.0), "a3": (1.5, 3.0)}, restarts=2, iterations=6)
    a, b = paper.optimize(**kw), paper.optimize(**kw)
    assert a.trace == b.trace
    assert paper.optimize(**kw, seed=3).trace[0] != a.trace[0]


def test_the_gradient_method_on_start_h(paper):
    best = paper.optimize({"a3": (0.5, 4.0)}, objective="start_h", method="gradient", restarts=1)
    # H at the two-stage start grows with the third link here: the bound
    assert best.values["a3"] == pytest.approx(4.0, abs=1e-6)
    assert best.terms["start_h"] == best.objective
    with pytest.raises(nullspace.ArgumentError, match="needs a differentiable objective"):
        paper.optimize({"a3": (0.5, 4.0)}, method="gradient")
    with pytest.raises(nullspace.ArgumentError, match="method"):
        paper.optimize({"a3": (0.5, 4.0)}, method="newton")


def test_optimize_a_4r_arm_with_a_weighted_objective():
    arm = nullspace.Arm.from_toml(EXAMPLES / "four_r.toml")
    best = arm.optimize(
        {"a4": (0.3, 1.0)},
        objective="two_stage_margin + 0.5 * sfs_fraction",
        circle=(0.3, 2.0),
        restarts=1,
        iterations=4,
        grid=16,
    )
    t = best.terms
    assert best.objective == pytest.approx(t["two_stage_margin"] + 0.5 * t["sfs_fraction"])
    frame = best.to_pandas() if _has("pandas") else None
    if frame is not None:
        assert list(frame.columns) == ["restart", "evaluation", "a4", "objective"]
        assert len(frame) == len(best.trace)


def _has(module):
    try:
        __import__(module)
        return True
    except ImportError:
        return False


@pytest.mark.parametrize(
    "kw, error, says",
    [
        (dict(vary={"a9": (1, 2)}), nullspace.ArgumentError, "vary: `a9`: the arm has joints 1 to 3"),
        (dict(vary={"a2": (3, 1)}), nullspace.ArgumentError, "LO (3) must be below HI (1)"),
        (dict(vary={"a2": 1.0}), nullspace.ArgumentError, "vary['a2']: give (lo, hi)"),
        (dict(vary={}), nullspace.ArgumentError, "vary: give a mapping"),
        (dict(vary={"a2": (1, 2)}, objective="margin"), nullspace.ArgumentError, "`margin` is no objective"),
        (dict(vary={"a2": (1, 2)}, restarts=0), nullspace.ArgumentError, "restarts"),
        (dict(vary={"a2": (1, 2)}, circle=(1, 3), line=(1, 0, 2, 0)), nullspace.ArgumentError, "not both"),
    ],
)
def test_bad_keywords_are_refused_by_name(paper, kw, error, says):
    with pytest.raises(error, match=None) as e:
        paper.optimize(**kw)
    assert says in str(e.value)
