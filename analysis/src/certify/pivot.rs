//! The pivoted adjugate basis of J in any scalar, for position (m = 2) and pose (m = 3)
//! tasks, and the pivot whose minor is farthest from 0 over a box.
//!
//! For a pivot P of m columns, column f (f ∉ P) of Z_P is z_P = −adj(J_P) J_f, z_f =
//! det J_P, zero elsewhere: J Z_P = 0, and Z_P has full rank wherever det J_P ≠ 0.

use nalgebra::{SMatrix, SVector};
use nullspace_runtime::{Interval, Real};

/// The columns not in the pivot, ascending.
pub(crate) fn split_columns<const N: usize, const M: usize>(pivot: [usize; M]) -> Vec<usize> {
    (0..N).filter(|c| !pivot.contains(c)).collect()
}

/// det A and adj(A) v for an m × m matrix A, m = 2 or 3 (written out: the same
/// operations in every scalar, so the enclosures follow the f64 evaluation).
pub(crate) fn adjugate_times<T: Real, const M: usize>(
    a: &SMatrix<T, M, M>,
    v: &SVector<T, M>,
) -> (T, SVector<T, M>) {
    match M {
        2 => {
            let (p, q, r, s) = (a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]);
            // adj = [[s, −q], [−r, p]]
            let out = [s * v[0] - q * v[1], p * v[1] - r * v[0]];
            (p * s - q * r, SVector::from_fn(|i, _| out[i]))
        }
        3 => {
            // adj(A)'s rows are the cross products of A's columns: (a1 × a2, a2 × a0, a0 × a1)
            let col = |j: usize| [a[(0, j)], a[(1, j)], a[(2, j)]];
            let cross = |x: [T; 3], y: [T; 3]| {
                [
                    x[1] * y[2] - x[2] * y[1],
                    x[2] * y[0] - x[0] * y[2],
                    x[0] * y[1] - x[1] * y[0],
                ]
            };
            let dot = |x: [T; 3], y: [T; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
            let rows = [
                cross(col(1), col(2)),
                cross(col(2), col(0)),
                cross(col(0), col(1)),
            ];
            let vv = [v[0], v[1], v[2]];
            let det = dot(col(0), rows[0]);
            (det, SVector::from_fn(|i, _| dot(rows[i], vv)))
        }
        _ => unreachable!("a planar task has 2 or 3 coordinates"),
    }
}

/// J's columns `pivot` as an m × m matrix.
fn minor<T: Real, const M: usize, const N: usize>(
    jac: &SMatrix<T, M, N>,
    pivot: [usize; M],
) -> SMatrix<T, M, M> {
    SMatrix::from_fn(|i, j| jac[(i, pivot[j])])
}

/// The adjugate basis of J for `pivot` (n × r, column-major vectors), in any scalar.
pub(crate) fn pivoted_basis<T: Real, const M: usize, const N: usize>(
    jac: &SMatrix<T, M, N>,
    pivot: [usize; M],
) -> Vec<Vec<T>> {
    let jp = minor(jac, pivot);
    split_columns::<N, M>(pivot)
        .into_iter()
        .map(|f| {
            let (det, w) = adjugate_times(&jp, &SVector::from_fn(|i, _| jac[(i, f)]));
            let mut z = vec![T::from_f64(0.0); N];
            for (k, &c) in pivot.iter().enumerate() {
                z[c] = -w[k];
            }
            z[f] = det;
            z
        })
        .collect()
}

/// The rows where each column of Z_P can be nonzero: the pivot's and the column's own
/// free one. The basis is an exact 0 elsewhere, so sums over these are the whole sums,
/// without the zeros that an interval sum would round outward.
pub(crate) fn support<const N: usize, const M: usize>(pivot: [usize; M]) -> Vec<Vec<usize>> {
    split_columns::<N, M>(pivot)
        .into_iter()
        .map(|f| pivot.iter().copied().chain([f]).collect())
        .collect()
}

/// g = Z_Pᵀ∇C for the basis `z` of `pivot` ([`pivoted_basis`]), in any scalar.
pub(crate) fn reduced_gradient<T: Real, const M: usize, const N: usize>(
    z: &[Vec<T>],
    gradient: &SVector<T, N>,
    pivot: [usize; M],
) -> Vec<T> {
    z.iter()
        .zip(support::<N, M>(pivot))
        .map(|(zc, rows)| {
            rows.iter()
                .fold(T::from_f64(0.0), |s, &k| s + zc[k] * gradient[k])
        })
        .collect()
}

/// Every set of m columns out of n, ascending, in lexicographic order; without
/// allocating, since [`choose`] runs on every box the search screens.
fn pivots<const M: usize, const N: usize>() -> impl Iterator<Item = [usize; M]> {
    let mut next = Some(core::array::from_fn(|k| k));
    core::iter::from_fn(move || {
        let p: [usize; M] = next?;
        // the rightmost column that can still move right, then the rest packed after it
        next = (0..M).rev().find(|&k| p[k] < N - M + k).map(|k| {
            let mut q = p;
            q[k] += 1;
            for j in k + 1..M {
                q[j] = q[j - 1] + 1;
            }
            q
        });
        Some(p)
    })
}

/// The pivot whose m × m minor of J is farthest from 0 over the box, if one excludes 0.
pub(crate) fn choose<const M: usize, const N: usize>(
    jac: &SMatrix<Interval, M, N>,
) -> Option<[usize; M]> {
    let zero = SVector::<Interval, M>::from_fn(|_, _| Interval::point(0.0));
    let mut best: Option<([usize; M], f64)> = None;
    for p in pivots::<M, N>() {
        let m = adjugate_times(&minor(jac, p), &zero).0.mig();
        if m > 0.0 && best.is_none_or(|(_, b)| m > b) {
            best = Some((p, m));
        }
    }
    best.map(|(p, _)| p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J Z_P = 0 for every pivot of a random 3 × 5 and 2 × 4 matrix, and det matches
    /// nalgebra's.
    #[test]
    fn the_basis_is_in_the_null_space() {
        let j3 = SMatrix::<f64, 3, 5>::from_fn(|i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
        for p in pivots::<3, 5>() {
            let (det, _) = adjugate_times(&minor(&j3, p), &SVector::zeros());
            assert!((det - minor(&j3, p).determinant()).abs() < 1e-12);
            for z in pivoted_basis(&j3, p) {
                let jz = j3 * SVector::<f64, 5>::from_column_slice(&z);
                assert!(jz.norm() < 1e-12, "{p:?}: {jz}");
            }
        }
        assert_eq!(pivots::<3, 5>().count(), 10);
        let j2 = SMatrix::<f64, 2, 4>::from_fn(|i, j| ((i * 5 + j * 2) as f64 * 0.61).cos());
        for p in pivots::<2, 4>() {
            for z in pivoted_basis(&j2, p) {
                assert!((j2 * SVector::<f64, 4>::from_column_slice(&z)).norm() < 1e-12);
            }
        }
    }
}
