//! One step of the extended Jacobian method, without allocation or `std`: what an
//! embedded controller calls every cycle.

use nalgebra::{SMatrix, SVector};

use crate::{PlanarArm, linalg};

/// J_e = [J ; y] and the right-hand side [ẋ_d + K e ; −K g] of the extended Jacobian method
/// (Eq. 12 with the task error and g fed back with gain K), for a caller that chose its own
/// (g, y) — the analysis' tracker does, to switch null bases; [`extended_jacobian_velocity`]
/// solves it with Eq. 11's basis.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, SVector, extended_system};
/// let arm = DhArm::paper();
/// let q = SVector::from([0.3, 1.2, -0.8]);
/// let o = Optimality::new(&arm.evaluate(&q), NullBasis::Unit);
/// let j = arm.jacobian(&q);
/// let (je, rhs) = extended_system(&arm, &j, (o.g, o.y), &arm.position(&q), &SVector::zeros(), 2.0, &q);
/// assert_eq!(je.fixed_rows::<2>(0), j);
/// assert!((rhs[2] + 2.0 * o.g[0]).abs() < 1e-12);
/// ```
pub fn extended_system<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    j: &SMatrix<f64, M, N>,
    (g, y): (SVector<f64, R>, SMatrix<f64, R, N>),
    x_d: &SVector<f64, M>,
    xdot_d: &SVector<f64, M>,
    gain: f64,
    q: &SVector<f64, N>,
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    let je = crate::extended_jacobian(j, &y);
    let mut rhs = SVector::<f64, N>::zeros();
    rhs.fixed_view_mut::<M, 1>(0, 0)
        .copy_from(&(xdot_d + task_error(x_d, &arm.position(q)) * gain));
    rhs.fixed_view_mut::<R, 1>(M, 0).copy_from(&(-g * gain));
    (je, rhs)
}

/// x_d − f(θ), the task error, with the orientation of a pose task (its third
/// coordinate) taken to [−π, π]: turning by 2π reaches the same pose, so a
/// configuration whose angles were wrapped is still on the path.
///
/// # Example
/// ```
/// use nullspace_runtime::{SVector, task_error};
/// let e = task_error(&SVector::from([1.0, 0.0, 0.1]), &SVector::from([1.0, 0.0, 0.1 + std::f64::consts::TAU]));
/// assert!(e.norm() < 1e-15);
/// // a position task's coordinates are plain lengths
/// assert_eq!(task_error(&SVector::from([7.0, 0.0]), &SVector::from([0.7, 0.0]))[0], 6.3);
/// ```
pub fn task_error<const M: usize>(x_d: &SVector<f64, M>, f: &SVector<f64, M>) -> SVector<f64, M> {
    let mut e = x_d - f;
    if M == 3 {
        let tau = core::f64::consts::TAU;
        e[2] -= tau * crate::math::round(e[2] / tau);
    }
    e
}

/// Wraps an angle to (−π, π]: the one convention for configurations and angles read in.
///
/// # Example
/// ```
/// use nullspace_runtime::wrap;
/// assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// ```
#[cfg(feature = "std")]
pub fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// One evaluation of the extended Jacobian method: θ̇ solving
/// J_e θ̇ = [ẋ_d + K (x_d − f(θ)) ; −K g] with J_e = [J ; y] and the adjugate g, y
/// (`PlanarArm::optimality_constraint`). No allocation; `None` where J_e is singular.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, extended_jacobian_velocity};
/// let arm = DhArm::paper();
/// let q = SVector::from([0.0, 1.2, 0.8]);
/// let x = arm.position(&q);
/// let dq = extended_jacobian_velocity(&arm, &x, &SVector::from([0.1, 0.0]), 10.0, &q).unwrap();
/// assert!(((arm.jacobian(&q) * dq)[0] - 0.1).abs() < 1e-9);
/// ```
pub fn extended_jacobian_velocity<
    const N: usize,
    const M: usize,
    const R: usize,
    A: PlanarArm<N, M, R>,
>(
    arm: &A,
    x_d: &SVector<f64, M>,
    xdot_d: &SVector<f64, M>,
    gain: f64,
    q: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let gy = arm.optimality_constraint(q);
    let (je, rhs) = extended_system(arm, &arm.jacobian(q), gy, x_d, xdot_d, gain, q);
    linalg::solve(&je, &rhs)
}
