//! The algorithmic singular curves of a pose task. There g = 0 and det ZᵀBZ = 0 are
//! r + 1 equations in the r + 2 coordinates of the θ1-quotient, so the set is a union of
//! curves. Each is traced by pseudo-arclength continuation and reported whole (closed or
//! open, its length, its range of |x|), so that neither the count nor the lengths hang on
//! the seeds, the step or the last bits, as the greedy net of samples before them did.

mod trace;
mod walk;

use nalgebra::SVector;

use super::quotient::{self, AlgorithmicPoint, AlgorithmicSearch, SearchRecord};
use super::{AnalysisError, Torus};
use nullspace_runtime::PlanarArm;
use trace::Trace;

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
    /// two curves meet (the equations' Jacobian loses rank), or where the criterion's
    /// derivatives change faster than the central differences of det ZᵀBZ follow.
    Stalled,
    /// It comes back onto a stretch it has passed already, not through its start: where
    /// two branches meet, or run closer than the steps can tell apart.
    Rejoined,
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
            Self::Stalled => {
                "a point where the corrector fails (curves meeting, or steep derivatives)"
            }
            Self::Rejoined => "a stretch of itself passed before (branches meeting)",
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

impl<const N: usize> CurveSearch<N> {
    /// Rounds of `first`, `first`, 2·`first`, … Halton seeds over the θ1-quotient
    /// (prismatic coordinates over ±`span`), each moved onto the set by minimum-norm Newton
    /// steps; a seed that lands on no curve traced yet starts a new one. It stops when two
    /// successive rounds add no curve, or at `max_seeds`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for a position task, without a revolute base, or
    /// for steps not 0 < `min_step` ≤ `step`; [`AnalysisError::Interrupted`] on Ctrl-C or
    /// past the study's deadline.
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

    /// The curves' samples, in the curves' order, with how they were found: what
    /// [`Study::algorithmic`](crate::Study::algorithmic) and `algorithmic_search` hold.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, Task};
    /// use nullspace_analysis::{CurveOptions, CurveSearch};
    /// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
    /// let s = CurveSearch::until_no_new_curve(&arm, 100, 1.0, 1600, &CurveOptions::default()).unwrap();
    /// let points = s.samples();
    /// assert_eq!(points.points.len(), s.curves.iter().map(|c| c.samples.len()).sum::<usize>());
    /// assert_eq!(points.record, s.record);
    /// ```
    pub fn samples(&self) -> AlgorithmicSearch {
        AlgorithmicSearch {
            points: self.curves.iter().flat_map(|c| c.samples.clone()).collect(),
            record: self.record,
        }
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
        let options = self.options.unwrap_or_default();
        let mut landed = landed.into_iter().flatten();
        // as many traces at once as there are threads, then kept in the seeds' order: the
        // curves a sequential loop would trace (a point on a curve kept before it in its
        // batch is dropped), at the cost of a curve traced twice in a batch
        loop {
            let batch: Vec<SVector<f64, N>> = landed
                .by_ref()
                .filter(|q| !self.on_traced(arm, q))
                .take(nullspace_runtime::parallel::threads())
                .collect();
            if batch.is_empty() {
                break;
            }
            let traces =
                crate::interrupt::map(batch.len(), |i| Trace::through(arm, &batch[i], &options))?;
            for (q, trace) in batch.iter().zip(traces) {
                if let Some(trace) = trace?
                    && !self.on_traced(arm, q)
                {
                    self.insert(arm, trace);
                }
            }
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
    /// assert!(!s.add_from(&arm, &q).unwrap()); // on a curve traced already
    /// ```
    ///
    /// # Errors
    /// [`AnalysisError::Interrupted`] on Ctrl-C or past the study's deadline.
    pub fn add_from<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> Result<bool, AnalysisError> {
        let mut q = *q;
        q[0] = 0.0;
        let added = match quotient::refine(arm, q) {
            Some(q) => self.add(arm, &q)?,
            None => false,
        };
        self.record.found_by_tracking += usize::from(added);
        Ok(added)
    }

    /// Traces the curve through q, a point of the set, unless q lies on one traced already.
    fn add<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> Result<bool, AnalysisError> {
        if self.on_traced(arm, q) {
            return Ok(false);
        }
        let Some(trace) = Trace::through(arm, q, &self.options.unwrap_or_default())? else {
            return Ok(false);
        };
        self.insert(arm, trace);
        Ok(true)
    }

    /// Whether q lies on a curve traced already.
    fn on_traced<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> bool {
        let torus = Torus::of_arm(arm);
        // a projected seed lies on its curve, and a chord of a step h turning at most
        // MAX_TURN·h strays less than MAX_TURN·h²/8 ≤ 0.025 h from it (h ≤ 0.1)
        let near = 0.1 * self.options.unwrap_or_default().step;
        self.traces.iter().any(|t| t.distance(&torus, q) < near)
    }

    /// Reports the trace and keeps it, the curves in their order.
    fn insert<const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        trace: Trace<N>,
    ) {
        let curve = trace.curve(arm);
        let at = self.curves.partition_point(|c| order(c, &curve).is_lt());
        self.curves.insert(at, curve);
        self.traces.push(trace);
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
