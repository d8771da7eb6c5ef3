"""Shared fixtures: arms that are not the paper's, the repository's paths, the peers."""

import os
import pathlib

import numpy as np
import pytest

import nullspace

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def require_peers() -> bool:
    """CI sets NULLSPACE_REQUIRE_PEERS=1: a missing peer or CLI is then a failure."""
    return os.environ.get("NULLSPACE_REQUIRE_PEERS") == "1"


def peer(module: str):
    """The peer's module, or a skip (a failure in CI) saying why it is absent."""
    try:
        return __import__(module)
    except ImportError as e:
        if require_peers():
            pytest.fail(f"{module} is required here (NULLSPACE_REQUIRE_PEERS=1): {e}")
        pytest.skip(f"{module} is not installed ({e}): pip install {module}")


def cli() -> str:
    """The `nullspace` command: $NULLSPACE_BIN, else the workspace's build."""
    for path in [os.environ.get("NULLSPACE_BIN"), ROOT / "target/release/nullspace", ROOT / "target/debug/nullspace"]:
        if path and os.access(path, os.X_OK):
            return str(path)
    if require_peers():
        pytest.fail("no nullspace command: set NULLSPACE_BIN or `cargo build --release -p nullspace-cli`")
    pytest.skip("no nullspace command: `cargo build --release -p nullspace-cli`")


@pytest.fixture
def paper() -> nullspace.Arm:
    return nullspace.Arm.from_toml(EXAMPLES / "paper.toml")


def five_r_limits() -> nullspace.Arm:
    """5R, offsets and limits, the joint-limit criterion: r = 3."""
    return nullspace.Arm(
        joints=[
            nullspace.revolute(1.1),
            nullspace.revolute(0.9, theta=0.2, limits=(-2.5, 2.5)),
            nullspace.revolute(0.8, limits=(-2.0, 2.2)),
            nullspace.revolute("l4", theta=-0.1),
            nullspace.revolute(0.5),
        ],
        parameters={"l4": 0.7},
        criterion="manipulability",
        name="FiveR",
    )


def pose_prismatic() -> nullspace.Arm:
    """A pose arm with a prismatic joint: n = 5, m = 3, r = 2."""
    return nullspace.Arm(
        task="pose",
        joints=[
            nullspace.revolute(1.0),
            nullspace.prismatic(0.6, theta=0.3, limits=(0.0, 1.0)),
            nullspace.revolute(0.8),
            nullspace.revolute(0.6, theta=0.1),
            nullspace.revolute(0.4),
        ],
        criterion="inverse_condition",
        name="PosePrismatic",
    )


ARMS = {
    "four_r": lambda: nullspace.Arm.from_toml(EXAMPLES / "four_r.toml"),
    "five_r_limits": five_r_limits,
    "pose_prismatic": pose_prismatic,
    "seven_r": lambda: nullspace.Arm(joints=[nullspace.revolute(1.0 - 0.1 * k) for k in range(7)]),
}


@pytest.fixture(params=sorted(ARMS))
def arm(request) -> nullspace.Arm:
    return ARMS[request.param]()


def configurations(arm: nullspace.Arm, k: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (k, arm.n))
