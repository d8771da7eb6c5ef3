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


def test_a_batch_beyond_memory_is_refused_before_its_copy(arm):
    """A (10**8, n) view costs nothing until copied: refused with the estimate before
    numpy copies it, and a (10**8, 7) pose arm's table needs far more than any machine."""
    seven = nullspace.Arm(
        joints=[nullspace.revolute(1.0 - 0.1 * k) for k in range(7)], task="pose"
    )
    huge = np.broadcast_to(np.zeros(7), (10**8, 7))
    with pytest.raises(nullspace.ResourceError) as e:
        seven.evaluate(huge)
    assert isinstance(e.value, MemoryError)
    assert "q: needs about" in str(e.value) and "rows at a time" in str(e.value), str(e.value)
    # and what it says fits, fits
    assert seven.evaluate(huge[:100])["manipulability"].shape == (100,)


WRONG = [
    ({"target": "far"}, "target"),
    ({"target": [2.0]}, "target: 1 coordinate"),
    ({"target": [np.nan, 0.0]}, "target: NaN is not finite"),
    ({"circle": (1.0,)}, "circle: 1 numbers, give 2"),
    ({"circle": (-1.0, 3.0)}, "the radius must be positive"),
    ({"circle": ("a", 3.0)}, "circle: must be numbers"),
    ({"line": (1.0, 0.0, 1.0, 0.0)}, "line:"),
    ({"line": (1.0, 0.0)}, "line: 2 numbers, give 4"),
    ({"grid": 3}, "grid: 3 is not in 8..=4096"),
    ({"grid": 16384}, "would need about 19.3 GB"),
    ({"grid": -16}, "grid: must be a whole number"),
    ({"grid": 16.5}, "grid: must be a whole number"),
    ({"grid": "256"}, "grid: must be a whole number"),
    ({"slice": (0, 2)}, "slice: 0,2: joints are numbered from 1"),
    ({"slice": (2,)}, "slice: give two joints"),
    ({"slice": "23"}, "slice: give two joints"),
    ({"slice": (2, 9)}, "slice"),
    ({"starts": "best"}, "starts: `best`"),
    ({"starts": 3}, "starts: must be a name"),
    ({"basis": "qr"}, "basis: `qr`"),
    ({"certify": "yes"}, "certify: give True, False or seconds"),
    ({"certify": -5.0}, "certify: -5 is not a positive number of seconds"),
    ({"time_limit": 0}, "time_limit: 0 is not a positive number of seconds"),
    ({"time_limit": "soon"}, "time_limit: must be a number of seconds"),
    ({"time_limit": float("inf")}, "time_limit: inf is not a positive number of seconds"),
]


@pytest.mark.parametrize("keywords, says", WRONG, ids=[next(iter(k)) + ":" + repr(next(iter(k.values()))) for k, _ in WRONG])
def test_analyze_with_each_keyword_wrong(arm, keywords, says):
    with pytest.raises(nullspace.ArgumentError, match=None) as e:
        arm.analyze(**keywords)
    assert says in str(e.value), str(e.value)
    # the interpreter and the arm still work
    assert arm.evaluate(np.zeros(arm.n))["det_jjt"] >= 0.0


def test_analyze_with_an_unknown_keyword_is_a_type_error(arm):
    with pytest.raises(TypeError, match="gird"):
        arm.analyze(gird=16)


def test_a_time_limit_gives_a_partial_record(arm):
    s = arm.analyze(target=(2.5, 0.5), grid=16, time_limit=1e-6)
    assert s.partial.time_limit == 1e-6
    assert s.partial.not_done[0].startswith("tracking from")
    assert s.critical_points and not s.tracking
    assert "Partial: the time limit" in s.tables()
    # the notebook view of a record without an SFS fraction (the limit skipped it)
    assert s.sfs_fraction is None
    view = s._repr_html_()
    assert "SFS fraction not computed" in view and "<strong>Partial:</strong>" in view
    whole = arm.analyze(target=(2.5, 0.5), grid=16, starts="maxima")
    assert whole.partial is None
