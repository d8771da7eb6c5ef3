//! The analysis's typed errors.

use thiserror::Error;

use crate::EvalError;

/// Why an analysis could not run or stopped without a result.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{AnalysisError, NewtonOptions, project};
/// // (9, 0) is beyond the reach of 7.5.
/// let e = project(&DhArm::paper(), &[0.0, 0.5, 0.5].into(), &[9.0, 0.0].into(), &NewtonOptions::default());
/// assert!(matches!(e, Err(AnalysisError::Unreachable { .. })));
/// ```
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The target is outside the arm's reach (or Newton found no configuration reaching it).
    #[error("target ({x:.4}, {y:.4}) is not reachable: Newton's residual stayed at {residual:.3e}")]
    Unreachable {
        /// Target x.
        x: f64,
        /// Target y.
        y: f64,
        /// The smallest residual ‖f(θ) − x‖ reached.
        residual: f64,
    },
    /// An input was NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An option is out of its range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// Torus maps of θ2–θ3 need n = 3 (or a slice that names two joints).
    #[error(
        "a θ2–θ3 map needs a 3-joint arm (this one has {n}); give a Slice of two joints instead"
    )]
    NeedsSlice {
        /// The arm's number of joints.
        n: usize,
    },
    /// The invertible workspace is defined for position tasks.
    #[error("this analysis needs a position task (M = 2), not M = {m}")]
    NeedsPositionTask {
        /// The arm's task dimension.
        m: usize,
    },
    /// A quantity was undefined at a configuration the analysis needed.
    #[error(transparent)]
    Eval(#[from] EvalError),
}
