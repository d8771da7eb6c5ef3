//! The paper's conclusion: the invertible workspace of a start, and the two-stage
//! method (start from the global maximum of H, then track with the extended Jacobian).

use nalgebra::SVector;

use super::AnalysisError;
use super::critical::CriticalPoint;
use super::track::{Method, Outcome, TrackOptions, Tracking, track};
use super::trajectory::{FnTrajectory, Trajectory};
use nullspace_runtime::PlanarArm;

/// Why a radial sweep of the MCL branch ended.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{RadialStop, TrackOptions, invertible_workspace};
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// // Start #2 of Section IV, a maximum whose extended-Jacobian run meets an algorithmic singularity.
/// let w = invertible_workspace(&DhArm::paper(), &[-1.45614, 3.13946, -1.43265].into(), 7.5, &opts).unwrap();
/// assert!(w.inner.1 == RadialStop::Algorithmic || w.outer.1 == RadialStop::Algorithmic);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RadialStop {
    /// An algorithmic singularity (Eq. 14): the branch turns back in |x|.
    Algorithmic,
    /// A kinematic singularity: the edge of the workspace, or an interior singular circle.
    Kinematic,
    /// The sweep reached its end (the base, inward) without a singularity.
    End,
    /// The integrator's limits were reached first.
    Limit,
    /// The fixed-pivot null basis lost rank ([`TrackOptions::basis`](super::TrackOptions::basis)).
    Representational,
}

/// The interval of |x| that the MCL branch through a start covers before a
/// singularity, for a position task: by rotational symmetry of planar arms, the
/// extended Jacobian method from that start tracks any path whose |x| stays inside.
///
/// # Example
/// ```
/// use nullspace_analysis::{InvertibleWorkspace, RadialStop};
/// let w = InvertibleWorkspace { inner: (1.5, RadialStop::Kinematic), outer: (4.5, RadialStop::Algorithmic) };
/// assert!(w.covers(2.0, 4.0)); // the circle of Eq. 18 stays in 2 ≤ |x| ≤ 4
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvertibleWorkspace {
    /// Smallest |x| reached moving inward, and why it stopped.
    pub inner: (f64, RadialStop),
    /// Largest |x| reached moving outward, and why it stopped.
    pub outer: (f64, RadialStop),
}

impl InvertibleWorkspace {
    /// Whether every |x| in [lo, hi] is covered.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::{InvertibleWorkspace, RadialStop};
    /// let w = InvertibleWorkspace { inner: (1.5, RadialStop::Kinematic), outer: (7.0, RadialStop::Kinematic) };
    /// assert!(w.covers(2.0, 4.0) && !w.covers(1.0, 4.0));
    /// ```
    pub fn covers(&self, lo: f64, hi: f64) -> bool {
        self.inner.0 <= lo && hi <= self.outer.0
    }
}

fn radial_stop(o: Outcome) -> RadialStop {
    match o {
        Outcome::Completed => RadialStop::End,
        Outcome::KinematicSingularity => RadialStop::Kinematic,
        Outcome::AlgorithmicSingularity => RadialStop::Algorithmic,
        Outcome::RepresentationalSingularity => RadialStop::Representational,
        Outcome::StepLimit | Outcome::Stalled | Outcome::TimeLimit | Outcome::JointLimit => {
            RadialStop::Limit
        }
    }
}

/// Sweeps |x| inward to the base and outward past the reach from `start` (a point of
/// the MCL) with the extended Jacobian method, and reports where each sweep stopped.
///
/// `reach` bounds |f(θ)| from above (for revolute arms, the sum of the link lengths).
///
/// # Errors
/// [`AnalysisError::NonFinite`] or [`AnalysisError::InvalidOption`] for bad inputs.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{TrackOptions, invertible_workspace};
/// // The global maximum of H on the manifold of (2, 0) (Section IV, start #0).
/// let start = [-1.52148, 1.95101, 1.35324].into();
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let w = invertible_workspace(&DhArm::paper(), &start, 7.5, &opts).unwrap();
/// assert!(w.covers(2.0, 4.0));
/// ```
pub fn invertible_workspace<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    start: &SVector<f64, N>,
    reach: f64,
    opts: &TrackOptions,
) -> Result<InvertibleWorkspace, AnalysisError>
where
    A: PlanarArm<N, M, R>,
{
    if M != 2 {
        return Err(AnalysisError::NeedsPositionTask { m: M });
    }
    if !reach.is_finite() || reach <= 0.0 {
        return Err(AnalysisError::InvalidOption(format!(
            "reach must be positive and finite, not {reach}"
        )));
    }
    let x0 = arm.position(start);
    let rho0 = x0.norm();
    if rho0 == 0.0 {
        return Err(AnalysisError::InvalidOption(
            "the start sits on the base: |x| has no direction".into(),
        ));
    }
    let dir = x0 / rho0;
    let method = Method::ExtendedJacobian { gain: 10.0 };
    let sweep = |to: f64| -> Result<(f64, RadialStop), AnalysisError> {
        let task = FnTrajectory {
            f: move |t: f64| dir * (rho0 + (to - rho0) * t),
            duration: 1.0,
        };
        let run = track(
            arm,
            &task,
            &method,
            start,
            &TrackOptions {
                max_step: 1e-3,
                ..*opts
            },
        )?;
        Ok((
            arm.position(&run.theta_end).norm(),
            radial_stop(run.outcome),
        ))
    };
    Ok(InvertibleWorkspace {
        inner: sweep(0.0)?,
        outer: sweep(1.5 * reach)?,
    })
}

/// The two-stage method for any arm: the critical points of H on the self-motion
/// manifold of x_d(0) ([`self_motion`](super::self_motion)
/// with the paper's settings), then a run of the extended Jacobian method from the
/// global maximum.
///
/// # Errors
/// [`AnalysisError::Unreachable`] if x_d(0) is out of reach; [`AnalysisError::InvalidOption`]
/// if the manifold has no maximum of H.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Circle, Outcome, TrackOptions, two_stage};
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let (start, run) = two_stage(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, 10.0, &opts).unwrap();
/// assert!((start.h - 8.6625).abs() < 1e-4);
/// assert_eq!(run.outcome, Outcome::Completed);
/// ```
pub fn two_stage<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R> + Sync>(
    arm: &A,
    task: &dyn Trajectory<M>,
    gain: f64,
    opts: &TrackOptions,
) -> Result<(CriticalPoint<N>, Tracking<N>), AnalysisError> {
    let x0 = task.position(0.0);
    // the reach bounds the samples' prismatic extensions
    let reach: f64 = 1.0 + x0.norm();
    let points = super::self_motion(arm, &x0, &super::StudyOptions::paper(reach))?.points;
    let best = points.into_iter().find(|c| c.global_max).ok_or_else(|| {
        AnalysisError::InvalidOption("the initial self-motion manifold has no maximum of H".into())
    })?;
    let run = track(
        arm,
        task,
        &Method::ExtendedJacobian { gain },
        &best.theta,
        opts,
    )?;
    Ok((best, run))
}
