//! The safe layer under hostile inputs, on generated code: random link lengths from 0
//! and 1e-12 to 1e12, exactly singular configurations (stretched, folded, det J_m = 0,
//! prismatic joints at zero extension), NaN and ±∞. Every call returns finite values or a
//! typed error, and never panics.
//!
//! Cases: 3000 by default; set NULLSPACE_LONG_TESTS=1 for 100,000.
#![allow(clippy::duplicated_attributes)] // repeated #[dh] (rust-clippy#13238)

use std::f64::consts::PI;

use nullspace::analysis::{Circle, Method, NewtonOptions, TrackOptions, project, track};
use nullspace::{EvalError, NullBasis, PlanarArm, SVector, SafeArm, ToDhArm, Tolerances};
use proptest::prelude::*;

#[derive(PlanarArm)]
#[dh(revolute, a = a1)]
#[dh(revolute, a = a2, theta = t2)]
#[dh(prismatic, a = a3, theta = t3)]
#[dh(revolute, a = a4)]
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
#[dh(revolute, a = a1)]
#[dh(revolute, a = a2)]
#[dh(revolute, a = a3)]
#[dh(revolute, a = a4)]
struct Pose4 {
    a1: f64,
    a2: f64,
    a3: f64,
    a4: f64,
}

#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
#[dh(prismatic, a = 0.8, theta = 0.3)]
#[dh(revolute, a = 0.6)]
struct Rpr;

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
    for basis in [NullBasis::Eq11, NullBasis::Adjugate, NullBasis::Unit] {
        match arm.try_optimality(q, basis, &t) {
            Ok(o) => prop_assert!(all_finite(
                o.curvature
                    .iter()
                    .chain(o.y.iter())
                    .chain(o.g.iter())
                    .chain(o.lambda.iter())
            )),
            Err(
                EvalError::NonFiniteInput { .. }
                | EvalError::KinematicSingularity { .. }
                | EvalError::SingularMinor { .. }
                | EvalError::NonFiniteOutput { .. },
            ) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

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
        if let Ok(run) = track(&arm, &Circle { r: 0.2, c: 1.5 }, &Method::ExtendedJacobian { gain: 5.0 }, &q, &opts) {
            prop_assert!(run.samples.len() <= 201);
        }
    }
}
