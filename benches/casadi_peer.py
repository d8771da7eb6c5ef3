#!/usr/bin/env python3
"""The benchmark peer: the same bundle as the derived `evaluate` (f, J, ∇²F_i, D, H, ∇H,
∇²H and Eq. 11's Z), built in CasADi SX and generated as C, for the arms of
benches/kinematics.rs. The kinematics bench compiles what this writes with `cc` and
measures it beside the generated Rust in the same run.

    python3 -m pip install casadi     # 3.8 was measured
    python3 benches/casadi_peer.py    # writes target/casadi/*.c

Output layout (one dense vector, row-major matrices): f (m), J (m×n), ∇²F_1..m (n×n
each), D, H, ∇H (n), ∇²H (n×n), Z (n×r). The bench checks it against the derived code
before timing anything.
"""
import pathlib
import sys

import casadi as ca

# the designs of benches/kinematics.rs
SIZES = [("position", n) for n in [3, 4, 6, 7, 8, 10, 12]] + [("pose", n) for n in [4, 6, 7, 8, 10, 12]]


def links(task, n):
    if task == "position" and n == 3:
        return [3.0, 2.5, 2.0]
    return [1.0 - 0.05 * k for k in range(n)]


def bundle(task, n):
    a = links(task, n)
    m = 2 if task == "position" else 3
    q = ca.SX.sym("q", n)
    phi, x, y = 0, 0, 0
    for k in range(n):
        phi = phi + q[k]
        x = x + a[k] * ca.cos(phi)
        y = y + a[k] * ca.sin(phi)
    f = ca.vertcat(x, y) if m == 2 else ca.vertcat(x, y, phi)
    J = ca.jacobian(f, q)
    hessians = [ca.hessian(f[i], q)[0] for i in range(m)]
    D = ca.det(ca.mtimes(J, J.T))
    H = ca.sqrt(D)
    grad_h = ca.gradient(H, q)
    hess_h = ca.hessian(H, q)[0]
    # Eq. 11: Z = [J_m⁻¹ J_r; −I]
    jm, jr = J[:, :m], J[:, m:]
    Z = ca.vertcat(ca.mtimes(ca.inv(jm), jr), -ca.SX.eye(n - m))
    rows = lambda M: ca.vec(M.T)
    out = ca.densify(ca.vertcat(f, rows(J), *[rows(h) for h in hessians], D, H, grad_h, rows(hess_h), rows(Z)))
    return ca.Function(f"casadi_{task}_{n}", [q], [out])


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/casadi")
    out.mkdir(parents=True, exist_ok=True)
    for task, n in SIZES:
        fn = bundle(task, n)
        name = f"casadi_{task}_{n}"
        cg = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        cg.add(fn)
        cg.generate(str(out) + "/")
        print(f"{out / (name + '.c')}: {fn.n_instructions()} instructions")
    (out / "VERSION").write_text(ca.__version__ + "\n")


if __name__ == "__main__":
    main()
