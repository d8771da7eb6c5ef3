//! Critical points of H on a self-motion manifold (g = 0, Eq. 7), refined on the
//! square system [f(θ) − x ; g(θ)] = 0 and classified by ZᵀBZ (Eq. 10).

use nalgebra::SVector;

use super::brackets::root_guesses;
use super::manifold::Manifold;
use super::{AnalysisError, NewtonStep, NewtonSteps, NoConvergence, Torus, damped_newton};
use nullspace_runtime::{
    EvalError, Extremum, NullBasis, Optimality, PlanarArm, SafeArm, Tolerances, linalg, task_error,
};

/// One configuration of the MCL on a self-motion manifold.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Extremum, Tolerances};
/// use nullspace_analysis::{TraceOptions, components, critical_points, torus_seeds};
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let manifolds = components(&arm, &torus_seeds(&arm, &x, 48), &x, &TraceOptions::default()).unwrap();
/// let best = &critical_points(&arm, &x, &manifolds, 1e-9, &Tolerances::default()).unwrap()[0];
/// assert!(best.global_max && best.kind == Extremum::Maximum && best.curvature < 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalPoint<const N: usize> {
    /// θ, revolute coordinates wrapped to (−π, π].
    pub theta: SVector<f64, N>,
    /// H there.
    pub h: f64,
    /// For r = 1, ZᵀBZ with unit Z: d²H/dl² along the manifold; for r > 1 the largest
    /// principal curvature.
    pub curvature: f64,
    /// The principal curvatures: eigenvalues of ZᵀBZ with an orthonormal Z, ascending.
    pub eigenvalues: Vec<f64>,
    /// The Morse index: how many principal curvatures are negative (r for a maximum).
    pub index: usize,
    /// The traced component ([`Manifold`]) it lies on, by index; `None` when found from samples.
    pub component: Option<usize>,
    /// What the curvature says.
    pub kind: Extremum,
    /// H is the largest of all the maxima found (to 1e-9 relative: mirror-image
    /// maxima tie, and all of them are marked).
    pub global_max: bool,
}

/// g and the extended Jacobian at q: with the unit basis for r = 1 (d²H/dl² in arc
/// length, one orientation along each loop), with the pivoted basis for r > 1, whose g = 0
/// is the MCL alone wherever J has full rank (the fixed-pivot basis adds a spurious branch
/// where det J_m = 0, and is undefined near it).
pub(crate) fn constraint<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
) -> Result<Optimality<N, M, R>, AnalysisError> {
    let basis = if R == 1 {
        NullBasis::Unit
    } else {
        NullBasis::Pivoted
    };
    Ok(arm.try_optimality(q, basis, tol)?)
}

/// Newton on [f(θ) − x ; g(θ)] = 0 with J_e = [J ; y] (the extended Jacobian, Eq. 13):
/// n equations in n unknowns for any r. `None` where it does not converge to
/// ‖f − x‖ ≤ 1e-11 and ‖g‖ ≤ 1e-10 (relative).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, PlanarArm, SVector, Task, Tolerances};
/// use nullspace_analysis::refine_critical_point;
/// // A 4R position arm (r = 2): from near a configuration reaching (2, 0.5).
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
/// let x = SVector::from([2.0, 0.5]);
/// let q = refine_critical_point(&arm, &x, &SVector::from([0.2, 0.6, 0.6, 0.6]), &Tolerances::default()).unwrap();
/// assert!(nullspace_runtime::task_error(&x, &arm.position(&q)).norm() < 1e-10);
/// assert!(arm.optimality_constraint(&q).0.norm() < 1e-9); // g = 0
/// ```
pub fn refine_critical_point<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    seed: &SVector<f64, N>,
    tol: &Tolerances,
) -> Option<SVector<f64, N>>
where
    A: PlanarArm<N, M, R>,
{
    let steps = NewtonSteps {
        max_iterations: 40,
        step_tolerance: 1e-14,
        relative: true,
        ..NewtonSteps::DAMPED
    };
    let q = match damped_newton(*seed, &steps, |q| {
        let o = constraint(arm, q, tol).ok()?;
        let mut r = SVector::<f64, N>::zeros();
        r.fixed_view_mut::<M, 1>(0, 0)
            .copy_from(&task_error(x, &arm.position(q)));
        r.fixed_view_mut::<R, 1>(M, 0).copy_from(&-o.g);
        let je = o.extended_jacobian(&arm.jacobian(q));
        linalg::solve(&je, &r).map(NewtonStep::Step)
    }) {
        // out of iterations is not yet a failure: the residual below decides
        Ok(q) | Err(NoConvergence::Exhausted { at: q }) => q,
        Err(NoConvergence::Failed { .. }) => return None,
    };
    let o = constraint(arm, &q, tol).ok()?;
    let ok = task_error(x, &arm.position(&q)).norm() < 1e-11 * (1.0 + x.norm())
        && o.g.norm() < 1e-10 * (1.0 + o.b.norm());
    ok.then_some(q)
}

/// The critical point Newton reaches from `seed`, wrapped to (−π, π].
///
/// A criterion that is not 2π-periodic (joint limits) is a function of the coordinates,
/// not of the configuration, and wrapping moves a critical point off g = 0 (the paper's
/// arm with Liégeois's criterion had two such points in its list, g ≈ −9 there). Its
/// critical points are those in the chart (−π, π]: a point Newton reached outside it is
/// refined again from its wrapped image and kept only if that stays inside.
fn refine_in_chart<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    seed: &SVector<f64, N>,
    tol: &Tolerances,
    chart: &Chart<N>,
) -> Option<SVector<f64, N>> {
    let q = refine_critical_point(arm, x, seed, tol)?;
    let w = chart.torus.wrap(&q);
    // wrapping rounds the last bits even inside the chart: a turn moves by about 2π
    let turned = |a: &SVector<f64, N>, b: &SVector<f64, N>| (a - b).norm() > 1.0;
    if chart.periodic || !turned(&w, &q) {
        return Some(w);
    }
    let q = refine_critical_point(arm, x, &w, tol)?;
    let w = chart.torus.wrap(&q);
    (!turned(&w, &q)).then_some(w)
}

/// Where critical points are reported: revolute coordinates in (−π, π], and whether the
/// criterion is 2π-periodic (then any representative is one).
struct Chart<const N: usize> {
    torus: Torus<N>,
    periodic: bool,
}

impl<const N: usize> Chart<N> {
    fn of<const M: usize, const R: usize>(arm: &impl PlanarArm<N, M, R>) -> Self {
        Chart {
            torus: Torus::of_arm(arm),
            periodic: super::topology::periodic(arm),
        }
    }
}

/// The critical point Newton reaches from `seed` ([`refine_in_chart`]), unless it is one
/// of `found`.
fn new_point<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    seed: &SVector<f64, N>,
    tol: &Tolerances,
    chart: &Chart<N>,
    found: &[CriticalPoint<N>],
) -> Option<SVector<f64, N>> {
    let q = refine_in_chart(arm, x, seed, tol, chart)?;
    (!known(&chart.torus, found, &q)).then_some(q)
}

/// Whether q is one of `found` already (Newton's roots agree to far better than 1e-7).
fn known<const N: usize>(
    torus: &Torus<N>,
    found: &[CriticalPoint<N>],
    q: &SVector<f64, N>,
) -> bool {
    torus.contains(found.iter().map(|c| &c.theta), q, 1e-7)
}

/// `None` where the criterion is undefined because a joint is beyond its limits (the
/// barrier): no critical point is sought there; every other error stands.
pub(crate) fn within_limits<T>(r: Result<T, AnalysisError>) -> Result<Option<T>, AnalysisError> {
    match r {
        Err(AnalysisError::Eval(EvalError::JointLimit { .. })) => Ok(None),
        r => r.map(Some),
    }
}

/// The class of a critical point q (g = 0): from ZᵀBZ with the unit basis (Eq. 10).
fn classify_at<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
    rel_tol: f64,
    tol: &Tolerances,
    component: Option<usize>,
) -> Result<CriticalPoint<N>, AnalysisError> {
    let o = constraint(arm, q, tol)?;
    let eig = o.principal_curvatures();
    Ok(CriticalPoint {
        theta: *q,
        h: arm.criterion(q),
        curvature: if R == 1 {
            o.reduced_hessian[(0, 0)]
        } else {
            eig[R - 1]
        },
        eigenvalues: eig.iter().copied().collect(),
        index: eig.iter().filter(|&&v| v < 0.0).count(),
        component,
        kind: o.extremum(rel_tol),
        global_max: false,
    })
}

/// Critical points of H on the self-motion manifold of `x`, for any redundancy r: each
/// seed refined by Newton on [f − x ; g] = 0 ([`refine_critical_point`]), the results
/// deduplicated (revolute coordinates modulo 2π) and classified by the principal
/// curvatures; sorted by H, largest first (ties to 1e-9 by θ), global maxima (ties
/// included) marked.
///
/// Seeds near the manifold ([`manifold_samples`](super::manifold_samples)) find the
/// critical points near them; which ones a sparse set of seeds misses is for a
/// completeness check to say.
///
/// # Errors
/// [`AnalysisError::Eval`] if a refined point is a kinematic singularity.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Extremum, Joint, SVector, Task, Tolerances};
/// use nullspace_analysis::{critical_points_from, manifold_samples};
/// // A 4R position arm, r = 2: the self-motion manifold of (2, 0.5) is a surface.
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
/// let x = SVector::from([2.0, 0.5]);
/// let seeds = manifold_samples(&arm, &x, 64, 1.0);
/// let points = critical_points_from(&arm, &x, &seeds, 1e-9, &Tolerances::default()).unwrap();
/// let best = &points[0];
/// assert!(best.global_max && best.kind == Extremum::Maximum && best.index == 2);
/// assert!(best.eigenvalues.iter().all(|&k| k < 0.0));
/// ```
pub fn critical_points_from<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    x: &SVector<f64, M>,
    seeds: &[SVector<f64, N>],
    rel_tol: f64,
    tol: &Tolerances,
) -> Result<Vec<CriticalPoint<N>>, AnalysisError>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let chart = Chart::of(arm);
    // Newton from every seed at once (each is on its own); then, in seed order, the first
    // arrival at each point is kept, so the result is the one a loop over the seeds gives
    let refined: Vec<Option<SVector<f64, N>>> = crate::interrupt::map(seeds.len(), |i| {
        refine_in_chart(arm, x, &seeds[i], tol, &chart)
    })?;
    let mut found: Vec<CriticalPoint<N>> = Vec::new();
    for q in refined.into_iter().flatten() {
        if !known(&chart.torus, &found, &q) {
            found.extend(within_limits(classify_at(arm, &q, rel_tol, tol, None))?);
        }
    }
    sort_for_report(&mut found);
    mark_global_maxima(&mut found);
    Ok(found)
}

/// The counts c_0, …, c_r of critical points by Morse index, or how many are degenerate
/// (where some principal curvature is zero the index says nothing, and no Morse
/// inequality holds).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Tolerances};
/// use nullspace_analysis::{TraceOptions, components, critical_points, index_counts, torus_seeds};
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let loops = components(&arm, &torus_seeds(&arm, &x, 48), &x, &TraceOptions::default()).unwrap();
/// let points = critical_points(&arm, &x, &loops, 1e-9, &Tolerances::default()).unwrap();
/// assert_eq!(index_counts(points.iter(), 1), Ok(vec![6, 6])); // 6 minima, 6 maxima
/// ```
///
/// # Errors
/// The number of degenerate points, where there are some.
pub fn index_counts<'a, const N: usize>(
    points: impl Iterator<Item = &'a CriticalPoint<N>>,
    r: usize,
) -> Result<Vec<usize>, usize> {
    let mut counts = vec![0; r + 1];
    let mut degenerate = 0;
    for p in points {
        if p.kind == Extremum::Degenerate || p.index > r {
            degenerate += 1;
        } else {
            counts[p.index] += 1;
        }
    }
    if degenerate == 0 {
        Ok(counts)
    } else {
        Err(degenerate)
    }
}

/// Largest H first. H is compared at [`GLOBAL_TIE`] of the largest |H| and ties go by θ
/// (each coordinate to 1e-9 rad): mirror images have the same H but for the last bits,
/// and the order of the report, and of the tracking seeded from it, must not hang on
/// those bits. Quantised keys keep the comparison a total order.
fn sort_for_report<const N: usize>(found: &mut [CriticalPoint<N>]) {
    let scale = found
        .iter()
        .map(|c| c.h.abs())
        .filter(|h| h.is_finite())
        .fold(f64::MIN_POSITIVE, f64::max);
    let step = GLOBAL_TIE * scale;
    // largest first: −H quantises as H does, rounding being symmetric
    found
        .sort_by(|a, b| report_order((-a.h, a.theta.as_slice()), (-b.h, b.theta.as_slice()), step));
}

/// The order of reported points: by a value quantised to `step` (so that values equal but
/// for the last bits, like mirror images', tie), then by θ, each coordinate to 1e-9 rad.
/// Quantised keys keep the comparison a total order.
pub(crate) fn report_order(
    (a, a_theta): (f64, &[f64]),
    (b, b_theta): (f64, &[f64]),
    step: f64,
) -> core::cmp::Ordering {
    let key = |x: f64, step: f64| (x / step).round();
    key(a, step).total_cmp(&key(b, step)).then_with(|| {
        a_theta
            .iter()
            .zip(b_theta)
            .map(|(x, y)| key(*x, 1e-9).total_cmp(&key(*y, 1e-9)))
            .find(|o| o.is_ne())
            .unwrap_or(core::cmp::Ordering::Equal)
    })
}

/// Marks every maximum whose H ties the largest maximum's to [`GLOBAL_TIE`] relative.
pub(crate) fn mark_global_maxima<const N: usize>(points: &mut [CriticalPoint<N>]) {
    let maxima = points.iter().filter(|c| c.kind == Extremum::Maximum);
    let Some(best) = maxima.map(|c| c.h).reduce(f64::max) else {
        return;
    };
    for c in points.iter_mut() {
        c.global_max = c.kind == Extremum::Maximum && c.h >= best - GLOBAL_TIE * best.abs();
    }
}

/// Relative difference in H under which two maxima count as equally global: the
/// accuracy of H after Newton refinement (Eq. 16's mirror images differ by ~1e-15).
pub const GLOBAL_TIE: f64 = 1e-9;

/// Every point of the traced manifolds where g = Zᵀ∇H changes sign, refined by
/// Newton on the extended system and classified; sorted by H, largest first (ties to
/// 1e-9 by θ). A trace step without a sign change is halved on the manifold until a
/// bound from dg/dl rules out a pair of roots inside it, so a maximum–minimum pair
/// within one step is found and the points do not depend on the trace's step.
///
/// `rel_tol` decides degeneracy (see [`Optimality::extremum`]); `tol` where g is
/// undefined (the safe layer's thresholds). Sign changes are
/// read with the unit null basis, which keeps its orientation along the manifold.
///
/// # Errors
/// [`AnalysisError::Eval`] if a manifold passes through a kinematic singularity
/// where g is undefined.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Tolerances};
/// use nullspace_analysis::{TraceOptions, components, critical_points, torus_seeds};
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let manifolds = components(&arm, &torus_seeds(&arm, &x, 48), &x, &TraceOptions::default()).unwrap();
/// let points = critical_points(&arm, &x, &manifolds, 1e-9, &Tolerances::default()).unwrap();
/// assert_eq!(points.len(), 12); // six mirror pairs on the manifold of (2, 0)
/// // largest H first, mirror images (equal H to 1e-9) in a fixed order by θ
/// assert!(points.windows(2).all(|p| p[0].h >= p[1].h - 1e-9 * points[0].h));
/// ```
pub fn critical_points<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    x: &SVector<f64, M>,
    manifolds: &[Manifold<N>],
    rel_tol: f64,
    tol: &Tolerances,
) -> Result<Vec<CriticalPoint<N>>, AnalysisError> {
    if R != 1 {
        return Err(AnalysisError::NeedsLoop { r: R });
    }
    let chart = Chart::of(arm);
    let mut found: Vec<CriticalPoint<N>> = Vec::new();
    for (component, m) in manifolds.iter().enumerate() {
        for guess in root_guesses(arm, x, m, &chart.torus, tol)? {
            if let Some(q) = new_point(arm, x, &guess, tol, &chart, &found) {
                // (Newton may leave the limits: then it is no critical point of the criterion)
                let point = classify_at(arm, &q, rel_tol, tol, Some(component));
                found.extend(within_limits(point)?);
            }
        }
    }
    sort_for_report(&mut found);
    mark_global_maxima(&mut found);
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(h: f64, kind: Extremum) -> CriticalPoint<3> {
        CriticalPoint {
            theta: SVector::zeros(),
            h,
            curvature: 0.0,
            eigenvalues: vec![0.0],
            index: 0,
            component: None,
            kind,
            global_max: false,
        }
    }

    #[test]
    fn tied_maxima_are_all_global() {
        let mut p = [
            point(9.0, Extremum::Minimum),
            point(8.662536839903183, Extremum::Maximum),
            point(8.662536839903172, Extremum::Maximum),
            point(8.6, Extremum::Maximum),
        ];
        mark_global_maxima(&mut p);
        let marked: Vec<bool> = p.iter().map(|c| c.global_max).collect();
        assert_eq!(marked, [false, true, true, false]);
    }

    #[test]
    fn mirror_images_keep_their_order_whichever_h_rounds_higher() {
        let at = |h: f64, t: [f64; 3]| CriticalPoint {
            theta: SVector::from(t),
            ..point(h, Extremum::Maximum)
        };
        let (left, right) = ([-1.52, 1.95, 1.35], [1.52, -1.95, -1.35]);
        // the same pair with H's last bits one way, then the other, in either input order
        let orders: Vec<Vec<f64>> = [
            [
                at(8.662536839903181, left),
                at(8.662536839903174, right),
                at(7.8, left),
            ],
            [
                at(8.662536839903174, left),
                at(8.662536839903181, right),
                at(7.8, left),
            ],
            [
                at(8.662536839903181, right),
                at(8.662536839903174, left),
                at(7.8, left),
            ],
        ]
        .into_iter()
        .map(|mut p| {
            sort_for_report(&mut p);
            p.iter().map(|c| c.theta[0]).collect()
        })
        .collect();
        assert_eq!(orders[0], [-1.52, 1.52, -1.52]);
        assert!(orders.iter().all(|o| *o == orders[0]), "{orders:?}");
    }

    #[test]
    fn no_maximum_no_global() {
        let mut p = [point(1.0, Extremum::Minimum), point(2.0, Extremum::Saddle)];
        mark_global_maxima(&mut p);
        assert!(p.iter().all(|c| !c.global_max));
    }
}
