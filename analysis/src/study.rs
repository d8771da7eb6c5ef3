//! Section IV end to end for any arm: critical points of H on the self-motion manifold
//! of a target, tracking of a path (the circle of Eq. 18, or a line) from each with both
//! methods, invertible workspaces (position tasks), the two-stage choice and, for three
//! joints and a position task, the θ2–θ3 maps. The example `paper` and the
//! `nullspace analyze` command are this, printed.

use nalgebra::SVector;

use super::{
    AlgorithmicPoint, AlgorithmicSearch, AnalysisError, CriticalPoint, CurveOptions, CurveSearch,
    HeldPath, InvertibleWorkspace, Manifold, ManifoldMesh, MapOptions, Method, MethodKind, Outcome,
    SearchRecord, SelfMotion, SfsEstimate, Slice, StudyOptions, TorusMap, TrackOptions, Tracking,
    algorithmic_singular_points, invertible_workspace, map_slice, self_motion, sfs_fraction, track,
};
use crate::limit::Deadline;
use nullspace_runtime::{EvalError, JointKind, PlanarArm};

/// The most Halton seeds, per [`StudyOptions::samples`], that the search for algorithmic
/// points may use before two successive rounds come up empty: 8 × 512 = 4096 seeds take
/// seconds on a 6- or 7-joint arm, whose hundreds of points need more (the record then
/// says the rule was not met).
const ALGORITHMIC_SEED_LIMIT: usize = 8;

/// Quasi-Monte Carlo points of the SFS fraction per [`StudyOptions::samples`]: 8 × 512 =
/// 4096 points put the fraction's error near 1/√4096 ≈ 1.6 %, below what the tables print
/// a difference for, in about the time the map of the same arm takes.
const SFS_POINTS_PER_SAMPLE: usize = 8;

/// A position target within this fraction of the reach (or absolutely, for an arm shorter
/// than 1) of the base is the base: far below any target a user types, far above the
/// rounding of one that was meant as the origin.
const BASE_TOLERANCE: f64 = 1e-12;

/// One tracking run: from which start, with which method, and how it went.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MethodKind, Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// assert_eq!(study.runs.len(), 2 * study.points.len());
/// assert_eq!(study.runs[0].method.kind(), MethodKind::ExtendedJacobian);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct StudyRun<const N: usize> {
    /// Index into [`Study::points`].
    pub start: usize,
    /// The method, with its gains.
    pub method: Method,
    /// The run.
    pub tracking: Tracking<N>,
}

/// How far [`Study::run_observed`] has got, for progress reports.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Stage, Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let opts = StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) };
/// let mut tracked = Vec::new();
/// Study::run_observed(&DhArm::paper(), &opts, &mut |s| if let Stage::Tracking { done, total } = s { tracked.push((done, total)) }).unwrap();
/// // one report per start, then the last: 0/12, 1/12, …, 12/12
/// assert_eq!(tracked, (0..=12).map(|k| (k, 12)).collect::<Vec<_>>());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Tracing the self-motion manifold and finding its critical points.
    Manifold,
    /// `done` of `total` starts tracked (both methods, and the invertible workspace).
    Tracking {
        /// Starts finished.
        done: usize,
        /// Starts in all.
        total: usize,
    },
    /// Computing the θ2–θ3 maps on a `grid`×`grid` torus.
    Map {
        /// Side of the grid.
        grid: usize,
    },
    /// Sampling the θ1-quotient torus (SFS fraction, algorithmic singular points).
    Quotient {
        /// Halton points for the SFS fraction.
        samples: usize,
    },
}

/// Everything Section IV computes for one arm.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let table = study.to_string(); // the tables of Section IV
/// assert!(table.contains("global max") && table.contains("SFS fraction"));
/// ```
#[derive(Clone, Debug)]
pub struct Study<const N: usize> {
    /// The options it ran with.
    pub options: StudyOptions,
    /// The arm's (n, m, r).
    pub dims: (usize, usize, usize),
    /// The kind of every joint.
    pub joint_kinds: [JointKind; N],
    /// Each joint's limits, where it has some ([`PlanarArm::joint_limits`]).
    pub joint_limits: [Option<(f64, f64)>; N],
    /// Components of the self-motion manifold of the target, traced (r = 1; empty for
    /// r > 1, whose manifolds are sampled).
    pub manifolds: Vec<Manifold<N>>,
    /// The manifold meshed in (θ2, θ3, θ4) (r = 2, see [`manifold_mesh`](super::manifold_mesh)).
    pub mesh: Option<ManifoldMesh<N>>,
    /// Critical points of H on the manifold, largest H first; after them any that a
    /// certificate found and the search missed ([`Study::certify`]).
    pub points: Vec<CriticalPoint<N>>,
    /// The manifold's Betti numbers, or why none apply ([`manifold_betti`](super::manifold_betti)).
    pub betti: Result<Vec<usize>, super::NoBetti>,
    /// Rounds of seeds the critical points took ([`self_motion`]).
    pub seeding_rounds: usize,
    /// The invertible workspace of each critical point, by index: for the tracked starts
    /// of position tasks with a revolute base (`None` for the others; empty otherwise).
    pub workspaces: Vec<Option<InvertibleWorkspace>>,
    /// Two runs per tracked start ([`StudyOptions::starts`]).
    pub runs: Vec<StudyRun<N>>,
    /// The θ2–θ3 maps: of the whole θ1-quotient for three revolute joints and a position
    /// task, of a slice through the global maximum ([`StudyOptions::slice`]) for n > 3
    /// with a revolute base and revolute slice joints; `None` otherwise.
    pub map: Option<TorusMap<N>>,
    /// The SFS fraction of the whole θ1-quotient by quasi-Monte Carlo, for arms with a
    /// revolute base whose map (if any) is a slice.
    pub sfs: Option<SfsEstimate>,
    /// The algorithmic singular points (MCL ∩ {det ZᵀBZ = 0}), Newton-refined: on the map
    /// for 3R arms, on the whole quotient for other position arms with a revolute base;
    /// for pose arms, samples 0.05 rad apart of the algorithmic curves;
    /// after them any that a certificate found and the search missed.
    pub algorithmic: Vec<AlgorithmicPoint>,
    /// How the algorithmic points (the curves, for a pose task) were found: rounds and
    /// seeds, and how many tracking found.
    pub algorithmic_search: SearchRecord,
    /// For a pose task, the algorithmic singular curves, each traced whole
    /// ([`CurveSearch`]); their samples are [`Study::algorithmic`]. Empty for a position task.
    pub algorithmic_curves: Vec<super::AlgorithmicCurve>,
    /// The proof of the critical points, if asked for ([`Study::certify`]).
    pub certificate: Option<super::StudyCertificate>,
    /// What [`StudyOptions::time_limit`] left undone; `None` for a whole study.
    pub partial: Option<super::Partial>,
}

impl<const N: usize> Study<N> {
    /// Runs the study.
    ///
    /// # Errors
    /// [`AnalysisError`] when the target is unreachable, the manifold is not regular
    /// or an option is out of range.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{Study, StudyOptions};
    /// use nullspace_analysis::TrackOptions;
    /// // Coarser than the paper's settings, to keep the example quick.
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let opts = StudyOptions { map_grid: 32, track, ..StudyOptions::paper(7.5) };
    /// let study = Study::run(&DhArm::paper(), &opts).unwrap();
    /// assert_eq!(study.points.len(), 12);
    /// assert!(study.two_stage_start().is_some());
    /// ```
    pub fn run<const M: usize, const R: usize, A: PlanarArm<N, M, R> + Sync>(
        arm: &A,
        options: &StudyOptions,
    ) -> Result<Self, AnalysisError> {
        Self::run_observed(arm, options, &mut |_| {})
    }

    /// [`Study::run`], calling `observe` as each stage starts.
    ///
    /// # Errors
    /// As [`Study::run`].
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{Stage, Study, StudyOptions};
    /// let mut stages = Vec::new();
    /// use nullspace_analysis::TrackOptions;
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let opts = StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) };
    /// Study::run_observed(&DhArm::paper(), &opts, &mut |s| stages.push(s)).unwrap();
    /// assert_eq!(stages.first(), Some(&Stage::Manifold));
    /// assert_eq!(stages.last(), Some(&Stage::Map { grid: 16 }));
    /// ```
    pub fn run_observed<const M: usize, const R: usize, A: PlanarArm<N, M, R> + Sync>(
        arm: &A,
        options: &StudyOptions,
        observe: &mut dyn FnMut(Stage),
    ) -> Result<Self, AnalysisError> {
        // the study records the starts it tracked from, not the rule that chose them
        let options = &StudyOptions {
            starts: options.starts.resolve(R),
            ..*options
        };
        // each stage starts with a look at the flag the caller may raise (Ctrl-C)
        let mut observe = |stage: Stage| {
            observe(stage);
            crate::interrupt::check()
        };
        observe(Stage::Manifold)?;
        let kinds = arm.joint_kinds();
        let revolute_base = kinds[0] == JointKind::Revolute;
        let target: Vec<f64> = options
            .target
            .iter()
            .copied()
            .chain([options.phi])
            .take(M)
            .collect();
        let x0 = SVector::<f64, M>::from_column_slice(&target);
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite { what: "target" });
        }
        let planar = x0.fixed_view::<2, 1>(0, 0).norm();
        if M == 2 && planar <= BASE_TOLERANCE * options.reach.max(1.0) && revolute_base {
            return Err(AnalysisError::DegenerateTarget {
                target,
                reason: "the base: its self-motion manifold is a rotation about joint 1 with the other joints fixed, along which H is constant, so no critical point is isolated: give a target away from the base",
            });
        }
        let SelfMotion {
            manifolds,
            mesh,
            points,
            betti,
            rounds,
        } = self_motion(arm, &x0, options).map_err(|e| match e {
            // the manifold is not smooth there: a target on (or within the tolerance of)
            // the image of a singular configuration, |x| = |a1 ± a2 ± …| for revolute arms
            AnalysisError::Eval(EvalError::KinematicSingularity { .. }) => {
                AnalysisError::DegenerateTarget {
                    target: target.clone(),
                    reason: "its self-motion manifold meets a kinematic singularity (H/‖J‖^m below the tolerance), where it is not a smooth manifold: move the target off the image of the singular configurations (for a revolute arm, the circles |x| = |a1 ± a2 ± …|)",
                }
            }
            e => e,
        })?;
        // the critical points are the record's core: the limit applies from here on
        let mut deadline = Deadline::new(options.time_limit);
        let all_revolute = kinds.iter().all(|&k| k == JointKind::Revolute);
        let mut workspaces = Vec::new();
        let mut runs = Vec::new();
        let total = points.iter().filter(|c| options.tracks(c)).count();
        let mut untracked = Vec::new();
        for (i, c) in points.iter().enumerate() {
            if M == 2 && revolute_base {
                workspaces.push(None);
            }
            if !options.tracks(c) {
                continue;
            }
            if deadline.passed() {
                untracked.push(format!("#{i}"));
                continue;
            }
            observe(Stage::Tracking {
                done: runs.len() / 2,
                total,
            })?;
            // a run under way when the limit is reached stops there (Outcome::TimeLimit)
            let track_options = TrackOptions {
                time_limit: options
                    .track
                    .time_limit
                    .into_iter()
                    .chain(deadline.remaining())
                    .min(),
                ..options.track
            };
            let (workspace, from) = runs_from(arm, options, i, &c.theta, &track_options)?;
            if M == 2 && revolute_base {
                workspaces[i] = workspace;
            }
            runs.extend(from);
        }
        let stopped = runs
            .iter()
            .filter(|r| r.tracking.outcome == Outcome::TimeLimit)
            .count();
        if stopped > 0 && deadline.passed() {
            deadline.skip(format!(
                "the rest of {stopped} tracking run{} the limit stopped (outcome time_limit)",
                if stopped == 1 { "" } else { "s" }
            ));
        }
        if !untracked.is_empty() {
            deadline.skip(format!(
                "tracking from {} of the {total} starts: {}",
                untracked.len(),
                untracked.join(", ")
            ));
        }
        observe(Stage::Tracking { done: total, total })?;
        let whole = N == 3 && M == 2 && all_revolute;
        let map_options = MapOptions {
            grid: options.map_grid,
            kinematic: options.map_kinematic,
        };
        // the algorithmic curves of a pose task (none for a position task)
        let mut curves = CurveSearch::<N>::default();
        let (map, algorithmic) = if whole {
            observe(Stage::Map {
                grid: options.map_grid,
            })?;
            let found = deadline.stage(
                "the θ2–θ3 map and its algorithmic singular points",
                || {
                    let map = TorusMap::compute(arm, Slice::theta23()?, &map_options)?;
                    let points = algorithmic_singular_points(arm, &map)
                        .into_iter()
                        .map(|(a, b)| AlgorithmicPoint {
                            theta: vec![a, b],
                            radius: arm.position(&map.slice.at(a, b)).norm(),
                            heading: None,
                        })
                        .collect();
                    Ok((map, points))
                },
            )?;
            match found {
                Some((map, points)) => (
                    Some(map),
                    AlgorithmicSearch {
                        points,
                        record: SearchRecord::default(),
                    },
                ),
                None => (None, AlgorithmicSearch::default()),
            }
        } else if revolute_base {
            observe(Stage::Quotient {
                samples: SFS_POINTS_PER_SAMPLE * options.samples,
            })?;
            let algorithmic = if M == 3 {
                // a curve takes many more seeds than a point: a quarter as many a round
                let found = deadline.stage("the algorithmic singular curves", || {
                    CurveSearch::until_no_new_curve(
                        arm,
                        (options.samples / 4).max(1),
                        options.prismatic_span(),
                        ALGORITHMIC_SEED_LIMIT * options.samples,
                        &CurveOptions::default(),
                    )
                })?;
                curves = found.unwrap_or_default();
                AlgorithmicSearch::default()
            } else {
                deadline
                    .stage("the algorithmic singular points", || {
                        AlgorithmicSearch::until_no_new_point(
                            arm,
                            options.samples,
                            options.prismatic_span(),
                            ALGORITHMIC_SEED_LIMIT * options.samples,
                        )
                    })?
                    .unwrap_or_default()
            };
            let slice = map_slice(&kinds, options.slice).map_err(AnalysisError::InvalidOption)?;
            let map = match slice {
                Some([a, b]) => {
                    observe(Stage::Map {
                        grid: options.map_grid,
                    })?;
                    let mut base = points
                        .iter()
                        .find(|c| c.global_max)
                        .map_or_else(SVector::zeros, |c| c.theta);
                    base[0] = 0.0;
                    deadline.stage("the θ2–θ3 slice map", || {
                        TorusMap::compute(arm, Slice { base, axes: (a, b) }, &map_options)
                    })?
                }
                None => None,
            };
            (map, algorithmic)
        } else {
            (None, AlgorithmicSearch::default())
        };
        // an extended-Jacobian run that stopped at an algorithmic singularity stopped next
        // to an algorithmic point: one the seeds missed joins them
        let mut algorithmic = algorithmic;
        if revolute_base {
            let stops = runs
                .iter()
                .map(|run| &run.tracking)
                .filter(|t| t.outcome == Outcome::AlgorithmicSingularity);
            if M == 3 {
                // a curve is traced whole, which can take long: under the deadline
                deadline.stage("the algorithmic curves where runs stopped", || {
                    for t in stops {
                        curves.add_from(arm, &t.theta_end)?;
                    }
                    Ok(())
                })?;
            } else {
                for t in stops {
                    algorithmic.add_from(arm, &t.theta_end);
                }
            }
        }
        if M == 3 {
            algorithmic = curves.samples();
        }
        let sfs = if !whole && revolute_base {
            deadline.stage("the SFS fraction", || {
                sfs_fraction(
                    arm,
                    SFS_POINTS_PER_SAMPLE * options.samples,
                    options.map_kinematic,
                    options.prismatic_span(),
                )
            })?
        } else {
            None
        };
        Ok(Self {
            options: *options,
            dims: (N, M, R),
            joint_kinds: kinds,
            joint_limits: arm.joint_limits(),
            manifolds,
            mesh,
            points,
            betti,
            seeding_rounds: rounds,
            workspaces,
            runs,
            map,
            sfs,
            algorithmic: algorithmic.points,
            algorithmic_search: algorithmic.record,
            algorithmic_curves: curves.curves,
            certificate: None,
            partial: deadline.partial(),
        })
    }

    /// The two-stage method's start: the global maximum of H on the manifold.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// assert_eq!(study.two_stage_start(), Some(0)); // points come largest H first
    /// ```
    pub fn two_stage_start(&self) -> Option<usize> {
        self.points.iter().position(|c| c.global_max)
    }

    /// The run from `start` with `method`.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{MethodKind, Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let run = study.run_of(0, MethodKind::GradientProjection).unwrap();
    /// assert_eq!((run.start, run.method.kind()), (0, MethodKind::GradientProjection));
    /// ```
    pub fn run_of(&self, start: usize, method: MethodKind) -> Option<&StudyRun<N>> {
        self.runs
            .iter()
            .find(|r| r.start == start && r.method.kind() == method)
    }
}

/// The invertible workspace from start `i` at `theta` (position tasks with a revolute
/// base; `None` otherwise) and the two runs from it, one per method: what the study
/// records for each start it tracks, and for a start a certificate adds.
pub(crate) fn runs_from<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    options: &StudyOptions,
    i: usize,
    theta: &SVector<f64, N>,
    track_options: &TrackOptions,
) -> Result<(Option<InvertibleWorkspace>, Vec<StudyRun<N>>), AnalysisError>
where
    A: PlanarArm<N, M, R>,
{
    let path = HeldPath {
        path: options.path,
        phi: options.phi,
    };
    let workspace = if M == 2 && arm.joint_kinds()[0] == JointKind::Revolute {
        Some(invertible_workspace(
            arm,
            theta,
            options.reach,
            track_options,
        )?)
    } else {
        None
    };
    let mut runs = Vec::new();
    for method in options.methods() {
        let tracking = track(arm, &path, &method, theta, track_options)?;
        runs.push(StudyRun {
            start: i,
            method,
            tracking,
        });
    }
    Ok((workspace, runs))
}
