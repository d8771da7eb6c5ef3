//! Small determinants over column subsets of J: Cauchy–Binet for D and the
//! adjugate (generalised cross product) null basis with its derivatives.

use nalgebra::{SMatrix, SVector};

/// Determinant of the k×k matrix `entry(row, col)`, k = `size` ≤ 3, by cofactor expansion.
fn det_small(size: usize, entry: &dyn Fn(usize, usize) -> f64) -> f64 {
    let e = entry;
    match size {
        1 => e(0, 0),
        2 => e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0),
        3 => {
            e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
                - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
                + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
        }
        _ => unreachable!("task dimension is 2 or 3 (checked by Dims)"),
    }
}

/// det of the square submatrix J[:, cols] (`cols`: m distinct column indices).
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors::det_cols};
/// let j = SMatrix::<f64, 2, 3>::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
/// assert_eq!(det_cols(&j, &[0, 2]), 1.0 * 6.0 - 3.0 * 4.0);
/// ```
pub fn det_cols<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>, cols: &[usize]) -> f64 {
    det_small(M, &|r, c| j[(r, cols[c])])
}

/// ∂/∂θ_l of det J[:, cols], from the task Hessians (∂J_{i,c}/∂θ_l = (∇²F_i)_{c,l}):
/// the sum over columns of the determinant with that column differentiated.
fn det_cols_derivative<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    hessians: &[SMatrix<f64, N, N>; M],
    cols: &[usize],
    l: usize,
) -> f64 {
    (0..M)
        .map(|d| {
            det_small(M, &|r, c| {
                if c == d {
                    hessians[r][(cols[c], l)]
                } else {
                    j[(r, cols[c])]
                }
            })
        })
        .sum()
}

/// Calls `visit` with every increasing M-subset of 0..N.
fn for_each_subset<const M: usize, const N: usize>(mut visit: impl FnMut(&[usize])) {
    let mut idx: [usize; M] = core::array::from_fn(|i| i);
    if M > N {
        return;
    }
    loop {
        visit(&idx);
        let Some(p) = (0..M).rev().find(|&p| idx[p] < N - M + p) else {
            return;
        };
        idx[p] += 1;
        for q in p + 1..M {
            idx[q] = idx[q - 1] + 1;
        }
    }
}

/// D = det(J Jᵀ) = Σ over m-column subsets S of det(J[:, S])² (Cauchy–Binet).
///
/// A sum of squares: it cannot go negative and keeps its relative accuracy
/// near singularities, where forming J Jᵀ first cancels catastrophically.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, minors};
/// let j = DhArm::paper().jacobian(&SVector::from([0.1, 0.7, -0.4]));
/// let direct = (j * j.transpose()).determinant();
/// assert!((minors::det_jjt(&j) - direct).abs() < 1e-10 * direct);
/// ```
pub fn det_jjt<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> f64 {
    let mut d = 0.0;
    for_each_subset::<M, N>(|cols| {
        let m = det_cols(j, cols);
        d += m * m;
    });
    d
}

/// The m pivot columns of a null basis, increasing (the first M entries are used).
pub(crate) type Pivot = [usize; 3];

/// The pivot of Eq. 11: the first m columns, J_m.
pub(crate) const FIRST_COLUMNS: Pivot = [0, 1, 2];

/// The columns of the pivot followed by the k-th column outside it (in increasing order).
fn block_columns<const M: usize, const N: usize>(pivot: &Pivot, k: usize) -> [usize; 4] {
    let mut s = [0; 4];
    s[..M].copy_from_slice(&pivot[..M]);
    s[M] = (0..N)
        .filter(|c| !pivot[..M].contains(c))
        .nth(k)
        .expect("R = N − M columns lie outside the pivot");
    s
}

/// The m columns whose minor |det J[:, P]| is largest (the first such subset on a tie):
/// the pivot of [`pivoted_null_basis`]. Some minor is nonzero wherever J has full rank
/// (Cauchy–Binet: D is their sum of squares), so that basis has full rank there.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors};
/// // the first two columns are parallel: the best pivot avoids them
/// let j = SMatrix::<f64, 2, 4>::new(1.0, 2.0, 0.0, 0.3, 1.0, 2.0, 1.0, -0.2);
/// assert_eq!(minors::best_pivot::<2, 4>(&j)[..2], [1, 2]);
/// ```
pub fn best_pivot<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> [usize; 3] {
    let (mut best, mut size) = (FIRST_COLUMNS, -1.0);
    for_each_subset::<M, N>(|cols| {
        let d = det_cols(j, cols).abs();
        if d > size {
            size = d;
            best[..M].copy_from_slice(cols);
        }
    });
    best
}

/// det(J_m)·Z of Eq. 11: column k is the generalised cross product of the
/// columns of J_m and the k-th redundant column, v_{s_i} = (−1)^{i+m+1} det J[:, S∖s_i].
///
/// A polynomial in the entries of J, so smooth everywhere; for R = 1 it is the
/// vector of signed m×m minors, of length exactly H, and nonzero wherever J has full rank.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, minors};
/// let arm = DhArm::paper();
/// let q = SVector::from([0.1, 0.7, -0.4]);
/// let (j, z) = (arm.jacobian(&q), minors::adjugate_null_basis::<3, 2, 1>(&arm.jacobian(&q)));
/// assert!((j * z).norm() < 1e-12);
/// assert!((z.norm() - arm.manipulability(&q)).abs() < 1e-12); // |Z_adj| = H for r = 1
/// ```
pub fn adjugate_null_basis<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
) -> SMatrix<f64, N, R> {
    adjugate_columns::<N, M, R>(&FIRST_COLUMNS, |cols| det_cols(j, cols))
}

/// [`adjugate_null_basis`] with the pivot `pivot` in place of J_m: column k is the
/// generalised cross product of the pivot's columns and the k-th column outside it, so
/// its pivot rows are adj(J_P) J_{:,k} and its k-th free row is −det J_P. A basis
/// wherever det J_P ≠ 0; with [`best_pivot`], wherever J has full rank.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors};
/// // J_m = J[:, 0..2] is singular here, so the adjugate basis loses rank; the pivoted one does not
/// let j = SMatrix::<f64, 2, 4>::new(1.0, 2.0, 0.0, 0.3, 1.0, 2.0, 1.0, -0.2);
/// let fixed = minors::adjugate_null_basis::<4, 2, 2>(&j);
/// let pivoted = minors::pivoted_null_basis::<4, 2, 2>(&j, &minors::best_pivot::<2, 4>(&j));
/// assert!((j * pivoted).norm() < 1e-12);
/// assert!((fixed.transpose() * fixed).determinant().abs() < 1e-12);
/// assert!((pivoted.transpose() * pivoted).determinant() > 1e-2);
/// ```
pub fn pivoted_null_basis<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
    pivot: &[usize; 3],
) -> SMatrix<f64, N, R> {
    adjugate_columns::<N, M, R>(pivot, |cols| det_cols(j, cols))
}

/// ∂/∂θ_l of [`adjugate_null_basis`], one n×r matrix per joint l.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, minors};
/// let arm = DhArm::paper();
/// let q = SVector::from([0.1, 0.7, -0.4]);
/// let dz = minors::adjugate_null_basis_derivatives::<3, 2, 1>(&arm.jacobian(&q), &arm.task_hessians(&q));
/// // ∂Z/∂θ_2 against a central difference.
/// let h = 1e-6;
/// let (mut qp, mut qm) = (q, q);
/// qp[1] += h;
/// qm[1] -= h;
/// let fd = (arm.adjugate_null_basis(&qp) - arm.adjugate_null_basis(&qm)) / (2.0 * h);
/// assert!((dz[1] - fd).norm() < 1e-6);
/// ```
pub fn adjugate_null_basis_derivatives<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
    hessians: &[SMatrix<f64, N, N>; M],
) -> [SMatrix<f64, N, R>; N] {
    pivoted_null_basis_derivatives(j, hessians, &FIRST_COLUMNS)
}

/// ∂/∂θ_l of [`pivoted_null_basis`] with the pivot held, one n×r matrix per joint l.
pub fn pivoted_null_basis_derivatives<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
    hessians: &[SMatrix<f64, N, N>; M],
    pivot: &[usize; 3],
) -> [SMatrix<f64, N, R>; N] {
    core::array::from_fn(|l| {
        adjugate_columns::<N, M, R>(pivot, |cols| det_cols_derivative(j, hessians, cols, l))
    })
}

/// Fills the generalised cross products, with `minor(cols)` standing for det J[:, cols]
/// or a derivative of it (both are linear in the same signed minors).
fn adjugate_columns<const N: usize, const M: usize, const R: usize>(
    pivot: &Pivot,
    minor: impl Fn(&[usize]) -> f64,
) -> SMatrix<f64, N, R> {
    let mut z = SMatrix::<f64, N, R>::zeros();
    for k in 0..R {
        let s = block_columns::<M, N>(pivot, k);
        for i in 0..=M {
            let rest = complement::<M>(&s, i);
            let sign = if (i + M + 1).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            z[(s[i], k)] = sign * minor(&rest[..M]);
        }
    }
    z
}

/// S without its i-th element (the first M entries of the result).
fn complement<const M: usize>(s: &[usize; 4], i: usize) -> [usize; 3] {
    let mut out = [0; 3];
    let mut w = 0;
    for (p, &c) in s.iter().take(M + 1).enumerate() {
        if p != i {
            out[w] = c;
            w += 1;
        }
    }
    out
}

/// det J_m, the determinant of the first m columns (the denominator of Eq. 11).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, minors};
/// let j = DhArm::paper().jacobian(&SVector::from([0.1, 0.7, -0.4]));
/// let jm = j.fixed_view::<2, 2>(0, 0).into_owned();
/// assert!((minors::det_jm(&j) - jm.determinant()).abs() < 1e-12);
/// ```
pub fn det_jm<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> f64 {
    det_cols(j, &FIRST_COLUMNS[..M])
}

/// The gradient of det J_m, used where Eq. 11's Z is differentiated.
pub(crate) fn det_jm_gradient<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    hessians: &[SMatrix<f64, N, N>; M],
) -> SVector<f64, N> {
    SVector::from_fn(|l, _| det_cols_derivative(j, hessians, &FIRST_COLUMNS[..M], l))
}

/// H/‖J‖_F^m, about σ_min/σ_max of J and free of the arm's scale: how far from a
/// kinematic singularity J is (0 for J = 0). The safe layer and the maps compare it
/// with their thresholds.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors::kinematic_ratio};
/// let j = SMatrix::<f64, 2, 3>::new(2.0, 0.0, 0.0, 0.0, 2.0, 0.0);
/// assert!((kinematic_ratio(&j) - 0.5).abs() < 1e-15); // H = 4, ‖J‖² = 8
/// assert_eq!(kinematic_ratio(&SMatrix::<f64, 2, 3>::zeros()), 0.0);
/// ```
pub fn kinematic_ratio<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> f64 {
    let scale = crate::math::powi(j.norm(), M as i32);
    if scale > 0.0 {
        crate::math::sqrt(det_jjt(j)) / scale
    } else {
        0.0
    }
}

/// |det J_m|/‖J_m‖_F^m for J_m the first m columns: how far Eq. 11's fixed-pivot basis is
/// from its poles, free of the arm's scale (0 for J_m = 0). The safe layer compares it with
/// [`Tolerances::minor`](crate::Tolerances::minor).
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors::minor_ratio};
/// let j = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 5.0, 0.0, 1.0, 5.0);
/// assert!((minor_ratio(&j) - 0.5).abs() < 1e-15); // det 1, ‖J_m‖² = 2
/// assert_eq!(minor_ratio(&SMatrix::<f64, 2, 3>::zeros()), 0.0);
/// ```
pub fn minor_ratio<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> f64 {
    let scale = crate::math::powi(j.fixed_view::<M, M>(0, 0).norm(), M as i32);
    if scale > 0.0 {
        det_jm(j).abs() / scale
    } else {
        0.0
    }
}

/// σ_min/σ_max of J's position rows (the first two), from the 2×2 Gram matrix's
/// eigenvalues: 1 where the singular values are equal, 0 at a kinematic singularity
/// (and for J = 0).
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors::position_inverse_condition};
/// let j = SMatrix::<f64, 2, 3>::new(2.0, 0.0, 0.0, 0.0, 1.0, 0.0);
/// assert!((position_inverse_condition(&j) - 0.5).abs() < 1e-15);
/// ```
pub fn position_inverse_condition<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> f64 {
    let dot = |a: usize, b: usize| (0..N).map(|k| j[(a, k)] * j[(b, k)]).sum::<f64>();
    let (a, b, c) = (dot(0, 0), dot(0, 1), dot(1, 1));
    let disc = crate::math::sqrt((a - c) * (a - c) + 4.0 * b * b);
    let max = 0.5 * (a + c + disc);
    if max > 0.0 {
        crate::math::sqrt(((a * c - b * b) / max).max(0.0) / max)
    } else {
        0.0
    }
}

/// Whether [`kinematic_ratio`] ≤ `threshold`, for a caller that already has D = det(J Jᵀ)
/// (a map cell): H ≤ threshold·‖J‖^m, without the ratio's division and, for m = 2, a root.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, minors::{det_jjt, in_kinematic_band}};
/// let j = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1e-9, 0.0);
/// assert!(in_kinematic_band(det_jjt(&j), &j, 1e-6));
/// let j = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
/// assert!(!in_kinematic_band(det_jjt(&j), &j, 1e-6));
/// ```
#[cfg(feature = "std")]
pub fn in_kinematic_band<const M: usize, const N: usize>(
    d: f64,
    j: &SMatrix<f64, M, N>,
    threshold: f64,
) -> bool {
    let norm2 = j.norm_squared();
    let scale = if M == 2 {
        norm2
    } else {
        norm2 * crate::math::sqrt(norm2)
    };
    crate::math::sqrt(d) <= threshold * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_all_visited_once() {
        let mut seen = Vec::new();
        for_each_subset::<3, 5>(|s| seen.push(s.to_vec()));
        assert_eq!(seen.len(), 10);
        assert_eq!(seen.first().unwrap(), &vec![0, 1, 2]);
        assert_eq!(seen.last().unwrap(), &vec![2, 3, 4]);
    }

    #[test]
    fn cauchy_binet_matches_the_definition() {
        let j = SMatrix::<f64, 3, 5>::from_fn(|r, c| {
            ((r * 7 + c * 3) % 5) as f64 - 1.7 + 0.1 * c as f64
        });
        let direct = (j * j.transpose()).determinant();
        assert!((det_jjt(&j) - direct).abs() <= 1e-9 * direct.abs().max(1.0));
    }

    #[test]
    fn adjugate_basis_is_det_jm_times_eq11() {
        let j = SMatrix::<f64, 2, 4>::new(1.0, 2.0, -0.5, 0.3, 0.7, -1.1, 2.0, 0.9);
        let z = adjugate_null_basis::<4, 2, 2>(&j);
        assert!((j * z).norm() < 1e-12);
        let d = det_jm(&j);
        // the lower block of det(J_m)·Z is −det(J_m)·I.
        assert!((z[(2, 0)] + d).abs() < 1e-12 && z[(3, 0)].abs() < 1e-12);
        assert!((z[(3, 1)] + d).abs() < 1e-12 && z[(2, 1)].abs() < 1e-12);
    }
}
