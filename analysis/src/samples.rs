//! Points on a self-motion manifold {θ : f(θ) = x} for any arm and redundancy:
//! quasi-random configurations projected onto it by Newton. They seed tracing (r = 1)
//! and the search for critical points (any r).

use nalgebra::SVector;

use super::{NewtonOptions, Torus, project};
use nullspace_runtime::PlanarArm;

/// `count` quasi-random configurations (a Halton sequence: revolute joints over
/// (−π, π], prismatic ones over [−`prismatic_span`, `prismatic_span`]) projected onto
/// f(θ) = x; those that converge, revolute coordinates wrapped. Empty when x is out
/// of reach.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, PlanarArm, SVector, Task};
/// use nullspace_analysis::manifold_samples;
/// // A 4R pose arm (r = 1): its manifold of (1.5, 0.5, 0.3) is a set of loops.
/// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
/// let x = SVector::from([1.5, 0.5, 0.3]);
/// let samples = manifold_samples(&arm, &x, 32, 1.0);
/// assert!(samples.len() > 16);
/// // on f = x, the orientation modulo 2π (the angles are wrapped)
/// assert!(samples.iter().all(|q| nullspace_runtime::task_error(&x, &arm.position(q)).norm() < 1e-9));
/// // out of reach: nothing
/// assert!(manifold_samples(&arm, &SVector::from([9.0, 0.0, 0.0]), 32, 1.0).is_empty());
/// ```
pub fn manifold_samples<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    count: usize,
    prismatic_span: f64,
) -> Vec<SVector<f64, N>>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let torus = Torus::of_arm(arm);
    let opts = NewtonOptions::default();
    // in parallel, in the sequence's order
    nullspace_runtime::parallel::map(count, |i| {
        let seed = torus.halton(i as u32 + 1, 0, prismatic_span);
        let q = project(arm, &seed, x, &opts).ok()?;
        Some(torus.wrap(&q))
    })
    .into_iter()
    .flatten()
    .collect()
}
