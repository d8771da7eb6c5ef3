//! A [`Study`] as plain data, with what produced it: the record a JSON file or a
//! results database keeps (`Serialize` with the `serde` feature).

use super::study::{Study, wrapped};
use super::{MethodKind, Outcome, StudyOptions};
use crate::{Extremum, Joint, Task};

/// One critical point.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.critical_points[0].kind, nullspace_runtime::Extremum::Maximum);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PointSummary {
    /// θ, wrapped to (−π, π].
    pub theta: [f64; 3],
    /// H.
    pub h: f64,
    /// ZᵀBZ with unit Z.
    pub curvature: f64,
    /// Its class.
    pub kind: Extremum,
    /// Whether it is the global maximum.
    pub global_max: bool,
}

/// One tracking run.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.tracking.len(), 24);
/// assert_eq!(s.tracking[1].method, nullspace_runtime::analysis::MethodKind::GradientProjection);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunSummary {
    /// Index of the start.
    pub start: usize,
    /// The method.
    pub method: MethodKind,
    /// How it ended.
    pub outcome: Outcome,
    /// Task time reached.
    pub t_end: f64,
    /// Whether the joint path closed (completed runs only).
    pub closed: Option<bool>,
    /// θ at the end, wrapped.
    pub theta_end: [f64; 3],
}

/// The arm the study ran on, when the caller knows it.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Task};
/// use nullspace_runtime::analysis::DesignSummary;
/// let arm = DhArm::paper();
/// let d = DesignSummary { task: arm.task(), joints: arm.joints().to_vec() };
/// assert_eq!((d.task, d.joints[0].a), (Task::Position, 3.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DesignSummary {
    /// The task.
    pub task: Task,
    /// Base to tip.
    pub joints: Vec<Joint>,
}

/// What produced a record: the version, the design if known, and every option as it ran.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Tolerances};
/// use nullspace_runtime::analysis::{Circle, Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let tolerances = Tolerances { kinematic: 1e-7, minor: 1e-9 };
/// let circle = Circle { r: 0.5, c: 3.0 };
/// let options = StudyOptions { map_grid: 16, map_kinematic: 1e-8, circle, track, tolerances, ..StudyOptions::paper(7.5) };
/// let s = Study::run(&DhArm::paper(), &options).unwrap().summary(None);
/// // What ran is recorded, not the defaults.
/// assert_eq!(s.meta.options, options);
/// assert_eq!(s.meta.crate_version, env!("CARGO_PKG_VERSION"));
/// assert!(s.meta.design.is_none());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Meta {
    /// The runtime's version.
    pub crate_version: &'static str,
    /// The design, if given.
    pub design: Option<DesignSummary>,
    /// The options the study ran with: target, circle, grids, gains, error control and thresholds.
    pub options: StudyOptions,
}

/// A study as a record.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.critical_points.len(), 12);
/// assert_eq!(s.algorithmic_singular_points.len(), study.algorithmic.len());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudySummary {
    /// Critical points, largest H first.
    pub critical_points: Vec<PointSummary>,
    /// Every tracking run.
    pub tracking: Vec<RunSummary>,
    /// Share of the θ2–θ3 torus where ZᵀBZ < 0.
    pub sfs_fraction: f64,
    /// (θ2, θ3) of the algorithmic singular points.
    pub algorithmic_singular_points: Vec<[f64; 2]>,
    /// What produced it.
    pub meta: Meta,
}

impl Study {
    /// The study as a record, with the design if the caller knows it.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// use nullspace_runtime::analysis::TrackOptions;
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&arm, &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let s = study.summary(Some((arm.task(), arm.joints().to_vec())));
    /// assert_eq!(s.critical_points.len(), 12);
    /// assert_eq!(s.meta.design.unwrap().joints.len(), 3);
    /// ```
    pub fn summary(&self, design: Option<(Task, Vec<Joint>)>) -> StudySummary {
        StudySummary {
            critical_points: self
                .points
                .iter()
                .map(|c| PointSummary {
                    theta: wrapped(&c.theta),
                    h: c.h,
                    curvature: c.curvature,
                    kind: c.kind,
                    global_max: c.global_max,
                })
                .collect(),
            tracking: self
                .runs
                .iter()
                .map(|r| RunSummary {
                    start: r.start,
                    method: r.method.kind(),
                    outcome: r.tracking.outcome,
                    t_end: r.tracking.t_end,
                    closed: r.tracking.closed,
                    theta_end: wrapped(&r.tracking.theta_end),
                })
                .collect(),
            sfs_fraction: self.map.sfs_fraction(),
            algorithmic_singular_points: self.algorithmic.iter().map(|&(a, b)| [a, b]).collect(),
            meta: Meta {
                crate_version: env!("CARGO_PKG_VERSION"),
                design: design.map(|(task, joints)| DesignSummary { task, joints }),
                options: self.options,
            },
        }
    }
}
