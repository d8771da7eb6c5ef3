"""The paper's Section IV from Python: the arm l = (3, 2.5, 2), the self-motion manifold of
(2, 0) and its twelve critical points, tracking of the circle of Eq. 18 (r = 1, c = 3),
the SFS and Figs. 2-4, the same tables `cargo run --release --example paper` prints.

    python python/examples/paper.py [OUT_DIR]      (default out/python)
"""

import sys

import nullspace

arm = nullspace.Arm(
    name="PaperArm",
    joints=[nullspace.revolute(3.0), nullspace.revolute(2.5), nullspace.revolute(2.0)],
)
study = arm.analyze(target=(2, 0), circle=(1, 3))
print(study)

maxima = [p for p in study.critical_points if p.kind == "maximum"]
best = max(maxima, key=lambda p: p.h)
print(f"{len(study.critical_points)} critical points, {len(maxima)} maxima; H = {best.h:.4f} at θ = {best.theta.round(5)}")

out = sys.argv[1] if len(sys.argv) > 1 else "out/python"
figures = study.write(out)
print(f"Wrote {out}/study.json, report.html and {', '.join(figures)} (PNG and SVG).")
