//! Every criterion on 25 random designs: the expressions the derive would emit (run by
//! the interpreter over the same graph) against the num-dual reference interpreting
//! the criterion, at 1,000 regular configurations per design and criterion.

use nullspace_cli::interpreted::Interpreted;
use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
use nullspace_runtime::{
    Criterion, DhArm, Function, Measure, PlanarArm, Quantity, SVector, ToDhArm,
    compare_with_reference, minors,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

const DESIGNS: usize = 25;
const CONFIGS: usize = 1000;

/// The built-in measures and three expressions over them, joints and constants.
fn criteria() -> Vec<Criterion> {
    let m = Criterion::Measure;
    let mut all: Vec<Criterion> = Measure::ALL.into_iter().map(m).collect();
    all.push(
        m(Measure::Manipulability)
            - Criterion::Const(0.1) * (Criterion::Joint(1).powi(2) + Criterion::Joint(2).powi(2)),
    );
    all.push(
        m(Measure::InverseCondition).call(Function::Ln)
            + Criterion::Const(0.5) * Criterion::Joint(2).call(Function::Cos),
    );
    all.push(
        (m(Measure::MinSingularValue) * m(Measure::Manipulability)).call(Function::Sqrt)
            / (Criterion::Const(1.0) + (-m(Measure::JointLimits)).call(Function::Exp))
            - Criterion::Const(0.05) * m(Measure::JointLimitBarrier),
    );
    all
}

fn uniform(runner: &mut TestRunner, lo: f64, hi: f64) -> f64 {
    (lo..hi).new_tree(runner).unwrap().current()
}

/// A random arm of n joints: lengths, offsets, a prismatic joint now and then, and
/// limits on about half the joints (at least one).
fn design(runner: &mut TestRunner, n: usize, task: Task) -> ArmSpec {
    let joints: Vec<JointSpec> = (0..n)
        .map(|k| {
            let prismatic = k > 0 && uniform(runner, 0.0, 1.0) < 0.2;
            JointSpec {
                kind: if prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                a: Value::Const(uniform(runner, 0.3, 1.5)),
                theta: Value::Const(uniform(runner, -0.8, 0.8)),
            }
        })
        .collect();
    let mut limits: Vec<Option<(f64, f64)>> = (0..n)
        .map(|k| {
            let lo = if joints[k].kind == JointKind::Prismatic {
                uniform(runner, -0.2, 0.0)
            } else {
                uniform(runner, -3.0, -0.5)
            };
            let hi = if joints[k].kind == JointKind::Prismatic {
                uniform(runner, 0.3, 1.0)
            } else {
                uniform(runner, 0.5, 3.0)
            };
            (uniform(runner, 0.0, 1.0) < 0.5).then_some((lo, hi))
        })
        .collect();
    if limits.iter().all(Option::is_none) {
        limits[n - 1] = Some((-2.0, 2.0));
    }
    ArmSpec {
        task,
        joints,
        params: vec![],
        criterion: Criterion::default(),
        limits,
    }
}

/// A configuration away from kinematic singularities, Eq. 11's poles, equal singular
/// values and the last 2 % of every limited joint's range.
fn regular<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    runner: &mut TestRunner,
) -> SVector<f64, N> {
    loop {
        let q = SVector::<f64, N>::from_fn(|k, _| match (arm.limits()[k], arm.joints()[k].kind) {
            (Some((lo, hi)), _) => lo + (hi - lo) * uniform(runner, 0.02, 0.98),
            (None, nullspace_runtime::JointKind::Revolute) => uniform(runner, -3.1, 3.1),
            (None, nullspace_runtime::JointKind::Prismatic) => uniform(runner, -0.2, 1.0),
        });
        let j = arm.jacobian(&q);
        let jm = minors::det_jm(&j).abs() / j.fixed_view::<M, M>(0, 0).norm().powi(M as i32);
        if minors::kinematic_ratio(&j) >= 1e-2
            && jm >= 1e-2
            && minors::position_inverse_condition(&j) <= 0.99
            && arm.null_basis(&q).norm() <= 50.0
        {
            return q;
        }
    }
}

/// The worst relative differences (value and gradient; second order) of one design
/// over every criterion.
fn check<const N: usize, const M: usize, const R: usize>(
    runner: &mut TestRunner,
    task: Task,
) -> (f64, f64) {
    let mut spec = design(runner, N, task);
    let mut worst = (0.0f64, 0.0f64);
    for c in criteria() {
        spec.criterion = c;
        let arm = Interpreted::<N, M, R>::new(&spec, vec![]).unwrap();
        let reference = arm.to_dh_arm().unwrap();
        assert_eq!(reference.criterion_expr(), &spec.criterion);
        for _ in 0..CONFIGS {
            let q = regular(&reference, runner);
            let d = compare_with_reference(&arm, &q).unwrap();
            let first = [
                Quantity::Criterion,
                Quantity::CriterionGradient,
                Quantity::OptimalityConstraint,
            ]
            .map(|k| d.get(k));
            let second = [
                Quantity::CriterionHessian,
                Quantity::ConstraintJacobian,
                Quantity::AdjugateReducedHessian,
            ]
            .map(|k| d.get(k));
            // (a NaN fails these, so the maxima below are of numbers)
            assert!(
                first.iter().all(|&v| v <= 1e-10) && second.iter().all(|&v| v <= 1e-9),
                "{}: {first:?} {second:?} at {q:?}",
                spec.criterion
            );
            let (first, second) = (
                first.into_iter().fold(0.0, f64::max),
                second.into_iter().fold(0.0, f64::max),
            );
            worst = (worst.0.max(first), worst.1.max(second));
            if second > 1e-10 {
                println!(
                    "n = {N}, m = {M}, {}: {first:.1e} {second:.1e}",
                    spec.criterion
                );
            }
        }
    }
    worst
}

#[test]
fn every_criterion_agrees_on_25_random_designs() {
    let mut runner = TestRunner::deterministic();
    let mut worst = (0.0f64, 0.0f64);
    for d in 0..DESIGNS {
        let w = match d % 6 {
            0 => check::<3, 2, 1>(&mut runner, Task::Position),
            1 => check::<4, 2, 2>(&mut runner, Task::Position),
            2 => check::<4, 3, 1>(&mut runner, Task::Pose),
            3 => check::<5, 2, 3>(&mut runner, Task::Position),
            4 => check::<5, 3, 2>(&mut runner, Task::Pose),
            _ => check::<6, 3, 3>(&mut runner, Task::Pose),
        };
        worst = (worst.0.max(w.0), worst.1.max(w.1));
    }
    println!(
        "{DESIGNS} designs × {} criteria × {CONFIGS} configurations: worst relative difference {:.1e} (H, ∇H, g), {:.1e} (∇²H, y, ZᵀBZ)",
        criteria().len(),
        worst.0,
        worst.1
    );
}

/// The TOML key reads the criterion as the derive does: parameters named only by the
/// criterion are parameters, limits come from the joints, errors carry line and column.
#[test]
fn toml_criteria_are_read_like_the_attribute() {
    let joints = "[[joint]]\nkind = \"revolute\"\na = 1.0\nlimits = [-2.0, 2.0]\n".repeat(3);
    let text = format!(
        "criterion = \"manipulability - w * joint_limits\"\n{joints}[parameters]\nw = 0.1\n"
    );
    let d = nullspace_cli::description::parse("arm.toml", &text).unwrap();
    assert_eq!(
        d.spec.criterion.to_string(),
        "manipulability - p0 * joint_limits"
    );
    assert_eq!(
        (d.spec.params.clone(), d.values.clone()),
        (vec!["w".to_string()], vec![Some(0.1)])
    );
    assert_eq!(d.spec.limit(2), Some((-2.0, 2.0)));
    let arm = Interpreted::<3, 2, 1>::new(&d.spec, vec![0.1]).unwrap();
    let q = SVector::from([0.2, 1.0, -0.5]);
    // limits (−2, 2) on all three joints: widths 4, midpoints 0
    let limits = -((0.2f64 / 4.0).powi(2) + (1.0f64 / 4.0).powi(2) + (0.5f64 / 4.0).powi(2));
    let expected = arm.manipulability(&q) - 0.1 * limits;
    assert!((arm.criterion(&q) - expected).abs() < 1e-14);

    for (criterion, message) in [
        ("q[3]", "q[3] is out of range"),
        ("manipulability.abs()", "method `abs` is not supported"),
        ("v * manipulability", "unknown name `v`"),
        ("q[0] +", "is not an expression"),
    ] {
        let text = format!("criterion = \"{criterion}\"\n{joints}");
        let e = nullspace_cli::description::parse("arm.toml", &text).unwrap_err();
        assert_eq!((e.line, e.column), (1, 13), "{e}");
        assert!(e.message.contains(message), "{e}");
    }
    let text = format!(
        "criterion = \"joint_limits\"\n{}",
        "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)
    );
    let e = nullspace_cli::description::parse("arm.toml", &text).unwrap_err();
    assert!(e.message.contains("needs limits"), "{e}");
    let text = joints.replacen("limits = [-2.0, 2.0]", "limits = [2.0, -2.0]", 1);
    let e = nullspace_cli::description::parse("arm.toml", &text).unwrap_err();
    assert!(e.message.contains("lower then upper") && e.line == 4, "{e}");
}
