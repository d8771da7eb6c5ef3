"""Values: batched against single, against differences of themselves, and invariants."""

import numpy as np
import pytest

import nullspace
from conftest import configurations

BUNDLE = [
    "position",
    "jacobian",
    "task_hessians",
    "det_jjt",
    "manipulability",
    "manipulability_gradient",
    "manipulability_hessian",
    "criterion",
    "criterion_gradient",
    "criterion_hessian",
    "null_basis",
]


def test_shapes_follow_the_table(arm):
    n, m, r = arm.n, arm.m, arm.r
    e = arm.evaluate(configurations(arm, 1)[0])
    expected = {
        "position": (m,),
        "jacobian": (m, n),
        "task_hessians": (m, n, n),
        "manipulability_gradient": (n,),
        "manipulability_hessian": (n, n),
        "null_basis": (n, r),
        "lambda": (m,),
        "g": (r,),
        "reduced_hessian": (r, r),
        "singular_values": (m,),
    }
    for k, shape in expected.items():
        assert np.shape(e[k]) == shape, k
    assert isinstance(e["manipulability"], float) and e.reason is None


def test_batched_equals_single_bit_for_bit(arm):
    q = configurations(arm, 64, seed=1)
    batch = arm.evaluate(q)
    for i in (0, 17, 63):
        one = arm.evaluate(q[i])
        for k, v in one.items():
            np.testing.assert_array_equal(batch[k][i], v, err_msg=k)


def test_a_singular_row_is_nan_where_undefined_and_says_why(paper):
    q = np.array([[0.3, 1.0, -0.5], [0.0, 0.0, 0.0]])
    e = paper.evaluate(q)
    assert np.isfinite(e["lambda"][0]).all() and np.isnan(e["lambda"][1]).all()
    assert e["manipulability"][1] == 0.0
    assert e.reasons[0] is None and "singularity" in e.reasons[1]
    one = paper.evaluate(q[1])
    assert one["lambda"] is None and one["manipulability"] == 0.0 and "singularity" in one.reason


def test_the_jacobian_is_the_derivative_of_the_position(arm):
    h = 1e-6
    for q in configurations(arm, 5, seed=2):
        J = arm.evaluate(q)["jacobian"]
        plus = arm.evaluate(q + h * np.eye(arm.n))["position"]
        minus = arm.evaluate(q - h * np.eye(arm.n))["position"]
        fd = ((plus - minus) / (2 * h)).T
        assert np.abs(fd - J).max() < 1e-7 * max(1.0, np.abs(J).max())


def test_gradient_and_hessian_of_h_are_its_derivatives(arm):
    h = 1e-6
    for q in configurations(arm, 5, seed=3):
        e = arm.evaluate(q)
        if e.reason is not None:
            continue
        steps = h * np.eye(arm.n)
        hp, hm = arm.evaluate(q + steps), arm.evaluate(q - steps)
        grad = (hp["manipulability"] - hm["manipulability"]) / (2 * h)
        hess = (hp["manipulability_gradient"] - hm["manipulability_gradient"]) / (2 * h)
        scale = max(1.0, np.abs(e["manipulability_hessian"]).max())
        assert np.abs(grad - e["manipulability_gradient"]).max() < 1e-6 * scale
        assert np.abs(hess - e["manipulability_hessian"]).max() < 1e-5 * scale


def test_the_null_basis_spans_the_null_space(arm):
    e = arm.evaluate(configurations(arm, 200, seed=4))
    jz = np.einsum("kmn,knr->kmr", e["jacobian"], e["null_basis"])
    scale = np.abs(e["jacobian"]).max(axis=(1, 2))[:, None, None] * np.abs(e["null_basis"]).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(jz) <= 1e-12 * np.maximum(scale, 1.0))
    z = e["orthonormal_null_basis"]
    ok = ~np.isnan(z).any(axis=(1, 2))
    ztz = np.einsum("knr,kns->krs", z[ok], z[ok])
    assert np.abs(ztz - np.eye(arm.r)).max() < 1e-12


def test_jacobian_dot_is_the_derivative_of_j_along_qd(arm):
    h = 1e-6
    for q in configurations(arm, 3, seed=5):
        qd = np.linspace(-1.0, 1.0, arm.n)
        e = arm.evaluate(q, qd=qd)
        fd = (arm.evaluate(q + h * qd)["jacobian"] - arm.evaluate(q - h * qd)["jacobian"]) / (2 * h)
        assert np.abs(fd - e["jacobian_dot"]).max() < 1e-7 * max(1.0, np.abs(fd).max())
        np.testing.assert_allclose(e["bias_acceleration"], e["jacobian_dot"] @ qd, atol=1e-12)


def test_a_subset_is_the_same_values(arm):
    q = configurations(arm, 10, seed=6)
    some = arm.evaluate(q, quantities=BUNDLE)
    assert list(some) == BUNDLE
    everything = arm.evaluate(q)
    for k in BUNDLE:
        np.testing.assert_array_equal(some[k], everything[k])


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.evaluate([0.0, 0.0]), "3 joints"),
        (lambda a: a.evaluate(np.zeros((4, 5))), "3 joints"),
        (lambda a: a.evaluate(np.zeros((0, 3))), "q: 0 values"),
        (lambda a: a.evaluate(np.zeros((2, 2, 3))), "shape"),
        (lambda a: a.evaluate([0.0, float("inf"), 0.0]), "not finite"),
        (lambda a: a.evaluate(["a", "b", "c"]), "numbers"),
        (lambda a: a.evaluate([0.0, 0.0, 0.0], quantities=["jacobain"]), "no quantity is named `jacobain`"),
        (lambda a: a.evaluate([0.0, 0.0, 0.0], quantities=["jacobian_dot"]), "without qd"),
        (lambda a: a.evaluate(np.zeros((2, 3)), qd=np.zeros((3, 3))), "qd: 3 rows, but q has 2"),
    ],
)
def test_bad_configurations_raise_argument_errors(paper, call, match):
    with pytest.raises(nullspace.ArgumentError, match=match):
        call(paper)


def test_a_large_batch_runs_and_agrees_with_its_rows():
    arm = nullspace.Arm(joints=[nullspace.revolute(1.0 - 0.1 * k) for k in range(7)])
    q = configurations(arm, 20000, seed=7)
    e = arm.evaluate(q, quantities=["manipulability", "null_basis"])
    assert e["null_basis"].shape == (20000, 7, 5)
    np.testing.assert_array_equal(e["manipulability"][12345], arm.evaluate(q[12345])["manipulability"])
