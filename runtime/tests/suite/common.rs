//! Shared test support: random designs and configurations, finite differences.
#![allow(dead_code)]

use nalgebra::{SMatrix, SVector};
use nullspace_runtime::{DhArm, Joint, JointKind, PlanarArm, Task};
use proptest::prelude::*;

pub use nullspace_testkit::{close, fd_jacobian, fd_jacobian_richardson};

/// ‖a − b‖_F / max(‖b‖_F, floor).
pub fn matrix_relative_error<const A: usize, const B: usize>(
    a: &SMatrix<f64, A, B>,
    b: &SMatrix<f64, A, B>,
    floor: f64,
) -> f64 {
    nullspace_testkit::relative_error(a.as_slice(), b.as_slice(), floor)
}

/// A random joint: mostly revolute, link lengths in [0.3, 3], offsets in [−π, π].
pub fn joint() -> impl Strategy<Value = Joint> {
    (prop::bool::weighted(0.75), 0.3f64..3.0, -3.1f64..3.1).prop_map(|(rev, a, theta)| {
        let kind = if rev {
            JointKind::Revolute
        } else {
            JointKind::Prismatic
        };
        Joint { kind, a, theta }
    })
}

/// A random valid design of N joints for a task of M coordinates (the first joint
/// is revolute for pose tasks, so orientation is controllable).
pub fn design<const N: usize, const M: usize, const R: usize>()
-> impl Strategy<Value = DhArm<N, M, R>> {
    prop::array::uniform(joint()).prop_map(|mut joints: [Joint; N]| {
        let task = if M == 2 { Task::Position } else { Task::Pose };
        if task == Task::Pose {
            joints[0].kind = JointKind::Revolute;
        }
        DhArm::new(task, joints).expect("valid random design")
    })
}

/// A random configuration: angles in [−π, π], prismatic extensions in [−0.2, 1].
pub fn configuration<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    prop::array::uniform(-3.1f64..3.1)
}

/// Maps raw random numbers to a configuration of `arm` (prismatic joints get extensions).
pub fn config_for<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    raw: [f64; N],
) -> SVector<f64, N> {
    SVector::from_fn(|k, _| match arm.joints()[k].kind {
        JointKind::Revolute => raw[k],
        JointKind::Prismatic => 0.4 + raw[k] / 5.0,
    })
}

/// H/‖J‖^m, a scale-free distance from kinematic singularities.
pub fn singularity_ratio<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> f64 {
    let j = arm.jacobian(q);
    arm.manipulability(q) / j.norm().powi(M as i32)
}
