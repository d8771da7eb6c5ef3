"""Batched evaluation from Python against the derive's compiled `evaluate` and Robotics
Toolbox's `jacobm`, per configuration, in one run (docs/python.md has the table).

    python python/examples/speed.py        (from the repository's root)

The compiled figures come from `cargo run --release --example evaluate_speed`, run first.
"""

import json
import os
import subprocess
import time

import numpy as np

import nullspace

BUNDLE = [
    "position", "jacobian", "task_hessians", "det_jjt", "manipulability",
    "manipulability_gradient", "manipulability_hessian", "criterion",
    "criterion_gradient", "criterion_hessian", "null_basis",
]


def best_of(f, repeats=5):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    compiled = json.loads(
        subprocess.run(
            ["cargo", "run", "--quiet", "--release", "--example", "evaluate_speed"],
            check=True, capture_output=True, text=True,
        ).stdout
    )
    arms = {
        "paper": nullspace.Arm(joints=[nullspace.revolute(a) for a in (3.0, 2.5, 2.0)]),
        "seven_r": nullspace.Arm(joints=[nullspace.revolute(1.0 - 0.1 * k) for k in range(7)]),
    }
    try:
        import roboticstoolbox as rtb
    except ImportError:
        rtb = None
    k = 100_000
    print(f"per configuration, {os.cpu_count()} cores, k = {k} (batched), best of 5")
    print(f"derive evaluate_batch on {compiled['threads']} threads: paper {compiled['paper_batch']:.0f} ns, 7R {compiled['seven_r_batch']:.0f} ns per configuration")
    print(f"{'arm':<8} {'derive evaluate':>16} {'Python, bundle':>15} {'Python, all':>12} {'RTB jacobm':>11}  bundle/derive  bundle/derive batch  RTB/bundle")
    for name, arm in arms.items():
        q = np.random.default_rng(0).uniform(-np.pi, np.pi, (k, arm.n))
        bundle = best_of(lambda: arm.evaluate(q, quantities=BUNDLE)) / k * 1e9
        everything = best_of(lambda: arm.evaluate(q), repeats=2) / k * 1e9
        derive, derive_batch = compiled[name], compiled[name + "_batch"]
        jacobm = float("nan")
        if rtb is not None:
            ets = rtb.ETS([e for j in arm.joints for e in (rtb.ET.Rz(), rtb.ET.tx(j.a))])
            robot = rtb.Robot(ets)
            axes = [True, True, False, False, False, False]
            few = q[:2000]
            jacobm = best_of(lambda: [robot.jacobm(x, axes=axes) for x in few], repeats=3) / len(few) * 1e9
        print(
            f"{name:<8} {derive:>13.0f} ns {bundle:>12.0f} ns {everything:>9.0f} ns {jacobm:>8.0f} ns"
            f"  {bundle / derive:>12.1f}×  {bundle / derive_batch:>19.1f}×  {jacobm / bundle:>9.0f}×"
        )


if __name__ == "__main__":
    main()
