//! The interpreted model that `analyze` and `sweep` run on, against the num-dual
//! reference built from the same description.

use std::path::Path;

use nullspace_cli::interpreted::Interpreted;
use nullspace_runtime::{DhArm, PlanarArm, SVector, Task};
use proptest::prelude::*;

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    d / b.iter().map(|y| y * y).sum::<f64>().sqrt().max(1.0)
}

fn check<const N: usize, const M: usize, const R: usize>(
    toml: &str,
    task: Task,
    q: [f64; N],
) -> Result<(), TestCaseError> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = nullspace_cli::load(&root.join(toml)).unwrap();
    let values = d.parameter_values().unwrap();
    let arm = Interpreted::<N, M, R>::new(&d.spec, values.clone()).unwrap();
    let joints: [nullspace_runtime::Joint; N] = d.joints_with(&values).try_into().unwrap();
    let reference = DhArm::<N, M, R>::new(task, joints).unwrap();
    let q = SVector::from(q);
    let (a, b) = (arm.evaluate(&q), reference.evaluate(&q));
    prop_assume!(b.manipulability > 1e-3 * b.jacobian.norm().powi(M as i32));
    prop_assert!(rel(a.position.as_slice(), b.position.as_slice()) < 1e-13);
    prop_assert!(rel(a.jacobian.as_slice(), b.jacobian.as_slice()) < 1e-13);
    prop_assert!(
        rel(
            a.manipulability_gradient.as_slice(),
            b.manipulability_gradient.as_slice()
        ) < 1e-10
    );
    prop_assert!(
        rel(
            a.manipulability_hessian.as_slice(),
            b.manipulability_hessian.as_slice()
        ) < 1e-9
    );
    let (c, d) = (
        arm.adjugate_reduced_hessian(&q),
        reference.adjugate_reduced_hessian(&q),
    );
    prop_assert!(rel(c.as_slice(), d.as_slice()) < 1e-9, "{c} vs {d}");
    let (g, y) = arm.optimality_constraint(&q);
    let (g2, y2) = reference.optimality_constraint(&q);
    prop_assert!(
        rel(g.as_slice(), g2.as_slice()) < 1e-10 && rel(y.as_slice(), y2.as_slice()) < 1e-9
    );
    if arm.joint_kinds()[0] == nullspace_runtime::JointKind::Revolute {
        invariant_under_base_rotation(&arm, &q)?;
    }
    Ok(())
}

/// A base rotation changes nothing the analysis uses, to the last bit: those quantities
/// come from the arm seen from its first link, so θ1 does not enter them at all, and
/// their θ1 derivatives are exactly zero.
fn invariant_under_base_rotation<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    q: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let mut turned = *q;
    turned[0] += 1.234;
    let (a, b) = (arm.evaluate(q), arm.evaluate(&turned));
    prop_assert_eq!(a.det_jjt.to_bits(), b.det_jjt.to_bits());
    prop_assert_eq!(a.manipulability_gradient, b.manipulability_gradient);
    prop_assert_eq!(a.manipulability_hessian, b.manipulability_hessian);
    prop_assert_eq!(
        arm.optimality_constraint(q),
        arm.optimality_constraint(&turned)
    );
    prop_assert_eq!(
        arm.adjugate_reduced_hessian(q),
        arm.adjugate_reduced_hessian(&turned)
    );
    prop_assert_eq!(a.manipulability_gradient[0], 0.0);
    prop_assert!(a.manipulability_hessian.row(0).iter().all(|&v| v == 0.0));
    prop_assert!(
        arm.optimality_constraint(q)
            .1
            .column(0)
            .iter()
            .all(|&v| v == 0.0)
    );
    // while the task coordinates do turn
    prop_assert!(a.position != b.position);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn paper_arm(q in prop::array::uniform3(-3.2..3.2f64)) {
        check::<3, 2, 1>("examples/paper.toml", Task::Position, q)?;
    }

    #[test]
    fn pose_arm_with_parameters(q in prop::array::uniform5(-3.2..3.2f64)) {
        check::<5, 3, 2>("cli/tests/data/pose_arm.toml", Task::Pose, q)?;
    }
}

#[test]
fn dimensions_must_match() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = nullspace_cli::load(&root.join("examples/paper.toml")).unwrap();
    assert!(Interpreted::<4, 2, 2>::new(&d.spec, vec![]).is_none());
    assert!(Interpreted::<3, 2, 1>::new(&d.spec, vec![1.0]).is_none());
}
