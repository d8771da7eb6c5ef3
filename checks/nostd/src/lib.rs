//! A `#![no_std]` library, no allocator: a derived 4-link arm with field parameters and
//! one step of the extended Jacobian method, as an embedded controller would run it.
//! `cargo build -p nullspace-nostd-check` builds it with `nullspace`'s `std` feature off.
#![no_std]
#![forbid(unsafe_code)]

use nullspace::{PlanarArm, SVector, extended_jacobian_velocity};

/// A 4-link position arm whose last two link lengths are set at run time.
#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.8 },
    revolute { a: l3 },
    revolute { a: l4, theta: 0.1 },
)]
pub struct Arm4 {
    /// Third link length \[m\].
    pub l3: f64,
    /// Fourth link length \[m\].
    pub l4: f64,
}

/// One control cycle: θ̇ that tracks (x_d, ẋ_d) while keeping g = 0; `None` at a singular J_e.
pub fn control_step(
    arm: &Arm4,
    q: &SVector<f64, 4>,
    x_d: &SVector<f64, 2>,
    xdot_d: &SVector<f64, 2>,
) -> Option<SVector<f64, 4>> {
    extended_jacobian_velocity(arm, x_d, xdot_d, 10.0, q)
}

/// An arm that spends its redundancy on isotropy and on staying away from its joint
/// limits: the criterion's derivatives are generated like the rest, with no allocation.
#[derive(PlanarArm)]
#[arm(criterion = inverse_condition - w * joint_limits)]
#[joints(
    revolute { a: 1.0 },
    revolute { a: 0.8, limits: (-2.5, 2.5) },
    revolute { a: 0.6, limits: (-2.0, 2.0) },
    revolute { a: 0.4 },
)]
pub struct Isotropic4 {
    /// Weight of the joint-limit term.
    pub w: f64,
}

/// One control cycle for [`Isotropic4`]: g = Zᵀ∇H of its own criterion kept at 0.
pub fn isotropic_step(
    arm: &Isotropic4,
    q: &SVector<f64, 4>,
    x_d: &SVector<f64, 2>,
    xdot_d: &SVector<f64, 2>,
) -> Option<SVector<f64, 4>> {
    extended_jacobian_velocity(arm, x_d, xdot_d, 10.0, q)
}

/// The same kind of arm in single precision, for FPUs without f64: generic over its
/// scalar, used as `Arm3<f32>` (sin, cos and sqrt from libm's f32 functions).
#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: l2 }, revolute { a: 0.5 })]
pub struct Arm3<T> {
    /// Second link length \[m\].
    pub l2: T,
}

/// H and g (Eq. 7, adjugate basis) in f32: is the arm near an optimum of H?
pub fn f32_optimality(arm: &Arm3<f32>, q: &SVector<f32, 3>) -> (f32, f32) {
    (arm.manipulability(q), arm.optimality_constraint(q).0[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_moves_the_tip_as_asked() {
        let arm = Arm4 { l3: 0.6, l4: 0.4 };
        let q = SVector::from([0.1, 0.7, -0.4, 0.9]);
        let x = arm.position(&q);
        let v = SVector::from([0.05, -0.02]);
        let dq = control_step(&arm, &q, &x, &v).unwrap();
        assert!((arm.jacobian(&q) * dq - v).norm() < 1e-9);
    }

    #[test]
    fn f32_agrees_with_f64() {
        let (h, g) = f32_optimality(&Arm3 { l2: 0.8 }, &SVector::from([0.1f32, 0.7, -0.4]));
        let a64 = Arm3 { l2: 0.8f64 };
        let q = SVector::from([0.1, 0.7, -0.4]);
        assert!((f64::from(h) - a64.manipulability(&q)).abs() < 1e-5);
        assert!((f64::from(g) - a64.optimality_constraint(&q).0[0]).abs() < 1e-5);
    }
}
