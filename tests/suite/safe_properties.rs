//! The safe layer under hostile inputs, on generated code: random link lengths from 0
//! and 1e-12 to 1e12, exactly singular configurations (stretched, folded, det J_m = 0,
//! prismatic joints at zero extension), NaN and ±∞. Every call returns finite values or a
//! typed error, and never panics.
//!
//! Cases: 3000 by default; set NULLSPACE_LONG_TESTS=1 for 100,000.

use std::f64::consts::PI;

use nullspace::analysis::{Circle, Method, NewtonOptions, TrackOptions, project, track};
use nullspace::{EvalError, NullBasis, PlanarArm, SVector, SafeArm, ToDhArm, Tolerances};
use proptest::prelude::*;

#[derive(PlanarArm)]
#[joints(
    revolute { a: a1 },
    revolute { a: a2, theta: t2 },
    prismatic { a: a3, theta: t3 },
    revolute { a: a4 },
)]
struct Rrpr {
    a1: f64,
    a2: f64,
    t2: f64,
    a3: f64,
    t3: f64,
    a4: f64,
}

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(revolute { a: a1 }, revolute { a: a2 }, revolute { a: a3 }, revolute { a: a4 })]
struct Pose4 {
    a1: f64,
    a2: f64,
    a3: f64,
    a4: f64,
}

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, prismatic { a: 0.8, theta: 0.3 }, revolute { a: 0.6 })]
struct Rpr;

#[derive(PlanarArm)]
#[arm(criterion = inverse_condition - 0.05 * joint_limits)]
#[joints(
    revolute { a: a1 },
    revolute { a: a2, limits: (-2.5, 2.5) },
    prismatic { a: a3, theta: 0.3, limits: (-0.5, 1.0) },
    revolute { a: a4, limits: (-1.0, 2.0) },
)]
struct RrprCondition {
    a1: f64,
    a2: f64,
    a3: f64,
    a4: f64,
}

#[derive(PlanarArm)]
#[arm(task = pose, criterion = min_singular_value.ln() + 0.1 * joint_limit_barrier)]
#[joints(
    revolute { a: a1, limits: (-3.0, 3.0) },
    revolute { a: a2, limits: (-2.0, 2.0) },
    revolute { a: a3 },
    revolute { a: a4, limits: (-1.5, 1.5) },
)]
struct Pose4Barrier {
    a1: f64,
    a2: f64,
    a3: f64,
    a4: f64,
}

fn cases() -> u32 {
    if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() {
        100_000
    } else {
        3000
    }
}

fn length() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(1e-12),
        Just(1e12),
        1e-12f64..1e-6,
        0.1f64..3.0,
        1e6f64..1e12,
        Just(f64::NAN),
        Just(f64::INFINITY)
    ]
}

fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(PI),
        Just(-PI),
        Just(PI / 2.0),
        -3.2f64..3.2,
        1e11f64..1e12,
        -1e-12f64..1e-12,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
    ]
}

fn all_finite<'a>(v: impl IntoIterator<Item = &'a f64>) -> bool {
    v.into_iter().all(|x| x.is_finite())
}

/// Every safe call on one arm and configuration: a value with finite entries, or an error.
fn check_safe<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let t = Tolerances::default();
    if let Ok(v) = arm.try_position(q) {
        prop_assert!(all_finite(v.iter()));
    }
    if let Ok(v) = arm.try_jacobian(q) {
        prop_assert!(all_finite(v.iter()));
    }
    if let Ok(v) = arm.try_task_hessians(q) {
        prop_assert!(v.iter().all(|h| all_finite(h.iter())));
    }
    if let Ok(v) = arm.try_manipulability(q) {
        prop_assert!(v.is_finite() && v >= 0.0);
    }
    if let Ok(v) = arm.try_manipulability_gradient(q, &t) {
        prop_assert!(all_finite(v.iter()));
    }
    if let Ok(v) = arm.try_manipulability_hessian(q, &t) {
        prop_assert!(all_finite(v.iter()));
    }
    if let Ok(v) = arm.try_null_basis(q, &t) {
        prop_assert!(all_finite(v.iter()));
    }
    if let Ok(e) = arm.try_evaluate(q, &t) {
        prop_assert!(
            all_finite(e.manipulability_hessian.iter()) && all_finite(e.null_basis.iter())
        );
    }
    // Each error must be the one the inputs call for, judged independently of the safe
    // layer: J Jᵀ's determinant by nalgebra's LU, not the Cauchy–Binet minors it uses.
    let input_finite = all_finite(q.iter());
    let (kinematic, minor) = if input_finite {
        let j = arm.jacobian(q);
        let ratio = |d: f64, m: nalgebra::DMatrix<f64>| d.abs().sqrt() / m.norm().powi(M as i32);
        let jd = nalgebra::DMatrix::from_column_slice(M, N, j.as_slice());
        let jm = jd.columns(0, M).into_owned();
        (
            ratio((&jd * jd.transpose()).determinant(), jd),
            ratio(jm.determinant().powi(2), jm),
        )
    } else {
        (f64::NAN, f64::NAN)
    };
    for basis in [NullBasis::Eq11, NullBasis::Adjugate, NullBasis::Unit] {
        match arm.try_optimality(q, basis, &t) {
            Ok(o) => {
                prop_assert!(input_finite);
                prop_assert!(all_finite(
                    o.reduced_hessian
                        .iter()
                        .chain(o.y.iter())
                        .chain(o.g.iter())
                        .chain(o.lambda.iter())
                ));
            }
            Err(EvalError::NonFiniteInput { joint, .. }) => {
                prop_assert!(!q[joint].is_finite(), "joint {joint} is finite: {q:?}")
            }
            // 4× margin: the two ratios round differently near the threshold
            Err(EvalError::KinematicSingularity { .. }) => prop_assert!(
                input_finite && (kinematic.is_nan() || kinematic <= 4.0 * t.kinematic),
                "refused as singular at H/|J|^m = {kinematic:e}"
            ),
            Err(EvalError::SingularMinor { .. }) => prop_assert!(
                (basis == NullBasis::Eq11 || R > 1) && (minor.is_nan() || minor <= 4.0 * t.minor),
                "refused for det J_m at |det J_m|/|J_m|^m = {minor:e} with {basis:?}"
            ),
            // overflow of a huge but finite design
            Err(EvalError::NonFiniteOutput { .. }) => prop_assert!(input_finite),
            Err(e @ (EvalError::JointLimit { .. } | EvalError::EqualSingularValues { .. })) => {
                criterion_error_is_called_for(arm, q, &e)?
            }
            Err(e) => prop_assert!(false, "an error the safe layer does not document: {e}"),
        }
    }
    Ok(())
}

/// A criterion error names what an independent check finds at q: a joint at or beyond
/// its limits, or σ_min = σ_max by nalgebra's SVD.
fn criterion_error_is_called_for<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
    e: &EvalError,
) -> Result<(), TestCaseError> {
    match *e {
        EvalError::JointLimit {
            joint,
            value,
            lo,
            hi,
        } => {
            prop_assert_eq!(arm.joint_limits()[joint], Some((lo, hi)));
            prop_assert!(value == q[joint] && !(lo < value && value < hi), "{e}");
        }
        EvalError::EqualSingularValues { .. } => {
            let j = arm.jacobian(q);
            let rows = nalgebra::DMatrix::from_fn(2, N, |r, c| j[(r, c)]);
            let sv = rows.svd(false, false).singular_values;
            prop_assert!(sv.min() >= (1.0 - 1e-4) * sv.max(), "{e}: σ = {sv}");
        }
        _ => prop_assert!(false, "not a criterion error: {e}"),
    }
    Ok(())
}

/// The criterion's safe methods: finite values, or the error the inputs call for.
fn check_criterion<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let t = Tolerances::default();
    let results = [
        arm.try_criterion(q, &t).map(|v| vec![v]),
        arm.try_criterion_gradient(q, &t)
            .map(|v| v.as_slice().to_vec()),
        arm.try_criterion_hessian(q, &t)
            .map(|v| v.as_slice().to_vec()),
    ];
    for r in results {
        match r {
            Ok(v) => prop_assert!(all_finite(v.iter())),
            Err(EvalError::NonFiniteInput { joint, .. }) => prop_assert!(!q[joint].is_finite()),
            // (NaN only for a design whose J is not finite, an infinite link say)
            Err(EvalError::KinematicSingularity { ratio, .. }) => prop_assert!(
                ratio <= 4.0 * t.kinematic
                    || (ratio.is_nan() && !all_finite(arm.jacobian(q).iter())),
                "refused as singular at {ratio:e}"
            ),
            Err(EvalError::NonFiniteOutput { .. }) => prop_assert!(all_finite(q.iter())),
            Err(e) => criterion_error_is_called_for(arm, q, &e)?,
        }
    }
    check_safe(arm, q)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// Every built-in criterion and three expressions, on the reference (the criterion is
    /// a run-time value there), over the same hostile designs and configurations.
    #[test]
    fn every_criterion_is_safe_on_the_reference(a in prop::array::uniform4(length()), q in prop::array::uniform4(angle())) {
        use nullspace::{Criterion, DhArm, Function, Joint, Measure, Task};
        let m = Criterion::Measure;
        let criteria = Measure::ALL.map(m).into_iter().chain([
            m(Measure::Manipulability) - Criterion::Const(0.1) * Criterion::Joint(1).powi(2),
            m(Measure::MinSingularValue).call(Function::Ln) + Criterion::Const(0.1) * m(Measure::JointLimitBarrier),
            m(Measure::InverseCondition) / (Criterion::Const(1.0) + (-m(Measure::JointLimits)).call(Function::Exp)),
        ]);
        let joints = [Joint::revolute(a[0]), Joint::revolute(a[1]), Joint::prismatic(a[2]).with_theta(0.3), Joint::revolute(a[3])];
        // a design that is not finite is refused by its description, as above
        if let Ok(arm) = DhArm::<4, 2, 2>::new(Task::Position, joints) {
            let arm = arm.with_limits([None, Some((-2.5, 2.5)), Some((-0.5, 1.0)), Some((-1.0, 2.0))]).unwrap();
            for c in criteria {
                check_criterion(&arm.clone().with_criterion(c).unwrap(), &SVector::from(q))?;
            }
        }
    }

    #[test]
    fn criteria_never_return_non_finite_values(a in prop::array::uniform4(length()), q in prop::array::uniform4(angle())) {
        check_criterion(&RrprCondition { a1: a[0], a2: a[1], a3: a[2], a4: a[3] }, &SVector::from(q))?;
        check_criterion(&Pose4Barrier { a1: a[0], a2: a[1], a3: a[2], a4: a[3] }, &SVector::from(q))?;
    }

    #[test]
    fn generated_rrpr_never_returns_non_finite_values(
        a in prop::array::uniform4(length()), t2 in angle(), t3 in angle(), q in prop::array::uniform4(angle()),
    ) {
        let arm = Rrpr { a1: a[0], a2: a[1], t2, a3: a[2], t3, a4: a[3] };
        // a non-finite design is rejected by its description
        prop_assert_eq!(arm.to_dh_arm().is_ok(), a.iter().all(|v| v.is_finite()) && t2.is_finite() && t3.is_finite());
        check_safe(&arm, &SVector::from(q))?;
    }

    #[test]
    fn generated_pose_arm_never_returns_non_finite_values(a in prop::array::uniform4(length()), q in prop::array::uniform4(angle())) {
        check_safe(&Pose4 { a1: a[0], a2: a[1], a3: a[2], a4: a[3] }, &SVector::from(q))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 30, failure_persistence: None, ..ProptestConfig::default() })]

    /// The analysis entry points return values or typed errors on hostile starts and targets.
    #[test]
    fn analysis_never_panics(q in prop::array::uniform3(angle()), x in prop::array::uniform2(prop_oneof![-10.0f64..10.0, Just(f64::NAN), Just(1e300)])) {
        let arm = Rpr;
        let q = SVector::from(q);
        let _ = project(&arm, &q, &SVector::from(x), &NewtonOptions::default());
        let opts = TrackOptions { max_steps: 200, ..TrackOptions::default() };
        let circle = Circle { r: 0.2, c: 1.5 };
        if let Ok(run) = track(&arm, &circle, &Method::ExtendedJacobian { gain: 5.0 }, &q, &opts) {
            // whatever the start (off the path, the error feedback pulls it on), the
            // samples are finite, in time order, and report the task error they have
            use nullspace::analysis::Trajectory as _;
            for s in &run.samples {
                prop_assert!(s.theta.iter().all(|v| v.is_finite()));
                let error = (arm.position(&s.theta) - circle.position(s.t)).norm();
                prop_assert!((s.error - error).abs() <= 1e-9 * (1.0 + error), "reported {} vs {error} at t = {}", s.error, s.t);
            }
            prop_assert!(run.samples.windows(2).all(|w| w[0].t <= w[1].t));
            prop_assert!(run.t_end >= 0.0 && run.t_end <= 1.0);
        }
    }
}
