//! Tracking a task with the extended Jacobian method or gradient projection,
//! integrated by Dormand–Prince 5(4) with error control, stopping cleanly at singularities.

use nalgebra::{SMatrix, SVector};

use super::dopri;
use super::hidden::{Probe, first_hidden};
use super::trajectory::Trajectory;
use super::{AnalysisError, Torus};
use nullspace_runtime::extended_system;
use nullspace_runtime::{NullBasis, Optimality, PlanarArm, linalg, minors, task_error};

/// The redundancy-resolution scheme.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Circle, Method, Outcome, TrackOptions, track};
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
/// use nullspace_analysis::{Circle, Method, Outcome, TrackOptions, track};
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
    /// J has full rank and the principal curvatures of H on the self-motion manifold
    /// (the eigenvalues of ZᵀBZ with an orthonormal Z) have one at zero: J_e is singular
    /// for every basis (Eq. 14), a fold of the path in t.
    AlgorithmicSingularity,
    /// J has full rank and ZᵀBZ is regular, but the null basis the method was told to use
    /// lost rank (the fixed-pivot adjugate basis where det J_m = 0, r > 1): a singularity
    /// of the representation, not of the arm.
    RepresentationalSingularity,
    /// The step limit was reached first.
    StepLimit,
    /// The rates could not be solved or the step collapsed with every margin more than
    /// ten times its threshold: a failure no singularity explains (or one the margins do
    /// not see), not a located event.
    Stalled,
    /// The time limit was reached first.
    TimeLimit,
    /// A joint reached one of its limits ([`PlanarArm::joint_limits`](nullspace_runtime::PlanarArm::joint_limits)).
    JointLimit,
}

/// Its two names: the record's (`completed`, `algorithmic_singularity`, …, as serde writes
/// it) and the words tables and figures print.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Circle, Method, TrackOptions, track};
/// let opts = TrackOptions { max_steps: 3, ..TrackOptions::default() };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &Method::ExtendedJacobian { gain: 10.0 }, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// assert_eq!((run.outcome.name(), run.outcome.to_string().as_str()), ("step_limit", "step limit"));
/// ```
impl Outcome {
    /// The record's name, as `study.json` and the sweep's CSV write it.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::Outcome;
    /// let o = Outcome::AlgorithmicSingularity;
    /// assert_eq!((o.name(), o.to_string().as_str()), ("algorithmic_singularity", "algorithmic singularity"));
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::KinematicSingularity => "kinematic_singularity",
            Outcome::AlgorithmicSingularity => "algorithmic_singularity",
            Outcome::RepresentationalSingularity => "representational_singularity",
            Outcome::StepLimit => "step_limit",
            Outcome::Stalled => "stalled",
            Outcome::TimeLimit => "time_limit",
            Outcome::JointLimit => "joint_limit",
        }
    }
}

/// In words, for people (tables, figures): the record's name with spaces.
impl core::fmt::Display for Outcome {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            Outcome::Completed => "completed",
            Outcome::KinematicSingularity => "kinematic singularity",
            Outcome::AlgorithmicSingularity => "algorithmic singularity",
            Outcome::RepresentationalSingularity => "representational singularity",
            Outcome::StepLimit => "step limit",
            Outcome::Stalled => "stalled",
            Outcome::TimeLimit => "time limit",
            Outcome::JointLimit => "joint limit",
        })
    }
}

/// Which method a [`Method`] is, without its gains: what reports name.
///
/// # Example
/// ```
/// use nullspace_analysis::{Method, MethodKind};
/// let m = Method::GradientProjection { gain: 10.0, k: 1.0 };
/// assert_eq!((m.kind(), m.kind().to_string()), (MethodKind::GradientProjection, "gradient projection".into()));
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

impl MethodKind {
    /// The record's name, as `study.json` writes it and the animations' file names use it.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::MethodKind;
    /// let m = MethodKind::ExtendedJacobian;
    /// assert_eq!((m.name(), m.to_string().as_str()), ("extended_jacobian", "extended Jacobian"));
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            MethodKind::ExtendedJacobian => "extended_jacobian",
            MethodKind::GradientProjection => "gradient_projection",
        }
    }
}

/// In words, for people (tables, figures).
impl core::fmt::Display for MethodKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            MethodKind::ExtendedJacobian => "extended Jacobian",
            MethodKind::GradientProjection => "gradient projection",
        })
    }
}

impl Method {
    /// The method without its gains.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::{Method, MethodKind};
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
/// use nullspace_analysis::{Circle, Method, Outcome, TrackOptions, track};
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
    /// Algorithmic singularity below this σ_min(ZᵀBZ)/σ_max(BZ) with an orthonormal Z: the
    /// smallest principal curvature against B's size along the manifold, which no choice of
    /// basis changes (for r = 1, |d²H/dl²| / |B z|); for a basis with a fixed pivot,
    /// also the representational singularity below this |det J_m| / max_P |det J_P|.
    pub algorithmic: f64,
    /// The null basis of g and y in the extended Jacobian method: [`NullBasis::Pivoted`]
    /// (the default), of full rank wherever J is, or [`NullBasis::Adjugate`], the paper's
    /// fixed pivot J_m, which for r > 1 loses rank where det J_m = 0: its extra stops are
    /// [`Outcome::RepresentationalSingularity`]. For r = 1 the two are one basis.
    pub basis: NullBasis,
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
            basis: NullBasis::Pivoted,
        }
    }
}

/// One accepted step of a run, with the margins to each kind of singularity.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Circle, Method, TrackOptions, track};
/// let opts = TrackOptions { max_steps: 20, ..TrackOptions::default() };
/// let ej = Method::ExtendedJacobian { gain: 10.0 };
/// let run = track(&DhArm::paper(), &Circle { r: 1.0, c: 3.0 }, &ej, &[-1.52148, 1.95101, 1.35324].into(), &opts).unwrap();
/// let s = &run.samples[0];
/// assert_eq!(s.t, 0.0);
/// assert!(s.sigma_j > 0.0 && s.algorithmic_margin > 0.0 && (s.h - 8.6625).abs() < 1e-3);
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
    /// σ_min(ZᵀBZ)/σ_max(BZ) with an orthonormal Z (extended Jacobian runs; NaN
    /// otherwise): zero at an algorithmic singularity, whatever the basis.
    pub algorithmic_margin: f64,
    /// |det J_m| / max_P |det J_P|: how far a fixed-pivot basis is from losing rank
    /// (extended Jacobian runs with such a basis; NaN otherwise).
    pub basis_margin: f64,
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
/// use nullspace_analysis::{Circle, Method, Outcome, TrackOptions, track};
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

/// The margins to each kind of singularity at one configuration: σ(J) and the principal
/// curvatures, which no choice of basis changes, and the fixed-pivot basis's own.
#[derive(Clone, Copy)]
struct Margins {
    sigma_j: f64,
    /// σ_min(ZᵀBZ)/σ_max(BZ), Z orthonormal (extended Jacobian runs; NaN otherwise).
    algorithmic: f64,
    /// The sign of det ZᵀBZ with an orthonormal Z (±1; 0 where undefined).
    curvature_sign: f64,
    /// |det J_m| / max_P |det J_P| where the basis has a fixed pivot that can lose rank.
    basis: f64,
    /// The sign of det J_m there (0 otherwise).
    pivot_sign: f64,
}

/// Whether `basis` pivots on J_m whatever J is, and so loses rank where det J_m = 0
/// although J has full rank (for r = 1 the adjugate column does not: it is the vector
/// of every m×m minor).
fn fixed_pivot_degenerates<const R: usize>(basis: NullBasis) -> bool {
    match basis {
        NullBasis::Pivoted => false,
        NullBasis::Eq11 => true,
        NullBasis::Adjugate | NullBasis::Unit => R > 1,
    }
}

fn margins<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    method: &Method,
    basis: NullBasis,
    q: &SVector<f64, N>,
) -> Margins {
    let j = arm.jacobian(q);
    let sv = linalg::singular_values(&j);
    let mut m = Margins {
        sigma_j: if sv[0] > 0.0 { sv[M - 1] / sv[0] } else { 0.0 },
        algorithmic: f64::NAN,
        curvature_sign: 0.0,
        basis: f64::NAN,
        pivot_sign: 0.0,
    };
    if let Method::ExtendedJacobian { .. } = method {
        let o = Optimality::new(&arm.evaluate(q), NullBasis::Pivoted);
        if let Some(frame) = o.orthonormal() {
            let k = frame.principal_curvatures;
            let scale = linalg::singular_values(&(o.b * frame.z).transpose())[0];
            if scale > 0.0 && k.iter().all(|v| v.is_finite()) {
                m.algorithmic = k.iter().map(|v| v.abs()).fold(f64::INFINITY, f64::min) / scale;
                if k.iter().all(|&v| v != 0.0) {
                    m.curvature_sign = k.iter().map(|v| v.signum()).product();
                }
            }
        }
        if fixed_pivot_degenerates::<R>(basis) {
            let best = minors::det_cols(&j, &minors::best_pivot(&j)[..M]).abs();
            let d = minors::det_jm(&j);
            m.basis = if best > 0.0 { d.abs() / best } else { 0.0 };
            m.pivot_sign = d.signum();
        }
    }
    m
}

/// (g, y) in `basis`: the generated adjugate pair where that is the basis asked for.
fn constraint<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    basis: NullBasis,
    q: &SVector<f64, N>,
) -> (SVector<f64, R>, SMatrix<f64, R, N>) {
    if basis == NullBasis::Adjugate || (basis == NullBasis::Pivoted && R == 1) {
        arm.optimality_constraint(q)
    } else {
        let o = Optimality::new(&arm.evaluate(q), basis);
        (o.g, o.y)
    }
}

fn rates<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    task: &dyn Trajectory<M>,
    method: &Method,
    basis: NullBasis,
    t: f64,
    q: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let j = arm.jacobian(q);
    match *method {
        Method::ExtendedJacobian { gain } => {
            let gy = constraint(arm, basis, q);
            let (je, rhs) =
                extended_system(arm, &j, gy, &task.position(t), &task.velocity(t), gain, q);
            linalg::solve(&je, &rhs)
        }
        Method::GradientProjection { gain, k } => {
            let e = task_error(&task.position(t), &arm.position(q));
            let v = task.velocity(t) + e * gain;
            let jp = j.transpose()
                * linalg::solve(&(j * j.transpose()), &SMatrix::<f64, M, M>::identity())?;
            let grad = arm.criterion_gradient(q);
            let null = SMatrix::<f64, N, N>::identity() - jp * j;
            Some(jp * v + null * grad * k)
        }
    }
    .filter(|dq| dq.iter().all(|v| v.is_finite()))
}

/// Iterations over which a run must advance by [`STALL_PROGRESS`] of the task.
const STALL_WINDOW: usize = 1000;

/// The least share of the task a run advances in [`STALL_WINDOW`] iterations: slower is a
/// stall (1e-7 of the task a step, where a run's steps are 1e-3 to 1e-1 of it).
const STALL_PROGRESS: f64 = 1e-4;

/// Where a located event may lie, as a share of the task's duration: bisection stops
/// when the bracket is this narrow.
const LOCATE_TOLERANCE: f64 = 1e-10;

/// Tracks `task` from `start` with `method`: integrates θ̇ by Dormand–Prince 5(4)
/// with local error control, and stops at the end, at a kinematic, algorithmic or
/// representational singularity (by the margins and thresholds in `opts`), at a joint
/// limit, or at the step limit.
///
/// Stops are classified by quantities no basis changes: σ_min(J)/σ_max(J) for a
/// kinematic singularity; with J of full rank, a principal curvature at zero for an
/// algorithmic one (Eq. 14 in every basis); only the fixed-pivot basis's own rank loss
/// is representational. They are located, not sampled: a step that crosses a threshold,
/// or over which det ZᵀBZ (or, for a fixed pivot, det J_m) changes sign, is cut back by
/// bisection to the first time the event holds, so t_end does not depend on the step size.
///
/// # Errors
/// [`AnalysisError::NonFinite`] for a non-finite start, [`AnalysisError::InvalidOption`]
/// for non-positive tolerances.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, SVector};
/// use nullspace_analysis::{track, Circle, Method, Outcome, TrackOptions};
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
    let basis = opts.basis;
    let torus = Torus::of_arm(arm);
    let t_end = task.duration();
    let (mut t, mut q) = (0.0, *start);
    let mut h = opts.max_step * 0.1;
    let mut samples = Vec::new();
    let record = |t: f64, q: &SVector<f64, N>, m: &Margins, samples: &mut Vec<Sample<N>>| {
        samples.push(Sample {
            t,
            theta: *q,
            sigma_j: m.sigma_j,
            algorithmic_margin: m.algorithmic,
            basis_margin: m.basis,
            h: arm.criterion(q),
            error: task_error(&task.position(t), &arm.position(q)).norm(),
            g: arm.optimality_constraint(q).0.norm(),
        });
    };
    let limits = arm.joint_limits();
    let stop = |q: &SVector<f64, N>, m: &Margins| -> Option<Outcome> {
        let outside = |(k, l): (usize, &Option<(f64, f64)>)| {
            l.is_some_and(|(lo, hi)| !(lo < q[k] && q[k] < hi))
        };
        if limits.iter().enumerate().any(outside) {
            Some(Outcome::JointLimit)
        } else if m.sigma_j < opts.kinematic {
            Some(Outcome::KinematicSingularity)
        } else if m.algorithmic < opts.algorithmic {
            Some(Outcome::AlgorithmicSingularity)
        } else if m.basis < opts.algorithmic {
            Some(Outcome::RepresentationalSingularity)
        } else {
            None
        }
    };
    // a stop at q, or a sign change since `before` that no threshold saw
    let event = |before: &Margins, q: &SVector<f64, N>, m: &Margins| {
        let crossed = if before.curvature_sign * m.curvature_sign < 0.0 {
            Some(Outcome::AlgorithmicSingularity)
        } else if before.pivot_sign * m.pivot_sign < 0.0 {
            Some(Outcome::RepresentationalSingularity)
        } else {
            None
        };
        stop(q, m).or(crossed)
    };
    // how far the margins are from their thresholds, the least of them
    let room = |m: &Margins| {
        let above = |v: f64, threshold: f64| {
            if v.is_nan() {
                f64::INFINITY
            } else {
                v - threshold
            }
        };
        above(m.sigma_j, opts.kinematic)
            .min(above(m.algorithmic, opts.algorithmic))
            .min(above(m.basis, opts.algorithmic))
    };
    // where J_e cannot be solved, or the step collapses: a margin within ten times its
    // threshold names it, and with none the run stalled
    let failure = |m: &Margins| {
        if m.sigma_j < 10.0 * opts.kinematic {
            Outcome::KinematicSingularity
        } else if m.basis < 10.0 * opts.algorithmic {
            Outcome::RepresentationalSingularity
        } else if m.algorithmic < 10.0 * opts.algorithmic {
            Outcome::AlgorithmicSingularity
        } else {
            Outcome::Stalled
        }
    };
    let finish = |outcome, t, q: SVector<f64, N>, samples| {
        let closed = (outcome == Outcome::Completed
            && (task.position(t_end) - task.position(0.0)).norm() < 1e-9)
            .then(|| torus.difference(&q, start).iter().all(|d| d.abs() < 1e-6));
        Ok(Tracking {
            outcome,
            t_end: t,
            theta_end: q,
            closed,
            samples,
        })
    };
    let f = |ts: f64, qs: &SVector<f64, N>| rates(arm, task, method, basis, ts, qs);
    let mut before = margins(arm, method, basis, &q);
    record(t, &q, &before, &mut samples);
    if let Some(o) = stop(&q, &before) {
        return finish(o, t, q, samples);
    }
    let Some(mut k1) = f(t, &q) else {
        return finish(failure(&before), t, q, samples);
    };
    let started = std::time::Instant::now();
    // (iteration, t) where the current window of STALL_WINDOW iterations began
    let mut window = (0, t);
    for i in 0..opts.max_steps {
        crate::interrupt::check()?;
        if t >= t_end {
            return finish(Outcome::Completed, t, q, samples);
        }
        if i - window.0 == STALL_WINDOW {
            // steps that stay 1e-7 of the task or shorter, without collapsing: the
            // run chatters at a singularity the thresholds do not quite reach
            if t - window.1 < STALL_PROGRESS * t_end {
                return finish(failure(&before), t, q, samples);
            }
            window = (i, t);
        }
        if opts.time_limit.is_some_and(|l| started.elapsed() >= l) {
            return finish(Outcome::TimeLimit, t, q, samples);
        }
        h = h.min(opts.max_step).min(t_end - t);
        let tol = (opts.atol, opts.rtol);
        let (q5, err) = dopri::step(f, (t, &q), &k1, h, tol);
        if err <= 1.0 {
            let m = margins(arm, method, basis, &q5);
            // an event at the step's end, or one its ends cannot show (two sign changes
            // of det ZᵀBZ, a margin dipping below its threshold and back)
            let found = event(&before, &q5, &m).map(|o| (h, q5, m, o)).or_else(|| {
                let span = (q5 - q).norm();
                let point = |s: f64, qs: SVector<f64, N>, ms: Margins| Probe {
                    along: s,
                    theta: span * s / h,
                    room: event(&before, &qs, &ms).is_none().then(|| room(&ms)),
                    state: (qs, ms),
                };
                let hit = first_hidden(point(0.0, q, before), point(h, q5, m), |s| {
                    let (qs, e) = dopri::step(f, (t, &q), &k1, s, tol);
                    (e.is_finite() && qs.iter().all(|v| v.is_finite()))
                        .then(|| point(s, qs, margins(arm, method, basis, &qs)))
                })?;
                let (qs, ms) = hit.state;
                Some((hit.along, qs, ms, event(&before, &qs, &ms)?))
            });
            if let Some((end, qe, me, o)) = found {
                // bisect the step's length down to the first time the event holds; a
                // non-finite trial step narrows the bracket but has no state to report,
                // so the stop is the last finite one, at its own time
                let (mut lo, mut hi, mut at) = (0.0, end, (end, qe, me, o));
                while hi - lo > LOCATE_TOLERANCE * t_end {
                    let mid = 0.5 * (lo + hi);
                    let (qm, e) = dopri::step(f, (t, &q), &k1, mid, tol);
                    if !(e.is_finite() && qm.iter().all(|v| v.is_finite())) {
                        hi = mid;
                        continue;
                    }
                    let mm = margins(arm, method, basis, &qm);
                    match event(&before, &qm, &mm) {
                        Some(o) => (hi, at) = (mid, (mid, qm, mm, o)),
                        None => lo = mid,
                    }
                }
                let (he, qe, me, o) = at;
                record(t + he, &qe, &me, &mut samples);
                return finish(o, t + he, qe, samples);
            }
            t += h;
            q = q5;
            record(t, &q, &m, &mut samples);
            let Some(r) = f(t, &q) else {
                return finish(failure(&m), t, q, samples);
            };
            k1 = r;
            before = m;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        if h < 1e-12 * t_end {
            // The solution runs away faster than any step can follow: a singularity
            // the thresholds did not catch yet, if a margin is near one.
            return finish(failure(&before), t, q, samples);
        }
    }
    finish(Outcome::StepLimit, t, q, samples)
}
