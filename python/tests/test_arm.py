"""Arms from keywords and TOML: the same description either way, and what is refused."""

import pickle

import numpy as np
import pytest

import nullspace
from conftest import EXAMPLES, configurations


def test_keywords_and_toml_describe_the_same_arm(arm):
    again = nullspace.Arm.from_toml(arm.to_toml())
    assert (again.n, again.m, again.task, again.criterion, again.joints, again.parameters) == (
        arm.n,
        arm.m,
        arm.task,
        arm.criterion,
        arm.joints,
        arm.parameters,
    )
    q = configurations(arm, 50)
    a, b = arm.evaluate(q), again.evaluate(q)
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_the_paper_file_reads_as_its_keywords(paper):
    kw = nullspace.Arm(joints=[nullspace.revolute(3.0), nullspace.revolute(2.5), nullspace.revolute(2.0)])
    q = configurations(kw, 20)
    np.testing.assert_array_equal(paper.evaluate(q)["manipulability_hessian"], kw.evaluate(q)["manipulability_hessian"])
    assert (paper.name, paper.n, paper.m, paper.r) == ("PaperArm", 3, 2, 1)


def test_a_description_error_carries_line_and_column():
    with pytest.raises(nullspace.DescriptionError) as e:
        nullspace.Arm.from_toml('[[joint]]\nkind = "revolut"\na = 1.0\n')
    assert (e.value.file, e.value.line, e.value.column, e.value.field) == ("<toml>", 2, 8, None)
    assert "revolute" in e.value.message
    assert str(e.value) == f"<toml>:2:8: {e.value.message}"
    assert isinstance(e.value, ValueError)
    again = pickle.loads(pickle.dumps(e.value))
    assert (again.file, again.line, again.column, again.message, str(again)) == (
        "<toml>",
        2,
        8,
        e.value.message,
        str(e.value),
    )


R = nullspace.revolute


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: nullspace.Arm(joints=[R(1.0)] * 2), "task"),
        (lambda: nullspace.Arm(joints=[R(1.0)] * 3, task="orientation"), "task"),
        (lambda: nullspace.Arm(joints=[R(1.0)] * 3, name="my arm"), "name"),
        (lambda: nullspace.Arm(joints=[R(1.0), R(float("nan")), R(1.0)]), "joints[1].a"),
        (lambda: nullspace.Arm(joints=[R(1.0), R(1.0, theta="2x"), R(1.0)]), "joints[1].theta"),
        (lambda: nullspace.Arm(joints=[R(1.0), R(1.0), nullspace.Joint("hinge", 1.0)]), "joints[2].kind"),
        (lambda: nullspace.Arm(joints=[R(1.0), R(1.0, limits=(2.0, 1.0)), R(1.0)]), "joints[1].limits"),
        (lambda: nullspace.Arm(joints=[R(1.0)] * 3, criterion="q[7]"), "criterion"),
        (lambda: nullspace.Arm(joints=[R(1.0)] * 3, parameters={"unused": 1.0}), 'parameters["unused"]'),
        (lambda: nullspace.Arm(joints=[R(1.0), R("l"), R(1.0)], parameters={"l": float("inf")}), 'parameters["l"]'),
    ],
)
def test_a_keyword_arm_error_names_the_keyword(make, field):
    with pytest.raises(nullspace.DescriptionError) as e:
        make()
    assert (e.value.field, e.value.line, e.value.column) == (field, 0, 0)
    assert str(e.value) == f"{field}: {e.value.message}" and e.value.message
    again = pickle.loads(pickle.dumps(e.value))
    assert (type(again), again.field, again.message, str(again)) == (type(e.value), field, e.value.message, str(e.value))


def test_a_file_that_does_not_exist_is_an_os_error(tmp_path):
    with pytest.raises(nullspace.OutputError) as e:
        nullspace.Arm.from_toml(tmp_path / "none.toml")
    assert isinstance(e.value, OSError)


@pytest.mark.parametrize(
    "make, error",
    [
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0)] * 2), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3, task="orientation"), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(float("nan"))] * 3), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute([1.0])] * 3), nullspace.ArgumentError),
        (lambda: nullspace.Arm(joints=[1.0, 2.0, 3.0]), nullspace.ArgumentError),
        (lambda: nullspace.Arm(joints=[nullspace.Joint("hinge", 1.0)] * 3), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0, limits=(2.0, 1.0))] * 3), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3, parameters={"unused": 1.0}), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3, criterion="manipulability +"), nullspace.DescriptionError),
        (lambda: nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3, criterion="q[7]"), nullspace.DescriptionError),
        (lambda: nullspace.Arm.from_toml("name = 3\n"), nullspace.DescriptionError),
        (lambda: nullspace.Arm.from_toml(""), nullspace.DescriptionError),
        (lambda: nullspace.Arm.from_toml(b"[[joint]]"), nullspace.ArgumentError),
    ],
)
def test_bad_descriptions_raise_value_errors(make, error):
    with pytest.raises(error) as e:
        make()
    assert isinstance(e.value, ValueError) and str(e.value)


HOSTILE = [
    "(" * 5000 + "manipulability" + ")" * 5000,
    " + ".join(["manipulability"] * 20000),
    "manipulability.powi(2147483647)",
    "manipulability.powi(-2147483648)",
    "1e308 * 1e308 * manipulability",
    "q[18446744073709551616]",
    "manipulability / 0.0",
    "(-1.0).ln() + manipulability",
    "exp(exp(exp(exp(manipulability))))",
    "\u0000\u202e manipulability",
    "manipulability" + "\udcff".encode("utf-8", "surrogatepass").decode("utf-8", "replace"),
    "'\\\"\n[[joint]]\nkind = \"revolute\"",
]


@pytest.mark.parametrize("criterion", HOSTILE, ids=range(len(HOSTILE)))
def test_a_hostile_criterion_raises_or_evaluates_it_never_crashes(criterion):
    try:
        arm = nullspace.Arm(joints=[nullspace.revolute(1.0)] * 3, criterion=criterion)
    except nullspace.DescriptionError as e:
        assert e.message
        return
    e = arm.evaluate(configurations(arm, 8))
    assert e["criterion"].shape == (8,)


def test_parameters_without_values_and_long_arms_are_refused_on_use():
    arm = nullspace.Arm(joints=[nullspace.revolute(1.0), nullspace.revolute("l2"), nullspace.revolute(1.0)])
    assert arm.parameters == {"l2": None}
    with pytest.raises(nullspace.UnsupportedArmError, match="l2"):
        arm.evaluate([0.0, 0.0, 0.0])
    long = nullspace.Arm(joints=[nullspace.revolute(1.0)] * (nullspace.MAX_JOINTS + 1))
    with pytest.raises(nullspace.UnsupportedArmError, match="joints"):
        long.evaluate(np.zeros(long.n))
    assert "impl" in long.codegen()  # the generator takes longer arms


def test_codegen_is_the_clis(paper):
    code = paper.codegen()
    committed = (EXAMPLES.parent / "commands" / "tests" / "generated" / "paper_arm.rs").read_text()
    # the header quotes the call (the CLI's, its command line); the code is the same
    assert code.startswith("// Generated by `Arm.codegen()` on ") and "paper.toml" in code.splitlines()[0]
    assert committed.startswith("// Generated by `nullspace codegen examples/paper.toml` (nullspace ")
    strip = lambda s: "\n".join(l for l in s.splitlines() if not l.startswith("// Generated by"))
    assert strip(code) == strip(committed)


def test_every_example_file_loads():
    loaded = {}
    for path in sorted(EXAMPLES.glob("*.toml")):
        loaded[path.stem] = nullspace.Arm.from_toml(path)
    # the files the README and the guide name are there, with their shapes
    shapes = {name: (arm.n, arm.m) for name, arm in loaded.items()}
    assert shapes["paper"] == (3, 2) and shapes["four_r"] == (4, 2) and shapes["five_r"] == (5, 2), shapes
    assert {"paper_joint_limits", "paper_joint_limit_barrier", "paper_inverse_condition"} <= set(shapes)


def test_an_error_in_a_keyword_arm_quotes_the_offending_value_not_a_position():
    with pytest.raises(nullspace.DescriptionError) as e:
        nullspace.Arm(joints=[nullspace.Joint("hinge", 1.0)] * 3)
    assert str(e.value).startswith("joints[0].kind: unknown joint kind `hinge`") and "<arm>:" not in str(e.value)
