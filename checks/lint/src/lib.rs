//! A user's crate that denies every warning, clippy's pedantic group included, and
//! derives arms the way the README shows: equal link lengths, repeated joint kinds,
//! prismatic joints, field parameters, a pose task and a generic scalar. CI runs
//! `cargo clippy --all-targets -- -D warnings` on it; nothing here may carry an `allow`.
#![deny(warnings)]
#![warn(clippy::all, clippy::pedantic)]

use nullspace::PlanarArm;

/// Four equal revolute links.
#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 1.0 },
    revolute { a: 1.0 },
    revolute { a: 1.0 },
)]
pub struct Equal4;

/// A criterion expression with a field, limits and every function: `criterion` and
/// `limits` in the attributes leave nothing to allow either.
#[derive(PlanarArm)]
#[arm(task = pose, criterion = (min_singular_value * manipulability).sqrt().ln() - w * joint_limit_barrier + q[1].sin().powi(2) * q[2].cos().exp())]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 1.0, limits: (-2.0, 2.0) },
    revolute { a: 1.0, limits: (-2.0, 2.0) },
    revolute { a: 1.0 },
)]
pub struct Criterion4 {
    /// Weight of the barrier.
    pub w: f64,
}

/// Repeated kinds and repeated values, with field parameters, for a pose task.
#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: l },
    prismatic { a: l, theta: 0.3 },
    prismatic { a: l, theta: 0.3 },
    revolute { a: l },
    revolute { a: 0.5, theta: -0.2 },
)]
pub struct Pose5 {
    /// Every link's length.
    pub l: f64,
}

/// Generic over its scalar.
#[derive(PlanarArm)]
#[joints(revolute { a: l1 }, revolute { a: l1 }, revolute { a: l1 })]
pub struct Generic<T> {
    /// Every link's length.
    pub l1: T,
}

#[cfg(test)]
mod tests {
    use super::{Equal4, Generic, Pose5};
    use nullspace::{PlanarArm, SVector, compare_with_reference};

    #[test]
    fn the_derived_arms_agree_with_their_reference() {
        let q4 = SVector::from([0.3, 1.1, -0.4, 0.9]);
        assert!(compare_with_reference(&Equal4, &q4).unwrap().worst() < 1e-10);
        let q5 = SVector::from([0.3, 0.2, 0.1, -0.4, 0.9]);
        assert!(
            compare_with_reference(&Pose5 { l: 0.8 }, &q5)
                .unwrap()
                .worst()
                < 1e-10
        );
        let h32 = Generic { l1: 1.0f32 }.manipulability(&SVector::from([0.1f32, 1.0, 0.5]));
        let h64 = Generic { l1: 1.0f64 }.manipulability(&SVector::from([0.1, 1.0, 0.5]));
        assert!((f64::from(h32) - h64).abs() < 1e-5 * h64);
    }
}
