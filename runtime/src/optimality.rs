//! The optimality quantities of Sections II–III: λ, B, ZᵀBZ, g, y, J_e and Eq. 14.
//!
//! Everything here is computed from an [`Evaluation`], so it runs unchanged on
//! generated solvers and on the num-dual reference.

use nalgebra::{SMatrix, SVector};

use crate::{Dims, Evaluation, NullBasis, null_basis};

/// What ZᵀBZ says about a point of the measure constraint locus (Eq. 10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
///
/// # Example
/// ```
/// use nullspace_runtime::{Extremum, SMatrix, classify};
/// assert_eq!(classify(&SMatrix::<f64, 1, 1>::new(-2.0), 1e-9), Extremum::Maximum);
/// ```
pub enum Extremum {
    /// ZᵀBZ negative definite: H has a strict local maximum along the self-motion manifold.
    Maximum,
    /// ZᵀBZ positive definite: a strict local minimum.
    Minimum,
    /// Eigenvalues of both signs (possible only for R ≥ 2): a saddle.
    Saddle,
    /// Some eigenvalue is zero within tolerance: an inflection (Eq. 12 boundary), undecided at second order.
    Degenerate,
}

/// The report's name, as serde writes it: `maximum`, `minimum`, `saddle`, `degenerate`.
///
/// # Example
/// ```
/// use nullspace_runtime::{Extremum, SMatrix, classify};
/// let kind = classify(&SMatrix::<f64, 2, 2>::new(-1.0, 0.0, 0.0, 2.0), 1e-9);
/// assert_eq!(kind.to_string(), "saddle");
/// ```
impl core::fmt::Display for Extremum {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // `pad`, so that width and alignment in format strings apply
        f.pad(match self {
            Extremum::Maximum => "maximum",
            Extremum::Minimum => "minimum",
            Extremum::Saddle => "saddle",
            Extremum::Degenerate => "degenerate",
        })
    }
}

/// J_e = [J ; y] (Eq. 13): the m rows of J over r more rows, n×n. With y = ∂g/∂θ it is
/// the extended Jacobian; tracing uses it with a tangent row to step along a manifold.
///
/// # Example
/// ```
/// use nullspace_runtime::{SMatrix, extended_jacobian};
/// let j = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
/// let y = SMatrix::<f64, 1, 3>::new(0.0, 0.0, 1.0);
/// assert_eq!(extended_jacobian(&j, &y), SMatrix::<f64, 3, 3>::identity());
/// ```
pub fn extended_jacobian<const N: usize, const M: usize, const R: usize>(
    j: &SMatrix<f64, M, N>,
    y: &SMatrix<f64, R, N>,
) -> SMatrix<f64, N, N> {
    let () = crate::Dims::<N, M, R>::CHECK;
    let mut je = SMatrix::<f64, N, N>::zeros();
    je.fixed_view_mut::<M, N>(0, 0).copy_from(j);
    je.fixed_view_mut::<R, N>(M, 0).copy_from(y);
    je
}

/// λ = (J Jᵀ)⁻¹ J ∇H, the multiplier of Eqs. 8–9 (λᵀ = ∇Hᵀ J⁺).
///
/// On the MCL ∇H = Jᵀλ exactly; elsewhere λ is the least-squares fit. NaN where J Jᵀ is singular.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, multiplier};
/// let arm = DhArm::paper();
/// let e = arm.evaluate(&SVector::from([0.1, 0.7, -0.4]));
/// let lambda = multiplier(&e);
/// // Eq. 8 projected: J(∇H − Jᵀλ) = 0.
/// assert!((e.jacobian * (e.criterion_gradient - e.jacobian.transpose() * lambda)).norm() < 1e-10);
/// ```
pub fn multiplier<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
) -> SVector<f64, M> {
    let jjt = e.jacobian * e.jacobian.transpose();
    let rhs = e.jacobian * e.criterion_gradient;
    crate::linalg::solve(&jjt, &rhs).unwrap_or_else(|| SVector::from_element(f64::NAN))
}

/// B = ∇²H − Σ λ_i ∇²F_i (Eq. 10, with the sign corrected).
///
/// The paper prints B = ∇²H **+** Σ λ_i ∇²F_i. Eqs. 4 and 8 give, along the
/// self-motion manifold, ∇Hᵀ dZ/dl = λᵀ J dZ/dl = −Σ λ_i Zᵀ∇²F_i Z, hence the minus
/// sign. The test `tests/suite/curvature.rs` confirms it by measuring d²H/dl² along traced
/// manifolds: with unit Z, d²H/dl² = ZᵀBZ holds with the minus sign, on and off the
/// MCL, and the printed sign misses by the size of the λ term.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, SVector, bordered_hessian, multiplier};
/// let e = DhArm::paper().evaluate(&SVector::from([0.1, 0.7, -0.4]));
/// let b = bordered_hessian(&e, &multiplier(&e));
/// assert!((b - b.transpose()).norm() < 1e-10); // symmetric
/// ```
pub fn bordered_hessian<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
    lambda: &SVector<f64, M>,
) -> SMatrix<f64, N, N> {
    let mut b = e.criterion_hessian;
    for (h, l) in e.task_hessians.iter().zip(lambda.iter()) {
        b -= h * *l;
    }
    b
}

/// Classifies a symmetric r×r reduced Hessian ZᵀBZ; eigenvalues within `tol` of 0 are degenerate.
///
/// # Example
/// ```
/// use nalgebra::SMatrix;
/// use nullspace_runtime::{classify, Extremum};
/// assert_eq!(classify(&SMatrix::<f64, 1, 1>::new(-2.0), 1e-9), Extremum::Maximum);
/// assert_eq!(classify(&SMatrix::<f64, 1, 1>::new(0.0), 1e-9), Extremum::Degenerate);
/// ```
pub fn classify<const R: usize>(reduced_hessian: &SMatrix<f64, R, R>, tol: f64) -> Extremum {
    let eig = crate::linalg::symmetric_eigenvalues(reduced_hessian);
    if eig.iter().any(|v| v.abs() <= tol || !v.is_finite()) {
        Extremum::Degenerate
    } else if eig.iter().all(|&v| v < 0.0) {
        Extremum::Maximum
    } else if eig.iter().all(|&v| v > 0.0) {
        Extremum::Minimum
    } else {
        Extremum::Saddle
    }
}

/// The optimality quantities at one configuration, for one choice of null basis.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm};
/// let arm = DhArm::paper();
/// let e = arm.evaluate(&[0.0, 1.2, 0.8].into());
/// let o = Optimality::new(&e, NullBasis::Unit);
/// assert!((e.jacobian * o.z).norm() < 1e-12);
/// // g is dH/dl along the unit tangent (Eq. 7).
/// assert!((o.g[0] - e.criterion_gradient.dot(&o.z.column(0))).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Optimality<const N: usize, const M: usize, const R: usize> {
    /// The basis used for Z, g and y.
    pub basis: NullBasis,
    /// Z, n×r.
    pub z: SMatrix<f64, N, R>,
    /// λ (Eq. 9).
    pub lambda: SVector<f64, M>,
    /// B (Eq. 10, sign corrected; see [`bordered_hessian`]).
    pub b: SMatrix<f64, N, N>,
    /// ZᵀBZ, r×r (Eq. 10); with `NullBasis::Unit` and R = 1 it equals d²H/dl².
    pub reduced_hessian: SMatrix<f64, R, R>,
    /// g = Zᵀ∇H (Eq. 7); g = 0 is the measure constraint locus (MCL).
    pub g: SVector<f64, R>,
    /// y = ∂g/∂θ, r×n (Eq. 13): the rows the extended Jacobian adds to J.
    pub y: SMatrix<f64, R, N>,
}

impl<const N: usize, const M: usize, const R: usize> Optimality<N, M, R> {
    /// Computes every quantity from one evaluation. Entries are non-finite where
    /// D = 0, or where the chosen basis is undefined (see [`NullBasis`]).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, SVector};
    /// let e = DhArm::paper().evaluate(&SVector::from([0.1, 0.7, -0.4]));
    /// let o = Optimality::new(&e, NullBasis::Adjugate);
    /// assert!((o.g[0] - o.z.column(0).dot(&e.criterion_gradient)).abs() < 1e-12); // Eq. 7
    /// ```
    pub fn new(e: &Evaluation<N, M, R>, basis: NullBasis) -> Self {
        let () = Dims::<N, M, R>::CHECK;
        let z = null_basis::compute::<N, M, R>(basis, &e.jacobian);
        let dz = null_basis::derivatives::<N, M, R>(basis, &e.jacobian, &e.task_hessians);
        let lambda = multiplier(e);
        let b = bordered_hessian(e, &lambda);
        let reduced_hessian = z.transpose() * b * z;
        let g = z.transpose() * e.criterion_gradient;
        // Eq. 13: y_{k,l} = ∂/∂θ_l (Z_kᵀ ∇H) = (∂Z_k/∂θ_l)ᵀ∇H + Z_kᵀ (∇²H)_{:,l}.
        let mut y = z.transpose() * e.criterion_hessian;
        for (l, dzl) in dz.iter().enumerate() {
            let col = dzl.transpose() * e.criterion_gradient;
            for k in 0..R {
                y[(k, l)] += col[k];
            }
        }
        Self {
            basis,
            z,
            lambda,
            b,
            reduced_hessian,
            g,
            y,
        }
    }

    /// J_e = [J ; y], the n×n extended Jacobian of the optimality-constraint method.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, SVector};
    /// let arm = DhArm::paper();
    /// let q = SVector::from([0.1, 0.7, -0.4]);
    /// let o = Optimality::new(&arm.evaluate(&q), NullBasis::Adjugate);
    /// let je = o.extended_jacobian(&arm.jacobian(&q)); // [J ; y], 3×3
    /// assert_eq!(je.row(2), o.y.row(0));
    /// ```
    pub fn extended_jacobian(&self, jacobian: &SMatrix<f64, M, N>) -> SMatrix<f64, N, N> {
        extended_jacobian(jacobian, &self.y)
    }

    /// Zᵀyᵀ (Eq. 14), r×r. With J of full rank, J_e is singular exactly when this
    /// is: an algorithmic singularity. On the MCL with unit Z and R = 1 it equals ZᵀBZ.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, SVector};
    /// let e = DhArm::paper().evaluate(&SVector::from([0.1, 0.7, -0.4]));
    /// let o = Optimality::new(&e, NullBasis::Unit);
    /// // Zᵀyᵀ is the curvature along the manifold where g = 0; here it is finite.
    /// assert!(o.eq14()[(0, 0)].is_finite());
    /// ```
    pub fn eq14(&self) -> SMatrix<f64, R, R> {
        self.z.transpose() * self.y.transpose()
    }

    /// The classification of ZᵀBZ, with eigenvalues below `rel_tol`·‖B‖·max‖Z_k‖² called
    /// degenerate (r = 1); for r > 1 from the principal curvatures, with those below
    /// `rel_tol`·‖B‖ degenerate, so that no basis — orthogonal or not — changes the class.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Extremum, NullBasis, Optimality, PlanarArm, SVector};
    /// let e = DhArm::paper().evaluate(&SVector::from([0.0, 1.2, 0.8]));
    /// assert_eq!(Optimality::new(&e, NullBasis::Unit).extremum(1e-9), Extremum::Maximum);
    /// ```
    pub fn extremum(&self, rel_tol: f64) -> Extremum {
        if R > 1 {
            let k = SMatrix::<f64, R, R>::from_diagonal(&self.principal_curvatures());
            return classify(&k, rel_tol * self.b.norm());
        }
        let zmax = self
            .z
            .column_iter()
            .map(|c| c.norm_squared())
            .fold(0.0, f64::max);
        classify(&self.reduced_hessian, rel_tol * self.b.norm() * zmax)
    }

    /// The eigenvalues of ZᵀBZ for an orthonormal basis of the null space, ascending.
    /// Where g = 0 they are the principal curvatures of H on the self-motion manifold
    /// (for r = 1, d²H/dl² in arc length); their signs give a critical point's class and
    /// Morse index in any basis. They are computed in [`Optimality::orthonormal`]'s basis,
    /// whatever basis Z this was computed with. NaN where Z is rank-deficient.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, Joint, NullBasis, Optimality, PlanarArm, SVector, Task};
    /// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
    /// let e = arm.evaluate(&SVector::from([0.1, 0.9, -0.6, 1.3]));
    /// // the same curvatures from the smooth and the Eq. 11 basis
    /// let (a, b) = (Optimality::new(&e, NullBasis::Adjugate), Optimality::new(&e, NullBasis::Eq11));
    /// let (ea, eb) = (a.principal_curvatures(), b.principal_curvatures());
    /// assert!((ea - eb).norm() < 1e-9 * (1.0 + ea.norm()));
    /// ```
    pub fn principal_curvatures(&self) -> SVector<f64, R> {
        self.orthonormal()
            .map_or(SVector::from_element(f64::NAN), |o| o.principal_curvatures)
    }

    /// The null space in its one orthonormal basis ([`linalg::orthonormal_columns`](crate::linalg::orthonormal_columns)
    /// of Z), with ZᵀBZ and its eigenvalues there: what the principal curvatures and the
    /// algorithmic margin are read from. `None` where Z is rank-deficient.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, NullBasis, Optimality, PlanarArm, SVector};
    /// let e = DhArm::paper().evaluate(&SVector::from([0.1, 0.7, -0.4]));
    /// let o = Optimality::new(&e, NullBasis::Adjugate);
    /// let frame = o.orthonormal().unwrap();
    /// assert!((frame.z.norm() - 1.0).abs() < 1e-12);
    /// assert_eq!(frame.principal_curvatures[0], frame.reduced_hessian[(0, 0)]); // r = 1
    /// ```
    pub fn orthonormal(&self) -> Option<Orthonormal<N, R>> {
        Orthonormal::new(&self.z, &self.b)
    }
}

/// The null space in an orthonormal basis Z, with ZᵀBZ and its eigenvalues, the
/// principal curvatures ([`Optimality::orthonormal`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orthonormal<const N: usize, const R: usize> {
    /// Z with orthonormal columns spanning the null space of J.
    pub z: SMatrix<f64, N, R>,
    /// ZᵀBZ in this basis (Eq. 10).
    pub reduced_hessian: SMatrix<f64, R, R>,
    /// Its eigenvalues, ascending.
    pub principal_curvatures: SVector<f64, R>,
}

impl<const N: usize, const R: usize> Orthonormal<N, R> {
    /// The one routine: any basis `z` of the null space orthonormalised, then ZᵀBZ and its
    /// eigenvalues there.
    fn new(z: &SMatrix<f64, N, R>, b: &SMatrix<f64, N, N>) -> Option<Self> {
        let z = crate::linalg::orthonormal_columns(z)?;
        let reduced_hessian = z.transpose() * b * z;
        Some(Self {
            z,
            reduced_hessian,
            principal_curvatures: crate::linalg::symmetric_eigenvalues(&reduced_hessian),
        })
    }
}

/// The principal curvatures at one evaluation with the given basis, without g, y or the
/// basis's derivatives ([`Optimality::principal_curvatures`] for less work).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, NullBasis, Optimality, PlanarArm, SVector, Task, principal_curvatures};
/// let arm = DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap();
/// let e = arm.evaluate(&SVector::from([0.1, 0.9, -0.6, 1.3]));
/// let k = principal_curvatures(&e, NullBasis::Pivoted);
/// assert!((k - Optimality::new(&e, NullBasis::Unit).principal_curvatures()).norm() < 1e-9);
/// ```
pub fn principal_curvatures<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
    basis: NullBasis,
) -> SVector<f64, R> {
    let z = null_basis::compute::<N, M, R>(basis, &e.jacobian);
    Orthonormal::new(&z, &bordered_hessian(e, &multiplier(e)))
        .map_or(SVector::from_element(f64::NAN), |o| o.principal_curvatures)
}
