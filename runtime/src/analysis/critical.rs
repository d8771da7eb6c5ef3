//! Critical points of H on a self-motion manifold (g = 0, Eq. 7), refined on the
//! square system [f(θ) − x ; g(θ)] = 0 and classified by ZᵀBZ (Eq. 10).

use nalgebra::SVector;

use super::manifold::Manifold;
use super::{AnalysisError, torus_distance, wrap};
use crate::{Extremum, JointKind, NullBasis, Optimality, PlanarArm, SafeArm, Tolerances, linalg};

/// One configuration of the MCL on a self-motion manifold.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Extremum, Tolerances};
/// use nullspace_runtime::analysis::{TraceOptions, components, critical_points, torus_seeds};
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
    /// ZᵀBZ with unit Z: d²H/dl² along the manifold.
    pub curvature: f64,
    /// What the curvature says.
    pub kind: Extremum,
    /// H is the largest of all the maxima found (to 1e-9 relative: mirror-image
    /// maxima tie, and all of them are marked).
    pub global_max: bool,
}

/// g and the extended Jacobian with the unit basis at q.
fn constraint<const N: usize, const M: usize, A: PlanarArm<N, M, 1>>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
) -> Result<Optimality<N, M, 1>, AnalysisError> {
    Ok(arm.try_optimality(q, NullBasis::Unit, tol)?)
}

/// Newton on [f(θ) − x ; g(θ)] = 0 with J_e = [J ; y] (the extended Jacobian).
fn refine<const N: usize, const M: usize, A: PlanarArm<N, M, 1>>(
    arm: &A,
    x: &SVector<f64, M>,
    seed: &SVector<f64, N>,
    tol: &Tolerances,
) -> Option<SVector<f64, N>> {
    let mut q = *seed;
    for _ in 0..30 {
        let o = constraint(arm, &q, tol).ok()?;
        let mut r = SVector::<f64, N>::zeros();
        r.fixed_view_mut::<M, 1>(0, 0)
            .copy_from(&(x - arm.position(&q)));
        r[M] = -o.g[0];
        let je = o.extended_jacobian(&arm.jacobian(&q));
        let dq = linalg::solve(&je, &r)?;
        q += dq;
        if dq.norm() < 1e-14 * (1.0 + q.norm()) {
            break;
        }
    }
    let o = constraint(arm, &q, tol).ok()?;
    let ok = (x - arm.position(&q)).norm() < 1e-11 * (1.0 + x.norm())
        && o.g[0].abs() < 1e-10 * (1.0 + o.b.norm());
    ok.then_some(q)
}

/// Marks every maximum whose H ties the largest maximum's to [`GLOBAL_TIE`] relative.
fn mark_global_maxima<const N: usize>(points: &mut [CriticalPoint<N>]) {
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
/// Newton on the extended system and classified; sorted by H, largest first.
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
/// use nullspace_runtime::analysis::{TraceOptions, components, critical_points, torus_seeds};
/// let (arm, x) = (DhArm::paper(), [2.0, 0.0].into());
/// let manifolds = components(&arm, &torus_seeds(&arm, &x, 48), &x, &TraceOptions::default()).unwrap();
/// let points = critical_points(&arm, &x, &manifolds, 1e-9, &Tolerances::default()).unwrap();
/// assert_eq!(points.len(), 12); // six mirror pairs on the manifold of (2, 0)
/// assert!(points.windows(2).all(|p| p[0].h >= p[1].h));
/// ```
pub fn critical_points<const N: usize, const M: usize, A: PlanarArm<N, M, 1>>(
    arm: &A,
    x: &SVector<f64, M>,
    manifolds: &[Manifold<N>],
    rel_tol: f64,
    tol: &Tolerances,
) -> Result<Vec<CriticalPoint<N>>, AnalysisError> {
    let revolute = arm.joint_kinds().map(|k| k == JointKind::Revolute);
    let mut found: Vec<CriticalPoint<N>> = Vec::new();
    for m in manifolds {
        let mut pts = m.points.clone();
        if m.stop == super::TraceStop::Closed {
            pts.push(m.points[0]);
        }
        let gs: Vec<f64> = pts
            .iter()
            .map(|q| constraint(arm, q, tol).map(|o| o.g[0]))
            .collect::<Result<_, _>>()?;
        for k in 0..pts.len().saturating_sub(1) {
            if gs[k].signum() == gs[k + 1].signum() && gs[k] != 0.0 {
                continue;
            }
            // secant guess between the two points, then Newton
            let s = gs[k] / (gs[k] - gs[k + 1]);
            let guess = pts[k] + (pts[k + 1] - pts[k]) * s;
            let Some(q) = refine(arm, x, &guess, tol) else {
                continue;
            };
            let q = SVector::<f64, N>::from_fn(|i, _| if revolute[i] { wrap(q[i]) } else { q[i] });
            if found
                .iter()
                .any(|c| torus_distance(&revolute, &c.theta, &q) < 1e-7)
            {
                continue;
            }
            let o = constraint(arm, &q, tol)?;
            found.push(CriticalPoint {
                theta: q,
                h: arm.manipulability(&q),
                curvature: o.reduced_hessian[(0, 0)],
                kind: o.extremum(rel_tol),
                global_max: false,
            });
        }
    }
    found.sort_by(|a, b| b.h.total_cmp(&a.h));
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
    fn no_maximum_no_global() {
        let mut p = [point(1.0, Extremum::Minimum), point(2.0, Extremum::Saddle)];
        mark_global_maxima(&mut p);
        assert!(p.iter().all(|c| !c.global_max));
    }
}
