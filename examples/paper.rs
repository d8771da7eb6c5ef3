//! The paper's arm (Section IV): H, ∇H and ZᵀBZ with its classification at a few
//! configurations, from the num-dual reference.
//!
//! Run: `cargo run --release --example paper`

use nullspace::{DhArm, NullBasis, SVector, SafeArm, Tolerances};

fn main() {
    let arm = DhArm::paper();
    let tol = Tolerances::default();
    println!("paper arm: a = (3, 2.5, 2), task = position, H = sqrt(det(J Jᵀ))");
    println!(
        "{:<22} {:>9} {:>32} {:>12} {:>10}",
        "θ [rad]", "H", "∇H", "ZᵀBZ", "kind"
    );
    for q in [
        [0.0, 1.2, 0.8],
        [0.0, 1.6, 1.7],
        [0.0, -1.6, -1.7],
        [0.0, 2.5, -0.4],
        [0.0, 0.0, 0.0],
    ] {
        let q = SVector::from(q);
        let label = format!("({:.2}, {:.2}, {:.2})", q[0], q[1], q[2]);
        match (
            arm.try_manipulability(&q),
            arm.try_manipulability_gradient(&q, &tol),
            arm.try_optimality(&q, NullBasis::Unit, &tol),
        ) {
            (Ok(h), Ok(g), Ok(o)) => println!(
                "{label:<22} {h:>9.4} {:>32} {:>12.4} {:>10?}",
                format!("({:.3}, {:.3}, {:.3})", g[0], g[1], g[2]),
                o.curvature[(0, 0)],
                o.extremum(1e-9),
            ),
            (h, _, Err(e)) => println!("{label:<22} {:>9.4} {e}", h.unwrap_or(f64::NAN)),
            (_, Err(e), _) | (Err(e), _, _) => println!("{label:<22} {e}"),
        }
    }
    println!("(ZᵀBZ with unit Z is d²H/dl² along the self-motion manifold; the kind is what it");
    println!(" would mean at a point of the MCL, g = Zᵀ∇H = 0.)");
}
