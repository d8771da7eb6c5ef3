//! What a study is asked to do: the path, the starts, the grids and tolerances, and the
//! one check of the map's slice that every front end shares.

use super::{Circle, MapOptions, Method, TrackOptions, Trajectory};
use nalgebra::SVector;
use nullspace_runtime::{JointKind, Tolerances};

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
/// assert_eq!(StudyOptions::paper(7.5).starts, Starts::ByRedundancy);
/// assert_eq!(Starts::Maxima.to_string(), "maxima");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum Starts {
    /// Every critical point for r ≤ 2, the maxima for r ≥ 3 ([`Starts::resolve`]): what
    /// every front end runs unless told otherwise.
    #[default]
    ByRedundancy,
    /// Every critical point, as Section IV does.
    All,
    /// The maxima only: the starts the two-stage method picks from. For r ≥ 3 a manifold
    /// has many more saddles than maxima, and tracking from each dominates the time.
    Maxima,
}

impl Starts {
    /// The starts a study of redundancy `r` tracks from: [`Starts::ByRedundancy`] is
    /// [`Starts::All`] for r ≤ 2 and [`Starts::Maxima`] for r ≥ 3, whose manifolds have
    /// hundreds of saddles; the others are themselves.
    ///
    /// # Example
    /// ```
    /// use nullspace_analysis::Starts;
    /// assert_eq!(Starts::ByRedundancy.resolve(2), Starts::All);
    /// assert_eq!(Starts::ByRedundancy.resolve(3), Starts::Maxima);
    /// assert_eq!(Starts::All.resolve(3), Starts::All);
    /// ```
    pub fn resolve(self, r: usize) -> Starts {
        match self {
            Starts::ByRedundancy if r >= 3 => Starts::Maxima,
            Starts::ByRedundancy => Starts::All,
            other => other,
        }
    }
}

impl core::fmt::Display for Starts {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            Starts::ByRedundancy => "by_redundancy",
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
    /// Seconds after which the stages still to come are skipped, the one under way is
    /// stopped, and the study is a partial record ([`crate::Partial`]); the critical
    /// points are always found.
    pub time_limit: Option<f64>,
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
            starts: Starts::ByRedundancy,
            tolerances: Tolerances::default(),
            time_limit: None,
        }
    }

    /// Whether a study with these options tracks from `c`: every critical point for
    /// [`Starts::All`], the maxima otherwise (the rule resolved by the study first).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{Starts, Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let o = StudyOptions { starts: Starts::Maxima, map_grid: 16, track, ..StudyOptions::paper(7.5) };
    /// let study = Study::run(&DhArm::paper(), &o).unwrap();
    /// assert_eq!(study.runs.len(), 2 * study.points.iter().filter(|c| o.tracks(c)).count());
    /// ```
    pub fn tracks<const N: usize>(&self, c: &crate::CriticalPoint<N>) -> bool {
        self.starts == Starts::All || c.kind == nullspace_runtime::Extremum::Maximum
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

/// The map's slice of an arm with these joint kinds, 0-based: the two joints `slice` names
/// (`None`: the first two revolute joints after the base), or `None` where the arm has no
/// slice map (n = 3 maps the whole θ2–θ3 torus; fewer than two revolute joints after the
/// base). The one check of a slice: the study, the command line and Python call it.
///
/// # Errors
/// What is wrong with `slice`, 1-based as users number joints: given for a 3-joint arm,
/// or not two distinct revolute joints among 2..=n.
///
/// # Example
/// ```
/// use nullspace_runtime::JointKind::{Prismatic, Revolute};
/// use nullspace_analysis::map_slice;
/// let kinds = [Revolute, Prismatic, Revolute, Revolute];
/// assert_eq!(map_slice(&kinds, None), Ok(Some([2, 3])));
/// assert!(map_slice(&kinds, Some([1, 2])).unwrap_err().contains("revolute"));
/// assert!(map_slice(&[Revolute; 3], Some([1, 2])).unwrap_err().contains("whole"));
/// ```
pub fn map_slice(
    kinds: &[JointKind],
    slice: Option<[usize; 2]>,
) -> Result<Option<[usize; 2]>, String> {
    let n = kinds.len();
    let revolute = |k: usize| k > 0 && k < n && kinds[k] == JointKind::Revolute;
    match slice {
        Some([a, b]) if n == 3 => Err(format!(
            "{},{}: a 3-joint arm's map is the whole θ2–θ3 torus already",
            a + 1,
            b + 1
        )),
        Some([a, b]) if !(revolute(a) && revolute(b) && a != b) => Err(format!(
            "{},{}: the map's slice needs two distinct revolute joints among 2..={n}",
            a + 1,
            b + 1
        )),
        Some(axes) => Ok(Some(axes)),
        None if n == 3 => Ok(None),
        None => {
            let mut free = (1..n).filter(|&k| revolute(k));
            Ok(free.next().zip(free.next()).map(|(a, b)| [a, b]))
        }
    }
}
