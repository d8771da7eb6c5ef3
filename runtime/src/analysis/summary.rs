//! A [`Study`] as plain data, with what produced it: the record a JSON file or a
//! results database keeps (`Serialize` with the `serde` feature).

use super::study::{Study, wrapped};
use super::{Circle, Outcome};
use crate::{Extremum, Joint, Task, Tolerances};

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
/// assert_eq!(s.tracking[1].method, "gradient_projection");
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunSummary {
    /// Index of the start.
    pub start: usize,
    /// The method's name.
    pub method: &'static str,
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

/// Options and thresholds, so that a result can be traced and reproduced.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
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
    /// Circle (r, c) and target x0.
    pub task: TaskSummary,
    /// Grids, gains and error control.
    pub options: OptionsSummary,
    /// Singularity thresholds.
    pub thresholds: ThresholdSummary,
}

/// The cyclic task and the target.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.meta.task.x0, [2.0, 0.0]);
/// assert_eq!((s.meta.task.circle.r, s.meta.task.circle.c), (1.0, 3.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TaskSummary {
    /// The circle: radius r and centre (c, 0).
    pub circle: Circle,
    /// The target of stage 1.
    pub x0: [f64; 2],
}

/// What the study was run with.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.meta.options.map_grid, 16);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OptionsSummary {
    /// Seed grid side.
    pub torus_seed_grid: usize,
    /// Map grid side.
    pub map_grid: usize,
    /// ZᵀBZ counts as zero below this, relatively.
    pub classification_rel_tol: f64,
    /// K of the extended Jacobian method.
    pub extended_jacobian_gain: f64,
    /// K and k of gradient projection.
    pub gradient_projection: GainsSummary,
    /// Error control of tracking.
    pub track: TrackSummary,
}

/// Gradient projection's gains.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.meta.options.gradient_projection.k, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GainsSummary {
    /// Task error gain K.
    pub gain: f64,
    /// Null-space gain k.
    pub k: f64,
}

/// Error control of tracking.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.meta.options.track.rtol, 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrackSummary {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step.
    pub max_step: f64,
    /// Step limit.
    pub max_steps: usize,
}

/// Thresholds on singular-value ratios and of the safe layer.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
/// use nullspace_runtime::Tolerances;
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let tolerances = Tolerances { kinematic: 1e-7, minor: 1e-9 };
/// let options = StudyOptions { map_grid: 16, map_kinematic: 1e-8, track, tolerances, ..StudyOptions::paper(7.5) };
/// let s = Study::run(&DhArm::paper(), &options).unwrap().summary(None);
/// // What ran is recorded, not the defaults.
/// assert_eq!(s.meta.thresholds.safe_layer, tolerances);
/// assert_eq!(s.meta.thresholds.map_kinematic_ratio, 1e-8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ThresholdSummary {
    /// σ_min/σ_max(J) below which tracking stops at a kinematic singularity.
    pub kinematic_sigma_ratio: f64,
    /// σ_min/σ_max(J_e) below which tracking stops at an algorithmic singularity.
    pub algorithmic_sigma_ratio: f64,
    /// H/‖J‖^m below which a map cell counts as singular.
    pub map_kinematic_ratio: f64,
    /// The safe layer's tolerances.
    pub safe_layer: Tolerances,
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
        let o = &self.options;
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
                    method: r.method,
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
                task: TaskSummary {
                    circle: o.circle,
                    x0: o.target,
                },
                options: OptionsSummary {
                    torus_seed_grid: o.seed_grid,
                    map_grid: self.map.grid,
                    classification_rel_tol: o.classification_rel_tol,
                    extended_jacobian_gain: o.extended_jacobian_gain,
                    gradient_projection: GainsSummary {
                        gain: o.gradient_projection.0,
                        k: o.gradient_projection.1,
                    },
                    track: TrackSummary {
                        rtol: o.track.rtol,
                        atol: o.track.atol,
                        max_step: o.track.max_step,
                        max_steps: o.track.max_steps,
                    },
                },
                thresholds: ThresholdSummary {
                    kinematic_sigma_ratio: o.track.kinematic,
                    algorithmic_sigma_ratio: o.track.algorithmic,
                    map_kinematic_ratio: self.map.kinematic,
                    safe_layer: o.tolerances,
                },
            },
        }
    }
}
