//! System (b): the algorithmic singular points on the θ1-quotient of a position arm,
//! where the MCL (g = 0) meets det ZᵀBZ = 0 (the paper's Fig. 3 points; Eqs. 7, 10):
//! F = [Z_Pᵀ∇C ; det(Z_Pᵀ (D B) Z_P)], n − 1 equations in θ2…θn.
//!
//! D B = D ∇²C − Σ_i (adj(G) J∇C)_i ∇²f_i with G = J Jᵀ and D = det G (B times D, so that
//! no division by D is needed): where D > 0 its determinant on the null space vanishes
//! exactly where ZᵀBZ is singular, in any basis of full rank. Where D = 0 the system
//! degenerates (for the manipulability ∇D = 0 there, so g = 0 on the whole singular set),
//! so boxes with D < δ over them are left out as a band, and the certificate says so.

use nalgebra::SVector;
use nullspace_runtime::{Enclose, Interval, Jet, Real, Taylor2};

use super::critical::{jets, point, taylors2};
use super::krawczyk::{BoxSystem, Eval, Screen, judge2};
use super::pivot::{pivoted_basis, reduced_gradient, support};

/// The system on an arm with a position task (M = 2).
pub(crate) struct Algorithmic<'a, A, const N: usize, const M: usize, const R: usize> {
    pub arm: &'a A,
    /// Which of θ2…θn are angles.
    pub periodic: Vec<bool>,
    /// Boxes whose D = det(J Jᵀ) stays below this are the band.
    pub delta: f64,
}

type J<const N: usize> = Jet<Interval, N>;

/// det of a small square matrix (r ≤ 4: the analysis's arms) by cofactors, in any scalar:
/// no pivoting, so no choice that an interval could not make.
pub(crate) fn det<T: Real>(a: &[Vec<T>]) -> T {
    match a.len() {
        0 => T::from_f64(1.0),
        1 => a[0][0],
        2 => a[0][0] * a[1][1] - a[0][1] * a[1][0],
        n => (0..n).fold(T::from_f64(0.0), |acc, c| {
            let minor: Vec<Vec<T>> = a[1..]
                .iter()
                .map(|row| {
                    row.iter()
                        .enumerate()
                        .filter(|&(k, _)| k != c)
                        .map(|(_, v)| *v)
                        .collect()
                })
                .collect();
            let term = a[0][c] * det(&minor);
            if c % 2 == 0 { acc + term } else { acc - term }
        }),
    }
}

/// D = det(J Jᵀ) of a position task's Jacobian (its two rows), in any scalar.
fn gram_det<T: Real, const M: usize, const N: usize>(j: &nalgebra::SMatrix<T, M, N>) -> T {
    let dot = |a: usize, b: usize| (0..N).fold(T::from_f64(0.0), |s, c| s + j[(a, c)] * j[(b, c)]);
    dot(0, 0) * dot(1, 1) - dot(0, 1) * dot(0, 1)
}

/// Z_Pᵀ (D B) Z_P (r × r) and g = Z_Pᵀ∇C from the enclosure's values, in any scalar.
pub(crate) fn scaled_reduced_hessian<T: Real, const N: usize>(
    jac: &nalgebra::SMatrix<T, 2, N>,
    gradient: &SVector<T, N>,
    hess: &nalgebra::SMatrix<T, N, N>,
    tasks: [&nalgebra::SMatrix<T, N, N>; 2],
    pivot: [usize; 2],
) -> (Vec<T>, Vec<Vec<T>>) {
    let zero = T::from_f64(0.0);
    let dot = |a: usize, b: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * jac[(b, c)]);
    let (g00, g01, g11) = (dot(0, 0), dot(0, 1), dot(1, 1));
    let d = g00 * g11 - g01 * g01;
    let jg = |a: usize| (0..N).fold(zero, |s, c| s + jac[(a, c)] * gradient[c]);
    let (w0, w1) = (jg(0), jg(1));
    // D λ = adj(G) J∇C
    let dl = [g11 * w0 - g01 * w1, g00 * w1 - g01 * w0];
    // B once, symmetric: D∇²C − Σ (Dλ)_i ∇²f_i
    let mut b = vec![vec![zero; N]; N];
    for k in 0..N {
        for l in k..N {
            let v = d * hess[(k, l)] - dl[0] * tasks[0][(k, l)] - dl[1] * tasks[1][(k, l)];
            b[k][l] = v;
            b[l][k] = v;
        }
    }
    let z = pivoted_basis(jac, pivot);
    let g = reduced_gradient(&z, gradient, pivot);
    let support = support::<N, 2>(pivot);
    let r = z.len();
    let mut a = vec![vec![zero; r]; r];
    for i in 0..r {
        for j in i..r {
            let mut s = zero;
            for &k in &support[i] {
                let bz = support[j].iter().fold(zero, |t, &l| t + b[k][l] * z[j][l]);
                s = s + z[i][k] * bz;
            }
            a[i][j] = s;
            a[j][i] = s;
        }
    }
    (g, a)
}

impl<A: Enclose<N, M, R> + Sync, const N: usize, const M: usize, const R: usize> BoxSystem
    for Algorithmic<'_, A, N, M, R>
{
    type Choice = [usize; 2];

    fn dim(&self) -> usize {
        N - 1
    }

    fn periodic(&self) -> &[bool] {
        &self.periodic
    }

    /// g excludes 0 by its natural enclosure (first order, no Hessians), or some row of
    /// F by its first-order Taylor model (tighter on small boxes by a factor that grows
    /// as they shrink).
    fn screen(&self, x: &[Interval]) -> Screen {
        let open = Screen::Open {
            linear: false,
            axis: None,
        };
        let e = self.arm.enclose(&point(x), false);
        let jac = nalgebra::SMatrix::<Interval, 2, N>::from_fn(|i, j| e.jacobian[(i, j)]);
        let Some(pivot) = super::pivot::choose(&jac) else {
            return open;
        };
        let natural = reduced_gradient(&pivoted_basis(&jac, pivot), &e.gradient, pivot);
        if natural.iter().any(|g| !g.contains_zero()) {
            return Screen::Empty;
        }
        // g alone, second order: most boxes that are empty are empty by g, without the
        // Hessians' cost (a third of the full model's)
        let first = self.arm.enclose(&taylors2(x), false);
        let jac1 = nalgebra::SMatrix::<Taylor2<N>, 2, N>::from_fn(|i, j| first.jacobian[(i, j)]);
        let by_g = reduced_gradient(&pivoted_basis(&jac1, pivot), &first.gradient, pivot);
        if by_g.iter().any(|g| !g.bound().contains_zero()) {
            return Screen::Empty;
        }
        let t = self.arm.enclose(&taylors2(x), true);
        let Some((hess, tasks)) = t.second.as_ref() else {
            return open;
        };
        let jac = nalgebra::SMatrix::<Taylor2<N>, 2, N>::from_fn(|i, j| t.jacobian[(i, j)]);
        let (mut rows, a) =
            scaled_reduced_hessian(&jac, &t.gradient, hess, [&tasks[0], &tasks[1]], pivot);
        rows.push(det(&a));
        judge2(&rows)
    }

    /// D = det(J Jᵀ) < δ over the whole box: by intervals, or where those cannot tell
    /// (some point of the box may have D < δ), by second-order models, which see the
    /// band's boxes near a singular configuration at several times their width.
    fn band(&self, x: &[Interval]) -> bool {
        let d = gram_det(&self.arm.enclose(&point(x), false).jacobian);
        if d.hi < self.delta {
            return true;
        }
        if d.lo >= self.delta {
            return false;
        }
        gram_det(&self.arm.enclose(&taylors2(x), false).jacobian)
            .bound()
            .hi
            < self.delta
    }

    fn eval(&self, x: &[Interval], pivot: Option<[usize; 2]>) -> Option<(Eval, [usize; 2])> {
        let d = N - 1;
        let e = self.arm.enclose(&jets(x), true);
        let jac = nalgebra::SMatrix::<J<N>, 2, N>::from_fn(|i, j| e.jacobian[(i, j)]);
        let pivot = match pivot {
            Some(p) => p,
            None => super::pivot::choose(&jac.map(|v| v.v))?,
        };
        let (hess, tasks) = e.second.as_ref()?;
        let (g, a) = scaled_reduced_hessian(&jac, &e.gradient, hess, [&tasks[0], &tasks[1]], pivot);
        let mut rows = g;
        rows.push(det(&a));
        let eval = Eval {
            f: rows.iter().map(|r| r.v).collect(),
            jac: rows.iter().flat_map(|r| r.d[..d].to_vec()).collect(),
        };
        Some((eval, pivot))
    }
}

#[cfg(test)]
mod tests {
    use super::det;

    #[test]
    fn cofactor_determinants() {
        assert_eq!(det::<f64>(&[vec![2.0]]), 2.0);
        assert_eq!(det::<f64>(&[vec![1.0, 2.0], vec![3.0, 4.0]]), -2.0);
        let a = vec![
            vec![2.0, 0.0, 1.0],
            vec![1.0, 3.0, 2.0],
            vec![1.0, 1.0, 1.0],
        ];
        assert_eq!(det::<f64>(&a), 2.0 * 1.0 - 0.0 + 1.0 * (1.0 - 3.0));
    }
}
