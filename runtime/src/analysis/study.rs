//! Section IV end to end for a 3-joint position arm: critical points of H on the
//! self-motion manifold of a target, tracking of a circle (Eq. 18) from each with
//! both methods, invertible workspaces, the two-stage choice and the θ2–θ3 maps.
//! The example `paper` and the `nullspace analyze` command are this, printed.

use nalgebra::SVector;

use super::{
    AnalysisError, Circle, CriticalPoint, InvertibleWorkspace, Manifold, MapOptions, Method,
    MethodKind, Slice, TorusMap, TraceOptions, TrackOptions, Tracking, algorithmic_singular_points,
    components, critical_points, invertible_workspace, torus_seeds, track, wrap,
};
use crate::{PlanarArm, Tolerances};

/// What to study, and how finely.
///
/// # Example
/// ```
/// use nullspace_runtime::SVector;
/// use nullspace_runtime::analysis::{Circle, StudyOptions, Trajectory};
/// // Another cyclic task than the paper's; its start is the stage-1 target.
/// let circle = Circle { r: 0.5, c: 3.5 };
/// let o = StudyOptions { target: [3.0, 0.0], circle, ..StudyOptions::paper(7.5) };
/// assert!((o.circle.position(0.0) - SVector::from(o.target)).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudyOptions {
    /// The target whose self-motion manifold holds the starts (the paper: (2, 0)).
    pub target: [f64; 2],
    /// The cyclic task (the paper: r = 1, c = 3).
    pub circle: Circle,
    /// The reach, the largest |x| swept by the invertible workspace (Σ|a_i| for revolute arms).
    pub reach: f64,
    /// Grid of the |f(0, θ2, θ3)| contours that seed the manifold's components.
    pub seed_grid: usize,
    /// Side of the θ2–θ3 map grid.
    pub map_grid: usize,
    /// H/‖J‖^m below which a map cell counts as singular ([`MapOptions::kinematic`]).
    pub map_kinematic: f64,
    /// Relative tolerance under which ZᵀBZ counts as zero when classifying.
    pub classification_rel_tol: f64,
    /// K of the extended Jacobian method.
    pub extended_jacobian_gain: f64,
    /// (K, k) of gradient projection.
    pub gradient_projection: (f64, f64),
    /// Error control and thresholds of every tracking run.
    pub track: TrackOptions,
    /// Where g and ZᵀBZ count as undefined while finding critical points (the safe layer's).
    pub tolerances: Tolerances,
}

impl StudyOptions {
    /// The paper's settings for an arm of the given reach.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::SVector;
    /// use nullspace_runtime::analysis::{StudyOptions, Trajectory};
    /// let o = StudyOptions::paper(7.5);
    /// // Eq. 18 starts at the target (2, 0) and passes (4, 0) halfway.
    /// assert!((o.circle.position(0.0) - SVector::from(o.target)).norm() < 1e-12);
    /// assert!((o.circle.position(0.5) - SVector::from([4.0, 0.0])).norm() < 1e-12);
    /// ```
    pub fn paper(reach: f64) -> Self {
        Self {
            target: [2.0, 0.0],
            circle: Circle { r: 1.0, c: 3.0 },
            reach,
            seed_grid: 96,
            map_grid: 256,
            map_kinematic: MapOptions::default().kinematic,
            classification_rel_tol: 1e-9,
            extended_jacobian_gain: 10.0,
            gradient_projection: (10.0, 1.0),
            track: TrackOptions::default(),
            tolerances: Tolerances::default(),
        }
    }

    /// The two methods with these options' gains, extended Jacobian first.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::analysis::{Method, StudyOptions};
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
}

/// One tracking run: from which start, with which method, and how it went.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{MethodKind, Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// assert_eq!(study.runs.len(), 2 * study.points.len());
/// assert_eq!(study.runs[0].method.kind(), MethodKind::ExtendedJacobian);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct StudyRun {
    /// Index into [`Study::points`].
    pub start: usize,
    /// The method, with its gains.
    pub method: Method,
    /// The run.
    pub tracking: Tracking<3>,
}

/// How far [`Study::run_observed`] has got, for progress reports.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Stage, Study, StudyOptions, TrackOptions};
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
}

/// Everything Section IV computes for one arm.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let table = study.to_string(); // the tables of Section IV
/// assert!(table.contains("global max") && table.contains("SFS fraction"));
/// ```
#[derive(Clone, Debug)]
pub struct Study {
    /// The options it ran with.
    pub options: StudyOptions,
    /// Components of the self-motion manifold of the target.
    pub manifolds: Vec<Manifold<3>>,
    /// Critical points of H on them, largest H first.
    pub points: Vec<CriticalPoint<3>>,
    /// The invertible workspace of each start, by index.
    pub workspaces: Vec<InvertibleWorkspace>,
    /// Two runs per start.
    pub runs: Vec<StudyRun>,
    /// The θ2–θ3 maps.
    pub map: TorusMap<3>,
    /// MCL ∩ {ZᵀBZ = 0}, Newton-refined.
    pub algorithmic: Vec<(f64, f64)>,
}

impl Study {
    /// Runs the study.
    ///
    /// # Errors
    /// [`AnalysisError`] when the target is unreachable, the manifold is not regular
    /// or an option is out of range.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{Study, StudyOptions};
    /// use nullspace_runtime::analysis::TrackOptions;
    /// // Coarser than the paper's settings, to keep the example quick.
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let opts = StudyOptions { map_grid: 32, track, ..StudyOptions::paper(7.5) };
    /// let study = Study::run(&DhArm::paper(), &opts).unwrap();
    /// assert_eq!(study.points.len(), 12);
    /// assert!(study.two_stage_start().is_some());
    /// ```
    pub fn run<A: PlanarArm<3, 2, 1> + Sync>(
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
    /// use nullspace_runtime::analysis::{Stage, Study, StudyOptions};
    /// let mut stages = Vec::new();
    /// use nullspace_runtime::analysis::TrackOptions;
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let opts = StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) };
    /// Study::run_observed(&DhArm::paper(), &opts, &mut |s| stages.push(s)).unwrap();
    /// assert_eq!(stages.first(), Some(&Stage::Manifold));
    /// assert_eq!(stages.last(), Some(&Stage::Map { grid: 16 }));
    /// ```
    pub fn run_observed<A: PlanarArm<3, 2, 1> + Sync>(
        arm: &A,
        options: &StudyOptions,
        observe: &mut dyn FnMut(Stage),
    ) -> Result<Self, AnalysisError> {
        observe(Stage::Manifold);
        let x0 = SVector::from(options.target);
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite { what: "target" });
        }
        if x0.norm() <= 1e-12 * options.reach.max(1.0)
            && arm.joint_kinds()[0] == crate::JointKind::Revolute
        {
            return Err(AnalysisError::DegenerateTarget {
                target: options.target.to_vec(),
                reason: "the base: its self-motion manifold is a rotation about joint 1 with θ2, θ3 fixed, along which H is constant, so no critical point is isolated",
            });
        }
        let seeds = torus_seeds(arm, &x0, options.seed_grid);
        if seeds.is_empty() {
            return Err(AnalysisError::Unreachable {
                target: options.target.to_vec(),
                residual: None,
            });
        }
        let manifolds = components(arm, &seeds, &x0, &TraceOptions::default())?;
        let points = critical_points(
            arm,
            &x0,
            &manifolds,
            options.classification_rel_tol,
            &options.tolerances,
        )?;
        let mut workspaces = Vec::new();
        let mut runs = Vec::new();
        for (i, c) in points.iter().enumerate() {
            observe(Stage::Tracking {
                done: i,
                total: points.len(),
            });
            workspaces.push(invertible_workspace(
                arm,
                &c.theta,
                options.reach,
                &options.track,
            )?);
            for method in options.methods() {
                let tracking = track(arm, &options.circle, &method, &c.theta, &options.track)?;
                runs.push(StudyRun {
                    start: i,
                    method,
                    tracking,
                });
            }
        }
        observe(Stage::Tracking {
            done: points.len(),
            total: points.len(),
        });
        observe(Stage::Map {
            grid: options.map_grid,
        });
        let map_options = MapOptions {
            grid: options.map_grid,
            kinematic: options.map_kinematic,
        };
        let map = TorusMap::compute(arm, Slice::theta23()?, &map_options)?;
        let algorithmic = algorithmic_singular_points(arm, &map);
        Ok(Self {
            options: *options,
            manifolds,
            points,
            workspaces,
            runs,
            map,
            algorithmic,
        })
    }

    /// The two-stage method's start: the global maximum of H on the manifold.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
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
    /// use nullspace_runtime::analysis::{MethodKind, Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let run = study.run_of(0, MethodKind::GradientProjection).unwrap();
    /// assert_eq!((run.start, run.method.kind()), (0, MethodKind::GradientProjection));
    /// ```
    pub fn run_of(&self, start: usize, method: MethodKind) -> Option<&StudyRun> {
        self.runs
            .iter()
            .find(|r| r.start == start && r.method.kind() == method)
    }
}

/// θ with every coordinate wrapped to (−π, π] (the study's arms are revolute on the torus).
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::wrapped;
/// let w = wrapped(&[7.0, -4.0, 0.5].into());
/// assert!(w.iter().all(|a| a.abs() <= std::f64::consts::PI));
/// ```
pub fn wrapped(q: &SVector<f64, 3>) -> [f64; 3] {
    [wrap(q[0]), wrap(q[1]), wrap(q[2])]
}
