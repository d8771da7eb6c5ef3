//! Dense kernels for statically sized matrices that nalgebra's decompositions
//! do not offer for generic const dimensions: a pivoted solve and Jacobi eigenvalues.

use nalgebra::{SMatrix, SVector};

/// Solves A X = B by Gaussian elimination with partial pivoting; `None` if a pivot
/// is exactly zero or the result is not finite.
///
/// # Example
/// ```
/// use nalgebra::{SMatrix, SVector};
/// let a = SMatrix::<f64, 2, 2>::new(0.0, 1.0, 2.0, 0.0);
/// let x = nullspace_runtime::linalg::solve(&a, &SVector::<f64, 2>::new(3.0, 4.0)).unwrap();
/// assert_eq!((x[0], x[1]), (2.0, 3.0));
/// ```
pub fn solve<const K: usize, const C: usize>(
    a: &SMatrix<f64, K, K>,
    b: &SMatrix<f64, K, C>,
) -> Option<SMatrix<f64, K, C>> {
    let (mut a, mut b) = (*a, *b);
    for col in 0..K {
        let pivot = (col..K).max_by(|&i, &j| a[(i, col)].abs().total_cmp(&a[(j, col)].abs()))?;
        if a[(pivot, col)] == 0.0 {
            return None;
        }
        a.swap_rows(col, pivot);
        b.swap_rows(col, pivot);
        for row in col + 1..K {
            let f = a[(row, col)] / a[(col, col)];
            for c in col..K {
                a[(row, c)] -= f * a[(col, c)];
            }
            for c in 0..C {
                b[(row, c)] -= f * b[(col, c)];
            }
        }
    }
    for col in (0..K).rev() {
        for c in 0..C {
            let mut s = b[(col, c)];
            for k in col + 1..K {
                s -= a[(col, k)] * b[(k, c)];
            }
            b[(col, c)] = s / a[(col, col)];
        }
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

/// Eigenvalues of a symmetric matrix (its symmetric part is used), ascending, by cyclic Jacobi rotations.
///
/// # Example
/// ```
/// use nalgebra::SMatrix;
/// let e = nullspace_runtime::linalg::symmetric_eigenvalues(&SMatrix::<f64, 2, 2>::new(2.0, 1.0, 1.0, 2.0));
/// assert!((e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12);
/// ```
pub fn symmetric_eigenvalues<const K: usize>(a: &SMatrix<f64, K, K>) -> SVector<f64, K> {
    let mut a = (a + a.transpose()) * 0.5;
    // Quadratic convergence: 50 sweeps is far more than any K ≤ 12 needs.
    for _ in 0..50 {
        let off: f64 = (0..K)
            .flat_map(|i| (0..K).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[(i, j)].powi(2))
            .sum();
        if off <= f64::EPSILON.powi(2) * a.norm_squared() || !off.is_finite() {
            break;
        }
        for p in 0..K {
            for q in p + 1..K {
                if a[(p, q)] == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * a[(p, q)]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..K {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..K {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut e = a.diagonal();
    e.as_mut_slice().sort_by(f64::total_cmp);
    e
}
