#!/usr/bin/env python3
"""Tables from criterion's estimates (target/criterion): ns per call (median) and the
ratios measured in the same run. Run after `cargo bench --bench kinematics`."""
import json, math, pathlib, sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")

def median(group, func, n):
    f = root / group / func / str(n) / "new" / "estimates.json"
    if not f.exists():
        return None
    return json.loads(f.read_text())["median"]["point_estimate"]

rows = []
for task in ["position", "pose"]:
    for n in [3, 4, 6, 7, 8, 10, 12]:
        g = f"{task}_{n}"
        b = median(g, "generated_bundle", n)
        if b is None:
            continue
        j = median(g, "generated_jacobian", n)
        hh = median(g, "generated_manipulability_hessian", n)
        oc = median(g, "generated_optimality_constraint", n)
        ref = median(g, "reference_bundle", n)
        trig = median(g, "trig_floor", n)
        rows.append((task, n, b, j, hh, oc, ref, trig))

print("| task | n | bundle [ns] | J [ns] | ∇²H [ns] | (g, y) [ns] | reference [ns] | trig floor [ns] | bundle / trig | reference / bundle |")
print("|---|---|---|---|---|---|---|---|---|---|")
for task, n, b, j, hh, oc, ref, trig in rows:
    print(f"| {task} | {n} | {b:.0f} | {j:.0f} | {hh:.0f} | {oc:.0f} | {ref:.0f} | {trig:.0f} | {b/trig:.2f} | {ref/b:.0f} |")

for task in ["position", "pose"]:
    pts = [(n, b) for t, n, b, *_ in rows if t == task and n >= 4]
    if len(pts) >= 2:
        xs = [math.log(n) for n, _ in pts]; ys = [math.log(b) for _, b in pts]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        print(f"\n{task}: bundle time grows like n^{k:.2f} (least squares on log-log, n = 4..12)")
