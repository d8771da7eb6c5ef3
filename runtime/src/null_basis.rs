//! Null bases of J (Eq. 11 and its smooth forms) and their derivatives along θ.

use nalgebra::{SMatrix, SVector};

use crate::minors;

/// Which basis of the null space of J an analysis uses.
///
/// | kind | formula | valid where | smooth |
/// |---|---|---|---|
/// | `Eq11` | [J_m⁻¹ J_r ; −I] (Eq. 11) | det J_m ≠ 0 | no: a pole and a sign flip across det J_m = 0 |
/// | `Adjugate` | det(J_m)·Z = [adj(J_m) J_r ; −det(J_m) I] | a basis where rank J = m (R = 1) or det J_m ≠ 0 (R > 1) | yes, polynomial in J |
/// | `Unit` | each `Adjugate` column scaled to length 1 | every column nonzero: for R = 1, wherever H > 0 | yes, where valid |
/// | `Pivoted` | `Adjugate` with the largest m×m minor J_P as pivot ([`minors::best_pivot`]) | wherever rank J = m | between pivot switches; for R = 1 it is `Adjugate` |
///
/// For R = 1 the adjugate column is the vector of signed m×m minors of J
/// (a generalised cross product) of length exactly H, so `Unit` is the unit
/// tangent of the self-motion manifold with one orientation everywhere.
/// Definiteness of ZᵀBZ does not depend on the basis (Sylvester's law of inertia).
///
/// For R > 1 the adjugate columns lose rank wherever det J_m = 0, although J has full
/// rank there: g = Zᵀ∇H = 0 gains a spurious branch and J_e = [J ; y] a spurious
/// singularity. `Pivoted` has neither: where two pivots P, P' are both valid,
/// Z_P' = Z_P M with M invertible, so g' = Mᵀg and, where g = 0, y' = Mᵀy — the same
/// MCL and the same extended-Jacobian flow, whichever pivot is used.
///
/// # Example
/// ```
/// use nullspace_runtime::{null_basis, DhArm, NullBasis, PlanarArm};
/// let arm = DhArm::paper();
/// let j = arm.jacobian(&[0.2, 0.9, -0.4].into());
/// let u = null_basis::compute::<3, 2, 1>(NullBasis::Unit, &j);
/// assert!((u.norm() - 1.0).abs() < 1e-12);
/// assert!((j * u).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum NullBasis {
    /// Eq. 11 exactly as printed.
    Eq11,
    /// det(J_m) times Eq. 11: the generalised cross product, smooth everywhere.
    Adjugate,
    /// `Adjugate` with unit-length columns: the arc-length tangent for R = 1.
    #[default]
    Unit,
    /// `Adjugate` pivoted on the largest m×m minor: a basis wherever J has full rank.
    Pivoted,
}

/// The pivot a basis of this kind uses at J.
fn pivot_of<const N: usize, const M: usize, const R: usize>(
    kind: NullBasis,
    j: &SMatrix<f64, M, N>,
) -> minors::Pivot {
    if kind == NullBasis::Pivoted && R > 1 {
        minors::best_pivot(j)
    } else {
        minors::FIRST_COLUMNS
    }
}

/// Z of Eq. 11 by solving J_m X = J_r (pivoted elimination); NaN entries where J_m is singular.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, null_basis};
/// let j = DhArm::paper().jacobian(&SVector::from([0.1, 0.7, -0.4]));
/// let z = null_basis::eq11::<3, 2, 1>(&j);
/// assert_eq!(z[2], -1.0); // the −I_r block
/// assert!((j * z).norm() < 1e-12);
/// ```
pub fn eq11<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
) -> SMatrix<f64, N, R> {
    let jm: SMatrix<f64, M, M> = j.fixed_view::<M, M>(0, 0).into_owned();
    let jr: SMatrix<f64, M, R> = j.fixed_view::<M, R>(0, M).into_owned();
    let top = crate::linalg::solve(&jm, &jr).unwrap_or_else(|| SMatrix::from_element(f64::NAN));
    let mut z = SMatrix::<f64, N, R>::zeros();
    z.fixed_view_mut::<M, R>(0, 0).copy_from(&top);
    for k in 0..R {
        z[(M + k, k)] = -1.0;
    }
    z
}

/// The null basis of the given kind at J.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, NullBasis, PlanarArm, SVector, null_basis};
/// let j = DhArm::paper().jacobian(&SVector::from([0.1, 0.7, -0.4]));
/// let z = null_basis::compute::<3, 2, 1>(NullBasis::Unit, &j);
/// assert!((z.norm() - 1.0).abs() < 1e-12 && (j * z).norm() < 1e-12);
/// ```
pub fn compute<const N: usize, const M: usize, const R: usize>(
    kind: NullBasis,
    j: &SMatrix<f64, M, N>,
) -> SMatrix<f64, N, R> {
    match kind {
        NullBasis::Eq11 => eq11(j),
        NullBasis::Adjugate => minors::adjugate_null_basis(j),
        NullBasis::Pivoted => minors::pivoted_null_basis(j, &pivot_of::<N, M, R>(kind, j)),
        NullBasis::Unit => {
            let mut v: SMatrix<f64, N, R> = minors::adjugate_null_basis(j);
            for mut col in v.column_iter_mut() {
                let len = col.norm();
                col /= len;
            }
            v
        }
    }
}

/// ∂Z/∂θ_l for every joint l, from J and the task Hessians (∂J_{i,:}/∂θ_l = row l of ∇²F_i).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, NullBasis, PlanarArm, SVector, null_basis};
/// let arm = DhArm::paper();
/// let q = SVector::from([0.1, 0.7, -0.4]);
/// let dz = null_basis::derivatives::<3, 2, 1>(NullBasis::Unit, &arm.jacobian(&q), &arm.task_hessians(&q));
/// // A unit basis stays unit: its derivatives are orthogonal to it.
/// let z = null_basis::compute::<3, 2, 1>(NullBasis::Unit, &arm.jacobian(&q));
/// assert!(dz.iter().all(|d| z.dot(d).abs() < 1e-12));
/// ```
pub fn derivatives<const N: usize, const M: usize, const R: usize>(
    kind: NullBasis,
    j: &SMatrix<f64, M, N>,
    hessians: &[SMatrix<f64, N, N>; M],
) -> [SMatrix<f64, N, R>; N] {
    let pivot = pivot_of::<N, M, R>(kind, j);
    let v: SMatrix<f64, N, R> = minors::pivoted_null_basis(j, &pivot);
    let dv = minors::pivoted_null_basis_derivatives::<N, M, R>(j, hessians, &pivot);
    match kind {
        NullBasis::Adjugate | NullBasis::Pivoted => dv,
        NullBasis::Eq11 => {
            // Z = V / d with d = det J_m.
            let d = minors::det_jm(j);
            let dd: SVector<f64, N> = minors::det_jm_gradient(j, hessians);
            core::array::from_fn(|l| dv[l] / d - v * (dd[l] / (d * d)))
        }
        NullBasis::Unit => core::array::from_fn(|l| {
            let mut out = SMatrix::<f64, N, R>::zeros();
            for k in 0..R {
                let len = v.column(k).norm();
                let u = v.column(k) / len;
                let dvk = dv[l].column(k);
                out.set_column(k, &((dvk - u * u.dot(&dvk)) / len));
            }
            out
        }),
    }
}
