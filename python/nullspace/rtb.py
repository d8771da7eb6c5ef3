"""Robotics Toolbox for Python models as nullspace joints.

An RTB robot (``Robot``, ``Robot2``, ``ERobot``...) or its ETS is a product of elementary
transforms. A planar chain is one of ``Rz`` (``R`` in 2-D) and ``tx``, fixed or variable:
nullspace's joint k is ``Rz(theta_k [+ q_k]) · tx(a_k [+ q_k])``. Fixed rotations before a
variable one sum into its ``theta`` (planar rotations commute); fixed translations after
a joint sum into its ``a``. Anything else (``ty``, ``tz``, ``Rx``, ``Ry``, a flipped joint,
a translation before the first joint, a fixed rotation and a translation between two
joints) has no such form and raises :class:`RtbError` naming the element.
"""

from __future__ import annotations

from typing import Any, List, Optional

from .arm import Joint
from .errors import RtbError

__all__ = ["joints_of"]


def _kind(et: Any) -> str:
    k = getattr(et, "kind", None)
    if callable(k) or k is None:
        k = et.axis
    return str(k)


def _param(et: Any) -> float:
    v = getattr(et, "param", None)
    if v is None:
        v = et.eta
    return float(v if v is not None else 0.0)


def _qlim(et: Any) -> Optional[tuple]:
    q = getattr(et, "qlim", None)
    if q is None:
        return None
    lo, hi = float(q[0]), float(q[1])
    return (lo, hi)


def joints_of(robot: Any, task: str = "position") -> List[Joint]:
    """The joints of ``robot`` (an RTB robot or an ETS), base to tip.

    >>> from roboticstoolbox import ET  # doctest: +SKIP
    >>> joints_of(ET.Rz() * ET.tx(1.0) * ET.Rz() * ET.tx(1.0))  # doctest: +SKIP
    [Joint(kind='revolute', a=1.0, theta=0.0, limits=None), Joint(kind='revolute', a=1.0, theta=0.0, limits=None)]
    """
    ets = robot.ets() if callable(getattr(robot, "ets", None)) else robot
    joints: List[dict] = []
    pending = 0.0  # fixed rotation not yet given to a joint
    translated = False  # whether the current joint has its translation
    for k, et in enumerate(ets):
        kind, variable = _kind(et), bool(et.isjoint)
        shown = f"element {k} ({et})"
        if getattr(et, "isflip", False):
            raise RtbError(f"{shown} is a flipped joint: nullspace's joint variables add to the angle or length")
        if kind in ("Rz", "R"):
            if variable:
                joints.append({"kind": "revolute", "a": 0.0, "theta": pending, "limits": _qlim(et)})
                pending, translated = 0.0, False
            elif joints and joints[-1]["kind"] == "revolute" and not translated:
                joints[-1]["theta"] += _param(et)
            else:
                pending += _param(et)
        elif kind == "tx":
            if variable:
                joints.append({"kind": "prismatic", "a": 0.0, "theta": pending, "limits": _qlim(et)})
                pending, translated = 0.0, True
            else:
                d = _param(et)
                if not joints:
                    if d != 0.0:
                        raise RtbError(f"{shown} translates the base before the first joint: nullspace's base is at the origin")
                    continue
                if pending != 0.0:
                    raise RtbError(
                        f"{shown} follows a fixed rotation with no joint between: a joint has one rotation "
                        "and one translation"
                    )
                joints[-1]["a"] += d
                translated = True
        else:
            raise RtbError(f"{shown} is `{kind}`: a planar chain has only Rz (R) and tx elements")
    if pending != 0.0 and task == "pose":
        raise RtbError("a fixed rotation after the last joint turns the tool: a pose task has no place for it")
    if not joints:
        raise RtbError("the model has no joints")
    return [Joint(j["kind"], j["a"], j["theta"], j["limits"]) for j in joints]
