//! Analyses on the θ1-quotient T^(n−1) of an arm with a revolute base, for any n: a
//! base rotation leaves H, Z, B, g, y and ZᵀBZ unchanged, so θ1 = 0 loses nothing.
//! The SFS fraction by quasi-Monte Carlo, and for position tasks the algorithmic
//! singular points, a finite set for every n (r + 1 = n − 1 equations in n − 1 unknowns).

use nalgebra::{DMatrix, DVector, SVector};

use super::{
    AnalysisError, CurveOptions, CurveSearch, NewtonStep, NewtonSteps, Torus, damped_newton, wrap,
};
use nullspace_runtime::{JointKind, NullBasis, Optimality, PlanarArm, linalg, minors};

/// The k-th point of a Halton sequence on the quotient: θ1 = 0, revolute joints over
/// (−π, π], prismatic ones over [−`span`, `span`].
pub(crate) fn quotient_point<const N: usize>(
    k: u32,
    kinds: &[JointKind; N],
    span: f64,
) -> SVector<f64, N> {
    Torus::new(kinds).halton(k, 1, span)
}

pub(crate) fn revolute_base<const N: usize>(kinds: &[JointKind; N]) -> Result<(), AnalysisError> {
    if kinds[0] == JointKind::Revolute {
        Ok(())
    } else {
        Err(AnalysisError::InvalidOption(
            "the quotient by θ1 needs a revolute base".into(),
        ))
    }
}

/// An estimate of the share of the quotient torus inside the SFS (ZᵀBZ negative
/// definite, Eq. 12), with its 95 % interval.
///
/// # Example
/// ```
/// use nullspace_analysis::SfsEstimate;
/// let e = SfsEstimate { fraction: 0.5, half_width: 0.01, samples: 10_000 };
/// assert!(e.contains(0.505) && !e.contains(0.52));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SfsEstimate {
    /// The fraction of samples in the SFS (kinematic singularities count as outside).
    pub fraction: f64,
    /// Half the width of the 95 % interval, 1.96·sqrt(p(1 − p)/N) (conservative for a
    /// Halton sequence, whose error shrinks faster than a random sample's).
    pub half_width: f64,
    /// N.
    pub samples: usize,
}

impl SfsEstimate {
    /// Whether `p` lies in the interval.
    pub fn contains(&self, p: f64) -> bool {
        (p - self.fraction).abs() <= self.half_width
    }
}

/// The SFS fraction of the whole quotient torus T^(n−1) from `samples` Halton points
/// (in parallel); a point with H/‖J‖^m ≤ `kinematic` is a kinematic singularity.
/// Prismatic coordinates range over ±`span`.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] without a revolute base or for no samples.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{MapOptions, Slice, TorusMap, sfs_fraction};
/// // On the paper's arm, against the 256² map's fraction.
/// let arm = DhArm::paper();
/// let e = sfs_fraction(&arm, 4096, 1e-9, 1.0).unwrap();
/// let map = TorusMap::compute(&arm, Slice::theta23().unwrap(), &MapOptions::default()).unwrap();
/// assert!(e.contains(map.sfs_fraction()), "{e:?} vs {}", map.sfs_fraction());
/// ```
pub fn sfs_fraction<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    samples: usize,
    kinematic: f64,
    span: f64,
) -> Result<SfsEstimate, AnalysisError>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let kinds = arm.joint_kinds();
    revolute_base(&kinds)?;
    if samples == 0 {
        return Err(AnalysisError::InvalidOption("no samples".into()));
    }
    let inside = crate::interrupt::map(samples, |i| {
        let q = quotient_point(i as u32 + 1, &kinds, span);
        if minors::kinematic_ratio(&arm.jacobian(&q)) <= kinematic {
            return false;
        }
        let o = Optimality::new(&arm.evaluate(&q), NullBasis::Adjugate);
        linalg::symmetric_eigenvalues(&o.reduced_hessian)[R - 1] < 0.0
    })?
    .into_iter()
    .filter(|&inside| inside)
    .count();
    let p = inside as f64 / samples as f64;
    Ok(SfsEstimate {
        fraction: p,
        half_width: 1.96 * (p * (1.0 - p) / samples as f64).sqrt(),
        samples,
    })
}

/// An algorithmic singular point of a position task: g = 0 and det ZᵀBZ = 0 (Eqs. 13–14).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AlgorithmicPoint {
    /// θ2, …, θn (θ1 = 0), revolute coordinates wrapped.
    pub theta: Vec<f64>,
    /// |x| of f(θ) (its position rows): the radius of the targets whose MCL branch turns
    /// back there.
    pub radius: f64,
    /// For a pose task, φ − arg x at θ: with the radius, the pose target up to a base
    /// rotation. `None` for position tasks.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub heading: Option<f64>,
}

impl AlgorithmicPoint {
    /// The point of q (θ1 = 0), its revolute coordinates wrapped.
    pub(crate) fn at<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        arm: &A,
        q: &SVector<f64, N>,
    ) -> Self {
        let q = Torus::of_arm(arm).wrap(q);
        let x = arm.position(&q);
        Self {
            theta: q.iter().skip(1).copied().collect(),
            radius: x[0].hypot(x[1]),
            heading: (M == 3).then(|| wrap(x[2] - x[1].atan2(x[0]))),
        }
    }
}

/// Π κ_i, the product of the principal curvatures: det(ZᵀBZ)/det(ZᵀZ), which no basis
/// changes (for r > 1 in a basis of full rank wherever J is: the fixed-pivot one loses
/// rank where det J_m = 0, adding spurious roots).
fn curvature_product<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> f64 {
    if R == 1 {
        linalg::symmetric_eigenvalues(&arm.adjugate_reduced_hessian(q))
            .iter()
            .product::<f64>()
    } else {
        nullspace_runtime::principal_curvatures(&arm.evaluate(q), NullBasis::Pivoted)
            .iter()
            .product::<f64>()
    }
}

/// [g ; Π κ_i] at θ = (0, θ') and y = ∂g/∂θ, g in the basis of [`curvature_product`].
fn residual<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> (DVector<f64>, nalgebra::SMatrix<f64, R, N>) {
    let (g, y, det) = if R == 1 {
        let (g, y) = arm.optimality_constraint(q);
        (g, y, curvature_product(arm, q))
    } else {
        let o = Optimality::new(&arm.evaluate(q), NullBasis::Pivoted);
        (o.g, o.y, o.principal_curvatures().iter().product())
    };
    (
        DVector::from_iterator(R + 1, g.iter().copied().chain([det])),
        y,
    )
}

/// The algorithmic singular set (g = 0, det ZᵀBZ = 0) on the quotient torus, θ1 = 0.
/// For a position task it is a finite set of points: Newton on the square system
/// [g ; det(Z_adjᵀBZ_adj)] = 0 in θ2, …, θn from `seeds` Halton points, converged ones
/// deduplicated (modulo 2π), sorted by radius. For a pose task the set is a family of
/// curves (r + 1 equations in r + 2 unknowns): the samples, 0.05 rad apart, of the curves
/// the seeds reach, each traced whole ([`CurveSearch`], one round). ∂g/∂θ is the
/// generated y; the determinant's row comes from central differences.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] without a revolute base.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, Task};
/// use nullspace_analysis::{MapOptions, Slice, TorusMap, algorithmic_points, algorithmic_singular_points};
/// // On the paper's arm, the same points as the θ2–θ3 map's contour crossings, but for
/// // the two at the base (|x| = 0, where every base rotation is a self-motion)
/// let arm = DhArm::paper();
/// let points = algorithmic_points(&arm, 2000, 1.0).unwrap();
/// let map = TorusMap::compute(&arm, Slice::theta23().unwrap(), &MapOptions { grid: 128, ..MapOptions::default() }).unwrap();
/// let at = |a: f64, b: f64| nullspace_runtime::PlanarArm::position(&arm, &[0.0, a, b].into()).norm();
/// let from_map: Vec<_> = algorithmic_singular_points(&arm, &map).into_iter().filter(|&(a, b)| at(a, b) > 1e-6).collect();
/// assert_eq!((points.len(), from_map.len()), (8, 8));
/// for (a, b) in from_map {
///     assert!(points.iter().any(|p| (p.theta[0] - a).abs() < 1e-6 && (p.theta[1] - b).abs() < 1e-6));
/// }
/// // A 4R pose arm: samples of curves, each with its heading φ − arg x.
/// let pose = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
/// let curve = algorithmic_points(&pose, 500, 1.0).unwrap();
/// assert!(curve.len() > 20 && curve.iter().all(|p| p.heading.is_some()));
/// ```
pub fn algorithmic_points<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    seeds: usize,
    span: f64,
) -> Result<Vec<AlgorithmicPoint>, AnalysisError>
where
    A: PlanarArm<N, M, R> + Sync,
{
    if M == 3 {
        let curves =
            CurveSearch::until_no_new_curve(arm, seeds, span, seeds, &CurveOptions::default())?;
        return Ok(curves.samples().points);
    }
    let mut search = AlgorithmicSearch::default();
    search.round(arm, seeds, span)?;
    Ok(search.points)
}

/// The algorithmic singular points and how they were found: seeds in rounds, and points
/// that tracking found where the seeds had not.
///
/// # Example
/// ```
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::AlgorithmicSearch;
/// let arm = DhArm::paper();
/// let s = AlgorithmicSearch::until_no_new_point(&arm, 500, 1.0, 8000).unwrap();
/// // two successive rounds found nothing new (500, then 500, 1000, … more seeds): the
/// // paper's ten points but the two at the base
/// assert_eq!(s.points.len(), 8);
/// assert!(s.record.converged && s.record.rounds >= 3 && s.record.seeds >= 2000);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AlgorithmicSearch {
    /// The points, sorted by radius.
    pub points: Vec<AlgorithmicPoint>,
    /// How they were found.
    pub record: SearchRecord,
}

/// How an [`AlgorithmicSearch`] went: what study.json records beside the points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SearchRecord {
    /// Rounds of seeds run (0 where the points come from a map's contours).
    pub rounds: usize,
    /// Halton seeds used in all.
    pub seeds: usize,
    /// Whether the last two rounds added no point (the stopping rule was met, rather than
    /// the seed limit).
    pub converged: bool,
    /// Points added from where a tracking run stopped ([`AlgorithmicSearch::add_from`]).
    pub found_by_tracking: usize,
}

impl AlgorithmicSearch {
    /// For a position task (finitely many points), rounds of `first`, `first`, 2·`first`,
    /// 4·`first`, … new Halton seeds until two successive rounds add no point, or until
    /// `max_seeds` are used; for a pose task the samples of the curves that
    /// [`CurveSearch::until_no_new_curve`] traces.
    ///
    /// # Errors
    /// As [`algorithmic_points`].
    pub fn until_no_new_point<const N: usize, const M: usize, const R: usize, A>(
        arm: &A,
        first: usize,
        span: f64,
        max_seeds: usize,
    ) -> Result<Self, AnalysisError>
    where
        A: PlanarArm<N, M, R> + Sync,
    {
        if M == 3 {
            let curves = CurveSearch::until_no_new_curve(
                arm,
                first,
                span,
                max_seeds,
                &CurveOptions::default(),
            )?;
            return Ok(curves.samples());
        }
        let mut search = Self::default();
        search.record.converged = until_quiet(first, max_seeds, |size| {
            let before = search.points.len();
            search.round(arm, size, span)?;
            Ok(search.points.len() > before)
        })?;
        Ok(search)
    }

    /// Newton from the next `count` Halton seeds; new points join, sorted by radius.
    fn round<const N: usize, const M: usize, const R: usize, A>(
        &mut self,
        arm: &A,
        count: usize,
        span: f64,
    ) -> Result<(), AnalysisError>
    where
        A: PlanarArm<N, M, R> + Sync,
    {
        let kinds = arm.joint_kinds();
        revolute_base(&kinds)?;
        let first = self.record.seeds as u32 + 1;
        let found: Vec<SVector<f64, N>> = crate::interrupt::map(count, |i| {
            refine(arm, quotient_point(first + i as u32, &kinds, span))
        })?
        .into_iter()
        .flatten()
        .collect();
        for q in found {
            self.insert(arm, &q);
        }
        self.record.seeds += count;
        self.record.rounds += 1;
        Ok(())
    }

    /// Refines from q (θ1 taken to 0) and adds the point reached if it is new: how an
    /// algorithmic stop of a tracking run joins the points the seeds found. Returns
    /// whether a point was added.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::DhArm;
    /// use nullspace_analysis::AlgorithmicSearch;
    /// let arm = DhArm::paper();
    /// let mut s = AlgorithmicSearch::default();
    /// // near the point at (θ2, θ3) = (-2.49344, 0.65782)
    /// assert!(s.add_from(&arm, &[0.4, -2.49, 0.66].into()));
    /// assert!(!s.add_from(&arm, &[0.0, -2.4934, 0.6578].into())); // the same point
    /// assert_eq!((s.points.len(), s.record.found_by_tracking), (1, 1));
    /// ```
    pub fn add_from<const N: usize, const M: usize, const R: usize, A>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> bool
    where
        A: PlanarArm<N, M, R>,
    {
        let mut q = *q;
        q[0] = 0.0;
        let added = refine(arm, q).is_some_and(|q| self.insert(arm, &q));
        self.record.found_by_tracking += usize::from(added);
        added
    }

    /// Adds q unless a point within 1e-7 (position tasks) or the curves' spacing (pose
    /// tasks) is there already.
    fn insert<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
        &mut self,
        arm: &A,
        q: &SVector<f64, N>,
    ) -> bool {
        let torus = Torus::of_arm(arm);
        // a point's θ2..θn with q's θ1: the distance on the quotient
        let lifted = |p: &AlgorithmicPoint| {
            SVector::<f64, N>::from_fn(|i, _| if i == 0 { q[0] } else { p.theta[i - 1] })
        };
        let apart = if M == 2 { 1e-7 } else { CURVE_SPACING };
        if self
            .points
            .iter()
            .any(|p| torus.distance(&lifted(p), q) < apart)
        {
            return false;
        }
        let point = AlgorithmicPoint::at(arm, q);
        // by |x| to 1e-9 relative (ln |x|; off the base, |x| > 0), mirror images tied and
        // ordered by θ, so that the order does not hang on the last bits
        let at = self.points.partition_point(|p| {
            crate::critical::report_order(
                (p.radius.ln(), &p.theta),
                (point.radius.ln(), &point.theta),
                1e-9,
            )
            .is_lt()
        });
        self.points.insert(at, point);
        true
    }
}

/// Rounds of `first`, `first`, 2·`first`, 4·`first`, … seeds (each as many as all before
/// it) until two successive rounds add nothing, or until `max_seeds` are used: `round`
/// runs one round of that many seeds and says whether it added anything. Returns whether
/// the rule stopped it (rather than the limit).
pub(crate) fn until_quiet(
    first: usize,
    max_seeds: usize,
    mut round: impl FnMut(usize) -> Result<bool, AnalysisError>,
) -> Result<bool, AnalysisError> {
    let (mut size, mut used, mut quiet) = (first.max(1), 0, 0);
    loop {
        quiet = if round(size)? { 0 } else { quiet + 1 };
        used += size;
        if quiet == 2 || used >= max_seeds {
            return Ok(quiet == 2);
        }
        size = used.min(max_seeds - used);
    }
}

/// Newton from q, wrapped, kept where it is a genuine point off the base.
pub(crate) fn refine<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let q = Torus::of_arm(arm).wrap(&newton(arm, q)?);
    (off_base(arm, &q) && genuine(arm, &q)).then_some(q)
}

/// Whether the tip (for a pose task with a revolute last joint, the wrist) is off the
/// base: where it is at the base a base rotation (turning the last joint back) moves along
/// the self-motion manifold itself, H is constant along it, and g = 0 with a singular ZᵀBZ
/// holds on a whole circle of configurations, none of them an isolated fold.
fn off_base<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> bool {
    let p = if M == 3 && arm.joint_kinds()[N - 1] == JointKind::Revolute {
        crate::surface::reach_point(arm, q)
    } else {
        let x = arm.position(q);
        nalgebra::Vector2::new(x[0], x[1])
    };
    p.norm() > 1e-9 * arm.jacobian(q).norm()
}

/// Whether q is an algorithmic singular point in an orthonormal null basis too: for
/// r > 1 the adjugate columns lose rank where det J_m = 0, where det(Z_adjᵀBZ_adj) and
/// part of g vanish without ZᵀBZ being singular. Z here is the one orthonormal basis,
/// [`Optimality::orthonormal`] of the pivoted basis (full rank wherever J is).
fn genuine<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> bool {
    let e = arm.evaluate(q);
    let o = Optimality::new(&e, NullBasis::Pivoted);
    let Some(frame) = o.orthonormal() else {
        return false;
    };
    let g = frame.z.transpose() * e.criterion_gradient;
    let smallest = frame
        .principal_curvatures
        .iter()
        .map(|v| v.abs())
        .fold(f64::INFINITY, f64::min);
    let scale = o.b.norm().max(f64::MIN_POSITIVE);
    g.norm() <= 1e-7 * (1.0 + e.criterion_gradient.norm()) && smallest <= 1e-6 * scale
}

/// How far apart the kept samples of a pose task's algorithmic curves are, in radians.
pub(crate) const CURVE_SPACING: f64 = 0.05;

/// [g ; Π κ] at q (θ1 = 0) and its Jacobian over θ2, …, θn: the generated y for the g
/// rows, central differences for the determinant's; `None` near a kinematic singularity
/// (H/|J|^m below 1e-6), where Z and g are not defined.
pub(crate) fn system<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> Option<(DVector<f64>, DMatrix<f64>)> {
    if minors::kinematic_ratio(&arm.jacobian(q)) < KINEMATIC_GATE {
        return None;
    }
    let k = N - 1;
    let (r, y) = residual(arm, q);
    let mut jac = DMatrix::<f64>::zeros(R + 1, k);
    for i in 0..R {
        for j in 0..k {
            jac[(i, j)] = y[(i, j + 1)];
        }
    }
    let h = 1e-6;
    for j in 0..k {
        let (mut qp, mut qm) = (*q, *q);
        qp[j + 1] += h;
        qm[j + 1] -= h;
        jac[(R, j)] = (curvature_product(arm, &qp) - curvature_product(arm, &qm)) / (2.0 * h);
    }
    (r.iter().chain(jac.iter()).all(|v| v.is_finite())).then_some((r, jac))
}

/// H/|J|^m below which [`system`] is undefined.
pub(crate) const KINEMATIC_GATE: f64 = 1e-6;

/// Newton on [g ; det] = 0 in θ2, …, θn from `q` (θ1 = 0); `None` where it does not
/// converge to a regular point of J.
pub(crate) fn newton<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    // the residual and the Jacobian's size at the last step, for the final test
    let mut last = (f64::INFINITY, 0.0);
    let steps = NewtonSteps {
        max_iterations: 40,
        step_tolerance: 1e-13,
        ..NewtonSteps::DAMPED
    };
    let q = damped_newton(q, &steps, |q| {
        let (r, jac) = system(arm, q)?;
        // square for a position task; for a pose task one unknown more than equations,
        // and the minimum-norm step moves straight onto the curve
        let dq = if M == 2 {
            jac.clone().lu().solve(&(-&r))?
        } else {
            let jjt = &jac * jac.transpose();
            jac.transpose() * jjt.lu().solve(&(-&r))?
        };
        last = (r.norm(), jac.norm());
        // θ1 stays 0
        Some(NewtonStep::Step(SVector::from_fn(|i, _| {
            if i == 0 { 0.0 } else { dq[i - 1] }
        })))
    })
    .ok()?;
    (last.0 <= 1e-8 * (1.0 + last.1)).then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nullspace_runtime::{DhArm, Joint, Task};

    /// Mirror images (θ ↦ −θ) have one |x| but for the last bits; whichever of them rounds
    /// higher, and in whichever order they are found, the list is the same.
    #[test]
    fn mirror_images_keep_their_order_whichever_radius_rounds_higher() {
        let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
        let (left, right) = ([0.0, 1.68, 2.54, -0.63], [0.0, -1.68, -2.54, 0.63]);
        let nudge = |t: [f64; 4], by: f64| {
            let mut q = SVector::from(t);
            q[2] += by; // moves |x| by about 1e-15
            q
        };
        let mut lists = Vec::new();
        for (a, b) in [(1e-15, 0.0), (0.0, 1e-15)] {
            for first_left in [true, false] {
                let mut s = AlgorithmicSearch::default();
                let (l, r) = (nudge(left, a), nudge(right, b));
                let order = if first_left { [l, r] } else { [r, l] };
                for q in order {
                    assert!(s.insert(&arm, &q));
                }
                lists.push(
                    s.points
                        .iter()
                        .map(|p| p.theta[0] > 0.0)
                        .collect::<Vec<_>>(),
                );
            }
        }
        assert!(lists.iter().all(|l| *l == [false, true]), "{lists:?}");
    }
}
