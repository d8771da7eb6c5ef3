//! The num-dual reference against central finite differences, over random designs.

use super::common;

use common::*;
use nalgebra::SVector;
use nullspace_runtime::{DhArm, PlanarArm};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use std::cell::Cell;

const CONFIGS_PER_DESIGN: usize = 5;

/// Every derivative of the reference against differences of the quantity below it:
/// relative error ≤ 1e-6, with an absolute floor of 1e-8 × the size of that quantity
/// for entries that are zero (where only the rounding of the difference remains).
fn check_design<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    raws: &[[f64; N]],
) -> Result<usize, TestCaseError> {
    let mut checked = 0;
    for raw in raws {
        let q = config_for(arm, *raw);
        // Finite differences lose their accuracy near D = 0; stay clear of it.
        if singularity_ratio(arm, &q) < 1e-2 {
            continue;
        }
        let h = 1e-5;
        let j = arm.jacobian(&q);
        let j_fd = fd_jacobian(|x| arm.position(x), &q, h);
        prop_assert!(
            close(&j, &j_fd, 1e-6, 1e-8 * (1.0 + arm.position(&q).norm())),
            "J: {j} vs {j_fd}"
        );

        let hess = arm.task_hessians(&q);
        for (i, hi) in hess.iter().enumerate() {
            let row_fd = fd_jacobian(|x| arm.jacobian(x).row(i).transpose(), &q, h);
            prop_assert!(
                close(hi, &row_fd, 1e-6, 1e-8 * (1.0 + j.norm())),
                "∇²F_{i}: {hi} vs {row_fd}"
            );
        }

        let grad = arm.manipulability_gradient(&q);
        let grad_fd =
            fd_jacobian(|x| SVector::<f64, 1>::new(arm.manipulability(x)), &q, h).transpose();
        prop_assert!(
            close(&grad, &grad_fd, 1e-6, 1e-8 * (1.0 + arm.manipulability(&q))),
            "∇H: {grad} vs {grad_fd}"
        );

        let hh = arm.manipulability_hessian(&q);
        let hh_fd = fd_jacobian(|x| arm.manipulability_gradient(x), &q, h);
        prop_assert!(
            close(&hh, &hh_fd, 1e-6, 1e-8 * (1.0 + grad.norm())),
            "∇²H: {hh} vs {hh_fd}"
        );
        prop_assert!(
            close(&hh, &hh.transpose(), 1e-12, 1e-12),
            "∇²H is symmetric"
        );
        checked += 1;
    }
    Ok(checked)
}

/// Runs `designs` random designs of one shape; returns (designs, configurations) checked.
fn run<const N: usize, const M: usize, const R: usize>(designs: u32) -> (usize, usize) {
    let mut runner = TestRunner::new(ProptestConfig {
        cases: designs,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let counts = Cell::new((0, 0));
    let strategy = (
        design::<N, M, R>(),
        prop::array::uniform::<_, CONFIGS_PER_DESIGN>(configuration::<N>()),
    );
    runner
        .run(&strategy, |(arm, raws)| {
            let checked = check_design(&arm, &raws)?;
            let (d, c) = counts.get();
            counts.set((d + 1, c + checked));
            Ok(())
        })
        .unwrap();
    counts.get()
}

#[test]
fn reference_matches_finite_differences() {
    let runs = [
        run::<3, 2, 1>(8),
        run::<4, 2, 2>(6),
        run::<5, 2, 3>(6),
        run::<6, 2, 4>(6),
        run::<7, 2, 5>(4),
        run::<8, 2, 6>(4),
        run::<4, 3, 1>(6),
        run::<5, 3, 2>(6),
        run::<6, 3, 3>(4),
        run::<8, 3, 5>(4),
    ];
    let designs: usize = runs.iter().map(|r| r.0).sum();
    let configs: usize = runs.iter().map(|r| r.1).sum();
    println!("reference vs finite differences: {designs} designs, {configs} configurations");
    assert!(
        designs >= 20 && configs >= 200,
        "{designs} designs, {configs} configurations"
    );
}

/// The paper's arm at a hand-picked configuration, against Eq. 17 written out.
#[test]
fn paper_jacobian_matches_eq17() {
    let (l1, l2, l3) = (3.0, 2.5, 2.0);
    let q = SVector::<f64, 3>::new(0.3, -1.1, 0.7);
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let (s123, c123) = (q[0] + q[1] + q[2]).sin_cos();
    let eq17 = nalgebra::SMatrix::<f64, 2, 3>::new(
        -(l1 * s1 + l2 * s12 + l3 * s123),
        -(l2 * s12 + l3 * s123),
        -l3 * s123,
        l1 * c1 + l2 * c12 + l3 * c123,
        l2 * c12 + l3 * c123,
        l3 * c123,
    );
    let j = DhArm::paper().jacobian(&q);
    assert!(close(&j, &eq17, 1e-14, 0.0), "{j} vs {eq17}");
}
