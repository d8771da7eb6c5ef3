//! Tracking a task with the extended Jacobian method or gradient projection,
//! integrated by Dormand–Prince 5(4) with error control, stopping cleanly at singularities.

use nalgebra::{SMatrix, SVector};

use super::dopri;
use super::trajectory::Trajectory;
use super::{AnalysisError, wrap};
use crate::step::extended_system;
use crate::{JointKind, PlanarArm, linalg, task_error};

/// The redundancy-resolution scheme.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, Outcome, TrackOptions, track};
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let gp = Method::GradientProjection { gain: 10.0, k: 1.0 };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &gp, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// assert_eq!(run.outcome, Outcome::Completed);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// J_e θ̇ = [ẋ_d + K e ; −K g] with J_e = [J ; y] (Eq. 13): stays on the MCL g = 0.
    ExtendedJacobian {
        /// K, the error feedback gain \[1/s\].
        gain: f64,
    },
    /// θ̇ = J⁺(ẋ_d + K e) + k (I − J⁺J) ∇H: climbs H in the null space.
    GradientProjection {
        /// K, the task error gain \[1/s\].
        gain: f64,
        /// k, the null-space gradient gain.
        k: f64,
    },
}

/// How a tracking run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, Outcome, TrackOptions, track};
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let ej = Method::ExtendedJacobian { gain: 10.0 };
/// // From start #2 of Section IV the extended Jacobian method meets an algorithmic singularity.
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &ej, &[-1.45614, 3.13946, -1.43265].into(), &opts).unwrap();
/// assert_eq!(run.outcome, Outcome::AlgorithmicSingularity);
/// ```
pub enum Outcome {
    /// The whole task was tracked.
    Completed,
    /// σ_min(J)/σ_max(J) fell below the threshold: J loses rank.
    KinematicSingularity,
    /// J has full rank but σ_min(J_e)/σ_max(J_e) fell below the threshold (Eq. 14).
    AlgorithmicSingularity,
    /// The step limit, or the smallest step, was reached first.
    StepLimit,
    /// The time limit was reached first.
    TimeLimit,
    /// A joint reached one of its limits ([`PlanarArm::joint_limits`](crate::PlanarArm::joint_limits)).
    JointLimit,
}

/// The report's name, as serde writes it (`completed`, `algorithmic_singularity`, …).
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, TrackOptions, track};
/// let opts = TrackOptions { max_steps: 3, ..TrackOptions::default() };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &Method::ExtendedJacobian { gain: 10.0 }, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// assert_eq!(run.outcome.to_string(), "step_limit");
/// ```
impl core::fmt::Display for Outcome {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            Outcome::Completed => "completed",
            Outcome::KinematicSingularity => "kinematic_singularity",
            Outcome::AlgorithmicSingularity => "algorithmic_singularity",
            Outcome::StepLimit => "step_limit",
            Outcome::TimeLimit => "time_limit",
            Outcome::JointLimit => "joint_limit",
        })
    }
}

/// Which method a [`Method`] is, without its gains: what reports name.
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::{Method, MethodKind};
/// let m = Method::GradientProjection { gain: 10.0, k: 1.0 };
/// assert_eq!((m.kind(), m.kind().to_string()), (MethodKind::GradientProjection, "gradient_projection".into()));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum MethodKind {
    /// [`Method::ExtendedJacobian`].
    ExtendedJacobian,
    /// [`Method::GradientProjection`].
    GradientProjection,
}

impl core::fmt::Display for MethodKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            MethodKind::ExtendedJacobian => "extended_jacobian",
            MethodKind::GradientProjection => "gradient_projection",
        })
    }
}

impl Method {
    /// The method without its gains.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::analysis::{Method, MethodKind};
    /// assert_eq!(Method::ExtendedJacobian { gain: 5.0 }.kind(), MethodKind::ExtendedJacobian);
    /// ```
    pub fn kind(&self) -> MethodKind {
        match self {
            Method::ExtendedJacobian { .. } => MethodKind::ExtendedJacobian,
            Method::GradientProjection { .. } => MethodKind::GradientProjection,
        }
    }
}

/// Error control and stopping thresholds of [`track`].
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, Outcome, TrackOptions, track};
/// let opts = TrackOptions { max_steps: 5, ..TrackOptions::default() };
/// let ej = Method::ExtendedJacobian { gain: 10.0 };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &ej, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// assert_eq!(run.outcome, Outcome::StepLimit);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrackOptions {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance of the local error \[rad\].
    pub atol: f64,
    /// Largest step \[s\] (also the sampling interval of the record).
    pub max_step: f64,
    /// Most accepted steps.
    pub max_steps: usize,
    /// Wall-clock budget; `None` for none.
    pub time_limit: Option<std::time::Duration>,
    /// Kinematic singularity below this σ_min(J)/σ_max(J).
    pub kinematic: f64,
    /// Algorithmic singularity below this σ_min(J_e)/σ_max(J_e), rows of J_e scaled to unit length.
    pub algorithmic: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            max_step: 2e-3,
            max_steps: 200_000,
            time_limit: None,
            kinematic: 1e-3,
            algorithmic: 1e-3,
        }
    }
}

/// One accepted step of a run, with the margins to each kind of singularity.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, TrackOptions, track};
/// let opts = TrackOptions { max_steps: 20, ..TrackOptions::default() };
/// let ej = Method::ExtendedJacobian { gain: 10.0 };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &ej, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// let s = &run.samples[0];
/// assert_eq!(s.t, 0.0);
/// assert!(s.sigma_j > 0.0 && s.sigma_je > 0.0 && (s.h - 8.6625).abs() < 1e-3);
/// assert!(run.samples.windows(2).all(|w| w[0].t < w[1].t));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize> {
    /// Time.
    pub t: f64,
    /// θ(t).
    pub theta: SVector<f64, N>,
    /// σ_min(J)/σ_max(J).
    pub sigma_j: f64,
    /// σ_min(J_e)/σ_max(J_e), rows scaled (extended Jacobian runs; NaN otherwise).
    pub sigma_je: f64,
    /// H.
    pub h: f64,
    /// ‖f(θ) − x_d(t)‖.
    pub error: f64,
    /// ‖g‖ with the adjugate basis, r rows (0 on the MCL).
    pub g: f64,
}

/// The record of a run.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Circle, Method, Outcome, TrackOptions, track};
/// let opts = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let ej = Method::ExtendedJacobian { gain: 10.0 };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &ej, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// assert_eq!((run.outcome, run.t_end), (Outcome::Completed, 1.0));
/// assert!(run.closed.is_some()); // decided for completed runs (here the start is rounded, so not closed)
/// assert_eq!(run.samples.last().unwrap().theta, run.theta_end);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Tracking<const N: usize> {
    /// How it ended.
    pub outcome: Outcome,
    /// The time reached.
    pub t_end: f64,
    /// θ at that time.
    pub theta_end: SVector<f64, N>,
    /// For a completed task that ends where it started (a cyclic task): whether the
    /// joint path closed, |θ(end) − θ(0)| modulo 2π below 1e-6. `None` otherwise.
    pub closed: Option<bool>,
    /// Every accepted step.
    pub samples: Vec<Sample<N>>,
}

/// The ratio σ_min/σ_max of a matrix with rows scaled to unit length.
fn conditioning<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>) -> f64 {
    let mut s = *a;
    for mut row in s.row_iter_mut() {
        let n = row.norm();
        if n > 0.0 {
            row /= n;
        }
    }
    let sv = linalg::singular_values(&s);
    if sv[0] > 0.0 { sv[R - 1] / sv[0] } else { 0.0 }
}

struct Rates<const N: usize> {
    dq: SVector<f64, N>,
    sigma_j: f64,
    sigma_je: f64,
}

fn rates<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    task: &dyn Trajectory<M>,
    method: &Method,
    t: f64,
    q: &SVector<f64, N>,
) -> Option<Rates<N>> {
    let j = arm.jacobian(q);
    let sv = linalg::singular_values(&j);
    let sigma_j = if sv[0] > 0.0 { sv[M - 1] / sv[0] } else { 0.0 };
    let e = task_error(&task.position(t), &arm.position(q));
    match *method {
        Method::ExtendedJacobian { gain } => {
            let (je, rhs) = extended_system(arm, &j, &task.position(t), &task.velocity(t), gain, q);
            let dq = linalg::solve(&je, &rhs)?;
            Some(Rates {
                dq,
                sigma_j,
                sigma_je: conditioning(&je),
            })
        }
        Method::GradientProjection { gain, k } => {
            let v = task.velocity(t) + e * gain;
            let jp = j.transpose()
                * linalg::solve(&(j * j.transpose()), &SMatrix::<f64, M, M>::identity())?;
            let grad = arm.criterion_gradient(q);
            let null = SMatrix::<f64, N, N>::identity() - jp * j;
            let dq = jp * v + null * grad * k;
            Some(Rates {
                dq,
                sigma_j,
                sigma_je: f64::NAN,
            })
        }
    }
}

/// Tracks `task` from `start` with `method`: integrates θ̇ by Dormand–Prince 5(4)
/// with local error control, and stops at the end, at a kinematic or algorithmic
/// singularity (by the thresholds in `opts`), or at the step limit.
///
/// # Errors
/// [`AnalysisError::NonFinite`] for a non-finite start, [`AnalysisError::InvalidOption`]
/// for non-positive tolerances.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, SVector, analysis::{track, Circle, Method, Outcome, TrackOptions}};
/// let arm = DhArm::paper();
/// let run = track(&arm, &Circle { r: 0.2, c: 5.0 }, &Method::GradientProjection { gain: 10.0, k: 0.0 },
///                 &SVector::from([-0.5, 0.6, 0.6]), &TrackOptions::default()).unwrap();
/// // the start is off the path: the error feedback pulls the tip onto it
/// let (first, last) = (run.samples[0].error, run.samples.last().unwrap().error);
/// assert_eq!(run.outcome, Outcome::Completed);
/// assert!(first > 0.1 && last < 1e-3 * first);
/// ```
pub fn track<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    task: &dyn Trajectory<M>,
    method: &Method,
    start: &SVector<f64, N>,
    opts: &TrackOptions,
) -> Result<Tracking<N>, AnalysisError> {
    if start.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "start configuration",
        });
    }
    if !(opts.rtol > 0.0 && opts.atol > 0.0 && opts.max_step > 0.0 && task.duration() > 0.0) {
        return Err(AnalysisError::InvalidOption(
            "tolerances, max_step and the task duration must be positive".into(),
        ));
    }
    let revolute = arm.joint_kinds().map(|k| k == JointKind::Revolute);
    let t_end = task.duration();
    let (mut t, mut q) = (0.0, *start);
    let mut h = opts.max_step * 0.1;
    let mut samples = Vec::new();
    let record = |t: f64, q: &SVector<f64, N>, r: &Rates<N>, samples: &mut Vec<Sample<N>>| {
        samples.push(Sample {
            t,
            theta: *q,
            sigma_j: r.sigma_j,
            sigma_je: r.sigma_je,
            h: arm.criterion(q),
            error: task_error(&task.position(t), &arm.position(q)).norm(),
            g: arm.optimality_constraint(q).0.norm(),
        });
    };
    let limits = arm.joint_limits();
    let stop = |q: &SVector<f64, N>, r: &Rates<N>| -> Option<Outcome> {
        let outside = |(k, l): (usize, &Option<(f64, f64)>)| {
            l.is_some_and(|(lo, hi)| !(lo < q[k] && q[k] < hi))
        };
        if limits.iter().enumerate().any(outside) {
            Some(Outcome::JointLimit)
        } else if r.sigma_j < opts.kinematic {
            Some(Outcome::KinematicSingularity)
        } else if r.sigma_je < opts.algorithmic {
            Some(Outcome::AlgorithmicSingularity)
        } else {
            None
        }
    };
    let finish = |outcome, t, q: SVector<f64, N>, samples| {
        let closed = (outcome == Outcome::Completed
            && (task.position(t_end) - task.position(0.0)).norm() < 1e-9)
            .then(|| {
                (0..N).all(|k| {
                    let d = q[k] - start[k];
                    (if revolute[k] { wrap(d) } else { d }).abs() < 1e-6
                })
            });
        Ok(Tracking {
            outcome,
            t_end: t,
            theta_end: q,
            closed,
            samples,
        })
    };
    let Some(mut k1) = rates(arm, task, method, t, &q) else {
        return finish(Outcome::AlgorithmicSingularity, t, q, samples);
    };
    record(t, &q, &k1, &mut samples);
    if let Some(o) = stop(&q, &k1) {
        return finish(o, t, q, samples);
    }
    let started = std::time::Instant::now();
    for _ in 0..opts.max_steps {
        if t >= t_end {
            return finish(Outcome::Completed, t, q, samples);
        }
        if opts.time_limit.is_some_and(|l| started.elapsed() >= l) {
            return finish(Outcome::TimeLimit, t, q, samples);
        }
        h = h.min(opts.max_step).min(t_end - t);
        let (q5, err) = dopri::step(
            |ts, qs| {
                rates(arm, task, method, ts, qs)
                    .map(|r| r.dq)
                    .filter(|dq| dq.iter().all(|v| v.is_finite()))
            },
            (t, &q),
            &k1.dq,
            h,
            (opts.atol, opts.rtol),
        );
        if err <= 1.0 {
            t += h;
            q = q5;
            let Some(r) = rates(arm, task, method, t, &q) else {
                return finish(Outcome::AlgorithmicSingularity, t, q, samples);
            };
            record(t, &q, &r, &mut samples);
            if let Some(o) = stop(&q, &r) {
                return finish(o, t, q, samples);
            }
            k1 = r;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        if h < 1e-12 * t_end {
            // The solution runs away faster than any step can follow: a singularity
            // the thresholds did not catch yet; classify by the last margins.
            let o = if k1.sigma_j < 10.0 * opts.kinematic {
                Outcome::KinematicSingularity
            } else if k1.sigma_je.is_finite() {
                Outcome::AlgorithmicSingularity
            } else {
                Outcome::StepLimit
            };
            return finish(o, t, q, samples);
        }
    }
    finish(Outcome::StepLimit, t, q, samples)
}
