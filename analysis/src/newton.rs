//! Newton projection onto the self-motion manifold {θ : f(θ) = x}.

use nalgebra::SVector;

use super::AnalysisError;
use nullspace_runtime::{PlanarArm, linalg, task_error};

/// Limits and tolerance of a Newton iteration.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm};
/// use nullspace_analysis::{NewtonOptions, project};
/// let arm = DhArm::paper();
/// let x = [2.0, 1.0].into();
/// let opts = NewtonOptions { max_iterations: 20, ..NewtonOptions::default() };
/// let q = project(&arm, &[0.3, 1.0, 1.0].into(), &x, &opts).unwrap();
/// assert!((arm.position(&q) - x).norm() < 1e-10);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Most iterations before giving up.
    pub max_iterations: usize,
    /// Converged when ‖f(θ) − x‖ ≤ `tolerance` · (1 + reach).
    pub tolerance: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-13,
        }
    }
}

/// Moves `seed` onto f(θ) = x by minimum-norm Newton steps Δθ = J⁺(x − f(θ)).
///
/// # Errors
/// [`AnalysisError::Unreachable`] if the residual does not fall below the tolerance
/// within the iteration limit (the target is out of reach, or the seed hits a singularity).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector};
/// use nullspace_analysis::{project, NewtonOptions};
/// let arm = DhArm::paper();
/// let x = SVector::from([2.0, 0.0]);
/// let q = project(&arm, &SVector::from([0.0, 1.0, 1.0]), &x, &NewtonOptions::default()).unwrap();
/// assert!((arm.position(&q) - x).norm() < 1e-12);
/// ```
pub fn project<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    seed: &SVector<f64, N>,
    x: &SVector<f64, M>,
    opts: &NewtonOptions,
) -> Result<SVector<f64, N>, AnalysisError> {
    if seed.iter().chain(x.iter()).any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "seed or target",
        });
    }
    let scale = 1.0 + x.norm() + arm.position(seed).norm();
    let mut q = *seed;
    let mut best = f64::INFINITY;
    for _ in 0..opts.max_iterations {
        let r = task_error(x, &arm.position(&q));
        let res = r.norm();
        best = best.min(res);
        if res <= opts.tolerance * scale {
            return Ok(q);
        }
        let Some(step) = linalg::min_norm_solve(&arm.jacobian(&q), &r) else {
            break;
        };
        // Damp long steps: Newton from far away on a torus can jump between branches.
        let len = step.norm();
        q += if len > 0.5 { step * (0.5 / len) } else { step };
    }
    Err(AnalysisError::Unreachable {
        target: x.iter().copied().collect(),
        residual: Some(best),
    })
}
