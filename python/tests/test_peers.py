"""Values against Robotics Toolbox for Python and Pinocchio, on arms that are not the
paper's; the RTB bridge against the TOML description."""

import numpy as np
import pytest

import nullspace
from conftest import configurations, peer

PLANAR = [True, True, False, False, False, False]


def rtb_chain(rtb, lengths, offsets):
    elements = []
    for a, t in zip(lengths, offsets):
        elements += ([rtb.ET.Rz(t)] if t else []) + [rtb.ET.Rz(), rtb.ET.tx(a)]
    return rtb.ETS(elements)


LENGTHS, OFFSETS = [1.2, 1.0, 0.8, 0.6, 0.45], [0.0, 0.3, 0.0, -0.2, 0.0]


def test_from_rtb_is_the_toml_description():
    rtb = peer("roboticstoolbox")
    robot = rtb.Robot(rtb_chain(rtb, LENGTHS, OFFSETS), name="five r")
    arm = nullspace.Arm.from_rtb(robot)
    toml = nullspace.Arm(joints=[nullspace.revolute(a, theta=t) for a, t in zip(LENGTHS, OFFSETS)])
    assert arm.name == "fiver" and arm.joints == toml.joints
    q = configurations(arm, 20)
    np.testing.assert_array_equal(arm.evaluate(q)["manipulability_hessian"], toml.evaluate(q)["manipulability_hessian"])


def test_values_agree_with_rtb():
    rtb = peer("roboticstoolbox")
    robot = rtb.Robot(rtb_chain(rtb, LENGTHS, OFFSETS))
    arm = nullspace.Arm.from_rtb(robot)
    for q in configurations(arm, 25, seed=11):
        e = arm.evaluate(q)
        np.testing.assert_allclose(e["position"], robot.fkine(q).A[:2, 3], atol=1e-13)
        np.testing.assert_allclose(e["jacobian"], robot.jacob0(q)[:2], atol=1e-13)
        np.testing.assert_allclose(e["manipulability"], robot.manipulability(q, axes=PLANAR), rtol=1e-12)
        np.testing.assert_allclose(e["manipulability_gradient"], robot.jacobm(q, axes=PLANAR).ravel(), atol=1e-12)


def test_the_rtb_bridge_takes_prismatic_joints_and_refuses_what_is_not_planar():
    rtb = peer("roboticstoolbox")
    ET = rtb.ET
    robot = rtb.Robot(ET.Rz() * ET.tx(1.0) * ET.Rz(0.4) * ET.tx(qlim=[0.0, 1.0]) * ET.tx(0.5) * ET.Rz() * ET.tx(0.7))
    arm = nullspace.Arm.from_rtb(robot)
    assert [j.kind for j in arm.joints] == ["revolute", "prismatic", "revolute"]
    assert arm.joints[1] == nullspace.prismatic(0.5, theta=0.4, limits=(0.0, 1.0))
    for q in configurations(arm, 10, seed=12):
        np.testing.assert_allclose(arm.evaluate(q)["jacobian"], robot.jacob0(q)[:2], atol=1e-13)
    for bad, match in [
        (ET.Rz() * ET.ty(1.0) * ET.Rz() * ET.tx(1.0) * ET.Rz() * ET.tx(1.0), "ty"),
        (ET.Ry() * ET.tx(1.0) * ET.Rz() * ET.tx(1.0) * ET.Rz() * ET.tx(1.0), "Ry"),
        (ET.tx(0.3) * ET.Rz() * ET.tx(1.0) * ET.Rz() * ET.tx(1.0), "base"),
        (ET.Rz() * ET.tx(1.0) * ET.Rz(0.2) * ET.tx(1.0) * ET.Rz() * ET.tx(1.0), "fixed rotation"),
    ]:
        with pytest.raises(nullspace.RtbError, match=match):
            nullspace.Arm.from_rtb(rtb.Robot(bad))


def pinocchio_chain(pin, arm):
    """The arm as a Pinocchio model: joint k at the end of link k−1, turned by θ_k."""
    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    for j in arm.joints:
        rot = pin.SE3(pin.utils.rotate("z", j.theta), np.zeros(3))
        joint = pin.JointModelRZ() if j.kind == "revolute" else pin.JointModelPX()
        parent = model.addJoint(parent, joint, placement * rot, f"j{len(model.names)}")
        placement = pin.SE3(np.eye(3), np.array([j.a, 0.0, 0.0]))
    tip = model.addFrame(pin.Frame("tip", parent, 0, placement, pin.FrameType.OP_FRAME))
    return model, tip


@pytest.mark.parametrize("prismatic", [False, True])
def test_values_agree_with_pinocchio(prismatic):
    pin = peer("pinocchio")
    joints = [nullspace.revolute(1.1), nullspace.revolute(0.9, theta=0.25), nullspace.revolute(0.7), nullspace.revolute(0.5, theta=-0.4)]
    if prismatic:
        joints[1] = nullspace.prismatic(0.6, theta=0.3)
    arm = nullspace.Arm(joints=joints)
    model, tip = pinocchio_chain(pin, arm)
    data = model.createData()

    def jacobian(q):
        return pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)[:2]

    h = 1e-6
    for q in configurations(arm, 20, seed=13):
        e = arm.evaluate(q)
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(e["position"], data.oMf[tip].translation[:2], atol=1e-13)
        np.testing.assert_allclose(e["jacobian"], jacobian(q), atol=1e-13)
        # ∇²F_i against central differences of Pinocchio's J
        fd = np.stack([(jacobian(q + h * d) - jacobian(q - h * d)) / (2 * h) for d in np.eye(arm.n)], axis=2)
        assert np.abs(fd - e["task_hessians"]).max() < 1e-7


def test_a_2d_rtb_robot_is_a_pose_arm():
    rtb = peer("roboticstoolbox")
    ET2 = rtb.ET2
    robot = rtb.Robot2(rtb.ETS2([e for a in (1.0, 0.8, 0.6, 0.4) for e in (ET2.R(), ET2.tx(a))]))
    arm = nullspace.Arm.from_rtb(robot, task="pose")
    assert (arm.n, arm.m) == (4, 3)
    for q in configurations(arm, 10, seed=14):
        e = arm.evaluate(q)
        T = robot.fkine(q).A
        np.testing.assert_allclose(e["position"][:2], T[:2, 2], atol=1e-13)
        np.testing.assert_allclose(e["jacobian"], robot.jacob0(q), atol=1e-13)
    with pytest.raises(nullspace.DescriptionError, match="at least 4 joints"):
        nullspace.Arm.from_rtb(rtb.models.ETS.Planar2(), task="pose")
