"""Ctrl-C stops a long call: `analyze` and a large batched `evaluate` raise
KeyboardInterrupt soon after SIGINT, and the process stays usable."""

import signal
import threading
import time

import numpy as np
import pytest

import nullspace

# (the bound: a call stops within half a second of Ctrl-C)
WITHIN = 0.5


def _sigint_after(seconds: float) -> dict:
    sent: dict = {}

    def send():
        sent["at"] = time.monotonic()
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    threading.Timer(seconds, send).start()
    return sent


def _seven_r() -> nullspace.Arm:
    return nullspace.Arm(joints=[nullspace.revolute(1.0 - 0.08 * k, theta=0.05 * k) for k in range(7)])


@pytest.mark.parametrize("after", [0.05, 0.4, 1.2])
def test_ctrl_c_stops_an_analysis(after):
    arm = _seven_r()
    sent = _sigint_after(after)
    with pytest.raises(KeyboardInterrupt):
        arm.analyze(target=(2.5, 1.0), grid=1024)
    stopped = time.monotonic() - sent["at"]
    assert stopped < WITHIN, f"stopped {stopped:.3f} s after SIGINT"
    # usable afterwards: the next study runs to its end
    small = nullspace.Arm(joints=[nullspace.revolute(1.2), nullspace.revolute(1.0), nullspace.revolute(0.7)])
    assert len(small.analyze(target=(1.5, 0.5), grid=16).critical_points) > 0


def test_ctrl_c_stops_a_large_batched_evaluate():
    arm = _seven_r()
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (400_000, arm.n))
    sent = _sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        arm.evaluate(q)
    stopped = time.monotonic() - sent["at"]
    assert stopped < WITHIN, f"stopped {stopped:.3f} s after SIGINT"
    assert arm.evaluate(q[:3])["manipulability"].shape == (3,)



def test_ctrl_c_stops_an_optimization():
    # a 4R arm: each design's two-stage run takes a tenth of a second or so
    arm = nullspace.Arm(joints=[nullspace.revolute(a) for a in (1.2, 1.0, 0.8, 0.6)])
    sent = _sigint_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        arm.optimize({"a4": (0.3, 1.0), "a3": (0.4, 1.2)}, circle=(0.3, 2.0), restarts=2, iterations=1000)
    stopped = time.monotonic() - sent["at"]
    # a design under way finishes first
    assert stopped < 2 * WITHIN, f"stopped {stopped:.3f} s after SIGINT"

def test_progress_reports_the_steps_and_a_tqdm_bar_draws_them(capsys):
    arm = _seven_r()
    seen = []
    arm.analyze(target=(2.5, 1.0), grid=64, progress=lambda what, done, total: seen.append((what, done, total)))
    whats = [w for w, _, _ in seen]
    assert any("tracking" in w for w in whats), seen
    tracking = [(d, t) for w, d, t in seen if "tracking" in w]
    assert all(0 <= d <= t for d, t in tracking) and tracking == sorted(tracking)
    # a callback that raises ends the call with its exception
    def boom(*_):
        raise ValueError("stop here")

    with pytest.raises(ValueError, match="stop here"):
        arm.analyze(target=(2.5, 1.0), grid=64, progress=boom)
    from conftest import peer

    peer("tqdm")
    arm.analyze(target=(2.5, 1.0), grid=64, progress=True)
    assert "tracking the path" in capsys.readouterr().err
