#!/usr/bin/env python3
"""Tables from criterion's estimates (target/criterion): ns per call (median) and the
ratios measured in the same run. Run after `cargo bench -p nullspace-benches --bench kinematics`; the CasADi
columns appear when the peer ran (benches/casadi_peer.py)."""
import json, math, pathlib, sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")

def median(group, func, n):
    f = root / group / func / str(n) / "new" / "estimates.json"
    if not f.exists():
        return None
    return json.loads(f.read_text())["median"]["point_estimate"]

fmt = lambda v, p=0: "–" if v is None else f"{v:.{p}f}"
ratio = lambda a, b, p=2: "–" if a is None or b is None else f"{a / b:.{p}f}"

rows = []
for task in ["position", "pose"]:
    for n in [3, 4, 6, 7, 8, 10, 12]:
        g = f"{task}_{n}"
        b = median(g, "generated_bundle", n)
        if b is None:
            continue
        cas = median(g, "casadi_bundle", n)
        ref = median(g, "reference_bundle", n)
        trig = median(g, "trig_floor", n)
        hh = median(g, "generated_manipulability_hessian", n)
        rows.append((task, n, b, cas, ref, trig, hh))

print("| task | n | bundle [ns] | CasADi C [ns] | reference [ns] | trig floor [ns] | bundle / CasADi | bundle / trig | reference / bundle |")
print("|---|---|---|---|---|---|---|---|---|")
for task, n, b, cas, ref, trig, hh in rows:
    print(f"| {task} | {n} | {b:.0f} | {fmt(cas)} | {fmt(ref)} | {fmt(trig)} | {ratio(b, cas)} | {ratio(b, trig)} | {ratio(ref, b, 0)} |")

for task in ["position", "pose"]:
    pts = [(n, b) for t, n, b, *_ in rows if t == task and n >= 4]
    if len(pts) >= 2:
        xs = [math.log(n) for n, _ in pts]; ys = [math.log(b) for _, b in pts]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        print(f"\n{task}: bundle time grows like n^{k:.2f} (least squares on log-log, n = {pts[0][0]}..{pts[-1][0]})")
