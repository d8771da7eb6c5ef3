//! Points on a self-motion manifold {θ : f(θ) = x} for any arm and redundancy:
//! quasi-random configurations projected onto it by Newton. They seed tracing (r = 1)
//! and the search for critical points (any r).

use nalgebra::SVector;

use super::{NewtonOptions, project, wrap};
use crate::{JointKind, PlanarArm};

/// The first primes, one Halton base per joint (up to [`MAX_JOINTS`](crate::MAX_JOINTS)).
const PRIMES: [u32; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

/// Coordinate `dim` of the k-th point of the Halton sequence, in [0, 1).
pub(crate) fn halton(k: u32, dim: usize) -> f64 {
    radical_inverse(k, PRIMES[dim % PRIMES.len()])
}

/// The k-th element of the van der Corput sequence in base b, in [0, 1).
fn radical_inverse(mut k: u32, b: u32) -> f64 {
    let (mut inv, mut f) = (0.0, 1.0 / f64::from(b));
    while k > 0 {
        inv += f64::from(k % b) * f;
        k /= b;
        f /= f64::from(b);
    }
    inv
}

/// `count` quasi-random configurations (a Halton sequence: revolute joints over
/// (−π, π], prismatic ones over [−`prismatic_span`, `prismatic_span`]) projected onto
/// f(θ) = x; those that converge, revolute coordinates wrapped. Empty when x is out
/// of reach.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, PlanarArm, SVector, Task};
/// use nullspace_runtime::analysis::manifold_samples;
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
    A: PlanarArm<N, M, R>,
{
    let kinds = arm.joint_kinds();
    let opts = NewtonOptions::default();
    (1..=count as u32)
        .filter_map(|k| {
            let seed = SVector::<f64, N>::from_fn(|i, _| {
                let u = halton(k, i);
                match kinds[i] {
                    JointKind::Revolute => std::f64::consts::PI * (2.0 * u - 1.0),
                    JointKind::Prismatic => prismatic_span * (2.0 * u - 1.0),
                }
            });
            let q = project(arm, &seed, x, &opts).ok()?;
            Some(SVector::from_fn(|i, _| match kinds[i] {
                JointKind::Revolute => wrap(q[i]),
                JointKind::Prismatic => q[i],
            }))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::radical_inverse;

    #[test]
    fn van_der_corput_in_base_two() {
        let v: Vec<f64> = (1..=4).map(|k| radical_inverse(k, 2)).collect();
        assert_eq!(v, [0.5, 0.25, 0.75, 0.125]);
    }
}
