//! The trait every planar arm implements: generated solvers and the num-dual reference alike.

use nalgebra::{SMatrix, SVector};

use crate::{DhArm, DhError, JointKind, Quantity, Real};

/// Every kinematic quantity at one configuration, as returned by [`PlanarArm::evaluate`].
///
/// Fields follow the paper's notation (Eqs. 3, 4, 11, 15). Where a quantity is
/// undefined the field holds what the raw method documents (non-finite values);
/// [`SafeArm::try_evaluate`](crate::SafeArm::try_evaluate) turns that into an error.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm};
/// let arm = DhArm::paper();
/// let e = arm.evaluate(&[0.3, 1.0, -0.5].into());
/// assert!((e.manipulability - e.det_jjt.sqrt()).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation<const N: usize, const M: usize, const R: usize, T = f64> {
    /// Task coordinates f(θ): (x, y) or (x, y, φ).
    pub position: SVector<T, M>,
    /// J = ∂f/∂θ (Eq. 3).
    pub jacobian: SMatrix<T, M, N>,
    /// ∇²F_i, one n×n Hessian per task coordinate (Eqs. 2, 4).
    pub task_hessians: [SMatrix<T, N, N>; M],
    /// D = det(J Jᵀ).
    pub det_jjt: T,
    /// H = sqrt(D) (Eq. 15).
    pub manipulability: T,
    /// ∇H; not finite where D = 0.
    pub manipulability_gradient: SVector<T, N>,
    /// ∇²H; not finite where D = 0.
    pub manipulability_hessian: SMatrix<T, N, N>,
    /// The criterion H(θ) (Eq. 5); the manipulability unless the arm chose another.
    pub criterion: T,
    /// Its gradient; not finite where the criterion is not differentiable.
    pub criterion_gradient: SVector<T, N>,
    /// Its Hessian; not finite where the criterion is not differentiable.
    pub criterion_hessian: SMatrix<T, N, N>,
    /// Z of Eq. 11; not finite where det J_m = 0.
    pub null_basis: SMatrix<T, N, R>,
}

/// A matrix's entries row by row, as the [`Quantity`] table flattens them.
#[cfg(feature = "std")]
pub(crate) fn row_major<T: Real, const A: usize, const B: usize>(m: &SMatrix<T, A, B>) -> Vec<T> {
    m.transpose().as_slice().to_vec()
}

impl<const N: usize, const M: usize, const R: usize, T: Real> Evaluation<N, M, R, T> {
    /// The entries of one quantity of the bundle, row-major as the [`Quantity`] table
    /// flattens them; `None` for a quantity `evaluate` does not return.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, Quantity};
    /// let e = DhArm::paper().evaluate(&[0.3, 1.0, -0.5].into());
    /// assert_eq!(e.values(Quantity::Manipulability), Some(vec![e.manipulability]));
    /// assert_eq!(e.values(Quantity::AdjugateNullBasis), None); // not in the bundle
    /// ```
    #[cfg(feature = "std")]
    pub fn values(&self, q: Quantity) -> Option<Vec<T>> {
        let s = q.shape();
        let len = [s.count, s.rows, s.cols]
            .iter()
            .map(|d| d.of(N, M))
            .product();
        let mut v = vec![T::from_f64(0.0); len];
        self.write_values(q, &mut v).then_some(v)
    }

    /// [`values`](Self::values) into `out` without allocating: whether `q` is in the
    /// bundle (`out` is left as it was if not).
    ///
    /// # Panics
    /// If `out` is shorter than the quantity (its shape's count × rows × cols).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, Quantity};
    /// let e = DhArm::paper().evaluate(&[0.3, 1.0, -0.5].into());
    /// let mut j = [0.0; 6];
    /// assert!(e.write_values(Quantity::Jacobian, &mut j));
    /// assert_eq!(j[1], e.jacobian[(0, 1)]); // row-major
    /// assert!(!e.write_values(Quantity::OptimalityConstraint, &mut j));
    /// ```
    pub fn write_values(&self, q: Quantity, out: &mut [T]) -> bool {
        fn rows<T: Real, const A: usize, const B: usize>(m: &SMatrix<T, A, B>, out: &mut [T]) {
            for i in 0..A {
                for j in 0..B {
                    out[i * B + j] = m[(i, j)];
                }
            }
        }
        match q {
            Quantity::Position => rows(&self.position, out),
            Quantity::Jacobian => rows(&self.jacobian, out),
            Quantity::TaskHessians => {
                for (h, o) in self.task_hessians.iter().zip(out.chunks_mut(N * N)) {
                    rows(h, o);
                }
            }
            Quantity::DetJjt => out[0] = self.det_jjt,
            Quantity::Manipulability => out[0] = self.manipulability,
            Quantity::ManipulabilityGradient => rows(&self.manipulability_gradient, out),
            Quantity::ManipulabilityHessian => rows(&self.manipulability_hessian, out),
            Quantity::Criterion => out[0] = self.criterion,
            Quantity::CriterionGradient => rows(&self.criterion_gradient, out),
            Quantity::CriterionHessian => rows(&self.criterion_hessian, out),
            Quantity::NullBasis => rows(&self.null_basis, out),
            Quantity::AdjugateNullBasis
            | Quantity::OptimalityConstraint
            | Quantity::ConstraintJacobian
            | Quantity::AdjugateReducedHessian => return false,
        }
        true
    }
}

impl<const N: usize, const M: usize, const R: usize> Evaluation<N, M, R> {
    /// The first quantity of the bundle, in the table's order, with an entry that is
    /// not finite (what the safe layer reports).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, Quantity};
    /// let arm = DhArm::paper();
    /// assert_eq!(arm.evaluate(&[0.3, 1.0, -0.5].into()).first_non_finite(), None);
    /// // stretched out, H = 0 and ∇H = ∇D/(2H) is undefined
    /// assert_eq!(arm.evaluate(&[0.0; 3].into()).first_non_finite(), Some(Quantity::ManipulabilityGradient));
    /// ```
    pub fn first_non_finite(&self) -> Option<Quantity> {
        let finite = |s: &[f64]| s.iter().all(|v| v.is_finite());
        Quantity::ALL.into_iter().find(|&q| !match q {
            Quantity::Position => finite(self.position.as_slice()),
            Quantity::Jacobian => finite(self.jacobian.as_slice()),
            Quantity::TaskHessians => self.task_hessians.iter().all(|h| finite(h.as_slice())),
            Quantity::DetJjt => self.det_jjt.is_finite(),
            Quantity::Manipulability => self.manipulability.is_finite(),
            Quantity::ManipulabilityGradient => finite(self.manipulability_gradient.as_slice()),
            Quantity::ManipulabilityHessian => finite(self.manipulability_hessian.as_slice()),
            Quantity::Criterion => self.criterion.is_finite(),
            Quantity::CriterionGradient => finite(self.criterion_gradient.as_slice()),
            Quantity::CriterionHessian => finite(self.criterion_hessian.as_slice()),
            Quantity::NullBasis => finite(self.null_basis.as_slice()),
            Quantity::AdjugateNullBasis
            | Quantity::OptimalityConstraint
            | Quantity::ConstraintJacobian
            | Quantity::AdjugateReducedHessian => true,
        })
    }
}

/// What [`PlanarArm::map_cell`] returns: the quantities a cell of a map needs
/// (the SFS and kinematic-singularity maps, Fig. 3), named as in the quantity table.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm};
/// let cell = DhArm::paper().map_cell(&[0.0, 0.5, 0.5].into());
/// assert!(cell.det_jjt > 0.0 && cell.position.norm() > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapCell<const N: usize, const M: usize, const R: usize, T: Real = f64> {
    /// f(θ).
    pub position: SVector<T, M>,
    /// J.
    pub jacobian: SMatrix<T, M, N>,
    /// D = det(J Jᵀ).
    pub det_jjt: T,
    /// g = Z_adjᵀ∇H (Eq. 7).
    pub optimality_constraint: SVector<T, R>,
    /// Z_adjᵀ B Z_adj (Eq. 10).
    pub adjugate_reduced_hessian: SMatrix<T, R, R>,
}

/// A kinematically redundant planar arm: N joints, M task coordinates, R = N − M,
/// computing in the scalar type `T` (`f64` unless the struct is generic, see [`Real`]).
///
/// Implemented by `#[derive(PlanarArm)]` with closed-form code and by
/// [`DhArm`](crate::DhArm) with forward-mode dual numbers. The dimensions are
/// checked at compile time by [`Dims`](crate::Dims).
///
/// The methods are *raw*: they never panic, and on the sets where a quantity is
/// undefined they return non-finite numbers, as documented per method. Use
/// [`SafeArm`](crate::SafeArm) for typed errors instead.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm};
/// let arm = DhArm::paper();
/// let q = [0.0, 0.5, 0.5].into();
/// let j = arm.jacobian(&q);
/// let z = arm.null_basis(&q);
/// assert!((j * z).norm() < 1e-12); // Eq. 3: J Z = 0
/// ```
pub trait PlanarArm<const N: usize, const M: usize, const R: usize, T: Real = f64> {
    /// The kind of every joint, base to tip (revolute coordinates live on a circle).
    fn joint_kinds(&self) -> [JointKind; N];

    /// Task coordinates f(θ) (Eq. 16 for the paper's arm).
    fn position(&self, q: &SVector<T, N>) -> SVector<T, M>;

    /// Jacobian J = ∂f/∂θ (Eqs. 3, 17). Defined everywhere.
    fn jacobian(&self, q: &SVector<T, N>) -> SMatrix<T, M, N>;

    /// Hessians ∇²F_i = ∂²f_i/∂θ², one per task coordinate (Eq. 4). Defined everywhere.
    fn task_hessians(&self, q: &SVector<T, N>) -> [SMatrix<T, N, N>; M];

    /// D = det(J Jᵀ), the squared manipulability. Defined everywhere, ≥ 0.
    ///
    /// Implementations sum the squares of the m×m minors of J (Cauchy–Binet),
    /// which stays accurate as D → 0 ([`minors::det_jjt`](crate::minors::det_jjt)).
    fn det_jjt(&self, q: &SVector<T, N>) -> T;

    /// Manipulability H = sqrt(det(J Jᵀ)) (Eq. 15). Defined everywhere, ≥ 0.
    fn manipulability(&self, q: &SVector<T, N>) -> T;

    /// ∇H = ∇D / (2H). Where D = 0 (a kinematic singularity) H is not
    /// differentiable and the entries are not finite (NaN or ±∞).
    fn manipulability_gradient(&self, q: &SVector<T, N>) -> SVector<T, N>;

    /// ∇²H = ∇²D/(2H) − ∇D∇Dᵀ/(4H³). Not finite where D = 0.
    fn manipulability_hessian(&self, q: &SVector<T, N>) -> SMatrix<T, N, N>;

    /// The criterion H(θ) that g, y, λ, ZᵀBZ and every analysis maximise (Eq. 5).
    /// The default is the manipulability; `#[arm(criterion = ...)]` (or
    /// [`DhArm::with_criterion`]) chooses another. Not finite where a term is
    /// undefined (a joint at or beyond a limit of `joint_limit_barrier`, the log of
    /// a non-positive number).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Criterion, DhArm, Measure, PlanarArm};
    /// let q = [0.3, 1.2, -0.7].into();
    /// let arm = DhArm::paper();
    /// assert_eq!(arm.criterion(&q), arm.manipulability(&q));
    /// let arm = arm.with_criterion(Criterion::Measure(Measure::InverseCondition)).unwrap();
    /// assert!(arm.criterion(&q) > 0.0 && arm.criterion(&q) < 1.0);
    /// ```
    fn criterion(&self, q: &SVector<T, N>) -> T {
        self.manipulability(q)
    }

    /// ∇H of the criterion (Eq. 6). Not finite where it is not differentiable: D = 0
    /// for the manipulability and the singular-value measures, σ₁ = σ₂ for the
    /// latter, a limit reached for the barrier.
    fn criterion_gradient(&self, q: &SVector<T, N>) -> SVector<T, N> {
        self.manipulability_gradient(q)
    }

    /// ∇²H of the criterion. Not finite where [`PlanarArm::criterion_gradient`] is not.
    fn criterion_hessian(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.manipulability_hessian(q)
    }

    /// Each joint's limits (lo, hi), where it has some: what the joint-limit
    /// measures read and the safe layer checks. None by default.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm};
    /// assert_eq!(DhArm::paper().joint_limits(), [None; 3]);
    /// let arm = DhArm::paper().with_limits([None, Some((-2.0, 2.0)), None]).unwrap();
    /// assert_eq!(arm.joint_limits()[1], Some((-2.0, 2.0)));
    /// ```
    fn joint_limits(&self) -> [Option<(f64, f64)>; N] {
        [None; N]
    }

    /// Z = [J_m⁻¹ J_r ; −I_r] with J = [J_m | J_r] (Eq. 11, exactly as printed).
    ///
    /// Not finite where det J_m = 0, even where J has full rank there; it also
    /// flips sign across that set. For anything that must be continuous use
    /// [`NullBasis::Adjugate`](crate::NullBasis) or [`NullBasis::Unit`](crate::NullBasis).
    fn null_basis(&self, q: &SVector<T, N>) -> SMatrix<T, N, R>;

    /// det(J_m)·Z, the adjugate null basis ([`NullBasis::Adjugate`](crate::NullBasis::Adjugate)): smooth, and for
    /// R = 1 of length H. Defined everywhere.
    fn adjugate_null_basis(&self, q: &SVector<T, N>) -> SMatrix<T, N, R>;

    /// (g, y) for the adjugate basis and the criterion: g = Z_adjᵀ∇H (Eq. 7) and y = ∂g/∂θ (Eq. 13),
    /// the rows the extended Jacobian adds to J. Not finite where D = 0.
    fn optimality_constraint(&self, q: &SVector<T, N>) -> (SVector<T, R>, SMatrix<T, R, N>);

    /// Z_adjᵀ B Z_adj (r×r) with B = ∇²H − Σ λ_i ∇²F_i (Eq. 10, sign corrected) for
    /// the criterion H, and the adjugate basis. Its definiteness is that of ZᵀBZ in any basis; for R = 1,
    /// dividing by D gives d²H/dl² (unit Z). Not finite where D = 0.
    fn adjugate_reduced_hessian(&self, q: &SVector<T, N>) -> SMatrix<T, R, R>;

    /// J̇ = Σ_k ∂J/∂θ_k θ̇_k: how J changes along a motion with joint velocities `qd`,
    /// from the task Hessians (Eq. 4). Defined everywhere. Generated code contracts the
    /// closed-form Hessians with θ̇ symbolically; the default contracts
    /// [`PlanarArm::task_hessians`].
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, SVector};
    /// let arm = DhArm::paper();
    /// let (q, qd) = (SVector::from([0.3, 1.2, -0.7]), SVector::from([0.5, -0.2, 0.1]));
    /// // along q(t) = q + t·qd, J̇ is the derivative of J
    /// let h = 1e-6;
    /// let fd = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
    /// assert!((arm.jacobian_dot(&q, &qd) - fd).norm() < 1e-8);
    /// ```
    fn jacobian_dot(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SMatrix<T, M, N> {
        let h = self.task_hessians(q);
        SMatrix::from_fn(|i, c| (0..N).fold(T::from_f64(0.0), |acc, k| acc + h[i][(c, k)] * qd[k]))
    }

    /// The bias acceleration J̇θ̇: the task acceleration f̈ = J θ̈ + J̇θ̇ at θ̈ = 0, what a
    /// second-order controller subtracts. Defined everywhere.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, SVector};
    /// let arm = DhArm::paper();
    /// let (q, qd) = (SVector::from([0.3, 1.2, -0.7]), SVector::from([0.5, -0.2, 0.1]));
    /// // f̈ along q(t) = q + t·qd (θ̈ = 0), by a central second difference
    /// let h = 1e-4;
    /// let fdd = (arm.position(&(q + qd * h)) - arm.position(&q) * 2.0 + arm.position(&(q - qd * h))) / (h * h);
    /// assert!((arm.bias_acceleration(&q, &qd) - fdd).norm() < 1e-6);
    /// ```
    fn bias_acceleration(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, M> {
        let jd = self.jacobian_dot(q, qd);
        SVector::from_fn(|i, _| (0..N).fold(T::from_f64(0.0), |acc, c| acc + jd[(i, c)] * qd[c]))
    }

    /// What one cell of a map over configurations needs (f, J, D, g and
    /// Z_adjᵀBZ_adj), from one block. Generated code shares every subexpression
    /// between them; the default calls each method.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm};
    /// let arm = DhArm::paper();
    /// let q = [0.3, 1.2, -0.7].into();
    /// let cell = arm.map_cell(&q);
    /// assert_eq!(cell.det_jjt, arm.det_jjt(&q));
    /// assert_eq!(cell.optimality_constraint, arm.optimality_constraint(&q).0);
    /// ```
    fn map_cell(&self, q: &SVector<T, N>) -> MapCell<N, M, R, T> {
        MapCell {
            position: self.position(q),
            jacobian: self.jacobian(q),
            det_jjt: self.det_jjt(q),
            optimality_constraint: self.optimality_constraint(q).0,
            adjugate_reduced_hessian: self.adjugate_reduced_hessian(q),
        }
    }

    /// [`PlanarArm::map_cell`] at four configurations. Derived `f64` arms evaluate the
    /// four in the lanes of one block ([`lanes`](crate::lanes)); the default calls
    /// `map_cell` four times.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, PlanarArm, SVector};
    /// let arm = DhArm::paper();
    /// let qs: [SVector<f64, 3>; 4] = [[0.1, 0.5, 0.5].into(), [0.2, 1.0, -1.0].into(), [0.0; 3].into(), [1.0, 2.0, 3.0].into()];
    /// let cells = arm.map_cells4(&qs);
    /// assert_eq!(cells[1], arm.map_cell(&qs[1]));
    /// ```
    fn map_cells4(&self, qs: &[SVector<T, N>; 4]) -> [MapCell<N, M, R, T>; 4] {
        qs.each_ref().map(|q| self.map_cell(q))
    }

    /// All of the above at one configuration. Generated code shares every
    /// subexpression between the quantities; the default calls each method.
    fn evaluate(&self, q: &SVector<T, N>) -> Evaluation<N, M, R, T> {
        Evaluation {
            position: self.position(q),
            jacobian: self.jacobian(q),
            task_hessians: self.task_hessians(q),
            det_jjt: self.det_jjt(q),
            manipulability: self.manipulability(q),
            manipulability_gradient: self.manipulability_gradient(q),
            manipulability_hessian: self.manipulability_hessian(q),
            criterion: self.criterion(q),
            criterion_gradient: self.criterion_gradient(q),
            criterion_hessian: self.criterion_hessian(q),
            null_basis: self.null_basis(q),
        }
    }
}

/// An arm that can describe itself as a runtime [`DhArm`], so that it can be
/// checked against the num-dual reference. `#[derive(PlanarArm)]` implements it
/// from the same attributes and the struct's field values.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, ToDhArm};
/// let arm = DhArm::paper();
/// assert_eq!(arm.to_dh_arm().unwrap(), arm);
/// ```
pub trait ToDhArm<const N: usize, const M: usize, const R: usize> {
    /// The description; fails if a field parameter is not finite.
    fn to_dh_arm(&self) -> Result<DhArm<N, M, R>, DhError>;
}

impl<const N: usize, const M: usize, const R: usize> ToDhArm<N, M, R> for DhArm<N, M, R> {
    fn to_dh_arm(&self) -> Result<DhArm<N, M, R>, DhError> {
        Ok(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The safe layer names the quantity that is not finite, each by its own name.
    #[test]
    fn non_finite_quantities_are_named_by_the_table() {
        let e = DhArm::paper().evaluate(&SVector::from([0.3, 1.0, -0.5]));
        assert_eq!(e.first_non_finite(), None);
        let mut h = e.clone();
        h.manipulability = f64::NAN;
        assert_eq!(
            h.first_non_finite().map(Quantity::name),
            Some("manipulability")
        );
        let mut z = e.clone();
        z.null_basis[1] = f64::INFINITY;
        assert_eq!(z.first_non_finite().map(Quantity::name), Some("null_basis"));
        let mut f = e;
        f.task_hessians[1][(2, 0)] = f64::NAN;
        assert_eq!(f.first_non_finite(), Some(Quantity::TaskHessians));
    }
}
