//! Null bases and the optimality quantities against independent checks.

use super::common;

use common::*;
use nalgebra::{SMatrix, SVector};
use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, minors, null_basis};
use proptest::prelude::*;

const BASES: [NullBasis; 3] = [NullBasis::Eq11, NullBasis::Adjugate, NullBasis::Unit];

fn check<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    raw: [f64; N],
) -> Result<(), TestCaseError> {
    let q = config_for(arm, raw);
    let j = arm.jacobian(&q);
    let ratio = singularity_ratio(arm, &q);
    let det_jm = minors::minor_ratio(&j);
    // Away from kinematic singularities and from the poles of Eq. 11, where
    // finite differences of Z lose their accuracy.
    prop_assume!(ratio > 1e-2 && det_jm > 1e-2 && arm.null_basis(&q).norm() < 20.0);
    for basis in BASES {
        let z = null_basis::compute::<N, M, R>(basis, &j);
        // J·Z = 0 to 1e-12 relative (Eq. 3).
        prop_assert!(
            (j * z).norm() <= 1e-12 * j.norm() * z.norm(),
            "{basis:?}: J Z = {}",
            j * z
        );
        // ∂Z/∂θ against central differences of Z.
        let dz = null_basis::derivatives::<N, M, R>(basis, &j, &arm.task_hessians(&q));
        for (l, dzl) in dz.iter().enumerate() {
            let central = |h: f64| {
                let (mut qp, mut qm) = (q, q);
                qp[l] += h;
                qm[l] -= h;
                (null_basis::compute::<N, M, R>(basis, &arm.jacobian(&qp))
                    - null_basis::compute::<N, M, R>(basis, &arm.jacobian(&qm)))
                    / (2.0 * h)
            };
            // Richardson-extrapolated (as `fd_jacobian_richardson`): near a pole of Eq. 11
            // ∂Z reaches 10³ and plain differences at 1e-5 missed by 1e-6 relative
            let fd = (central(1e-5) * 4.0 - central(2e-5)) / 3.0;
            prop_assert!(
                close(dzl, &fd, 1e-6, 1e-7 * (1.0 + z.norm())),
                "{basis:?} ∂Z/∂θ_{l}: {dzl} vs {fd}"
            );
        }
        // y = ∂g/∂θ (Eq. 13) against central differences of g (Eq. 7).
        let o = Optimality::new(&arm.evaluate(&q), basis);
        let g_of = |x: &SVector<f64, N>| Optimality::new(&arm.evaluate(x), basis).g;
        // (extrapolated: near the kinematic singularities this test admits, g's third
        // derivatives are large enough that plain differences missed by 2e-6 once)
        let y_fd: SMatrix<f64, R, N> = fd_jacobian_richardson(g_of, &q, 2e-5);
        prop_assert!(
            close(&o.y, &y_fd, 1e-6, 1e-7 * (1.0 + o.g.norm() + o.y.norm())),
            "{basis:?} y: {} vs {y_fd}",
            o.y
        );
    }
    // Eq. 11 is the adjugate form divided by det J_m, and the raw trait method is Eq. 11.
    let adj: SMatrix<f64, N, R> = minors::adjugate_null_basis(&j);
    let eq11 = arm.null_basis(&q);
    prop_assert!(close(&(adj / minors::det_jm(&j)), &eq11, 1e-10, 0.0));
    if R == 1 {
        // The generalised cross product has length exactly H.
        let h = arm.manipulability(&q);
        prop_assert!((adj.norm() - h).abs() <= 1e-12 * h);
    }
    Ok(())
}

macro_rules! suite {
    ($($(#[$attr:meta])* $name:ident: $n:literal, $m:literal, $r:literal;)*) => {$(
        proptest! {
            #![proptest_config(ProptestConfig { cases: 60, failure_persistence: None, ..ProptestConfig::default() })]
            #[test]
            $(#[$attr])*
            fn $name(arm in design::<$n, $m, $r>(), raw in configuration::<$n>()) {
                check(&arm, raw)?;
            }
        }
    )*};
}

suite! {
    bases_position_3: 3, 2, 1;
    bases_position_5: 5, 2, 3;
    bases_pose_4: 4, 3, 1;
    #[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
    bases_pose_6: 6, 3, 3;
}

/// The unit basis keeps one orientation where Eq. 11 flips: across det J_m = 0.
#[test]
fn unit_basis_is_continuous_across_the_pole_of_eq11() {
    let arm = DhArm::paper();
    // det J_m = l1 (l2 sin θ2 + l3 sin(θ2 + θ3)) changes sign between these two
    // configurations, where J keeps full rank.
    let (before, after) = (
        SVector::from([0.0, -0.3, 1.0]),
        SVector::from([0.0, -0.6, 1.0]),
    );
    let dj = |q: &SVector<f64, 3>| minors::det_jm(&arm.jacobian(q));
    let (mut lo, mut hi) = (before, after);
    assert!(
        dj(&lo).signum() != dj(&hi).signum(),
        "the segment crosses det J_m = 0"
    );
    for _ in 0..60 {
        let mid = (lo + hi) / 2.0;
        if dj(&mid).signum() == dj(&lo).signum() {
            lo = mid
        } else {
            hi = mid
        }
    }
    let eps = 1e-7;
    let a = lo - SVector::from([0.0, eps, 0.0]);
    let b = hi + SVector::from([0.0, eps, 0.0]);
    let ua = null_basis::compute::<3, 2, 1>(NullBasis::Unit, &arm.jacobian(&a));
    let ub = null_basis::compute::<3, 2, 1>(NullBasis::Unit, &arm.jacobian(&b));
    assert!(
        (ua - ub).norm() < 1e-5,
        "unit basis is continuous: {ua} vs {ub}"
    );
    let za = arm.null_basis(&a);
    let zb = arm.null_basis(&b);
    assert!(za[(2, 0)] == -1.0 && zb[(2, 0)] == -1.0);
    // Eq. 11 normalised points the other way on the far side of the pole.
    assert!(
        (za.normalize() + zb.normalize()).norm() < 1e-5,
        "Eq. 11 flips: {za} vs {zb}"
    );
}
