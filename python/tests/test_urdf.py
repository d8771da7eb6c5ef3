"""Planar URDF files: values against Pinocchio's own URDF loader (placement and frame
Jacobian of the tip link, projected on the plane nullspace reports), and what is refused."""

import glob
import math
import os

import numpy as np
import pytest

import nullspace
from conftest import EXAMPLES, configurations, peer

URDF = EXAMPLES / "urdf"

CASES = [
    ("three_r.urdf", None, "position"),
    ("four_r_offsets.urdf", "flange", "position"),  # rotated, lifted base; fixed joints; a branch
    ("four_r_offsets.urdf", "flange", "pose"),  # the tip link turned by 0.5 rad: phi_offset
    ("rprr.urdf", None, "position"),  # a prismatic joint
    ("rprr.urdf", None, "pose"),
    ("xz_plane.urdf", None, "position"),  # axes along y: the x-z plane
]


def _q_for_pinocchio(pin, model, names, q):
    qp = pin.neutral(model)
    for name, v in zip(names, q):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:  # continuous: (cos, sin)
            qp[joint.idx_q : joint.idx_q + 2] = [math.cos(v), math.sin(v)]
        else:
            qp[joint.idx_q] = v
    return qp


@pytest.mark.parametrize("file, tip, task", CASES)
def test_values_agree_with_pinocchios_urdf_loader(file, tip, task):
    pin = peer("pinocchio")
    arm = nullspace.Arm.from_urdf(URDF / file, tip=tip, task=task)
    plane = arm.plane
    o, x, y, n = (np.array(plane[k]) for k in ("origin", "x", "y", "normal"))
    model = pin.buildModelFromUrdf(str(URDF / file))
    data = model.createData()
    frame = model.getFrameId(plane["tip"])
    cols = [model.joints[model.getJointId(name)].idx_v for name in plane["joints"]]
    for q in configurations(arm, 25, seed=7):
        if arm.joints[1].kind == "prismatic":
            q[1] = 0.2 + 0.7 * (q[1] + np.pi) / (2 * np.pi)  # inside its limits
        qp = _q_for_pinocchio(pin, model, plane["joints"], q)
        J6 = pin.computeFrameJacobian(model, data, qp, frame, pin.LOCAL_WORLD_ALIGNED)
        placement = data.oMf[frame]
        p, R = placement.translation, placement.rotation
        ours = arm.evaluate(q)
        want = [(p - o) @ x, (p - o) @ y]
        jac = [x @ J6[:3, cols], y @ J6[:3, cols]]
        if task == "pose":
            phi = math.atan2(R[:, 0] @ y, R[:, 0] @ x) - plane["phi_offset"]
            # the arm's φ is continuous in q; compare modulo 2π
            d = (ours["position"][2] - phi + math.pi) % (2 * math.pi) - math.pi
            assert abs(d) < 1e-12, (q, ours["position"][2], phi)
            np.testing.assert_allclose(ours["jacobian"][2], n @ J6[3:, cols], atol=1e-12)
        np.testing.assert_allclose(ours["position"][:2], want, atol=1e-12)
        np.testing.assert_allclose(ours["jacobian"][:2], jac, atol=1e-12)
        # the plane holds: no motion along its normal
        np.testing.assert_allclose(n @ J6[:3, cols], 0.0, atol=1e-12)


def test_the_plane_is_reported():
    arm = nullspace.Arm.from_urdf(URDF / "xz_plane.urdf")
    p = arm.plane
    assert (p["base"], p["tip"], p["joints"]) == ("base_link", "ee", ["q1", "q2", "q3", "q4"])
    assert p["normal"] == [0.0, 1.0, 0.0] and p["x"] == [1.0, 0.0, 0.0] and p["y"] == [0.0, 0.0, -1.0]
    assert p["origin"] == [0.0, 0.0, 0.1]  # the first joint: the base link's offset is the task frame's
    assert "x along (1.000000, 0.000000, 0.000000)" in p["text"]
    # the same arm as the TOML it writes, and it pickles with its plane
    import pickle

    again = pickle.loads(pickle.dumps(arm))
    assert again == arm and again.plane == p
    assert nullspace.Arm.from_toml(arm.to_toml()) == arm


def test_urdf_text_works_like_a_path():
    text = (URDF / "three_r.urdf").read_text()
    assert nullspace.Arm.from_urdf(text) == nullspace.Arm.from_urdf(URDF / "three_r.urdf")


@pytest.mark.parametrize(
    "kwargs, says",
    [
        ({"source": URDF / "four_r_offsets.urdf"}, "name the tip"),
        ({"source": URDF / "four_r_offsets.urdf", "tip": "camera"}, "joint `camera_pan`: the axis is not parallel"),
        ({"source": URDF / "three_r.urdf", "base": "nowhere"}, "no link named `nowhere` for the base"),
        ({"source": URDF / "three_r.urdf", "task": "pose"}, "a pose task has 3 coordinates"),
        ({"source": "<robot><link name='a'></robot>"}, "<urdf>:1:"),
    ],
)
def test_what_is_not_a_planar_chain_raises(kwargs, says):
    with pytest.raises(nullspace.DescriptionError) as e:
        nullspace.Arm.from_urdf(**kwargs)
    assert says in str(e.value), str(e.value)


def test_a_spatial_arm_that_ships_with_a_package_is_refused_with_its_reason():
    rtbdata = peer("rtbdata")
    root = os.path.dirname(rtbdata.__file__)
    iiwa = glob.glob(os.path.join(root, "**", "lbr_iiwa_14_r820.urdf"), recursive=True)
    assert iiwa, "rtbdata ships lbr_iiwa_14_r820.urdf"
    with pytest.raises(nullspace.DescriptionError) as e:
        nullspace.Arm.from_urdf(iiwa[0], base="base_link", tip="tool0")
    # the KUKA iiwa's second joint turns about y while the first turns about z
    assert "the axis is not parallel" in e.value.message and e.value.line > 0, str(e.value)


def test_a_planar_arm_that_ships_with_a_package_is_read_and_refused_as_not_redundant():
    from importlib import metadata

    from conftest import require_peers

    try:
        files = metadata.files("example-robot-data") or []
    except metadata.PackageNotFoundError:
        if require_peers():
            pytest.fail("example-robot-data is required here (NULLSPACE_REQUIRE_PEERS=1)")
        pytest.skip("example-robot-data is not installed: pip install example-robot-data")
    path = next(str(f.locate()) for f in files if str(f).endswith("double_pendulum.urdf"))
    with pytest.raises(nullspace.DescriptionError) as e:
        nullspace.Arm.from_urdf(path)
    # planar (its second link sits 2.3 cm along the axis, which the plane ignores), but two
    # joints: no redundancy to resolve
    assert "not redundant" in e.value.message or "at least 3 joints" in e.value.message, str(e.value)
