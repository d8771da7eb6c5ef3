"""Codac's enclosure of the paper's critical points next to nullspace's certificate, in one
run: `python benches/codac_peer.py [path/to/nullspace]` (needs `pip install codac`).

Codac gets the system written by hand on the θ1-quotient (θ1 = 0, unknowns θ2, θ3): the
target's invariant |p|² − |x|² and g = z·∇D, z = (m23, −m13, m12) the null vector of J and
D = m12² + m13² + m23² (Cauchy–Binet, m_ij = r_i × r_j), paved by CtcInverse to 1e-4. It
encloses the solutions; it proves neither uniqueness nor an index. nullspace's time is the
certificate's own (search and separate check), from `analyze --certify`'s study.json."""

import json
import math
import subprocess
import sys
import tempfile
import time

import codac as c

A1, A2, A3 = 3.0, 2.5, 2.0
TARGET = (2.0, 0.0)


def codac_system():
    x = c.VectorVar(2)
    t2, t3 = x[0], x[1]
    s2, c2, s3, c3 = c.sin(t2), c.cos(t2), c.sin(t3), c.cos(t3)
    s23, c23 = c.sin(t2 + t3), c.cos(t2 + t3)
    px = A1 + A2 * c2 + A3 * c23
    py = A2 * s2 + A3 * s23
    m12 = A1 * (A2 * s2 + A3 * s23)
    m13 = A1 * A3 * s23 + A2 * A3 * s3
    m23 = A2 * A3 * s3
    d2 = 2 * (m12 * (A1 * (A2 * c2 + A3 * c23)) + m13 * (A1 * A3 * c23))
    d3 = 2 * (m12 * (A1 * A3 * c23) + m13 * (A1 * A3 * c23 + A2 * A3 * c3) + m23 * (A2 * A3 * c3))
    g = -m13 * d2 + m12 * d3
    r2 = TARGET[0] ** 2 + TARGET[1] ** 2
    return c.AnalyticFunction([x], c.vec(px * px + py * py - r2, g))


def main():
    f = codac_system()
    ctc = c.CtcInverse(f, c.IntervalVector([[0, 0], [0, 0]]))
    domain = c.IntervalVector([[-math.pi, math.pi], [-math.pi, math.pi]])
    start = time.perf_counter()
    paving = c.pave(domain, ctc, 1e-4)
    codac_s = time.perf_counter() - start
    clusters = len(paving.connected_subsets())
    print(f"Codac: CtcInverse + pave to 1e-4, {codac_s:.3f} s (enclosure only: no uniqueness, no index)")
    # (a solution on the seam θ = ±π is two sets: the domain is not periodic for Codac)
    print(f"  {clusters} connected sets of boxes hold the solutions")
    if len(sys.argv) > 1:
        with tempfile.TemporaryDirectory() as out:
            arm = f"{sys.path[0]}/../examples/paper.toml"
            subprocess.run([sys.argv[1], "analyze", arm, "--target", "2,0", "--certify=60",
                            "--no-animations", "-q", "--out", out], check=True, capture_output=True)
            cert = json.load(open(f"{out}/study.json"))["certificate"]["critical"]
            cert = cert.get("system", cert)
            print(f"nullspace: {len(cert['boxes'])} critical points, each proven unique with its index, the rest proven empty: {cert['seconds']:.3f} s")
            print(f"ratio Codac / nullspace: {codac_s / cert['seconds']:.1f}")


if __name__ == "__main__":
    main()
