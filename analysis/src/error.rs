//! The analysis's typed errors.

use thiserror::Error;

use nullspace_runtime::EvalError;

/// Why an analysis could not run or stopped without a result.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{AnalysisError, NewtonOptions, project};
/// // (9, 0) is beyond the reach of 7.5.
/// let e = project(&DhArm::paper(), &[0.0, 0.5, 0.5].into(), &[9.0, 0.0].into(), &NewtonOptions::default());
/// assert!(matches!(e, Err(AnalysisError::Unreachable { .. })));
/// ```
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The target is outside the arm's reach (or Newton found no configuration reaching
    /// it): its self-motion manifold is empty.
    #[error("target {} is not reachable{}: give a target inside the arm's workspace", Coords(target), residual.map_or(String::new(), |r| format!(" (Newton's residual stayed at {r:.3e})")))]
    Unreachable {
        /// The target: (x, y) or (x, y, φ).
        target: Vec<f64>,
        /// The smallest residual ‖f(θ) − x‖ Newton reached, if Newton ran.
        residual: Option<f64>,
    },
    /// The target is reachable but its self-motion manifold has no isolated critical
    /// points to classify (H is constant along it).
    #[error("target {} is degenerate: {reason}", Coords(target))]
    DegenerateTarget {
        /// The target: (x, y) or (x, y, φ).
        target: Vec<f64>,
        /// Why, in words.
        reason: &'static str,
    },
    /// The flag the study's thread watches was raised ([`crate::interrupt::watching`]):
    /// Ctrl-C in Python.
    #[error("interrupted")]
    Interrupted,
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
    /// Tracing follows a curve: the self-motion manifold is one only for r = 1.
    #[error(
        "tracing needs a 1-dimensional self-motion manifold (r = 1); this arm has r = {r}: sample it with manifold_samples"
    )]
    NeedsLoop {
        /// The arm's redundancy.
        r: usize,
    },
    /// A certificate does not cover this arm or task, and why.
    #[error("no certificate: {0}")]
    NotCertifiable(String),
    /// A quantity was undefined at a configuration the analysis needed.
    #[error(transparent)]
    Eval(#[from] EvalError),
}

/// A target as `(x, y)` or `(x, y, φ)`.
struct Coords<'a>(&'a [f64]);

impl core::fmt::Display for Coords<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|v| format!("{v}")).collect();
        write!(f, "({})", parts.join(", "))
    }
}
