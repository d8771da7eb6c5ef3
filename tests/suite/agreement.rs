//! Generated solvers against the num-dual reference: 25 designs, n = 3..10,
//! position and pose, revolute and prismatic, literal and field parameters;
//! every quantity at 1,000 random configurations away from singular sets.

use nullspace::{Discrepancy, PlanarArm, SVector, ToDhArm, compare_with_reference};
use nullspace_runtime::minors;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

const CONFIGS: usize = 1000;

#[derive(PlanarArm)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
struct Paper;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: l1 },
    revolute { a: l2, theta: t2 },
    revolute { a: l3, theta: -0.4 },
)]
struct PaperFields {
    l1: f64,
    l2: f64,
    l3: f64,
    t2: f64,
}

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, prismatic { a: 0.8, theta: 0.5 }, revolute { a: 0.9 })]
struct Rpr;

#[derive(PlanarArm)]
#[joints(
    prismatic { a: base, theta: 0.3 },
    revolute { a: 1.5, theta: 0.2 },
    revolute { a: 1 },
)]
struct Prr {
    base: f64,
}

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.7 },
    revolute { a: 0.5 },
)]
struct R4;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.2 },
    revolute { a: 1.0 },
    revolute { a: 0.8 },
    revolute { a: 0.5 },
)]
struct Pose4;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.8, theta: -0.3 },
    prismatic { a: ext, theta: 0.1 },
    revolute { a: 0.6 },
)]
struct Rrpr {
    ext: f64,
}

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    prismatic { a: 0.5, theta: 0.3 },
    revolute { a: 0.8 },
    revolute { a: 0.4 },
)]
struct PosePrismatic4;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 1.0 },
    revolute { a: 1.0 },
    revolute { a: 1.0 },
    revolute { a: 1.0 },
)]
struct R5;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.1 },
    revolute { a: 0.9, theta: t },
    revolute { a: 0.8 },
    revolute { a: 0.6 },
    revolute { a: 0.3 },
)]
struct Pose5 {
    t: f64,
}

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    prismatic { a: 0.4, theta: 1.0 },
    revolute { a: 0.7 },
    prismatic { a: 0.3, theta: -0.5 },
    revolute { a: 0.5 },
)]
struct Mixed5;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
    revolute { a: 0.5 },
)]
struct R6;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
    revolute { a: 0.5 },
)]
struct Pose6;

#[derive(PlanarArm)]
#[joints(
    prismatic { a: 0.5 },
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
)]
struct Prrrrr;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: a1 },
    prismatic { a: a2, theta: 0.7 },
    revolute { a: a3 },
    revolute { a: 0.7, theta: t4 },
    revolute { a: 0.6 },
    revolute { a: 0.2 },
)]
struct PoseFields6 {
    a1: f64,
    a2: f64,
    a3: f64,
    t4: f64,
}

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
)]
struct R7;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    prismatic { a: 0.4, theta: -0.6 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    prismatic { a: 0.3, theta: 0.9 },
    revolute { a: 0.5 },
)]
struct PoseMixed7;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.95 },
    revolute { a: 0.9 },
    revolute { a: 0.85 },
    revolute { a: 0.8 },
    revolute { a: 0.75 },
    revolute { a: 0.7 },
    revolute { a: 0.65 },
)]
struct R8;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.95 },
    revolute { a: 0.9 },
    revolute { a: 0.85 },
    revolute { a: 0.8 },
    revolute { a: 0.75 },
    revolute { a: 0.7 },
    revolute { a: 0.65 },
)]
struct Pose8;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
    revolute { a: 0.5 },
    revolute { a: 0.4 },
    revolute { a: 0.3 },
    revolute { a: 0.2 },
)]
struct R9;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
    revolute { a: 0.5 },
    revolute { a: 0.4 },
    revolute { a: 0.3 },
    revolute { a: 0.2 },
)]
struct Pose9;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
    revolute { a: 1 },
)]
struct R10;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.9 },
    revolute { a: 0.8 },
    revolute { a: 0.7 },
    revolute { a: 0.6 },
    revolute { a: 0.5 },
    revolute { a: 0.4 },
    revolute { a: 0.3 },
    revolute { a: 0.2 },
    revolute { a: 0.1 },
)]
struct Pose10;

#[derive(PlanarArm)]
#[joints(
    revolute { a: a1 },
    prismatic { a: 0.5, theta: 0.4 },
    revolute { a: a3, theta: t3 },
    revolute { a: 0.7 },
    prismatic { a: 0.3, theta: -1.2 },
    revolute { a: 0.6 },
    revolute { a: a7 },
    revolute { a: 0.4 },
    prismatic { a: 0.2, theta: 0.8 },
    revolute { a: 0.3 },
)]
struct Mixed10 {
    a1: f64,
    a3: f64,
    t3: f64,
    a7: f64,
}

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 2.0 },
    revolute { a: 1.0, theta: 1.5707963267948966 },
    revolute { a: 0.5 },
    revolute { a: 0.0 },
)]
struct PoseZeroLink;

/// Random configurations away from singular sets: H/‖J‖^m and |det J_m|/‖J_m‖^m
/// at least 1e-2, and Eq. 11's Z of moderate size.
fn agreement<const N: usize, const M: usize, const R: usize, A>(name: &str, arm: &A) -> Discrepancy
where
    A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
{
    let reference = arm.to_dh_arm().unwrap();
    let mut runner = TestRunner::deterministic();
    let mut worst = Discrepancy::default();
    let mut accepted = 0;
    let mut tried = 0;
    while accepted < CONFIGS {
        tried += 1;
        assert!(
            tried < 50 * CONFIGS,
            "{name}: too few regular configurations"
        );
        let raw = prop::array::uniform::<_, N>(-3.1f64..3.1)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        let q = SVector::<f64, N>::from_fn(|k, _| match reference.joints()[k].kind {
            nullspace::JointKind::Revolute => raw[k],
            nullspace::JointKind::Prismatic => 0.3 + raw[k] / 6.0,
        });
        let j = reference.jacobian(&q);
        let ratio = minors::det_jjt(&j).sqrt() / j.norm().powi(M as i32);
        let jm = minors::minor_ratio(&j);
        if ratio < 1e-2 || jm < 1e-2 || reference.null_basis(&q).norm() > 50.0 {
            continue;
        }
        accepted += 1;
        worst = worst.max(compare_with_reference(arm, &q).unwrap());
    }
    let ok = worst.fields().iter().all(|&(field, v)| {
        let tol = if matches!(
            field,
            "manipulability_hessian" | "constraint_jacobian" | "adjugate_reduced_hessian"
        ) {
            1e-9
        } else {
            1e-10
        };
        v <= tol
    });
    println!(
        "{name:>16} n = {N:>2}, m = {M}: worst {:.1e} ({} configurations)",
        worst.worst(),
        accepted
    );
    assert!(ok, "{name}: {worst:#?}");
    worst
}

// Three tests by size, not one: a failure names its group, and the harness can run them
// side by side.
#[test]
fn generated_code_agrees_with_the_reference_up_to_five_joints() {
    report([
        agreement("Paper", &Paper),
        agreement(
            "PaperFields",
            &PaperFields {
                l1: 3.0,
                l2: 2.5,
                l3: 2.0,
                t2: 0.3,
            },
        ),
        agreement("Rpr", &Rpr),
        agreement("Prr", &Prr { base: 0.7 }),
        agreement("R4", &R4),
        agreement("Pose4", &Pose4),
        agreement("Rrpr", &Rrpr { ext: 0.5 }),
        agreement("PosePrismatic4", &PosePrismatic4),
        agreement("PoseZeroLink", &PoseZeroLink),
        agreement("R5", &R5),
        agreement("Pose5", &Pose5 { t: -0.7 }),
        agreement("Mixed5", &Mixed5),
    ]);
}

#[test]
fn generated_code_agrees_with_the_reference_with_six_and_seven_joints() {
    report([
        agreement("R6", &R6),
        agreement("Pose6", &Pose6),
        agreement("Prrrrr", &Prrrrr),
        agreement(
            "PoseFields6",
            &PoseFields6 {
                a1: 1.3,
                a2: 0.4,
                a3: 0.9,
                t4: 0.25,
            },
        ),
        agreement("R7", &R7),
        agreement("PoseMixed7", &PoseMixed7),
    ]);
}

#[test]
fn generated_code_agrees_with_the_reference_with_eight_to_ten_joints() {
    report([
        agreement("R8", &R8),
        agreement("Pose8", &Pose8),
        agreement("R9", &R9),
        agreement("Pose9", &Pose9),
        agreement("R10", &R10),
        agreement("Pose10", &Pose10),
        agreement(
            "Mixed10",
            &Mixed10 {
                a1: 1.2,
                a3: 0.8,
                t3: 0.2,
                a7: 0.5,
            },
        ),
    ]);
}

/// The worst discrepancy per quantity over the designs (each design asserted its own).
fn report<const K: usize>(runs: [Discrepancy; K]) {
    let worst = runs
        .into_iter()
        .fold(Discrepancy::default(), Discrepancy::max);
    println!("worst per quantity over {K} designs × {CONFIGS} configurations:");
    for (field, v) in worst.fields() {
        println!("  {field:>24}: {v:.2e}");
    }
}
