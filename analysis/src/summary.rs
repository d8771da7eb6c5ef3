//! A [`Study`] as plain data, with what produced it: the record a JSON file or a
//! results database keeps (`Serialize` with the `serde` feature).

use super::study::Study;
use super::torus::wrapped;
use super::{
    AlgorithmicCurve, AlgorithmicPoint, CurveEnd, MeshComponent, MethodKind, Outcome, SearchRecord,
    StudyOptions, TopologyCheck, index_counts, morse_check,
};
use nullspace_runtime::{Criterion, DhArm, Extremum, Joint, Task};

/// A criterion in the record: its expression, as the TOML key and the derive take it.
#[cfg(feature = "serde")]
fn expression<S: serde::Serializer>(c: &Criterion, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(c)
}

/// One critical point.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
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
/// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// let s = study.summary(None);
/// assert_eq!(s.tracking.len(), 24);
/// assert_eq!(s.tracking[1].method, nullspace_analysis::MethodKind::GradientProjection);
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
/// use nullspace_analysis::DesignSummary;
/// let arm = DhArm::paper().with_criterion(Criterion::Measure(Measure::InverseCondition)).unwrap();
/// let d = DesignSummary::of(&arm);
/// assert_eq!((d.task, d.joints[0].a), (Task::Position, 3.0));
/// assert_eq!(d.criterion, Criterion::Measure(Measure::InverseCondition));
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
    /// The criterion H (`manipulability` by default), every parameter bound to its value;
    /// the record writes it as the expression.
    #[cfg_attr(feature = "serde", serde(serialize_with = "expression"))]
    pub criterion: Criterion,
}

impl DesignSummary {
    /// The description of a reference arm.
    pub fn of<const N: usize, const M: usize, const R: usize>(arm: &DhArm<N, M, R>) -> Self {
        Self {
            task: arm.task(),
            joints: arm.joints().to_vec(),
            limits: arm.limits().to_vec(),
            criterion: arm.criterion_expr().clone(),
        }
    }
}

/// What produced a record: the version, the design if known, and every option as it ran.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Tolerances};
/// use nullspace_analysis::{Circle, Study, StudyOptions, StudyPath, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let tolerances = Tolerances { kinematic: 1e-7, minor: 1e-9 };
/// let path = StudyPath::Circle(Circle { r: 0.5, c: 3.0 });
/// let options = StudyOptions { map_grid: 16, map_kinematic: 1e-8, path, track, tolerances, ..StudyOptions::paper(7.5) };
/// let s = Study::run(&DhArm::paper(), &options).unwrap().summary(None);
/// // What ran is recorded, not the defaults: the starts as the rule chose them (r = 1: all).
/// assert_eq!(s.meta.options, StudyOptions { starts: nullspace_analysis::Starts::All, ..options });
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
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{ArmDims, Study, StudyOptions, TrackOptions};
/// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
/// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
/// assert_eq!(study.summary(None).arm, ArmDims { n: 3, m: 2, r: 1 });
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

/// One component of the self-motion manifold and the checks of its critical points
/// against its topology: Σ (−1)^index over them equals the component's Euler
/// characteristic χ when none is missed (a closed loop: χ = 0, as many maxima as
/// minima), and where the Betti numbers are known (all-revolute arms) the counts by
/// index meet the Morse inequalities c_k ≥ b_k.
///
/// # Example
/// ```
/// use nullspace_analysis::{ComponentSummary, TopologyCheck};
/// let loop_ = ComponentSummary {
///     dimension: 1, critical_points: vec![0, 3], morse_sum: 0, euler_characteristic: Some(0),
///     betti: Some(vec![1, 1]), index_counts: vec![1, 1], check: TopologyCheck::Consistent, mesh: None,
/// };
/// assert_eq!(loop_.consistent(), Some(true));
/// let prismatic = ComponentSummary { betti: None, check: TopologyCheck::Unchecked("a prismatic joint".into()), ..loop_ };
/// assert_eq!(prismatic.consistent(), None); // nothing to check against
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
    /// V − E + F of its mesh; otherwise Σ(−1)^k b_k); `None` where it is not known (an
    /// open trace, a mesh that reaches the box's bounds or changes under refinement, a
    /// manifold without Betti numbers).
    pub euler_characteristic: Option<i64>,
    /// Its Betti numbers b_0, …, b_r (Farber–Schütz; where the manifold has two
    /// components, the mirror images of each other, each has half of them).
    pub betti: Option<Vec<usize>>,
    /// c_0, …, c_r: its critical points by Morse index (degenerate ones left out).
    pub index_counts: Vec<usize>,
    /// The verdict: consistent with the topology (a necessary condition, not a proof),
    /// incomplete (and what is missing) or unchecked (and why).
    pub check: TopologyCheck,
    /// The counts of the component's mesh (r = 2).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub mesh: Option<MeshComponent>,
}

impl ComponentSummary {
    /// Whether the critical points' counts passed the Morse check (consistent with the
    /// topology: necessary for a complete set, not sufficient); `None` where none applies.
    pub fn consistent(&self) -> Option<bool> {
        match self.check {
            TopologyCheck::Consistent => Some(true),
            TopologyCheck::Incomplete(_) => Some(false),
            TopologyCheck::Unchecked(_) => None,
        }
    }
}

/// One algorithmic singular curve of a pose task in study.json: [`AlgorithmicCurve`]
/// with its samples given as a range of `algorithmic_singular_points`.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, Task};
/// use nullspace_analysis::{CurveOptions, CurveSearch, CurveSummary};
/// let arm = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
/// let s = CurveSearch::until_no_new_curve(&arm, 100, 1.0, 1600, &CurveOptions::default()).unwrap();
/// let rows = CurveSummary::of(&s.curves);
/// assert_eq!(rows[1].first_sample, rows[0].samples);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurveSummary {
    /// Whether it closes.
    pub closed: bool,
    /// For an open curve, why each end ends.
    pub ends: Vec<CurveEnd>,
    /// Its arc length in θ2, …, θn.
    pub length: f64,
    /// The least and the greatest |x| on it.
    pub radius: [f64; 2],
    /// How often it passes through a kinematic singularity.
    pub singular_crossings: usize,
    /// The least and the greatest wrist radius, for a revolute last joint.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub wrist_radius: Option<[f64; 2]>,
    /// The index of its first sample in `algorithmic_singular_points`.
    pub first_sample: usize,
    /// How many samples it has there.
    pub samples: usize,
}

impl CurveSummary {
    /// The rows of `curves`, their samples taken in order.
    pub fn of(curves: &[AlgorithmicCurve]) -> Vec<Self> {
        let mut first = 0;
        curves
            .iter()
            .map(|c| {
                let row = Self {
                    closed: c.closed,
                    ends: c.ends.clone(),
                    length: c.length,
                    radius: c.radius,
                    singular_crossings: c.singular_crossings,
                    wrist_radius: c.wrist_radius,
                    first_sample: first,
                    samples: c.samples.len(),
                };
                first += c.samples.len();
                row
            })
            .collect()
    }
}

/// A study as a record.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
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
    /// How they were found: rounds of seeds, seeds, and points (curves, for a pose task)
    /// found by tracking.
    pub algorithmic_search: SearchRecord,
    /// For a pose task, the algorithmic singular curves, whose samples are
    /// `algorithmic_singular_points` (empty for a position task).
    pub algorithmic_curves: Vec<CurveSummary>,
    /// The proof of the critical points, where one was asked for.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub certificate: Option<super::StudyCertificate>,
    /// What the time limit left undone (`null`: the study is whole).
    pub partial: Option<super::Partial>,
    /// What produced it.
    pub meta: Meta,
}

/// A component before its checks: its points, its χ where known independently, its
/// mesh's counts, and why no check applies to it (an open trace or mesh).
type Part = (
    Vec<usize>,
    Option<i64>,
    Option<MeshComponent>,
    Option<String>,
);

impl<const N: usize> Study<N> {
    /// The components of the manifold with their checks: each traced loop (r = 1), each
    /// component of a resolved mesh (r = 2; points off every meshed component follow as one
    /// unchecked entry), or otherwise (r > 2, or a mesh that changes under refinement) the
    /// sampled manifold as one entry, checked against the Betti numbers of all its
    /// components together.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{Study, StudyOptions, TrackOptions};
    /// let track = TrackOptions { rtol: 1e-6, atol: 1e-8, max_step: 0.05, ..TrackOptions::default() };
    /// let study = Study::run(&DhArm::paper(), &StudyOptions { map_grid: 16, track, ..StudyOptions::paper(7.5) }).unwrap();
    /// let c = study.components();
    /// // one closed loop; its maxima and minima alternate, so they are as many
    /// assert_eq!((c.len(), c[0].consistent()), (1, Some(true)));
    /// ```
    pub fn components(&self) -> Vec<ComponentSummary> {
        let r = self.dims.2;
        let sign = |k: usize| if k.is_multiple_of(2) { 1 } else { -1 };
        // (points, χ known independently, the mesh's counts, why no check applies)
        let mut parts: Vec<Part> = Vec::new();
        let on = |k: usize| -> Vec<usize> {
            (0..self.points.len())
                .filter(|&i| self.points[i].component == Some(k))
                .collect()
        };
        if let Some(m) = self.mesh.as_ref().filter(|m| m.resolved) {
            for (k, c) in m.components.iter().enumerate() {
                let chi = (c.closed && m.resolved).then(|| c.euler_characteristic());
                let open = (!c.closed).then(|| "the mesh reaches its box".to_string());
                parts.push((on(k), chi, Some(*c), open));
            }
            let off: Vec<usize> = (0..self.points.len())
                .filter(|&i| self.points[i].component.is_none())
                .collect();
            if !off.is_empty() {
                parts.push((
                    off,
                    None,
                    None,
                    Some("points off every meshed component".into()),
                ));
            }
        } else if self.manifolds.is_empty() {
            parts.push(((0..self.points.len()).collect(), None, None, None));
        } else {
            for (k, m) in self.manifolds.iter().enumerate() {
                let closed = m.stop == super::TraceStop::Closed;
                let open = (!closed).then(|| "an open trace".to_string());
                parts.push((on(k), closed.then_some(0), None, open));
            }
        }
        // the components found against b₀, where they are separated (r ≤ 2)
        let resolved = self.mesh.as_ref().filter(|m| m.resolved);
        let separated = resolved.is_some() || !self.manifolds.is_empty();
        let found = resolved.map_or(self.manifolds.len(), |m| m.components.len());
        let share = |b: &Vec<usize>| -> Result<Vec<usize>, String> {
            if !separated {
                return Ok(b.clone());
            }
            if found != b[0] {
                return Err(format!("b₀ = {} component(s), {found} found", b[0]));
            }
            Ok(b.iter().map(|v| v / b[0]).collect())
        };
        parts
            .into_iter()
            .map(|(points, chi, mesh, open)| {
                let counts = index_counts(points.iter().map(|&i| &self.points[i]), r);
                let morse_sum: i64 = points.iter().map(|&i| sign(self.points[i].index)).sum();
                let betti = self.betti.as_ref().ok().map(share);
                let check = if let Some(why) = open {
                    TopologyCheck::Unchecked(why)
                } else if let Err(why) = self.betti {
                    // a closed loop or resolved mesh still has its χ, which its points
                    // must match; with no b₀, whole components can still be missing
                    match chi.filter(|_| why.closed_loops_still_count()) {
                        Some(chi) if chi == morse_sum => TopologyCheck::Unchecked(format!(
                            "{why}; on this component Σ(−1)^k c_k = χ = {chi}"
                        )),
                        Some(chi) => TopologyCheck::Incomplete(format!(
                            "Σ(−1)^k c_k = {morse_sum} but χ = {chi} ({why})"
                        )),
                        None => TopologyCheck::Unchecked(why.to_string()),
                    }
                } else if let Err(k) = counts {
                    TopologyCheck::Unchecked(format!(
                        "{k} degenerate critical point(s), where the criterion is not a Morse function"
                    ))
                } else {
                    match (&betti, &counts) {
                        (Some(Ok(b)), Ok(c)) => morse_check(b, c),
                        (Some(Err(why)), _) => TopologyCheck::Incomplete(why.clone()),
                        _ => TopologyCheck::Unchecked("no Betti numbers".into()),
                    }
                };
                let betti = betti.and_then(Result::ok);
                let on_it = || points.iter().map(|&i| &self.points[i]);
                let regular = on_it().filter(|p| p.kind != Extremum::Degenerate);
                let regular_counts = index_counts(regular, r).unwrap_or_default();
                ComponentSummary {
                    dimension: r,
                    morse_sum,
                    critical_points: points,
                    euler_characteristic: chi
                        .or_else(|| betti.as_deref().map(super::euler_characteristic)),
                    betti,
                    index_counts: counts.unwrap_or(regular_counts),
                    check,
                    mesh,
                }
            })
            .collect()
    }

    /// The study as a record, with the design if the caller knows it.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::{DesignSummary, Study, StudyOptions};
    /// let arm = DhArm::paper();
    /// use nullspace_analysis::TrackOptions;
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
            algorithmic_search: self.algorithmic_search,
            algorithmic_curves: CurveSummary::of(&self.algorithmic_curves),
            certificate: self.certificate.clone(),
            partial: self.partial.clone(),
            meta: Meta {
                crate_version: env!("CARGO_PKG_VERSION"),
                design,
                options: self.options,
            },
        }
    }
}
