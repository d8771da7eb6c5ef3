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

/// How a damped Newton iteration steps and when it stops: the one iteration behind the
/// projection onto a manifold, the trace's corrector, the refinement of critical points,
/// the algorithmic points and the map's MCL–inflection crossings. Each supplies its
/// equations as a closure.
///
/// # Example
/// ```
/// use nullspace_analysis::{NewtonStep, NewtonSteps, damped_newton};
/// use nullspace_runtime::SVector;
/// // x² = 2 from x = 1: steps shorter than 1e-15 relative to 1 + |x| end it
/// let steps = NewtonSteps { max_iterations: 20, max_step: f64::INFINITY, step_tolerance: 1e-15, relative: true };
/// let root = damped_newton(SVector::from([1.0]), &steps, |x| {
///     Some(NewtonStep::Step(SVector::from([(2.0 - x[0] * x[0]) / (2.0 * x[0])])))
/// })
/// .unwrap();
/// assert!((root[0] - 2f64.sqrt()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSteps {
    /// Most steps before giving up.
    pub max_iterations: usize,
    /// Longer steps are shortened to this length (Newton far from a root on a torus can
    /// jump between branches); `f64::INFINITY` for plain Newton.
    pub max_step: f64,
    /// Converged after a step shorter than this (before shortening), times 1 + ‖θ‖ when
    /// `relative`; 0 leaves the decision to the equations ([`NewtonStep::Converged`]).
    pub step_tolerance: f64,
    /// Whether `step_tolerance` scales with 1 + ‖θ‖.
    pub relative: bool,
}

/// What the equations say at one iterate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NewtonStep<const N: usize> {
    /// The residual is small enough: θ is the answer.
    Converged,
    /// The Newton step Δθ (the solution of J Δθ = −r, minimum-norm where J is wide).
    Step(SVector<f64, N>),
}

/// Why [`damped_newton`] returned no root; each carries the last iterate.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum NoConvergence<const N: usize> {
    /// The equations could not give a step (a singular Jacobian, an undefined value).
    #[error("Newton could not step (a singular Jacobian or an undefined value)")]
    Failed {
        /// Where it stopped.
        at: SVector<f64, N>,
    },
    /// [`NewtonSteps::max_iterations`] steps without converging.
    #[error("Newton did not converge within its iterations")]
    Exhausted {
        /// The last iterate.
        at: SVector<f64, N>,
    },
}

/// Damped Newton from `q`: `system` gives the step at each iterate (or says it has
/// converged, or `None` where it cannot); steps longer than `steps.max_step` are shortened
/// to it, and a step shorter than the tolerance ends the iteration there.
///
/// # Errors
/// [`NoConvergence::Failed`] where `system` returns `None`, [`NoConvergence::Exhausted`]
/// after `max_iterations` steps.
pub fn damped_newton<const N: usize>(
    mut q: SVector<f64, N>,
    steps: &NewtonSteps,
    mut system: impl FnMut(&SVector<f64, N>) -> Option<NewtonStep<N>>,
) -> Result<SVector<f64, N>, NoConvergence<N>> {
    for _ in 0..steps.max_iterations {
        let mut dq = match system(&q) {
            None => return Err(NoConvergence::Failed { at: q }),
            Some(NewtonStep::Converged) => return Ok(q),
            Some(NewtonStep::Step(dq)) => dq,
        };
        let len = dq.norm();
        if len > steps.max_step {
            dq *= steps.max_step / len;
        }
        q += dq;
        let tolerance = if steps.relative {
            steps.step_tolerance * (1.0 + q.norm())
        } else {
            steps.step_tolerance
        };
        if len < tolerance {
            return Ok(q);
        }
    }
    Err(NoConvergence::Exhausted { at: q })
}

impl NewtonSteps {
    /// Steps of at most 0.5 (radians, or lengths for prismatic joints), the equations
    /// deciding convergence: the projection's rule.
    pub const DAMPED: Self = Self {
        max_iterations: 50,
        max_step: 0.5,
        step_tolerance: 0.0,
        relative: false,
    };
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
    let mut best = f64::INFINITY;
    let steps = NewtonSteps {
        max_iterations: opts.max_iterations,
        ..NewtonSteps::DAMPED
    };
    damped_newton(*seed, &steps, |q| {
        let r = task_error(x, &arm.position(q));
        let res = r.norm();
        best = best.min(res);
        if res <= opts.tolerance * scale {
            return Some(NewtonStep::Converged);
        }
        linalg::min_norm_solve(&arm.jacobian(q), &r).map(NewtonStep::Step)
    })
    .map_err(|_| AnalysisError::Unreachable {
        target: x.iter().copied().collect(),
        residual: Some(best),
    })
}
