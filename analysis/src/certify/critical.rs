//! System (a): the critical points of the certified function on the self-motion
//! manifold of a position target, on the θ1-quotient (θ1 = 0, unknowns θ2…θn):
//! F = [|p|² − |x|² ; Z_Pᵀ ∇C] (n − 1 equations, Eq. 7 with the pivoted basis).
//!
//! Z_P is the adjugate basis of J for a pivot P of m columns whose minor det J_P
//! excludes 0 over the box: column f (f ∉ P) is z_P = −adj(J_P) J_f, z_f = det J_P, zero
//! elsewhere, so Z_P has full rank on the box and g = Z_Pᵀ∇C vanishes exactly on the MCL
//! there (with the fixed pivot, g also vanishes where det J_m = 0).

use nalgebra::{DMatrix, SVector};
use nullspace_runtime::{Enclose, Interval, Jet, JointKind, Real, Taylor};

use super::krawczyk::{BoxSystem, Eval, Screen, judge};

/// The system on an arm with a position task (M = 2).
pub(crate) struct Critical<'a, A, const N: usize, const M: usize, const R: usize> {
    pub arm: &'a A,
    /// |x|², enclosed.
    pub rho2: Interval,
    /// Which of θ2…θn are angles.
    pub periodic: Vec<bool>,
}

type J<const N: usize> = Jet<Interval, N>;

/// The pivot's columns, ascending, and the free columns, ascending.
pub(crate) fn split_columns<const N: usize>(pivot: [usize; 2]) -> Vec<usize> {
    (0..N).filter(|c| !pivot.contains(c)).collect()
}

/// The adjugate basis of J for `pivot` (n × r, column-major vectors), in any scalar.
pub(crate) fn pivoted_basis<T: Real, const N: usize>(
    jac: &nalgebra::SMatrix<T, 2, N>,
    pivot: [usize; 2],
) -> Vec<Vec<T>> {
    let [i, j] = pivot;
    let (a, b, c, d) = (jac[(0, i)], jac[(0, j)], jac[(1, i)], jac[(1, j)]);
    let det = a * d - b * c;
    split_columns::<N>(pivot)
        .into_iter()
        .map(|f| {
            let (u, v) = (jac[(0, f)], jac[(1, f)]);
            // −adj(J_P) J_f with adj = [[d, −b], [−c, a]]
            let mut z = vec![T::from_f64(0.0); N];
            z[i] = -(d * u - b * v);
            z[j] = -(a * v - c * u);
            z[f] = det;
            z
        })
        .collect()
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
    type Choice = [usize; 2];

    fn dim(&self) -> usize {
        N - 1
    }

    fn periodic(&self) -> &[bool] {
        &self.periodic
    }

    /// |p|² − |x|² excludes 0 by its natural enclosure over the box or by its
    /// first-order Taylor model, or some row of F by its model (far tighter on small boxes: the natural one
    /// squares enclosures of sums of cosines), with the pivot whose minor the models
    /// bound farthest from 0.
    fn screen(&self, x: &[Interval]) -> Screen {
        let p = self.arm.enclose_position(&point(x));
        if !(p[0] * p[0] + p[1] * p[1] - self.rho2).contains_zero() {
            return Screen::Empty;
        }
        // the constraint's model first: the position tape is a fraction of the full one
        let q = taylors(x);
        let p = self.arm.enclose_position(&q);
        let constraint = p[0] * p[0] + p[1] * p[1] - Taylor::constant(self.rho2);
        if !constraint.bound().contains_zero() {
            return Screen::Empty;
        }
        let t = self.arm.enclose(&q, false);
        let mut rows = vec![constraint];
        let jac = nalgebra::SMatrix::<Taylor<N>, 2, N>::from_fn(|i, j| t.jacobian[(i, j)]);
        if let Some(pivot) = choose(&jac.map(|v| v.bound())) {
            for z in pivoted_basis(&jac, pivot) {
                let zero = Taylor::constant(Interval::point(0.0));
                rows.push((0..N).fold(zero, |acc, k| acc + z[k] * t.gradient[k]));
            }
        }
        match judge(&rows) {
            // without a pivot, the constraint alone can say nothing more
            Screen::Open { .. } if rows.len() == 1 => Screen::Open { linear: false },
            s => s,
        }
    }

    fn eval(&self, x: &[Interval], pivot: Option<[usize; 2]>) -> Option<(Eval, [usize; 2])> {
        let d = N - 1;
        let e = self.arm.enclose(&jets(x), false);
        let jac = nalgebra::SMatrix::<J<N>, 2, N>::from_fn(|i, j| e.jacobian[(i, j)]);
        let pivot = match pivot {
            Some(p) => p,
            None => choose(&jac.map(|v| v.v))?,
        };
        let p = e.position;
        let constraint = p[0] * p[0] + p[1] * p[1] - J::<N>::constant(self.rho2);
        let mut rows = vec![constraint];
        for z in pivoted_basis(&jac, pivot) {
            let g = z
                .iter()
                .zip(e.gradient.iter())
                .fold(J::<N>::constant(Interval::point(0.0)), |acc, (&zk, &gk)| {
                    acc + zk * gk
                });
            rows.push(g);
        }
        let eval = Eval {
            f: rows.iter().map(|r| r.v).collect(),
            jac: rows.iter().flat_map(|r| r.d[..d].to_vec()).collect(),
        };
        Some((eval, pivot))
    }
}

/// The pivot whose 2 × 2 minor of J is farthest from 0 over the box, if one excludes 0.
pub(crate) fn choose<const N: usize>(
    jac: &nalgebra::SMatrix<Interval, 2, N>,
) -> Option<[usize; 2]> {
    let mut best: Option<([usize; 2], f64)> = None;
    for i in 0..N {
        for j in i + 1..N {
            let m = (jac[(0, i)] * jac[(1, j)] - jac[(0, j)] * jac[(1, i)]).mig();
            if m > 0.0 && best.is_none_or(|(_, b)| m > b) {
                best = Some(([i, j], m));
            }
        }
    }
    best.map(|(p, _)| p)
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
    pivot: [usize; 2],
) -> DMatrix<Interval> {
    let q: SVector<Interval, N> = SVector::from_fn(|k, _| {
        if k == 0 {
            Interval::point(0.0)
        } else {
            x[k - 1]
        }
    });
    let e = arm.enclose(&q, true);
    let zero = Interval::point(0.0);
    let (hess, tasks) = e.second.expect("asked for the Hessians");
    let jac = nalgebra::SMatrix::<Interval, 2, N>::from_fn(|i, j| e.jacobian[(i, j)]);
    // G = J Jᵀ (2 × 2), λ = adj(G) J∇C / det G
    let dot = |a: usize, b: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * jac[(b, c)]);
    let (g00, g01, g11) = (dot(0, 0), dot(0, 1), dot(1, 1));
    let det = g00 * g11 - g01 * g01;
    let jg = |a: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * e.gradient[c]);
    let (w0, w1) = (jg(0), jg(1));
    let lambda = [(g11 * w0 - g01 * w1) / det, (g00 * w1 - g01 * w0) / det];
    let b = |k: usize, l: usize| {
        hess[(k, l)] - lambda[0] * tasks[0][(k, l)] - lambda[1] * tasks[1][(k, l)]
    };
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
