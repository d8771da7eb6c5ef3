//! Dense kernels for statically sized matrices that nalgebra's decompositions
//! do not offer for generic const dimensions: a pivoted solve and Jacobi eigenvalues.

use nalgebra::{SMatrix, SVector};

use crate::math::sqrt;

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
            .map(|(i, j)| a[(i, j)] * a[(i, j)])
            .sum();
        if off <= f64::EPSILON * f64::EPSILON * a.norm_squared() || !off.is_finite() {
            break;
        }
        for p in 0..K {
            for q in p + 1..K {
                if a[(p, q)] == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * a[(p, q)]);
                let t = theta.signum() / (theta.abs() + sqrt(theta * theta + 1.0));
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / sqrt(t * t + 1.0);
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
    e.as_mut_slice().sort_unstable_by(f64::total_cmp);
    e
}

/// Singular values of an R×C matrix (R ≤ C), descending, by one-sided Jacobi
/// rotations on the rows: accurate to working precision even for tiny σ, which
/// the eigenvalues of A Aᵀ are not.
///
/// # Example
/// ```
/// use nalgebra::SMatrix;
/// let s = nullspace_runtime::linalg::singular_values(&SMatrix::<f64, 2, 3>::new(3.0, 0.0, 0.0, 0.0, 4.0, 0.0));
/// assert!((s[0] - 4.0).abs() < 1e-12 && (s[1] - 3.0).abs() < 1e-12);
/// ```
pub fn singular_values<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>) -> SVector<f64, R> {
    let mut u = *a;
    for _ in 0..60 {
        let mut rotated = false;
        for p in 0..R {
            for q in p + 1..R {
                let alpha = u.row(p).norm_squared();
                let beta = u.row(q).norm_squared();
                let gamma = u.row(p).dot(&u.row(q));
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * sqrt(alpha * beta) {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + sqrt(1.0 + zeta * zeta));
                let t = if zeta == 0.0 { 1.0 } else { t };
                let c = 1.0 / sqrt(1.0 + t * t);
                let s = c * t;
                for k in 0..C {
                    let (x, y) = (u[(p, k)], u[(q, k)]);
                    u[(p, k)] = c * x - s * y;
                    u[(q, k)] = s * x + c * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let mut s = SVector::<f64, R>::from_fn(|i, _| u.row(i).norm());
    s.as_mut_slice().sort_unstable_by(|x, y| y.total_cmp(x));
    s
}

/// The minimum-norm solution of A x = b for a full-row-rank R×C matrix A (R ≤ C):
/// x = Aᵀ (A Aᵀ)⁻¹ b. `None` where A Aᵀ is singular.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, SVector, linalg};
/// let a = SMatrix::<f64, 1, 2>::new(1.0, 1.0);
/// let x = linalg::min_norm_solve(&a, &SVector::from([2.0])).unwrap();
/// assert!((x - SVector::from([1.0, 1.0])).norm() < 1e-12);
/// ```
pub fn min_norm_solve<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SVector<f64, R>,
) -> Option<SVector<f64, C>> {
    solve(&(a * a.transpose()), b).map(|w| a.transpose() * w)
}

/// Z L⁻ᵀ with ZᵀZ = LLᵀ: an orthonormal basis of Z's column space (`None` where Z loses
/// rank). The one orthonormal null basis: from the adjugate or pivoted Z it is
/// independent of the pivot up to a rotation, so ZᵀBZ's eigenvalues (the principal
/// curvatures) and σ(ZᵀBZ) are the same from either.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SMatrix, SVector, linalg};
/// let (arm, q) = (DhArm::<4, 2, 2>::new(nullspace_runtime::Task::Position, [nullspace_runtime::Joint::revolute(1.0); 4]).unwrap(), SVector::from([0.3, 1.2, -0.7, 0.4]));
/// let z = linalg::orthonormal_columns(&arm.null_basis(&q)).unwrap();
/// assert!((z.transpose() * z - SMatrix::<f64, 2, 2>::identity()).norm() < 1e-12);
/// assert!((arm.jacobian(&q) * z).norm() < 1e-12);
/// ```
pub fn orthonormal_columns<const N: usize, const R: usize>(
    z: &SMatrix<f64, N, R>,
) -> Option<SMatrix<f64, N, R>> {
    let l = nalgebra::Cholesky::new(z.transpose() * z)?.l();
    Some(z * l.try_inverse()?.transpose())
}
