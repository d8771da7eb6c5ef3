//! The safe layer: every call returns finite values or a typed [`EvalError`].

use nalgebra::{SMatrix, SVector};
use thiserror::Error;

use crate::{Evaluation, NullBasis, Optimality, PlanarArm, Quantity, minors};

/// Thresholds that decide when a configuration counts as singular.
///
/// Both are dimensionless ratios, so they do not depend on the arm's scale:
/// - kinematic: ρ = H / ‖J‖_F^m, about σ_min/σ_max of J;
/// - Eq. 11 pole: |det J_m| / ‖J_m‖_F^m.
///
/// The defaults follow from the measurement in `docs/accuracy.md`: the relative error of
/// D, H, ∇H and ZᵀBZ from generated code stays below 28·u/ρ (u = 2⁻⁵³) on every path
/// measured, so at ρ ≥ 1e-8 what the safe layer returns is good to about 3e-7. Raise
/// `kinematic` for tighter accuracy: the bound scales as 1/ρ.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, EvalError, SafeArm, Tolerances};
/// // Nearly stretched out: H/‖J‖² is about 1e-5 here.
/// let q = [0.0, 3e-5, 3e-5].into();
/// let strict = Tolerances { kinematic: 1e-3, ..Tolerances::default() };
/// let arm = DhArm::paper();
/// assert!(arm.try_manipulability_gradient(&q, &Tolerances::default()).is_ok());
/// assert!(matches!(arm.try_manipulability_gradient(&q, &strict), Err(EvalError::KinematicSingularity { .. })));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Tolerances {
    /// Below this ratio a configuration is a kinematic singularity (∇H, ∇²H, λ undefined).
    pub kinematic: f64,
    /// Below this ratio J_m counts as singular (Eq. 11 undefined).
    pub minor: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            kinematic: 1e-8,
            minor: 1e-8,
        }
    }
}

/// Why the safe layer refused to return a value.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, EvalError, SafeArm, SVector, Tolerances};
/// // Stretched straight out, the paper's arm is singular.
/// let e = DhArm::paper().try_evaluate(&SVector::zeros(), &Tolerances::default());
/// assert!(matches!(e, Err(EvalError::KinematicSingularity { .. })));
/// ```
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A joint coordinate was NaN or infinite.
    #[error("joint {joint}: coordinate {value} is not finite")]
    NonFiniteInput {
        /// Index of the joint.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// D = det(J Jᵀ) is (numerically) zero: H is not differentiable here.
    #[error("kinematic singularity: H/|J|^m = {ratio:e} is below the threshold {threshold:e}")]
    KinematicSingularity {
        /// H / ‖J‖_F^m at the configuration.
        ratio: f64,
        /// The threshold it fell below.
        threshold: f64,
    },
    /// det J_m is (numerically) zero: Eq. 11 has a pole here; a smooth basis does not.
    #[error(
        "Eq. 11 is undefined: |det J_m|/|J_m|^m = {ratio:e} is below {threshold:e}; use a smooth null basis"
    )]
    SingularMinor {
        /// |det J_m| / ‖J_m‖_F^m at the configuration.
        ratio: f64,
        /// The threshold it fell below.
        threshold: f64,
    },
    /// A joint sits at or beyond one of its limits, where the criterion is undefined
    /// (`joint_limit_barrier`).
    #[error(
        "joint {joint}: θ = {value} is at or beyond its limits ({lo}, {hi}), where the criterion is undefined"
    )]
    JointLimit {
        /// Index of the joint.
        joint: usize,
        /// Its coordinate.
        value: f64,
        /// The lower limit.
        lo: f64,
        /// The upper limit.
        hi: f64,
    },
    /// σ_min = σ_max: the singular-value criteria are not differentiable here.
    #[error(
        "σ_min = σ_max (σ_min/σ_max = {ratio}): the singular-value criterion is not differentiable here"
    )]
    EqualSingularValues {
        /// σ_min/σ_max of the position rows of J.
        ratio: f64,
    },
    /// A result was not finite although the inputs passed every check (overflow, for instance).
    #[error("{quantity} is not finite at this configuration")]
    NonFiniteOutput {
        /// Which quantity.
        quantity: CheckedQuantity,
    },
}

/// A quantity the safe layer checks for finiteness: one of the quantity table's, or a
/// part of [`Optimality`] the table does not list.
///
/// # Example
/// ```
/// use nullspace_runtime::{CheckedQuantity, Quantity};
/// assert_eq!(CheckedQuantity::Table(Quantity::NullBasis).to_string(), "null_basis");
/// assert_eq!(CheckedQuantity::Lambda.to_string(), "lambda");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckedQuantity {
    /// A quantity of the table, printed by its name.
    Table(Quantity),
    /// λ = J⁺ᵀ∇H (Eq. 9).
    Lambda,
    /// The bordered Hessian B (Eq. 10).
    BorderedHessian,
    /// ZᵀBZ with the orthonormal Z.
    ReducedHessian,
}

impl core::fmt::Display for CheckedQuantity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            CheckedQuantity::Table(q) => q.name(),
            CheckedQuantity::Lambda => "lambda",
            CheckedQuantity::BorderedHessian => "bordered_hessian",
            CheckedQuantity::ReducedHessian => "reduced_hessian",
        })
    }
}

impl From<Quantity> for CheckedQuantity {
    fn from(q: Quantity) -> Self {
        CheckedQuantity::Table(q)
    }
}

fn finite_input<const N: usize>(q: &SVector<f64, N>) -> Result<(), EvalError> {
    match q.iter().position(|v| !v.is_finite()) {
        Some(joint) => Err(EvalError::NonFiniteInput {
            joint,
            value: q[joint],
        }),
        None => Ok(()),
    }
}

fn finite<T: AsRef<[f64]>>(
    quantity: impl Into<CheckedQuantity>,
    values: T,
) -> Result<(), EvalError> {
    if values.as_ref().iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EvalError::NonFiniteOutput {
            quantity: quantity.into(),
        })
    }
}

fn check_kinematic<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    tol: &Tolerances,
) -> Result<(), EvalError> {
    let ratio = minors::kinematic_ratio(j);
    if ratio >= tol.kinematic {
        Ok(())
    } else if ratio.is_nan() {
        // J or D overflowed (links of 1e200, say): not a singularity
        Err(EvalError::NonFiniteOutput {
            quantity: CheckedQuantity::Table(Quantity::DetJjt),
        })
    } else {
        Err(EvalError::KinematicSingularity {
            ratio,
            threshold: tol.kinematic,
        })
    }
}

/// `Ok` when the criterion's `values` are finite, else why they are not at q: a joint
/// at a limit, a kinematic singularity, equal singular values, else the quantity itself.
fn finite_criterion<const N: usize, const M: usize, const R: usize, A, T>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
    quantity: Quantity,
    values: T,
) -> Result<(), EvalError>
where
    A: PlanarArm<N, M, R> + ?Sized,
    T: AsRef<[f64]>,
{
    if values.as_ref().iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    Err(criterion_cause(arm, q, tol, quantity))
}

/// ∇H and ∇²H of an evaluation, each finite or the cause of its not being so.
fn finite_criterion_derivatives<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
    e: &Evaluation<N, M, R>,
) -> Result<(), EvalError>
where
    A: PlanarArm<N, M, R> + ?Sized,
{
    finite_criterion(
        arm,
        q,
        tol,
        Quantity::CriterionGradient,
        e.criterion_gradient,
    )?;
    finite_criterion(arm, q, tol, Quantity::CriterionHessian, e.criterion_hessian)
}

fn criterion_cause<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    q: &SVector<f64, N>,
    tol: &Tolerances,
    quantity: Quantity,
) -> EvalError
where
    A: PlanarArm<N, M, R> + ?Sized,
{
    let j = &arm.jacobian(q);
    for (joint, l) in arm.joint_limits().iter().enumerate() {
        if let Some((lo, hi)) = *l
            && !(lo < q[joint] && q[joint] < hi)
        {
            return EvalError::JointLimit {
                joint,
                value: q[joint],
                lo,
                hi,
            };
        }
    }
    if let Err(e) = check_kinematic(j, tol) {
        return e;
    }
    let ratio = minors::position_inverse_condition(j);
    if ratio > 1.0 - 1e-6 {
        return EvalError::EqualSingularValues { ratio };
    }
    EvalError::NonFiniteOutput {
        quantity: CheckedQuantity::Table(quantity),
    }
}

fn check_minor<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    tol: &Tolerances,
) -> Result<(), EvalError> {
    let ratio = minors::minor_ratio(j);
    if ratio >= tol.minor {
        Ok(())
    } else {
        Err(EvalError::SingularMinor {
            ratio,
            threshold: tol.minor,
        })
    }
}

/// Checked versions of every [`PlanarArm`] method, for any arm.
///
/// Each returns finite values or an [`EvalError`]: non-finite joint
/// coordinates, a kinematic singularity (for ∇H, ∇²H and what depends on them), or
/// the pole of Eq. 11, judged by [`Tolerances`].
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, EvalError, SafeArm, Tolerances};
/// let arm = DhArm::paper();
/// let tol = Tolerances::default();
/// // stretched out: θ2 = θ3 = 0 is a kinematic singularity
/// let err = arm.try_manipulability_gradient(&[0.4, 0.0, 0.0].into(), &tol).unwrap_err();
/// assert!(matches!(err, EvalError::KinematicSingularity { .. }));
/// assert!(arm.try_manipulability_gradient(&[0.4, 1.0, 0.5].into(), &tol).is_ok());
/// ```
pub trait SafeArm<const N: usize, const M: usize, const R: usize>: PlanarArm<N, M, R> {
    /// f(θ), finite for finite θ.
    fn try_position(&self, q: &SVector<f64, N>) -> Result<SVector<f64, M>, EvalError> {
        finite_input(q)?;
        let x = self.position(q);
        finite(Quantity::Position, x).map(|()| x)
    }

    /// J(θ).
    fn try_jacobian(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, M, N>, EvalError> {
        finite_input(q)?;
        let j = self.jacobian(q);
        finite(Quantity::Jacobian, j).map(|()| j)
    }

    /// ∇²F_i.
    fn try_task_hessians(&self, q: &SVector<f64, N>) -> Result<[SMatrix<f64, N, N>; M], EvalError> {
        finite_input(q)?;
        let h = self.task_hessians(q);
        for hi in &h {
            finite(Quantity::TaskHessians, hi)?;
        }
        Ok(h)
    }

    /// H, defined (and ≥ 0) at singularities too.
    fn try_manipulability(&self, q: &SVector<f64, N>) -> Result<f64, EvalError> {
        finite_input(q)?;
        let h = self.manipulability(q);
        finite(Quantity::Manipulability, [h]).map(|()| h)
    }

    /// ∇H, or [`EvalError::KinematicSingularity`].
    fn try_manipulability_gradient(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<SVector<f64, N>, EvalError> {
        finite_input(q)?;
        check_kinematic(&self.jacobian(q), tol)?;
        let g = self.manipulability_gradient(q);
        finite(Quantity::ManipulabilityGradient, g).map(|()| g)
    }

    /// ∇²H, or [`EvalError::KinematicSingularity`].
    fn try_manipulability_hessian(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<SMatrix<f64, N, N>, EvalError> {
        finite_input(q)?;
        check_kinematic(&self.jacobian(q), tol)?;
        let h = self.manipulability_hessian(q);
        finite(Quantity::ManipulabilityHessian, h).map(|()| h)
    }

    /// The criterion H(θ), or why it is undefined at q ([`EvalError::JointLimit`], …).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Criterion, DhArm, EvalError, Measure, SafeArm, Tolerances};
    /// let arm = DhArm::paper()
    ///     .with_limits([None, Some((-2.0, 2.0)), None]).unwrap()
    ///     .with_criterion(Criterion::Measure(Measure::JointLimitBarrier)).unwrap();
    /// let tol = Tolerances::default();
    /// assert_eq!(arm.try_criterion(&[0.0, 0.0, 1.0].into(), &tol), Ok(-1.0));
    /// let e = arm.try_criterion(&[0.0, 2.5, 1.0].into(), &tol).unwrap_err();
    /// assert!(matches!(e, EvalError::JointLimit { joint: 1, .. }));
    /// ```
    fn try_criterion(&self, q: &SVector<f64, N>, tol: &Tolerances) -> Result<f64, EvalError> {
        finite_input(q)?;
        let h = self.criterion(q);
        finite_criterion(self, q, tol, Quantity::Criterion, [h]).map(|()| h)
    }

    /// ∇H of the criterion, or why it is undefined at q: a limit reached, a kinematic
    /// singularity ([`EvalError::KinematicSingularity`]), σ_min = σ_max
    /// ([`EvalError::EqualSingularValues`]).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Criterion, DhArm, EvalError, Measure, SafeArm, Tolerances};
    /// let arm = DhArm::paper().with_criterion(Criterion::Measure(Measure::InverseCondition)).unwrap();
    /// let tol = Tolerances::default();
    /// assert!(arm.try_criterion_gradient(&[0.0, 1.0, 1.0].into(), &tol).is_ok());
    /// let stretched = arm.try_criterion_gradient(&[0.0, 0.0, 0.0].into(), &tol);
    /// assert!(matches!(stretched, Err(EvalError::KinematicSingularity { .. })));
    /// ```
    fn try_criterion_gradient(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<SVector<f64, N>, EvalError> {
        finite_input(q)?;
        let g = self.criterion_gradient(q);
        finite_criterion(self, q, tol, Quantity::CriterionGradient, g).map(|()| g)
    }

    /// ∇²H of the criterion, or why it is undefined at q.
    fn try_criterion_hessian(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<SMatrix<f64, N, N>, EvalError> {
        finite_input(q)?;
        let h = self.criterion_hessian(q);
        finite_criterion(self, q, tol, Quantity::CriterionHessian, h).map(|()| h)
    }

    /// Z of Eq. 11, or [`EvalError::SingularMinor`] on its poles.
    fn try_null_basis(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<SMatrix<f64, N, R>, EvalError> {
        finite_input(q)?;
        check_minor(&self.jacobian(q), tol)?;
        let z = self.null_basis(q);
        finite(Quantity::NullBasis, z).map(|()| z)
    }

    /// Every quantity; fails where any of them is undefined (including Eq. 11's poles).
    fn try_evaluate(
        &self,
        q: &SVector<f64, N>,
        tol: &Tolerances,
    ) -> Result<Evaluation<N, M, R>, EvalError> {
        finite_input(q)?;
        let e = self.evaluate(q);
        check_kinematic(&e.jacobian, tol)?;
        check_minor(&e.jacobian, tol)?;
        finite_criterion_derivatives(self, q, tol, &e)?;
        check_evaluation(&e)?;
        Ok(e)
    }

    /// The optimality quantities with the given null basis.
    ///
    /// Eq. 11's poles are an error only for `NullBasis::Eq11` (and, for R > 1, for
    /// `Adjugate` and `Unit`, whose columns then lose rank where det J_m = 0);
    /// `NullBasis::Pivoted` is a basis wherever J has full rank.
    fn try_optimality(
        &self,
        q: &SVector<f64, N>,
        basis: NullBasis,
        tol: &Tolerances,
    ) -> Result<Optimality<N, M, R>, EvalError> {
        finite_input(q)?;
        let e = self.evaluate(q);
        check_kinematic(&e.jacobian, tol)?;
        // Eq. 11 divides by det J_m; for R > 1 the adjugate columns also lose rank there.
        if basis == NullBasis::Eq11 || (R > 1 && basis != NullBasis::Pivoted) {
            check_minor(&e.jacobian, tol)?;
        }
        finite_criterion_derivatives(self, q, tol, &e)?;
        let o = Optimality::new(&e, basis);
        finite(Quantity::NullBasis, o.z)?;
        finite(CheckedQuantity::Lambda, o.lambda)?;
        finite(CheckedQuantity::BorderedHessian, o.b)?;
        finite(CheckedQuantity::ReducedHessian, o.reduced_hessian)?;
        finite(Quantity::OptimalityConstraint, o.g)?;
        finite(Quantity::ConstraintJacobian, o.y)?;
        Ok(o)
    }
}

fn check_evaluation<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
) -> Result<(), EvalError> {
    match e.first_non_finite() {
        Some(q) => Err(EvalError::NonFiniteOutput {
            quantity: CheckedQuantity::Table(q),
        }),
        None => Ok(()),
    }
}

impl<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R> + ?Sized>
    SafeArm<N, M, R> for A
{
}
