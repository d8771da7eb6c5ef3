//! What the workspace's tests share, written once: the relative error every comparison
//! uses, central differences, and a uniform draw from a proptest runner. Dev-only
//! (`publish = false`).
//!
//! # Example
//! ```
//! use nullspace_testkit::relative_error;
//! assert_eq!(relative_error(&[1.0, 2.0], &[1.0, 2.0], 1.0), 0.0);
//! assert!(relative_error(&[f64::NAN], &[1.0], 1.0).is_nan()); // never reads as agreement
//! ```

use nalgebra::{SMatrix, SVector};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;

/// ‖a − b‖ / max(‖b‖, floor) over the entries; NaN if either holds a NaN, so that a
/// check `relative_error(..) < tol` fails on it.
pub fn relative_error(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len(), "compared quantities differ in size");
    if a.iter().chain(b).any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    let nb = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / nb.max(floor)
}

/// ‖a − b‖_F ≤ rel·‖b‖_F + abs (false with a NaN anywhere).
///
/// # Example
/// ```
/// use nalgebra::SMatrix;
/// let a = SMatrix::<f64, 2, 2>::identity();
/// assert!(nullspace_testkit::close(&(a * (1.0 + 1e-12)), &a, 1e-10, 0.0));
/// ```
pub fn close<const A: usize, const B: usize>(
    a: &SMatrix<f64, A, B>,
    b: &SMatrix<f64, A, B>,
    rel: f64,
    abs: f64,
) -> bool {
    (a - b).norm() <= rel * b.norm() + abs
}

/// Central differences of a vector function: column l is ∂f/∂θ_l.
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// let j = nullspace_testkit::fd_jacobian(|q: &SVector<f64, 2>| SVector::<f64, 1>::new(q[0] * q[1]), &SVector::from([2.0, 3.0]), 1e-6);
/// assert!((j[(0, 0)] - 3.0).abs() < 1e-8 && (j[(0, 1)] - 2.0).abs() < 1e-8);
/// ```
pub fn fd_jacobian<const N: usize, const K: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, K>,
    q: &SVector<f64, N>,
    h: f64,
) -> SMatrix<f64, K, N> {
    let mut out = SMatrix::<f64, K, N>::zeros();
    for l in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[l] += h;
        qm[l] -= h;
        out.set_column(l, &((f(&qp) - f(&qm)) / (2.0 * h)));
    }
    out
}

/// Central differences with Richardson extrapolation, (4·D(h/2) − D(h))/3: the h² term
/// of the truncation error cancels, so a function with large third derivatives (near a
/// singularity) is differentiated to O(h⁴) where [`fd_jacobian`] is O(h²).
///
/// # Example
/// ```
/// use nalgebra::SVector;
/// let f = |q: &SVector<f64, 1>| SVector::<f64, 1>::new((10.0 * q[0]).sin());
/// let q = SVector::from([0.3]);
/// let exact = 10.0 * 3.0f64.cos();
/// let plain = nullspace_testkit::fd_jacobian(f, &q, 1e-3)[0];
/// let rich = nullspace_testkit::fd_jacobian_richardson(f, &q, 1e-3)[0];
/// assert!((rich - exact).abs() < 1e-3 * (plain - exact).abs());
/// ```
pub fn fd_jacobian_richardson<const N: usize, const K: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, K>,
    q: &SVector<f64, N>,
    h: f64,
) -> SMatrix<f64, K, N> {
    (fd_jacobian(&f, q, h / 2.0) * 4.0 - fd_jacobian(&f, q, h)) / 3.0
}

/// A uniform draw from [lo, hi) by `runner`'s generator.
pub fn uniform(runner: &mut TestRunner, lo: f64, hi: f64) -> f64 {
    (lo..hi)
        .new_tree(runner)
        .expect("a non-empty range")
        .current()
}
