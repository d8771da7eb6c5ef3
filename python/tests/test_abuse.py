"""evaluate under abuse: every numeric dtype and memory layout numpy offers, the wrong
shapes and values, many threads at once; typed exceptions, and the interpreter usable."""

import threading

import numpy as np
import pytest

import nullspace
from conftest import EXAMPLES


@pytest.fixture(scope="module")
def arm():
    return nullspace.Arm.from_toml(EXAMPLES / "four_r.toml")


@pytest.fixture(scope="module")
def q(arm):
    return np.random.default_rng(7).uniform(-3.0, 3.0, (64, arm.n))


def test_dtypes_and_layouts_give_the_float64_answer(arm, q):
    want = arm.evaluate(q)["manipulability"]
    rounded = np.round(q)
    for given, expect in [
        (q.astype(np.float32), arm.evaluate(q.astype(np.float32).astype(np.float64))),
        (rounded.astype(np.int64), arm.evaluate(rounded)),
        (np.asfortranarray(q), None),
        (np.repeat(q, 2, axis=0)[::2], None),  # non-contiguous rows
        (q.astype(object), None),
        (q.tolist(), None),
    ]:
        got = arm.evaluate(given)["manipulability"]
        ref = want if expect is None else expect["manipulability"]
        np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize(
    "bad, says",
    [
        (lambda q: q.astype(np.complex128), "complex values"),
        (lambda q: q[:0], "0 values"),
        (lambda q: q[:, :3], "but the arm has 4 joints"),
        (lambda q: q[None], "shape (1, 64, 4)"),
        (lambda q: np.where(np.arange(64)[:, None] == 5, np.nan, q), "NaN is not finite"),
        (lambda q: np.where(np.arange(64)[:, None] == 9, np.inf, q), "inf is not finite"),
        (lambda q: np.array([["a"] * 4]), "not an array of numbers"),
        (lambda q: [[1.0, 2.0], [3.0]], "not an array of numbers"),
    ],
)
def test_bad_arrays_raise_argument_errors_and_the_arm_still_works(arm, q, bad, says):
    with pytest.raises(nullspace.ArgumentError) as e:
        arm.evaluate(bad(q))
    assert says in str(e.value) and str(e.value).count(": ") <= 3, str(e.value)
    assert arm.evaluate(q[:2])["manipulability"].shape == (2,)


def test_eight_threads_at_once_equal_the_serial_answers(arm, q):
    serial = [arm.evaluate(q + k)["jacobian"] for k in range(8)]
    out = [None] * 8

    def work(k):
        out[k] = arm.evaluate(q + k)["jacobian"]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(8):
        np.testing.assert_array_equal(out[k], serial[k])
