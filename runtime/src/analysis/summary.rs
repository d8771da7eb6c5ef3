//! A [`Study`] as plain data, with what produced it: the record a JSON file or a
//! results database keeps (`Serialize` with the `serde` feature).

use super::study::{Study, wrapped};
use super::{AlgorithmicPoint, MeshComponent, MethodKind, Outcome, StudyOptions};
use crate::{DhArm, Extremum, Joint, Task};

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
    /// θ, revolute coordinates wrapped to (−π, π].
    pub theta: Vec<f64>,
    /// H.
    pub h: f64,
    /// ZᵀBZ with unit Z: d²H/dl² (r = 1 only).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub curvature: Option<f64>,
    /// The principal curvatures, ascending (r values).
    pub curvature_eigenvalues: Vec<f64>,
    /// Its class.
    pub kind: Extremum,
    /// The Morse index: negative principal curvatures.
    pub index: usize,
    /// The traced component it lies on (r = 1).
    pub component: Option<usize>,
    /// Whether it is a global maximum (ties included).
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
    /// θ at the end, revolute coordinates wrapped.
    pub theta_end: Vec<f64>,
}

/// The arm the study ran on, when the caller knows it, and the criterion it maximised.
///
/// # Example
/// ```
/// use nullspace_runtime::{Criterion, DhArm, Measure, Task};
/// use nullspace_runtime::analysis::DesignSummary;
/// let arm = DhArm::paper().with_criterion(Criterion::Measure(Measure::InverseCondition)).unwrap();
/// let d = DesignSummary::of(&arm);
/// assert_eq!((d.task, d.joints[0].a), (Task::Position, 3.0));
/// assert_eq!(d.criterion, "inverse_condition");
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DesignSummary {
    /// The task.
    pub task: Task,
    /// Base to tip.
    pub joints: Vec<Joint>,
    /// Each joint's limits, where it has some.
    pub limits: Vec<Option<(f64, f64)>>,
    /// The criterion H, as an expression (`manipulability` by default).
    pub criterion: String,
}

impl DesignSummary {
    /// The description of a reference arm.
    pub fn of<const N: usize, const M: usize, const R: usize>(arm: &DhArm<N, M, R>) -> Self {
        Self {
            task: arm.task(),
            joints: arm.joints().to_vec(),
            limits: arm.limits().to_vec(),
            criterion: arm.criterion_expr().to_string(),
        }
    }
}

/// What produced a record: the version, the design if known, and every option as it ran.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Tolerances};
/// use nullspace_runtime::analysis::{Circle, Study, StudyOptions, StudyPath, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let tolerances = Tolerances { kinematic: 1e-7, minor: 1e-9 };
/// let path = StudyPath::Circle(Circle { r: 0.5, c: 3.0 });
/// let options = StudyOptions { map_grid: 16, map_kinematic: 1e-8, path, track, tolerances, ..StudyOptions::paper(7.5) };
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

/// The arm's dimensions.
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::ArmDims;
/// let d = ArmDims { n: 4, m: 2, r: 2 };
/// assert_eq!(d.n, d.m + d.r);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ArmDims {
    /// Joints.
    pub n: usize,
    /// Task coordinates.
    pub m: usize,
    /// Redundancy n − m, the manifold's dimension.
    pub r: usize,
}

/// One component of the self-motion manifold and the Morse check of its critical
/// points: Σ (−1)^index over them equals the component's Euler characteristic χ when
/// none is missed (a closed loop: χ = 0, as many maxima as minima).
///
/// # Example
/// ```
/// use nullspace_runtime::analysis::ComponentSummary;
/// let loop_ = ComponentSummary { dimension: 1, critical_points: vec![0, 3], morse_sum: 0, euler_characteristic: Some(0), mesh: None };
/// assert_eq!(loop_.complete(), Some(true));
/// let sampled = ComponentSummary { dimension: 2, critical_points: vec![1], morse_sum: -1, euler_characteristic: None, mesh: None };
/// assert_eq!(sampled.complete(), None); // nothing to check against
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ComponentSummary {
    /// Its dimension r.
    pub dimension: usize,
    /// Indices into the critical points on it.
    pub critical_points: Vec<usize>,
    /// Σ (−1)^index over them.
    pub morse_sum: i64,
    /// χ, computed independently of the critical points (a closed loop: 0; a surface:
    /// V − E + F of its mesh); `None` where it is not known (an open trace, a mesh that
    /// reaches the box's bounds or changes under refinement, a manifold of r ≥ 3).
    pub euler_characteristic: Option<i64>,
    /// The counts of the component's mesh (r = 2).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub mesh: Option<MeshComponent>,
}

impl ComponentSummary {
    /// Whether the Morse count matches χ; `None` where χ is unknown.
    pub fn complete(&self) -> Option<bool> {
        self.euler_characteristic.map(|chi| chi == self.morse_sum)
    }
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
    /// n, m and r.
    pub arm: ArmDims,
    /// Critical points, largest H first.
    pub critical_points: Vec<PointSummary>,
    /// The components of the manifold and the completeness check on each.
    pub components: Vec<ComponentSummary>,
    /// Every tracking run.
    pub tracking: Vec<RunSummary>,
    /// Share of the θ2–θ3 torus where ZᵀBZ < 0 (three joints, position task).
    pub sfs_fraction: Option<f64>,
    /// Half the 95 % interval of `sfs_fraction` where it is a quasi-Monte Carlo estimate
    /// over the whole θ1-quotient (arms without a map).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub sfs_half_width: Option<f64>,
    /// The algorithmic singular points: θ2, …, θn (θ1 = 0) and |f(θ)|.
    pub algorithmic_singular_points: Vec<AlgorithmicPoint>,
    /// What produced it.
    pub meta: Meta,
}

impl<const N: usize> Study<N> {
    /// The components of the manifold with their Morse checks: each traced loop (r = 1),
    /// each component of the mesh (r = 2; points off every meshed component follow as one
    /// entry whose χ is unknown), or for r > 2 the sampled manifold as one entry whose χ
    /// is not known.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let c = study.components();
    /// // one closed loop; its maxima and minima alternate, so they are as many
    /// assert_eq!((c.len(), c[0].complete()), (1, Some(true)));
    /// ```
    pub fn components(&self) -> Vec<ComponentSummary> {
        let sign = |k: usize| if k.is_multiple_of(2) { 1 } else { -1 };
        let entry = |points: Vec<usize>, dimension, chi, mesh| ComponentSummary {
            dimension,
            morse_sum: points.iter().map(|&i| sign(self.points[i].index)).sum(),
            critical_points: points,
            euler_characteristic: chi,
            mesh,
        };
        let on = |k: usize| -> Vec<usize> {
            (0..self.points.len())
                .filter(|&i| self.points[i].component == Some(k))
                .collect()
        };
        if let Some(m) = &self.mesh {
            let mut out: Vec<ComponentSummary> = m
                .components
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let chi = (c.closed && m.resolved).then(|| c.euler_characteristic());
                    entry(on(k), 2, chi, Some(*c))
                })
                .collect();
            let off: Vec<usize> = (0..self.points.len())
                .filter(|&i| self.points[i].component.is_none())
                .collect();
            if !off.is_empty() {
                out.push(entry(off, 2, None, None));
            }
            return out;
        }
        if self.manifolds.is_empty() {
            return vec![entry(
                (0..self.points.len()).collect(),
                self.dims.2,
                None,
                None,
            )];
        }
        self.manifolds
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let closed = m.stop == super::TraceStop::Closed;
                entry(on(k), 1, closed.then_some(0), None)
            })
            .collect()
    }

    /// The study as a record, with the design if the caller knows it.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_runtime::analysis::{DesignSummary, Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// use nullspace_runtime::analysis::TrackOptions;
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&arm, &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let s = study.summary(Some(DesignSummary::of(&arm)));
    /// assert_eq!(s.critical_points.len(), 12);
    /// assert_eq!(s.meta.design.unwrap().joints.len(), 3);
    /// ```
    pub fn summary(&self, design: Option<DesignSummary>) -> StudySummary {
        StudySummary {
            critical_points: self
                .points
                .iter()
                .map(|c| PointSummary {
                    theta: wrapped(&c.theta, &self.joint_kinds),
                    h: c.h,
                    curvature: (self.dims.2 == 1).then_some(c.curvature),
                    curvature_eigenvalues: c.eigenvalues.clone(),
                    kind: c.kind,
                    index: c.index,
                    component: c.component,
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
                    theta_end: wrapped(&r.tracking.theta_end, &self.joint_kinds),
                })
                .collect(),
            arm: ArmDims {
                n: self.dims.0,
                m: self.dims.1,
                r: self.dims.2,
            },
            components: self.components(),
            sfs_fraction: self
                .sfs
                .map(|e| e.fraction)
                .or(self.map.as_ref().map(super::TorusMap::sfs_fraction)),
            sfs_half_width: self.sfs.map(|e| e.half_width),
            algorithmic_singular_points: self.algorithmic.clone(),
            meta: Meta {
                crate_version: env!("CARGO_PKG_VERSION"),
                design,
                options: self.options,
            },
        }
    }
}
