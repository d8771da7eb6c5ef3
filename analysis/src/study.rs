//! Section IV end to end for any arm: critical points of H on the self-motion manifold
//! of a target, tracking of a path (the circle of Eq. 18, or a line) from each with both
//! methods, invertible workspaces (position tasks), the two-stage choice and, for three
//! joints and a position task, the θ2–θ3 maps. The example `paper` and the
//! `nullspace analyze` command are this, printed.

use nalgebra::SVector;

use super::{
    AlgorithmicPoint, AlgorithmicSearch, AnalysisError, Circle, CriticalPoint, InvertibleWorkspace,
    Manifold, ManifoldMesh, MapOptions, Method, MethodKind, Outcome, SearchRecord, SelfMotion,
    SfsEstimate, Slice, Torus, TorusMap, TrackOptions, Tracking, Trajectory,
    algorithmic_singular_points, invertible_workspace, self_motion, sfs_fraction, track,
};
use nullspace_runtime::{JointKind, PlanarArm, Tolerances};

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

/// The least half-range over which prismatic joints are sampled (see
/// [`StudyOptions::prismatic_span`]).
const MIN_PRISMATIC_SPAN: f64 = 1.0;

/// The path a study tracks in the plane. A pose task holds the orientation
/// [`StudyOptions::phi`] along it.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyPath};
/// let line = StudyPath::Line { from: [2.0, 0.0], to: [3.0, 1.0] };
/// assert_eq!((line.point(0.5), line.is_closed()), ([2.5, 0.5], false));
/// assert!(StudyPath::Circle(Circle { r: 1.0, c: 3.0 }).is_closed());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum StudyPath {
    /// The circle of Eq. 18, t ∈ [0, 1].
    Circle(Circle),
    /// A straight line from `from` to `to`, t ∈ [0, 1].
    Line {
        /// Start (x, y).
        from: [f64; 2],
        /// End (x, y).
        to: [f64; 2],
    },
}

impl StudyPath {
    /// The point at t ∈ [0, 1].
    pub fn point(&self, t: f64) -> [f64; 2] {
        match self {
            StudyPath::Circle(c) => {
                let p = c.position(t);
                [p[0], p[1]]
            }
            StudyPath::Line { from, to } => [
                from[0] + (to[0] - from[0]) * t,
                from[1] + (to[1] - from[1]) * t,
            ],
        }
    }

    /// Whether it ends where it starts (a cyclic task, whose joint path may close).
    pub fn is_closed(&self) -> bool {
        matches!(self, StudyPath::Circle(_))
    }

    /// The largest |x| on it, for figures.
    pub fn farthest(&self) -> f64 {
        match self {
            StudyPath::Circle(c) => c.c.abs() + c.r.abs(),
            StudyPath::Line { from, to } => from[0].hypot(from[1]).max(to[0].hypot(to[1])),
        }
    }
}

/// A [`StudyPath`] as a task of M coordinates: (x, y), or (x, y, φ) with φ held.
/// A [`StudyPath`] as a trajectory of any task: the path in the plane and, for a pose
/// task (M = 3), the orientation held at `phi`; one unit of time end to end.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, HeldPath, StudyPath, Trajectory};
/// let p = HeldPath { path: StudyPath::Circle(Circle { r: 1.0, c: 3.0 }), phi: 0.4 };
/// let x: nullspace_runtime::SVector<f64, 3> = p.position(0.5);
/// assert!((x[0] - 4.0).abs() < 1e-12 && x[2] == 0.4);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldPath {
    /// The path.
    pub path: StudyPath,
    /// The orientation held along it (pose tasks).
    pub phi: f64,
}

impl<const M: usize> Trajectory<M> for HeldPath {
    fn position(&self, t: f64) -> SVector<f64, M> {
        let p = self.path.point(t);
        SVector::from_fn(|i, _| [p[0], p[1], self.phi][i])
    }
    fn velocity(&self, t: f64) -> SVector<f64, M> {
        let v = match self.path {
            StudyPath::Circle(c) => {
                let v = Trajectory::<2>::velocity(&c, t);
                [v[0], v[1]]
            }
            StudyPath::Line { from, to } => [to[0] - from[0], to[1] - from[1]],
        };
        SVector::from_fn(|i, _| [v[0], v[1], 0.0][i])
    }
    fn duration(&self) -> f64 {
        1.0
    }
}

/// Which critical points a study tracks the path from.
///
/// # Example
/// ```
/// use nullspace_analysis::{Starts, StudyOptions};
/// assert_eq!(StudyOptions::paper(7.5).starts, Starts::All);
/// assert_eq!(Starts::Maxima.to_string(), "maxima");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum Starts {
    /// Every critical point, as Section IV does.
    #[default]
    All,
    /// The maxima only: the starts the two-stage method picks from. For r ≥ 3 a manifold
    /// has many more saddles than maxima, and tracking from each dominates the time.
    Maxima,
}

impl core::fmt::Display for Starts {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            Starts::All => "all",
            Starts::Maxima => "maxima",
        })
    }
}

/// What to study, and how finely.
///
/// # Example
/// ```
/// use nullspace_analysis::{Circle, StudyOptions, StudyPath};
/// // Another cyclic task than the paper's; its start is the stage-1 target.
/// let path = StudyPath::Circle(Circle { r: 0.5, c: 3.5 });
/// let o = StudyOptions { target: [3.0, 0.0], path, ..StudyOptions::paper(7.5) };
/// assert_eq!(o.path.point(0.0), o.target);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudyOptions {
    /// The target (x, y) whose self-motion manifold holds the starts (the paper: (2, 0)).
    pub target: [f64; 2],
    /// For pose tasks, the orientation φ of the target and along the path \[rad\].
    pub phi: f64,
    /// The task tracked from each start (the paper: the circle r = 1, c = 3).
    pub path: StudyPath,
    /// The reach, the largest |x| swept by the invertible workspace (Σ|a_i| for revolute arms).
    pub reach: f64,
    /// Grid of the |f(0, θ2, θ3)| contours that seed the manifold's components (3R position arms).
    pub seed_grid: usize,
    /// Configurations projected onto the manifold to seed it for every other arm.
    pub samples: usize,
    /// Cells per axis of the mesh of an r = 2 manifold in (θ2, θ3, θ4), whose χ checks
    /// the critical points (checked against a mesh 1.5 times finer).
    pub mesh_grid: usize,
    /// Side of the θ2–θ3 map grid.
    pub map_grid: usize,
    /// The two joints (0-based, revolute) of the map for n > 3: a slice through the
    /// global maximum with the other joints held there (θ1 = 0); `None` takes the first
    /// two revolute joints after the base. n = 3 maps (1, 2), the whole θ1-quotient.
    pub slice: Option<[usize; 2]>,
    /// H/‖J‖^m below which a map cell counts as singular ([`MapOptions::kinematic`]).
    pub map_kinematic: f64,
    /// Relative tolerance under which ZᵀBZ counts as zero when classifying.
    pub classification_rel_tol: f64,
    /// K of the extended Jacobian method.
    pub extended_jacobian_gain: f64,
    /// (K, k) of gradient projection.
    pub gradient_projection: (f64, f64),
    /// Error control, thresholds and basis of every tracking run.
    pub track: TrackOptions,
    /// Which critical points to track from.
    pub starts: Starts,
    /// Where g and ZᵀBZ count as undefined while finding critical points (the safe layer's).
    pub tolerances: Tolerances,
}

impl StudyOptions {
    /// The paper's settings for an arm of the given reach.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::StudyOptions;
    /// let o = StudyOptions::paper(7.5);
    /// // Eq. 18 starts at the target (2, 0) and passes (4, 0) halfway.
    /// assert_eq!(o.path.point(0.0), o.target);
    /// assert!((o.path.point(0.5)[0] - 4.0).abs() < 1e-12 && o.path.point(0.5)[1].abs() < 1e-12);
    /// ```
    pub fn paper(reach: f64) -> Self {
        Self {
            target: [2.0, 0.0],
            phi: 0.0,
            path: StudyPath::Circle(Circle { r: 1.0, c: 3.0 }),
            reach,
            seed_grid: 96,
            samples: 512,
            mesh_grid: 48,
            map_grid: 256,
            slice: None,
            map_kinematic: MapOptions::default().kinematic,
            classification_rel_tol: 1e-9,
            extended_jacobian_gain: 10.0,
            gradient_projection: (10.0, 1.0),
            track: TrackOptions::default(),
            starts: Starts::All,
            tolerances: Tolerances::default(),
        }
    }

    /// The two methods with these options' gains, extended Jacobian first.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::{Method, StudyOptions};
    /// let o = StudyOptions { extended_jacobian_gain: 4.0, ..StudyOptions::paper(7.5) };
    /// assert_eq!(o.methods()[0], Method::ExtendedJacobian { gain: 4.0 });
    /// ```
    pub fn methods(&self) -> [Method; 2] {
        let (gain, k) = self.gradient_projection;
        [
            Method::ExtendedJacobian {
                gain: self.extended_jacobian_gain,
            },
            Method::GradientProjection { gain, k },
        ]
    }

    /// Half the range, [−span, span], over which seeds and samples put a prismatic joint:
    /// the reach, since no extension beyond it reaches a target; at least 1, so that an arm
    /// of short links is still sampled over extensions that move its tip.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::StudyOptions;
    /// assert_eq!(StudyOptions::paper(7.5).prismatic_span(), 7.5);
    /// assert_eq!(StudyOptions::paper(0.2).prismatic_span(), 1.0);
    /// ```
    pub fn prismatic_span(&self) -> f64 {
        self.reach.max(MIN_PRISMATIC_SPAN)
    }
}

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
    /// for pose arms, samples of the algorithmic curves ([`super::algorithmic_points`]);
    /// after them any that a certificate found and the search missed.
    pub algorithmic: Vec<AlgorithmicPoint>,
    /// How the algorithmic points were found: rounds and seeds, and how many tracking found.
    pub algorithmic_search: SearchRecord,
    /// The proof of the critical points, if asked for ([`Study::certify`]).
    pub certificate: Option<super::StudyCertificate>,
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
        observe(Stage::Manifold);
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
                reason: "the base: its self-motion manifold is a rotation about joint 1 with the other joints fixed, along which H is constant, so no critical point is isolated",
            });
        }
        let SelfMotion {
            manifolds,
            mesh,
            points,
            betti,
            rounds,
        } = self_motion(arm, &x0, options)?;
        let all_revolute = kinds.iter().all(|&k| k == JointKind::Revolute);
        let path = HeldPath {
            path: options.path,
            phi: options.phi,
        };
        let mut workspaces = Vec::new();
        let mut runs = Vec::new();
        let tracked = |c: &CriticalPoint<N>| {
            options.starts == Starts::All || c.kind == nullspace_runtime::Extremum::Maximum
        };
        let total = points.iter().filter(|c| tracked(c)).count();
        for (i, c) in points.iter().enumerate() {
            if M == 2 && revolute_base {
                workspaces.push(None);
            }
            if !tracked(c) {
                continue;
            }
            observe(Stage::Tracking {
                done: runs.len() / 2,
                total,
            });
            if M == 2 && revolute_base {
                workspaces[i] = Some(invertible_workspace(
                    arm,
                    &c.theta,
                    options.reach,
                    &options.track,
                )?);
            }
            for method in options.methods() {
                let tracking = track(arm, &path, &method, &c.theta, &options.track)?;
                runs.push(StudyRun {
                    start: i,
                    method,
                    tracking,
                });
            }
        }
        observe(Stage::Tracking { done: total, total });
        let whole = N == 3 && M == 2 && all_revolute;
        let map_options = MapOptions {
            grid: options.map_grid,
            kinematic: options.map_kinematic,
        };
        let (map, algorithmic) = if whole {
            observe(Stage::Map {
                grid: options.map_grid,
            });
            let map = TorusMap::compute(arm, Slice::theta23()?, &map_options)?;
            let points = algorithmic_singular_points(arm, &map)
                .into_iter()
                .map(|(a, b)| AlgorithmicPoint {
                    theta: vec![a, b],
                    radius: arm.position(&map.slice.at(a, b)).norm(),
                    heading: None,
                })
                .collect();
            let from_map = AlgorithmicSearch {
                points,
                record: SearchRecord::default(),
            };
            (Some(map), from_map)
        } else if revolute_base {
            observe(Stage::Quotient {
                samples: SFS_POINTS_PER_SAMPLE * options.samples,
            });
            let algorithmic = AlgorithmicSearch::until_no_new_point(
                arm,
                options.samples,
                options.prismatic_span(),
                ALGORITHMIC_SEED_LIMIT * options.samples,
            )?;
            let revolute = |k: usize| k > 0 && k < N && kinds[k] == JointKind::Revolute;
            let mut free = (1..N).filter(|&k| revolute(k));
            let [a, b] = options
                .slice
                .unwrap_or([free.next().unwrap_or(0), free.next().unwrap_or(0)]);
            let slice_ok = N > 3 && revolute(a) && revolute(b) && a != b;
            if N > 3 && options.slice.is_some() && !slice_ok {
                return Err(AnalysisError::InvalidOption(format!(
                    "the map's slice needs two distinct revolute joints among 2..={N}, not {} and {}",
                    a + 1,
                    b + 1
                )));
            }
            let map = if slice_ok {
                observe(Stage::Map {
                    grid: options.map_grid,
                });
                let mut base = points
                    .iter()
                    .find(|c| c.global_max)
                    .map_or_else(SVector::zeros, |c| c.theta);
                base[0] = 0.0;
                Some(TorusMap::compute(
                    arm,
                    Slice { base, axes: (a, b) },
                    &map_options,
                )?)
            } else {
                None
            };
            (map, algorithmic)
        } else {
            (None, AlgorithmicSearch::default())
        };
        // an extended-Jacobian run that stopped at an algorithmic singularity stopped next
        // to an algorithmic point: one the seeds missed joins them
        let mut algorithmic = algorithmic;
        if revolute_base {
            for run in &runs {
                let t = &run.tracking;
                if t.outcome == Outcome::AlgorithmicSingularity {
                    algorithmic.add_from(arm, &t.theta_end);
                }
            }
        }
        let sfs = if !whole && revolute_base {
            Some(sfs_fraction(
                arm,
                SFS_POINTS_PER_SAMPLE * options.samples,
                options.map_kinematic,
                options.prismatic_span(),
            )?)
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
            certificate: None,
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

/// θ with its revolute coordinates wrapped to (−π, π] (prismatic ones as they are).
///
/// # Example
/// ```
/// use nullspace_runtime::JointKind::{Prismatic, Revolute};
/// use nullspace_analysis::wrapped;
/// let w = wrapped(&[7.0, -4.0, 0.5].into(), &[Revolute, Prismatic, Revolute]);
/// assert_eq!((w[1], w[2]), (-4.0, 0.5));
/// assert!((w[0] - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
/// ```
pub fn wrapped<const N: usize>(q: &SVector<f64, N>, kinds: &[JointKind; N]) -> Vec<f64> {
    Torus::new(kinds).wrap(q).iter().copied().collect()
}
