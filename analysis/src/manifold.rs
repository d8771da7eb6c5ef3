//! Self-motion manifolds {θ : f(θ) = x} for R = 1, by predictor–corrector continuation.

use nalgebra::{SMatrix, SVector};

use super::newton::{
    NewtonOptions, NewtonStep, NewtonSteps, NoConvergence, damped_newton, project,
};
use super::{AnalysisError, Torus, wrap};
use nullspace_runtime::{NullBasis, PlanarArm, linalg, null_basis, task_error};

/// Step control and limits of [`trace`].
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{TraceOptions, TraceStop, trace};
/// let opts = TraceOptions { step: 0.05, ..TraceOptions::default() };
/// let m = trace(&DhArm::paper(), &[-1.52148, 1.95101, 1.35324].into(), &[2.0, 0.0].into(), &opts).unwrap();
/// assert_eq!(m.stop, TraceStop::Closed);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceOptions {
    /// First step length \[rad, m\].
    pub step: f64,
    /// Smallest step before the trace gives up (a singularity or a fold).
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most accepted steps.
    pub max_steps: usize,
    /// Wall-clock budget; `None` for none.
    pub time_limit: Option<std::time::Duration>,
    /// Newton's limits for the corrector.
    pub newton: NewtonOptions,
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self {
            step: 0.02,
            min_step: 1e-7,
            max_step: 0.05,
            max_steps: 20_000,
            time_limit: None,
            newton: NewtonOptions {
                max_iterations: 8,
                tolerance: 1e-12,
            },
        }
    }
}

/// Why a trace ended.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{TraceOptions, TraceStop, trace};
/// let opts = TraceOptions { max_steps: 10, ..TraceOptions::default() };
/// let m = trace(&DhArm::paper(), &[-1.52148, 1.95101, 1.35324].into(), &[2.0, 0.0].into(), &opts).unwrap();
/// assert_eq!((m.stop, m.points.len()), (TraceStop::MaxSteps, 11));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceStop {
    /// Back at the start: a closed loop on the torus.
    Closed,
    /// The step limit was reached first (the manifold may be unbounded).
    MaxSteps,
    /// The time limit was reached first; the points traced so far are kept.
    TimeLimit,
    /// The corrector failed at the smallest step: a kinematic singularity, where
    /// two manifolds touch, or a fold.
    Singular,
}

/// A traced self-motion manifold: points in order along the unit null vector.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{TraceOptions, trace};
/// let m = trace(&DhArm::paper(), &[-1.52148, 1.95101, 1.35324].into(), &[2.0, 0.0].into(), &TraceOptions::default()).unwrap();
/// assert_eq!(m.points.len(), m.arc.len());
/// assert!((m.length - 16.6072).abs() < 1e-3); // the whole manifold of (2, 0): one loop
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Manifold<const N: usize> {
    /// Configurations on f(θ) = x, a step apart; the first is the projected seed.
    pub points: Vec<SVector<f64, N>>,
    /// Arc length from the first point to each point.
    pub arc: Vec<f64>,
    /// Total arc length (including the closing chord when closed).
    pub length: f64,
    /// How the trace ended.
    pub stop: TraceStop,
}

/// The unit null vector at q (orientation from the adjugate form, so it never flips).
pub(crate) fn tangent<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    null_basis::compute::<N, M, R>(NullBasis::Unit, &arm.jacobian(q))
        .column(0)
        .into_owned()
}

/// Newton on [f(θ) − x ; u·(θ − p)] = 0: the manifold point in the hyperplane through p normal to u.
pub(crate) fn correct<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    p: &SVector<f64, N>,
    u: &SVector<f64, N>,
    opts: &NewtonOptions,
) -> Option<(SVector<f64, N>, usize)> {
    let scale = 1.0 + x.norm();
    // plain Newton, the residual deciding; the iterations taken steer the step length
    let steps = NewtonSteps {
        max_iterations: opts.max_iterations,
        max_step: f64::INFINITY,
        step_tolerance: 0.0,
        relative: false,
    };
    let mut it = 0;
    let q = match damped_newton(*p, &steps, |q| {
        let r = task_error(x, &arm.position(q));
        if r.norm() <= opts.tolerance * scale && it > 0 {
            return Some(NewtonStep::Converged);
        }
        it += 1;
        // [J ; uᵀ], square for r = 1 (the only r tracing runs for)
        let mut a = SMatrix::<f64, N, N>::zeros();
        a.fixed_view_mut::<M, N>(0, 0).copy_from(&arm.jacobian(q));
        a.set_row(M, &u.transpose());
        let mut rhs = SVector::<f64, N>::zeros();
        rhs.fixed_view_mut::<M, 1>(0, 0).copy_from(&r);
        rhs[M] = -u.dot(&(q - p));
        linalg::solve(&a, &rhs).map(NewtonStep::Step)
    }) {
        Ok(q) => return Some((q, it)),
        Err(NoConvergence::Exhausted { at }) => at,
        Err(NoConvergence::Failed { .. }) => return None,
    };
    let ok = task_error(x, &arm.position(&q)).norm() <= opts.tolerance * scale;
    ok.then_some((q, opts.max_iterations))
}

/// Traces the self-motion manifold of `x` through `seed` (projected onto it first).
///
/// Predictor along the unit null vector, corrector in the hyperplane normal to it,
/// adaptive step; it stops when the loop closes on the torus (revolute coordinates
/// modulo 2π), at a singularity, or at the step limit.
///
/// # Errors
/// [`AnalysisError::Unreachable`] if the seed cannot be projected onto f(θ) = x.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, SVector};
/// use nullspace_analysis::{trace, TraceOptions, TraceStop};
/// let arm = DhArm::paper();
/// let m = trace(&arm, &SVector::from([0.0, 1.0, 1.0]), &SVector::from([2.0, 0.0]), &TraceOptions::default()).unwrap();
/// assert_eq!(m.stop, TraceStop::Closed);
/// assert!(m.length > 1.0);
/// ```
pub fn trace<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    seed: &SVector<f64, N>,
    x: &SVector<f64, M>,
    opts: &TraceOptions,
) -> Result<Manifold<N>, AnalysisError> {
    if R != 1 {
        return Err(AnalysisError::NeedsLoop { r: R });
    }
    if !(opts.step > 0.0
        && opts.min_step > 0.0
        && opts.max_step >= opts.step
        && opts.step >= opts.min_step)
    {
        return Err(AnalysisError::InvalidOption(format!(
            "trace steps must satisfy 0 < min_step ≤ step ≤ max_step: {opts:?}"
        )));
    }
    let torus = Torus::of_arm(arm);
    let start = project(arm, seed, x, &NewtonOptions::default())?;
    let mut points = vec![start];
    let mut arc = vec![0.0];
    let mut length = 0.0;
    let mut q = start;
    let mut u = tangent(arm, &q);
    let mut h = opts.step;
    let started = std::time::Instant::now();
    for _ in 0..opts.max_steps {
        if opts.time_limit.is_some_and(|t| started.elapsed() >= t) {
            return Ok(Manifold {
                points,
                arc,
                length,
                stop: TraceStop::TimeLimit,
            });
        }
        let next = loop {
            let p = q + u * h;
            if let Some((qn, iters)) = correct(arm, x, &p, &u, &opts.newton) {
                let un = tangent(arm, &qn);
                // Accept if the tangent turned little and the point is about a step away.
                if un.dot(&u) > 0.95 && (qn - q).norm() < 2.0 * h {
                    if iters <= 2 {
                        h = (h * 1.5).min(opts.max_step);
                    } else if iters >= 5 {
                        h *= 0.7;
                    }
                    break Some((qn, un));
                }
            }
            h *= 0.5;
            if h < opts.min_step {
                break None;
            }
        };
        let Some((qn, un)) = next else {
            return Ok(Manifold {
                points,
                arc,
                length,
                stop: TraceStop::Singular,
            });
        };
        length += (qn - q).norm();
        // Closed when the start is within a step ahead, after leaving it.
        let to_start = torus.distance(&qn, &start);
        if length > 4.0 * opts.max_step && to_start < 1.5 * h.max(opts.step) {
            let ahead = torus.difference(&start, &qn);
            if ahead.dot(&un) > 0.0 {
                points.push(qn);
                arc.push(length);
                length += to_start;
                return Ok(Manifold {
                    points,
                    arc,
                    length,
                    stop: TraceStop::Closed,
                });
            }
        }
        points.push(qn);
        arc.push(length);
        q = qn;
        u = un;
    }
    Ok(Manifold {
        points,
        arc,
        length,
        stop: TraceStop::MaxSteps,
    })
}

/// Traces every distinct component reached from `seeds`: a seed whose projection
/// lies on an already traced component (within two steps) is skipped.
///
/// # Errors
/// As [`trace`]; seeds that cannot be projected are skipped, and if none can,
/// the last [`AnalysisError::Unreachable`] is returned.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{TraceOptions, components, torus_seeds};
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let seeds = torus_seeds(&arm, &x, 48);
/// let manifolds = components(&arm, &seeds, &x, &TraceOptions::default()).unwrap();
/// assert_eq!(manifolds.len(), 1); // every seed lies on the one loop
/// ```
pub fn components<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    seeds: &[SVector<f64, N>],
    x: &SVector<f64, M>,
    opts: &TraceOptions,
) -> Result<Vec<Manifold<N>>, AnalysisError> {
    let torus = Torus::of_arm(arm);
    let mut found: Vec<Manifold<N>> = Vec::new();
    let mut last_err = None;
    for seed in seeds {
        let q = match project(arm, seed, x, &NewtonOptions::default()) {
            Ok(q) => q,
            Err(e) => {
                last_err = Some(e);
                continue;
            }
        };
        let known = found
            .iter()
            .any(|m| torus.contains(&m.points, &q, 2.0 * opts.max_step));
        if !known {
            found.push(trace(arm, &q, x, opts)?);
        }
    }
    match (found.is_empty(), last_err) {
        (true, Some(e)) => Err(e),
        _ => Ok(found),
    }
}

/// Seeds for a 3-joint position arm with a revolute base: points of the contours
/// |f(0, θ2, θ3)| = |x| on a `grid`×`grid` θ2–θ3 torus, with θ1 turning f onto x.
/// Every component of the manifold crosses these contours, so none is missed. Empty
/// for other shapes (use [`manifold_samples`](super::manifold_samples)).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm};
/// use nullspace_analysis::torus_seeds;
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let seeds = torus_seeds(&arm, &x, 48);
/// assert!(!seeds.is_empty());
/// assert!(seeds.iter().all(|q| (arm.position(q) - x).norm() < 0.2)); // near f = x; Newton refines
/// ```
pub fn torus_seeds<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    grid: usize,
) -> Vec<SVector<f64, N>> {
    if N != 3 || M != 2 {
        return Vec::new();
    }
    let at3 = |t: [f64; 3]| SVector::<f64, N>::from_fn(|i, _| t[i]);
    let rho = x.norm();
    let step = std::f64::consts::TAU / grid as f64;
    let at = |i: usize| -std::f64::consts::PI + step * i as f64;
    let radius = |t2: f64, t3: f64| arm.position(&at3([0.0, t2, t3])).norm() - rho;
    let mut seeds = Vec::new();
    for i in 0..grid {
        for j in 0..grid {
            let (t2, t3) = (at(i), at(j));
            let (a, b) = (radius(t2, t3), radius(t2, at(j + 1)));
            if a.signum() != b.signum() {
                // linear interpolation along θ3, then θ1 from the angles of x and f
                let s = a / (a - b);
                let t3s = t3 + s * step;
                let f = arm.position(&at3([0.0, t2, t3s]));
                let t1 = wrap(x[1].atan2(x[0]) - f[1].atan2(f[0]));
                seeds.push(at3([t1, t2, t3s]));
            }
        }
    }
    seeds
}
