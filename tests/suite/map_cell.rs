//! The generated map kernel (`map_cell`, one block) computes exactly what the separate
//! generated methods compute, its four-lane form (`map_cells4`) what it computes per lane, and the reference's cell matches it within 1e-10, on arms
//! that are not the paper's: a pose arm with a prismatic joint and a 4R position arm.

use nullspace::{MapCell, PlanarArm, SVector, ToDhArm};
use proptest::prelude::*;

use super::arms;
use arms::{FourR, PoseArm};

fn separate<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> MapCell<N, M, R> {
    MapCell {
        position: arm.position(q),
        jacobian: arm.jacobian(q),
        det_jjt: arm.det_jjt(q),
        optimality_constraint: arm.optimality_constraint(q).0,
        adjugate_reduced_hessian: arm.adjugate_reduced_hessian(q),
    }
}

fn entries<const N: usize, const M: usize, const R: usize>(c: &MapCell<N, M, R>) -> Vec<f64> {
    let mut v: Vec<f64> = c
        .position
        .iter()
        .chain(c.jacobian.iter())
        .copied()
        .collect();
    v.push(c.det_jjt);
    v.extend(
        c.optimality_constraint
            .iter()
            .chain(c.adjugate_reduced_hessian.iter()),
    );
    v
}

fn check<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + ToDhArm<N, M, R>),
    q: SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let cell = entries(&arm.map_cell(&q));
    // bit for bit: the same expressions, emitted in one block instead of several
    let apart = entries(&separate(arm, &q));
    for (a, b) in cell.iter().zip(&apart) {
        prop_assert_eq!(a.to_bits(), b.to_bits(), "{} vs {}", a, b);
    }
    // away from kinematic singularities, where g and Z_adjᵀBZ_adj lose digits
    prop_assume!(arm.manipulability(&q) > 1e-3 * arm.jacobian(&q).norm().powi(M as i32));
    // four lanes: each the scalar cell, to rounding (vector sin_cos is within 2 ulp)
    let others = [q.map(|x| x + 0.3), q.map(|x| -x), q.map(|x| 0.5 * x)];
    let lanes = arm.map_cells4(&[others[0], q, others[1], others[2]]);
    for (lane, config) in lanes.iter().zip([others[0], q, others[1], others[2]]) {
        if arm.manipulability(&config) <= 1e-3 * arm.jacobian(&config).norm().powi(M as i32) {
            continue;
        }
        let (a, b) = (entries(lane), entries(&arm.map_cell(&config)));
        let scale = b
            .iter()
            .filter(|x| x.is_finite())
            .fold(1.0f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(&b) {
            prop_assert_eq!(x.is_nan(), y.is_nan());
            prop_assert!(
                !y.is_finite() || (x - y).abs() <= 1e-11 * scale,
                "lane {} vs {}",
                x,
                y
            );
        }
    }
    let reference = entries(&arm.to_dh_arm().unwrap().map_cell(&q));
    let scale = reference.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (a, b) in cell.iter().zip(&reference) {
        prop_assert!(
            a.is_finite() && (a - b).abs() <= 1e-10 * scale,
            "{} vs {}",
            a,
            b
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn pose_arm_cell(q in prop::array::uniform5(-3.0f64..3.0), l4 in 0.3f64..1.5) {
        let mut q = SVector::from(q);
        q[1] = 0.5 + q[1] / 6.0; // the prismatic joint's extension
        check(&PoseArm { l4 }, q)?;
    }

    #[test]
    fn four_r_cell(q in prop::array::uniform4(-3.0f64..3.0)) {
        check(&FourR, SVector::from(q))?;
    }
}
