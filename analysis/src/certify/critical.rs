//! System (a): the critical points of the certified function on the self-motion
//! manifold of a target, on the θ1-quotient (θ1 = 0, unknowns θ2…θn):
//! F = [the target's invariants under the base rotation ; Z_Pᵀ ∇C] (n − 1 equations,
//! Eq. 7 with the pivoted basis). A position target has one invariant, |p|² = |x|²; a pose
//! target (x, y, φ) two, the tip seen along and across the last link's direction
//! e = (cos φ, sin φ): p·e and p × e.
//!
//! Z_P is the adjugate basis of J ([`pivot`](super::pivot)) for a pivot whose minor
//! excludes 0 over the box, so Z_P has full rank on the box and g = Z_Pᵀ∇C vanishes
//! exactly on the MCL there (with the fixed pivot, g also vanishes where det J_m = 0).

use nalgebra::{DMatrix, SVector};
use nullspace_runtime::{Enclose, Interval, Jet, JointKind, Real, Taylor, Taylor2};

use super::krawczyk::{BoxSystem, Eval, Screen, judge, judge2};
use super::pivot::{adjugate_times, choose, pivoted_basis, reduced_gradient};

/// The system on an arm with a position (M = 2) or pose (M = 3) task.
pub(crate) struct Critical<'a, A, const N: usize, const M: usize, const R: usize> {
    pub arm: &'a A,
    /// The target's [`invariants`], enclosed.
    pub target: Vec<Interval>,
    /// Which of θ2…θn are angles.
    pub periodic: Vec<bool>,
}

type J<const N: usize> = Jet<Interval, N>;

/// What the base rotation leaves of f(θ): |p|² for a position task; for a pose task
/// (p, φ), p·e and p × e with e = (cos φ, sin φ) (turning the arm by α turns p and e
/// alike). Equal invariants and a revolute base put the tip on the target.
pub(crate) fn invariants<T: Real, const M: usize>(f: &SVector<T, M>) -> Vec<T> {
    if M == 2 {
        vec![f[0] * f[0] + f[1] * f[1]]
    } else {
        let (s, c) = f[2].sin_cos();
        vec![f[0] * c + f[1] * s, f[1] * c - f[0] * s]
    }
}

/// The quotient's configuration for unknowns `x` (θ1 = 0), as jets in θ2…θn.
pub(crate) fn jets<const N: usize>(x: &[Interval]) -> SVector<J<N>, N> {
    SVector::from_fn(|k, _| match k {
        0 => J::<N>::constant(Interval::point(0.0)),
        _ => J::<N>::variable(x[k - 1], k - 1),
    })
}

/// The same as first-order Taylor models over the box.
pub(crate) fn taylors<const N: usize>(x: &[Interval]) -> SVector<Taylor<N>, N> {
    SVector::from_fn(|k, _| match k {
        0 => Taylor::constant(Interval::point(0.0)),
        _ => Taylor::variable(x[k - 1], k - 1),
    })
}

/// The same as second-order Taylor models over the box.
pub(crate) fn taylors2<const N: usize>(x: &[Interval]) -> SVector<Taylor2<N>, N> {
    SVector::from_fn(|k, _| match k {
        0 => Taylor2::constant(Interval::point(0.0)),
        _ => Taylor2::variable(x[k - 1], k - 1),
    })
}

/// The same as intervals, without derivatives.
pub(crate) fn point<const N: usize>(x: &[Interval]) -> SVector<Interval, N> {
    SVector::from_fn(|k, _| {
        if k == 0 {
            Interval::point(0.0)
        } else {
            x[k - 1]
        }
    })
}

impl<A: Enclose<N, M, R> + Sync, const N: usize, const M: usize, const R: usize>
    Critical<'_, A, N, M, R>
{
    /// The screen's rows again as second-order models, for a position task where the
    /// first-order ones left the box open and not nearly linear: three times their cost,
    /// for a fraction of their excess (`benches/certify.rs`: 5R 31.8 → 23.8 s, the unit
    /// 5R 106 → 65 s). A pose task's rows cost more at second order and gain less (the
    /// pose 5R 43.9 → 58.7 s), so it keeps the first order.
    /// The first order's pivot is kept: its minor excludes 0 over the box already.
    fn second_order(&self, x: &[Interval], pivot: [usize; M]) -> Screen {
        let t = self.arm.enclose(&taylors2(x), false);
        let mut rows: Vec<Taylor2<N>> = invariants(&t.position)
            .into_iter()
            .zip(&self.target)
            .map(|(p, t)| p - Taylor2::constant(*t))
            .collect();
        rows.extend(reduced_gradient(
            &pivoted_basis(&t.jacobian, pivot),
            &t.gradient,
            pivot,
        ));
        judge2(&rows)
    }

    /// The domain: angles over one turn, a prismatic joint over its limits or `span`.
    pub fn domain(
        kinds: &[JointKind; N],
        limits: &[Option<(f64, f64)>; N],
        span: f64,
    ) -> Vec<Interval> {
        use core::f64::consts::PI;
        (1..N)
            .map(|k| match kinds[k] {
                JointKind::Revolute => Interval::new(-PI, PI),
                JointKind::Prismatic => {
                    let (lo, hi) = limits[k].unwrap_or((-span, span));
                    Interval::new(lo, hi)
                }
            })
            .collect()
    }
}

impl<A: Enclose<N, M, R> + Sync, const N: usize, const M: usize, const R: usize> BoxSystem
    for Critical<'_, A, N, M, R>
{
    type Choice = [usize; M];

    fn dim(&self) -> usize {
        N - 1
    }

    fn periodic(&self) -> &[bool] {
        &self.periodic
    }

    /// The invariants' rows exclude 0 by their natural enclosure over the box or by their
    /// first-order Taylor models, or some row of F by its model (far tighter on small boxes:
    /// the natural one squares enclosures of sums of cosines), with the pivot whose minor
    /// the models bound farthest from 0.
    fn screen(&self, x: &[Interval]) -> Screen {
        let p = invariants(&self.arm.enclose_position(&point(x)));
        if p.iter()
            .zip(&self.target)
            .any(|(p, t)| !(*p - *t).contains_zero())
        {
            return Screen::Empty;
        }
        // the invariants' models first: the position tape is a fraction of the full one
        let q = taylors(x);
        let mut rows: Vec<Taylor<N>> = invariants(&self.arm.enclose_position(&q))
            .into_iter()
            .zip(&self.target)
            .map(|(p, t)| p - Taylor::constant(*t))
            .collect();
        if rows.iter().any(|r| !r.bound().contains_zero()) {
            return Screen::Empty;
        }
        let t = self.arm.enclose(&q, false);
        let Some(pivot) = choose(&t.jacobian.map(|v| v.bound())) else {
            // without a pivot, the constraints alone can say nothing more
            return match judge(&rows) {
                Screen::Empty => Screen::Empty,
                Screen::Open { .. } => Screen::Open {
                    linear: false,
                    axis: None,
                },
            };
        };
        rows.extend(reduced_gradient(
            &pivoted_basis(&t.jacobian, pivot),
            &t.gradient,
            pivot,
        ));
        match judge(&rows) {
            Screen::Open { linear: false, .. } if M == 2 => self.second_order(x, pivot),
            s => s,
        }
    }

    fn eval(&self, x: &[Interval], pivot: Option<[usize; M]>) -> Option<(Eval, [usize; M])> {
        let d = N - 1;
        let e = self.arm.enclose(&jets(x), false);
        let pivot = match pivot {
            Some(p) => p,
            None => choose(&e.jacobian.map(|v| v.v))?,
        };
        let mut rows: Vec<J<N>> = invariants(&e.position)
            .into_iter()
            .zip(&self.target)
            .map(|(p, t)| p - J::<N>::constant(*t))
            .collect();
        rows.extend(reduced_gradient(
            &pivoted_basis(&e.jacobian, pivot),
            &e.gradient,
            pivot,
        ));
        let eval = Eval {
            f: rows.iter().map(|r| r.v).collect(),
            jac: rows.iter().flat_map(|r| r.d[..d].to_vec()).collect(),
        };
        Some((eval, pivot))
    }
}

/// Z_PᵀBZ_P over the box (θ1 = 0), B = ∇²C − Σ λ_i ∇²F_i with λ = (J Jᵀ)⁻¹ J ∇C (Eqs. 9,
/// 10): r × r, row-major. Its inertia is ZᵀBZ's in any basis (Sylvester).
pub(crate) fn reduced_hessian<
    A: Enclose<N, M, R>,
    const N: usize,
    const M: usize,
    const R: usize,
>(
    arm: &A,
    x: &[Interval],
    pivot: [usize; M],
) -> DMatrix<Interval> {
    let e = arm.enclose(&point::<N>(x), true);
    let zero = Interval::point(0.0);
    let (hess, tasks) = e.second.expect("asked for the Hessians");
    let jac = e.jacobian;
    // G = J Jᵀ (m × m), λ = adj(G) J∇C / det G
    let dot = |a: usize, b: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * jac[(b, c)]);
    let jg = |a: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * e.gradient[c]);
    let g = nalgebra::SMatrix::<Interval, M, M>::from_fn(dot);
    let (det, w) = adjugate_times(&g, &SVector::from_fn(|a, _| jg(a)));
    let lambda: Vec<Interval> = w.iter().map(|&w| w / det).collect();
    let b = |k: usize, l: usize| (0..M).fold(hess[(k, l)], |s, i| s - lambda[i] * tasks[i][(k, l)]);
    let z = pivoted_basis(&jac, pivot);
    let r = z.len();
    DMatrix::from_fn(r, r, |a, c| {
        let mut s = zero;
        for k in 0..N {
            for l in 0..N {
                s = s + z[a][k] * b(k, l) * z[c][l];
            }
        }
        s
    })
}
