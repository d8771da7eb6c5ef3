//! The algorithmic singular curves of a pose task. There g = 0 and det ZᵀBZ = 0 are
//! r + 1 equations in the r + 2 coordinates of the θ1-quotient, so the set is a union of
//! curves. Each is traced by pseudo-arclength continuation and reported whole (closed or
//! open, its length, its range of |x|), so that neither the count nor the lengths hang on
//! the seeds, the step or the last bits, as the greedy net of samples before them did.

use nalgebra::{DMatrix, DVector, SVector};

use super::quotient::{self, AlgorithmicPoint, CURVE_SPACING, KINEMATIC_GATE, SearchRecord};
use super::{AnalysisError, Torus};
use nullspace_runtime::{JointKind, PlanarArm, minors};

/// Step control of the curve tracing ([`CurveSearch::until_no_new_curve`]).
///
/// # Example
/// ```
/// use nullspace_analysis::CurveOptions;
/// let half = CurveOptions { step: 0.025, ..CurveOptions::default() };
/// assert!(half.step < CurveOptions::default().step);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveOptions {
    /// The first and largest step along a curve, in the quotient's coordinates (rad, or m
    /// for a prismatic joint).
    pub step: f64,
    /// The smallest step before a curve is said to end there.
    pub min_step: f64,
    /// The most steps along one curve.
    pub max_steps: usize,
}

impl Default for CurveOptions {
    fn default() -> Self {
        Self {
            step: 0.05,
            min_step: 1e-9,
            max_steps: 200_000,
        }
    }
}

/// Why an open curve ends where it does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum CurveEnd {
    /// It runs into a kinematic singularity, where Z and g are not defined (the curve is
    /// followed until H/|J|^m falls to 1e-6).
    KinematicSingularity,
    /// The corrector fails at the smallest step away from a kinematic singularity: where
    /// two curves meet or the equations' Jacobian loses rank.
    Stalled,
    /// The step limit came first.
    StepLimit,
}

impl CurveEnd {
    /// What the curve runs into there, in words.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::CurveEnd;
    /// assert_eq!(CurveEnd::KinematicSingularity.words(), "a kinematic singularity");
    /// ```
    pub fn words(self) -> &'static str {
        match self {
            Self::KinematicSingularity => "a kinematic singularity",
            Self::Stalled => "a point where the corrector fails (curves meeting)",
            Self::StepLimit => "the step limit",
        }
    }
}

/// One algorithmic singular curve of a pose task.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AlgorithmicCurve {
    /// Whether it closes on the quotient torus.
    pub closed: bool,
    /// For an open curve, why each end ends, the end of least |x| first; empty when closed.
    pub ends: Vec<CurveEnd>,
    /// Its arc length in θ2, …, θn.
    pub length: f64,
    /// The least and the greatest |x| on it.
    pub radius: [f64; 2],
    /// How often it passes through a kinematic singularity, where Z and g are undefined
    /// (a curve its own mirror image can, at a configuration of joints at 0 or π).
    pub singular_crossings: usize,
    /// The least and the greatest radius of the wrist (the tip less the last link) on it,
    /// for a revolute last joint.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub wrist_radius: Option<[f64; 2]>,
    /// Points on it 0.05 rad of arc apart, from its point of least |x| (closed, turning
    /// the way θ2 grows there) or its end of least |x| (open).
    pub samples: Vec<AlgorithmicPoint>,
}

/// The algorithmic singular curves of a pose task and how they were found.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, Task};
/// use nullspace_analysis::{CurveOptions, CurveSearch};
/// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
/// let s = CurveSearch::until_no_new_curve(&arm, 200, 1.0, 3200, &CurveOptions::default()).unwrap();
/// assert!(s.record.converged && !s.curves.is_empty());
/// for c in &s.curves {
///     assert!(c.length > 0.0 && c.radius[0] <= c.radius[1]);
///     assert_eq!(c.ends.len(), if c.closed { 0 } else { 2 });
/// }
/// ```
#[derive(Clone, Debug, Default)]
pub struct CurveSearch<const N: usize> {
    /// The curves, by least |x| (mirror images tied, then ordered by θ).
    pub curves: Vec<AlgorithmicCurve>,
    /// Rounds and seeds; a round adds no point unless it finds a curve not traced yet.
    pub record: SearchRecord,
    traces: Vec<Trace<N>>,
    options: Option<CurveOptions>,
}

/// A traced curve: points on it (θ1 = 0, unwrapped along the curve), the unit tangent at
/// each and the arc length to each.
#[derive(Clone, Debug)]
struct Trace<const N: usize> {
    points: Vec<SVector<f64, N>>,
    tangents: Vec<SVector<f64, N>>,
    arc: Vec<f64>,
    /// `None` when closed, else why each end ends (start, finish).
    ends: Option<[CurveEnd; 2]>,
}

impl<const N: usize> CurveSearch<N> {
    /// Rounds of `first`, `first`, 2·`first`, … Halton seeds over the θ1-quotient
    /// (prismatic coordinates over ±`span`), each moved onto the set by minimum-norm Newton
    /// steps; a seed that lands on no curve traced yet starts a new one. It stops when two
    /// successive rounds add no curve, or at `max_seeds`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for a position task, without a revolute base, or
    /// for steps not 0 < `min_step` ≤ `step`; [`AnalysisError::Interrupted`] on Ctrl-C.
    pub fn until_no_new_curve<const M: usize, const R: usize, A>(
        arm: &A,
        first: usize,
        span: f64,
        max_seeds: usize,
        options: &CurveOptions,
    ) -> Result<Self, AnalysisError>
    where
        A: PlanarArm<N, M, R> + Sync,
    {
        let mut search = Self::new(arm, options)?;
        let kinds = arm.joint_kinds();
        search.record.converged = quotient::until_quiet(first, max_seeds, |size| {
            let from = search.record.seeds as u32 + 1;
            let seeds: Vec<SVector<f64, N>> = (0..size as u32)
                .map(|i| quotient::quotient_point(from + i, &kinds, span))
                .collect();
            Ok(search.add_seeds(arm, &seeds)? > 0)
        })?;
        Ok(search)
    }

    /// An empty search with these steps.
    ///
    /// # Errors
    /// As [`until_no_new_curve`](Self::until_no_new_curve).
    pub fn new<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        arm: &A,
        options: &CurveOptions,
    ) -> Result<Self, AnalysisError> {
        if M != 3 {
            return Err(AnalysisError::InvalidOption(
                "the algorithmic set is a curve for pose tasks only; a position task's are points"
                    .into(),
            ));
        }
        quotient::revolute_base(&arm.joint_kinds())?;
        if !(options.min_step > 0.0 && options.step >= options.min_step && options.max_steps > 0) {
            return Err(AnalysisError::InvalidOption(format!(
                "curve steps must satisfy 0 < min_step ≤ step and max_steps > 0: {options:?}"
            )));
        }
        Ok(Self {
            options: Some(*options),
            ..Self::default()
        })
    }

    /// One round: Newton from each seed (θ1 taken to 0; in parallel), then, in the seeds'
    /// order, a trace from each landing on no curve yet. Returns how many curves it added.
    ///
    /// # Errors
    /// [`AnalysisError::Interrupted`] on Ctrl-C.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, SVector, Task};
    /// use nullspace_analysis::{CurveOptions, CurveSearch};
    /// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
    /// let mut s = CurveSearch::new(&arm, &CurveOptions::default()).unwrap();
    /// let seeds: Vec<SVector<f64, 4>> = (1..200).map(|k| nullspace_analysis::Torus::of_arm(&arm).halton(k, 1, 1.0)).collect();
    /// let added = s.add_seeds(&arm, &seeds).unwrap();
    /// assert!(added > 0 && added == s.curves.len());
    /// ```
    pub fn add_seeds<const M: usize, const R: usize, A>(
        &mut self,
        arm: &A,
        seeds: &[SVector<f64, N>],
    ) -> Result<usize, AnalysisError>
    where
        A: PlanarArm<N, M, R> + Sync,
    {
        let landed = crate::interrupt::map(seeds.len(), |i| {
            let mut q = seeds[i];
            q[0] = 0.0;
            quotient::refine(arm, q)
        })?;
        let before = self.traces.len();
        for q in landed.into_iter().flatten() {
            crate::interrupt::check()?;
            self.add(arm, &q);
        }
        self.record.seeds += seeds.len();
        self.record.rounds += 1;
        Ok(self.traces.len() - before)
    }

    /// Refines from q (θ1 taken to 0) and traces the curve reached unless it is traced
    /// already: how an algorithmic stop of a tracking run joins the curves the seeds
    /// found. Returns whether a curve was added.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, Task};
    /// use nullspace_analysis::{CurveOptions, CurveSearch};
    /// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
    /// let mut s = CurveSearch::until_no_new_curve(&arm, 200, 1.0, 3200, &CurveOptions::default()).unwrap();
    /// let on = &s.curves[0].samples[3];
    /// let q = [0.3, on.theta[0], on.theta[1], on.theta[2]].into();
    /// assert!(!s.add_from(&arm, &q)); // on a curve traced already
    /// ```
    pub fn add_from<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> bool {
        let mut q = *q;
        q[0] = 0.0;
        let added = quotient::refine(arm, q).is_some_and(|q| self.add(arm, &q));
        self.record.found_by_tracking += usize::from(added);
        added
    }

    /// Traces the curve through q, a point of the set, unless q lies on one traced already.
    fn add<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> bool {
        let options = self.options.unwrap_or_default();
        let torus = Torus::of_arm(arm);
        // a projected seed lies on its curve, and a chord of a step h turning at most
        // MAX_TURN·h strays less than MAX_TURN·h²/8 ≤ 0.025 h from it (h ≤ 0.1)
        let near = 0.1 * options.step;
        if self.traces.iter().any(|t| t.distance(&torus, q) < near) {
            return false;
        }
        let Some(trace) = Trace::through(arm, q, &options) else {
            return false;
        };
        let curve = trace.curve(arm);
        let at = self.curves.partition_point(|c| order(c, &curve).is_lt());
        self.curves.insert(at, curve);
        self.traces.push(trace);
        true
    }
}

/// By least |x| (quantised, so that mirror images tie), then by the first sample's θ.
fn order(a: &AlgorithmicCurve, b: &AlgorithmicCurve) -> core::cmp::Ordering {
    let key = |c: &AlgorithmicCurve| {
        (
            c.radius[0],
            c.samples.first().map_or(Vec::new(), |p| p.theta.clone()),
        )
    };
    let (ka, kb) = (key(a), key(b));
    crate::critical::report_order((ka.0, &ka.1), (kb.0, &kb.1), 1e-7)
}

/// The most a step may turn the tangent, in radians, per unit of the step option: so that
/// halving the step halves the turns too, where the curvature holds the steps short.
const MAX_TURN: f64 = 2.0;

/// θ with its first coordinate (θ1) 0 and the others from v.
fn lift<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i == 0 { 0.0 } else { v[i - 1] })
}

/// θ2, …, θn of q.
fn drop_base<const N: usize>(q: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_iterator(N - 1, q.iter().skip(1).copied())
}

/// The unit null vector of the (k − 1) × k `jac`: turned towards `along` when given
/// (from the bordered system [jac; alongᵀ] t = e_k), else the eigenvector of jacᵀjac of
/// least eigenvalue.
fn null_vector<const N: usize>(
    jac: &DMatrix<f64>,
    along: Option<&SVector<f64, N>>,
) -> Option<SVector<f64, N>> {
    let k = jac.ncols();
    let t = match along {
        Some(u) => {
            let mut e = DVector::zeros(k);
            e[k - 1] = 1.0;
            bordered(jac, &drop_base(u)).lu().solve(&e)?
        }
        None => {
            let eig = (jac.transpose() * jac).symmetric_eigen();
            eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned()
        }
    };
    let n = t.norm();
    (n.is_finite() && n > 0.0).then(|| lift(&(t / n)))
}

/// [jac; uᵀ]: square.
fn bordered(jac: &DMatrix<f64>, u: &DVector<f64>) -> DMatrix<f64> {
    let k = jac.ncols();
    let mut a = jac.clone().insert_row(k - 1, 0.0);
    a.set_row(k - 1, &u.transpose());
    a
}

/// Why [`correct`] found no point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Miss {
    /// An iterate came within the gate of a kinematic singularity.
    Singular,
    /// Newton did not contract.
    Diverged,
}

/// Newton on [g ; det ; t·(q − p)] = 0 from p: the curve's point in the hyperplane through
/// p normal to t, the equations' Jacobian there and the iterations taken.
fn correct<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, DMatrix<f64>, usize), Miss> {
    let system = |q: &SVector<f64, N>| {
        quotient::system(arm, q).ok_or(
            if minors::kinematic_ratio(&arm.jacobian(q)) < KINEMATIC_GATE {
                Miss::Singular
            } else {
                Miss::Diverged
            },
        )
    };
    let mut q = *p;
    let t = &drop_base(t);
    let mut last = f64::INFINITY;
    for it in 1..=10 {
        let (r, jac) = system(&q)?;
        let rhs = -r.clone().insert_row(r.len(), t.dot(&drop_base(&(q - p))));
        let dq = bordered(&jac, t).lu().solve(&rhs).ok_or(Miss::Diverged)?;
        let len = dq.norm();
        if it > 2 && len > 0.5 * last {
            return Err(Miss::Diverged);
        }
        q += lift::<N>(&dq);
        last = len;
        if len <= 1e-12 * (1.0 + q.norm()) {
            let (r, jac) = system(&q)?;
            return if r.norm() <= 1e-8 * (1.0 + jac.norm()) {
                Ok((q, jac, it))
            } else {
                Err(Miss::Diverged)
            };
        }
    }
    Err(Miss::Diverged)
}

/// The tangents' length for the cubic Hermite arc from p to q with unit tangents t, u:
/// c / cos²(θ/4) for a chord c and a turn θ, with which the cubic follows a circular arc
/// to O(θ⁶) (the chord alone, to O(θ⁴)).
fn handle<const N: usize>(
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
    q: &SVector<f64, N>,
    u: &SVector<f64, N>,
) -> f64 {
    let turn = t.dot(u).clamp(-1.0, 1.0).acos();
    (q - p).norm() / (turn / 4.0).cos().powi(2)
}

/// The length of the cubic Hermite arc from p to q with unit tangents t, u (3-point
/// Gauss–Legendre), the curve's own to far less than the chord's O(h³) a step.
fn hermite_length<const N: usize>(
    p: &SVector<f64, N>,
    t: &SVector<f64, N>,
    q: &SVector<f64, N>,
    u: &SVector<f64, N>,
) -> f64 {
    let chord = q - p;
    let m = handle(p, t, q, u);
    let speed = |s: f64| {
        (chord * (6.0 * s - 6.0 * s * s)
            + t * (m * (3.0 * s * s - 4.0 * s + 1.0))
            + u * (m * (3.0 * s * s - 2.0 * s)))
            .norm()
    };
    let a = (0.6f64).sqrt() / 2.0;
    (5.0 * speed(0.5 - a) + 8.0 * speed(0.5) + 5.0 * speed(0.5 + a)) / 18.0
}

/// One direction's walk along a curve.
struct Walk<const N: usize> {
    points: Vec<SVector<f64, N>>,
    tangents: Vec<SVector<f64, N>>,
    arc: Vec<f64>,
    /// `None` when it came back to the start.
    end: Option<CurveEnd>,
}

/// Walks from `start` along `t0` until the curve closes (if `close`) or ends.
fn walk<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    start: &SVector<f64, N>,
    t0: &SVector<f64, N>,
    options: &CurveOptions,
    close: bool,
) -> Walk<N> {
    let torus = Torus::of_arm(arm);
    let mut w = Walk {
        points: vec![*start],
        tangents: vec![*t0],
        arc: vec![0.0],
        end: Some(CurveEnd::StepLimit),
    };
    let (mut q, mut t) = (*start, *t0);
    let mut h = options.step;
    let max_turn = MAX_TURN * options.step;
    let mut left = false;
    for _ in 0..options.max_steps {
        let attempt = |h: f64, turn: f64| {
            let p = q + t * h;
            let (qn, jac, it) = correct(arm, &p, &t)?;
            let tn = null_vector(&jac, Some(&t)).ok_or(Miss::Diverged)?;
            // turned little and landed near the prediction
            if tn.dot(&t) > turn.cos() && (qn - p).norm() < 0.25 * h {
                Ok((qn, tn, it))
            } else {
                Err(Miss::Diverged)
            }
        };
        let next = loop {
            match attempt(h, max_turn) {
                Ok(step) => break Some(step),
                // a symmetric curve can pass through a kinematic singularity (a point
                // where Z is undefined): step over it, with a longer step
                Err(Miss::Singular) => {
                    let over = (1..=4)
                        .map(|j| h * f64::from(1 << j))
                        .take_while(|&l| l <= 4.0 * options.step)
                        .find_map(|l| attempt(l, 4.0 * max_turn).ok());
                    if over.is_some() {
                        break over;
                    }
                }
                Err(Miss::Diverged) => {}
            }
            h *= 0.5;
            if h < options.min_step {
                break None;
            }
        };
        let Some((qn, tn, it)) = next else {
            let ratio = minors::kinematic_ratio(&arm.jacobian(&q));
            w.end = Some(if ratio < 10.0 * KINEMATIC_GATE {
                CurveEnd::KinematicSingularity
            } else {
                CurveEnd::Stalled
            });
            return w;
        };
        let arc = w.arc[w.arc.len() - 1];
        if close && left {
            // back at the start on the torus: it lies on this step's chord
            let s = torus.difference(start, &q);
            let d = qn - q;
            let lambda = s.dot(&d) / d.dot(&d);
            if (-1e-9..=1.0 + 1e-9).contains(&lambda)
                && (s - d * lambda).norm() < 0.1 * d.norm()
                && t.dot(t0) > 0.0
            {
                let end = q + s;
                w.arc.push(arc + hermite_length(&q, &t, &end, t0));
                w.points.push(end);
                w.tangents.push(*t0);
                w.end = None;
                return w;
            }
        }
        w.arc.push(arc + hermite_length(&q, &t, &qn, &tn));
        left |= torus.distance(&qn, start) > 2.0 * (qn - q).norm();
        if it <= 3 {
            h = (1.5 * h).min(options.step);
        }
        w.points.push(qn);
        w.tangents.push(tn);
        (q, t) = (qn, tn);
    }
    w
}

impl<const N: usize> Trace<N> {
    /// The whole curve through q: one walk if it closes, else one each way, joined.
    fn through<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        arm: &A,
        q: &SVector<f64, N>,
        options: &CurveOptions,
    ) -> Option<Self> {
        let (_, jac) = quotient::system(arm, q)?;
        let t0 = null_vector(&jac, None)?;
        let ahead = walk(arm, q, &t0, options, true);
        let Some(finish) = ahead.end else {
            return Some(Self {
                points: ahead.points,
                tangents: ahead.tangents,
                arc: ahead.arc,
                ends: None,
            })
            .filter(|t| t.points.len() >= 3);
        };
        let back = walk(arm, q, &-t0, options, false);
        let start = back.end.unwrap_or(CurveEnd::Stalled);
        let total = back.arc[back.arc.len() - 1];
        let mut trace = Self {
            points: back.points.iter().rev().copied().collect(),
            tangents: back.tangents.iter().rev().map(|t| -t).collect(),
            arc: back.arc.iter().rev().map(|a| total - a).collect(),
            ends: Some([start, finish]),
        };
        trace.points.extend(&ahead.points[1..]);
        trace.tangents.extend(&ahead.tangents[1..]);
        trace.arc.extend(ahead.arc[1..].iter().map(|a| a + total));
        // a point alone (both walks failed at once) is no curve
        (trace.points.len() >= 2).then_some(trace)
    }

    fn length(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// The distance from q to the trace's chords, on the torus.
    fn distance(&self, torus: &Torus<N>, q: &SVector<f64, N>) -> f64 {
        self.points
            .windows(2)
            .map(|w| {
                let s = torus.difference(q, &w[0]);
                let d = w[1] - w[0];
                let lambda = (s.dot(&d) / d.dot(&d)).clamp(0.0, 1.0);
                if lambda.is_finite() {
                    (s - d * lambda).norm()
                } else {
                    s.norm()
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The point at arc length a: Hermite interpolation on its step, then Newton onto the
    /// curve.
    fn at<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        a: f64,
    ) -> SVector<f64, N> {
        let i = self
            .arc
            .partition_point(|&s| s <= a)
            .clamp(1, self.arc.len() - 1)
            - 1;
        let (p, q) = (self.points[i], self.points[i + 1]);
        let span = self.arc[i + 1] - self.arc[i];
        let s = if span > 0.0 {
            ((a - self.arc[i]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (t, u) = (self.tangents[i], self.tangents[i + 1]);
        let c = handle(&p, &t, &q, &u);
        let guess = p * (2.0 * s.powi(3) - 3.0 * s * s + 1.0)
            + t * (c * (s.powi(3) - 2.0 * s * s + s))
            + q * (-2.0 * s.powi(3) + 3.0 * s * s)
            + u * (c * (s.powi(3) - s * s));
        // onto the curve in the hyperplane normal to the chord: a step's guess is close
        let normal = (q - p).normalize();
        correct(arm, &guess, &normal).map_or(guess, |(q, _, _)| q)
    }

    /// The report of the trace: what hangs on the curve alone, not on where the trace
    /// began or the steps it took.
    fn curve<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
    ) -> AlgorithmicCurve {
        let radius = |q: &SVector<f64, N>| {
            let x = arm.position(q);
            x[0].hypot(x[1])
        };
        let wrist = |q: &SVector<f64, N>| crate::surface::reach_point(arm, q).norm();
        let radii: Vec<f64> = self.points.iter().map(radius).collect();
        let range = |f: &dyn Fn(&SVector<f64, N>) -> f64| {
            let values: Vec<f64> = self.points.iter().map(f).collect();
            [
                self.extremum(arm, &values, f, 1.0).1,
                self.extremum(arm, &values, f, -1.0).1,
            ]
        };
        let revolute_wrist = arm.joint_kinds()[N - 1] == JointKind::Revolute;
        let length = self.length();
        let (from, sign, mut ends) = match self.ends {
            None => {
                // from the least |x|, the way θ2 grows there; where mirror images share it
                // (a curve its own mirror image), from the one of greater sin θ
                let low = radii.iter().copied().fold(f64::INFINITY, f64::min);
                let last = radii.len() - 1;
                let mut best: Option<(f64, f64, Vec<f64>, usize)> = None;
                for i in 0..last {
                    let before = radii[if i == 0 { last - 1 } else { i - 1 }];
                    let local = radii[i] <= before && radii[i] <= radii[i + 1];
                    // a vertex can sit h²·|x|''/8 above the curve's minimum next to it
                    if !local || radii[i] > low + 1e-2 * (1.0 + low) {
                        continue;
                    }
                    let (a, v) = self.refine_extremum(arm, i, &radii, &radius, 1.0);
                    let key = sine_key(&self.at(arm, a.rem_euclid(length)));
                    let better = best.as_ref().is_none_or(|(_, bv, bk, _)| {
                        let tie = (v - bv).abs() <= 1e-9 * (1.0 + bv.abs());
                        if tie { key > *bk } else { v < *bv }
                    });
                    if better {
                        best = Some((a, v, key, i));
                    }
                }
                let (from, _, _, i) = best.unwrap_or((0.0, radii[0], Vec::new(), 0));
                let sign = if self.tangents[i][1] >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                (from, sign, Vec::new())
            }
            Some([a, b]) => {
                let (r0, r1) = (radii[0], radii[radii.len() - 1]);
                let tie = (r0 - r1).abs() <= 1e-9 * (1.0 + r0.abs());
                let reverse = if tie {
                    sine_key(&self.points[self.points.len() - 1]) > sine_key(&self.points[0])
                } else {
                    r1 < r0
                };
                if reverse {
                    (length, -1.0, vec![b, a])
                } else {
                    (0.0, 1.0, vec![a, b])
                }
            }
        };
        ends.shrink_to_fit();
        let count = (length / CURVE_SPACING).floor() as usize + usize::from(self.ends.is_some());
        let samples = (0..count.max(1))
            .map(|j| {
                let a = from + sign * j as f64 * CURVE_SPACING;
                let a = if self.ends.is_none() {
                    a.rem_euclid(length)
                } else {
                    a.clamp(0.0, length)
                };
                AlgorithmicPoint::at(arm, &self.at(arm, a))
            })
            .collect();
        AlgorithmicCurve {
            closed: self.ends.is_none(),
            ends,
            length,
            radius: range(&radius),
            singular_crossings: self.crossings(arm),
            wrist_radius: revolute_wrist.then(|| range(&wrist)),
            samples,
        }
    }
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&a, &b| v[a].total_cmp(&v[b]))
        .unwrap_or(0)
}

impl<const N: usize> Trace<N> {
    /// Where along the trace `f` (`values` at the points) is least (`sign` 1) or greatest
    /// (`sign` −1), and its value there: golden-section search on the curve itself, over
    /// the steps either side of the extreme point (across the start of a closed trace), so
    /// that it hangs on no step.
    fn extremum<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        values: &[f64],
        f: &dyn Fn(&SVector<f64, N>) -> f64,
        sign: f64,
    ) -> (f64, f64) {
        let signed: Vec<f64> = values.iter().map(|v| sign * v).collect();
        self.refine_extremum(arm, argmin(&signed), values, f, sign)
    }

    /// How often the trace passes through a kinematic singularity: the local minima of
    /// H/|J|^m at its points (its ends aside) that a search on the curve takes below ten
    /// times the gate, wherever the steps fell.
    fn crossings<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(&self, arm: &A) -> usize {
        let ratio = |q: &SVector<f64, N>| minors::kinematic_ratio(&arm.jacobian(q));
        let values: Vec<f64> = self.points.iter().map(ratio).collect();
        let last = values.len() - 1;
        let closed = self.ends.is_none();
        (0..last)
            .filter(|&i| {
                let before = match (i, closed) {
                    (0, true) => values[last - 1],
                    (0, false) => return false,
                    _ => values[i - 1],
                };
                values[i] <= before
                    && values[i] <= values[i + 1]
                    && (closed || i + 1 < last)
                    && values[i] < 0.05
                    && self.refine_extremum(arm, i, &values, &ratio, 1.0).1 < 10.0 * KINEMATIC_GATE
            })
            .count()
    }

    /// The extremum of `f` on the steps either side of point i, as [`Self::extremum`].
    fn refine_extremum<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        i: usize,
        values: &[f64],
        f: &dyn Fn(&SVector<f64, N>) -> f64,
        sign: f64,
    ) -> (f64, f64) {
        let last = values.len() - 1;
        let length = self.length();
        let (mut lo, mut hi) = if 0 < i && i < last {
            (self.arc[i - 1], self.arc[i + 1])
        } else if self.ends.is_none() && last >= 2 {
            (self.arc[last - 1] - length, self.arc[1])
        } else {
            return (self.arc[i], values[i]);
        };
        let at = |a: f64| {
            let a = if self.ends.is_none() {
                a.rem_euclid(length)
            } else {
                a
            };
            sign * f(&self.at(arm, a))
        };
        let mut best = (self.arc[i], sign * values[i]);
        let ratio = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        let (mut fa, mut fb) = (at(a), at(b));
        // a point of the curve to 1e-8 rad puts the value within O(1e-16) of its extremum
        while hi - lo > 1e-8 {
            if fa < fb {
                (hi, b, fb) = (b, a, fa);
                a = hi - ratio * (hi - lo);
                fa = at(a);
            } else {
                (lo, a, fa) = (a, b, fb);
                b = lo + ratio * (hi - lo);
                fb = at(b);
            }
            for (s, v) in [(a, fa), (b, fb)] {
                if v < best.1 {
                    best = (s, v);
                }
            }
        }
        (best.0, sign * best.1)
    }
}

/// sin θ2, …, sin θn to 1e-7: a key that mirror images (θ ↦ −θ) tell apart and that the
/// wrap at ±π does not change.
fn sine_key<const N: usize>(q: &SVector<f64, N>) -> Vec<f64> {
    q.iter().skip(1).map(|v| (v.sin() / 1e-7).round()).collect()
}
