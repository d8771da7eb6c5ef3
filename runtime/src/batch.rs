//! Many configurations at once: `evaluate` over a slice, split across rayon's threads.

use rayon::prelude::*;

use crate::{Evaluation, PlanarArm, SVector};

/// Fewer configurations than this per task would cost more in scheduling than they
/// save (a generated `evaluate` takes 0.1–1 µs for n = 3–7).
const MIN_PER_TASK: usize = 256;

/// `arm.evaluate(q)` for every `q` of `qs`, in order, in parallel on rayon's pool: the
/// batch form of the bundle for a sweep, a sampling study or a caller with many
/// configurations (the Python package's batched `evaluate` is this, per row).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, evaluate_batch};
/// let arm = DhArm::paper();
/// let qs: Vec<SVector<f64, 3>> = (0..1000).map(|i| SVector::from([0.001 * i as f64, 1.0, -0.5])).collect();
/// let all = evaluate_batch(&arm, &qs);
/// assert_eq!(all.len(), 1000);
/// assert_eq!(all[417], arm.evaluate(&qs[417]));
/// ```
pub fn evaluate_batch<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    qs: &[SVector<f64, N>],
) -> Vec<Evaluation<N, M, R>>
where
    A: PlanarArm<N, M, R> + Sync + ?Sized,
{
    qs.par_iter()
        .with_min_len(MIN_PER_TASK)
        .map(|q| arm.evaluate(q))
        .collect()
}
