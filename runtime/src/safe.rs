//! The safe layer: every call returns finite values or a typed [`EvalError`].

use nalgebra::{SMatrix, SVector};
use thiserror::Error;

use crate::{Evaluation, NullBasis, Optimality, PlanarArm, minors};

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
    /// A result was not finite although the inputs passed every check (overflow, for instance).
    #[error("{quantity} is not finite at this configuration")]
    NonFiniteOutput {
        /// Which quantity.
        quantity: &'static str,
    },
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

fn finite<T: AsRef<[f64]>>(quantity: &'static str, values: T) -> Result<(), EvalError> {
    if values.as_ref().iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EvalError::NonFiniteOutput { quantity })
    }
}

fn check_kinematic<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    tol: &Tolerances,
) -> Result<(), EvalError> {
    let ratio = minors::kinematic_ratio(j);
    if ratio >= tol.kinematic {
        Ok(())
    } else {
        Err(EvalError::KinematicSingularity {
            ratio,
            threshold: tol.kinematic,
        })
    }
}

fn check_minor<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    tol: &Tolerances,
) -> Result<(), EvalError> {
    let jm = j.fixed_view::<M, M>(0, 0);
    let scale = crate::math::powi(jm.norm(), M as i32);
    let ratio = if scale > 0.0 {
        minors::det_jm(j).abs() / scale
    } else {
        0.0
    };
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
        finite("position", x).map(|()| x)
    }

    /// J(θ).
    fn try_jacobian(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, M, N>, EvalError> {
        finite_input(q)?;
        let j = self.jacobian(q);
        finite("jacobian", j).map(|()| j)
    }

    /// ∇²F_i.
    fn try_task_hessians(&self, q: &SVector<f64, N>) -> Result<[SMatrix<f64, N, N>; M], EvalError> {
        finite_input(q)?;
        let h = self.task_hessians(q);
        for hi in &h {
            finite("task_hessians", hi)?;
        }
        Ok(h)
    }

    /// H, defined (and ≥ 0) at singularities too.
    fn try_manipulability(&self, q: &SVector<f64, N>) -> Result<f64, EvalError> {
        finite_input(q)?;
        let h = self.manipulability(q);
        finite("manipulability", [h]).map(|()| h)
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
        finite("manipulability_gradient", g).map(|()| g)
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
        finite("manipulability_hessian", h).map(|()| h)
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
        finite("null_basis", z).map(|()| z)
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
        check_evaluation(&e)?;
        Ok(e)
    }

    /// The optimality quantities with the given null basis.
    ///
    /// Eq. 11's poles are an error only for `NullBasis::Eq11` (and, for R > 1, for
    /// every basis, since the adjugate columns then lose rank where det J_m = 0).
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
        if basis == NullBasis::Eq11 || R > 1 {
            check_minor(&e.jacobian, tol)?;
        }
        let o = Optimality::new(&e, basis);
        finite("null_basis", o.z)?;
        finite("lambda", o.lambda)?;
        finite("bordered_hessian", o.b)?;
        finite("reduced_hessian", o.reduced_hessian)?;
        finite("optimality_constraint", o.g)?;
        finite("constraint_jacobian", o.y)?;
        Ok(o)
    }
}

fn check_evaluation<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
) -> Result<(), EvalError> {
    match e.first_non_finite() {
        Some(q) => Err(EvalError::NonFiniteOutput { quantity: q.name() }),
        None => Ok(()),
    }
}

impl<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R> + ?Sized>
    SafeArm<N, M, R> for A
{
}
