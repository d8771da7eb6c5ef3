//! Checking any arm against its num-dual reference in one call.

use nalgebra::SVector;

use crate::{DhError, PlanarArm, Quantity, ToDhArm};

/// Relative discrepancies ‖a − b‖_F / ‖b‖_F (absolute where ‖b‖ = 0) between an
/// arm's quantities and those of its [`DhArm`](crate::DhArm) reference, at one
/// configuration: one per entry of the [`Quantity`] table, and `bundle`, `evaluate`
/// against the arm's own individual methods. A NaN anywhere stays NaN: it is the worst
/// disagreement, never agreement.
///
/// # Example
/// ```
/// use nullspace_runtime::{Discrepancy, Quantity};
/// let mut d = Discrepancy::default();
/// d.quantities[Quantity::ManipulabilityGradient.index()] = 3e-13;
/// assert_eq!((d.get(Quantity::ManipulabilityGradient), d.worst()), (3e-13, 3e-13));
/// d.bundle = f64::NAN; // a NaN is never agreement
/// assert!(d.worst().is_nan());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Discrepancy {
    /// By [`Quantity::index`].
    pub quantities: [f64; Quantity::ALL.len()],
    /// `evaluate` against the individual methods of the same arm.
    pub bundle: f64,
}

impl Discrepancy {
    /// The discrepancy of one quantity.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Discrepancy, Quantity};
    /// assert_eq!(Discrepancy::default().get(Quantity::Jacobian), 0.0);
    /// ```
    pub fn get(&self, q: Quantity) -> f64 {
        self.quantities[q.index()]
    }

    /// The largest of all; NaN if any is NaN.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Discrepancy, Quantity};
    /// let mut d = Discrepancy { bundle: 1e-15, ..Discrepancy::default() };
    /// d.quantities[Quantity::NullBasis.index()] = 1e-12;
    /// assert_eq!(d.worst(), 1e-12);
    /// ```
    pub fn worst(&self) -> f64 {
        self.fields().into_iter().map(|(_, v)| v).fold(0.0, worse)
    }

    /// Every discrepancy with its name: the table's names, then `"evaluate vs methods"`.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::Discrepancy;
    /// let names: Vec<&str> = Discrepancy::default().fields().into_iter().map(|f| f.0).collect();
    /// assert_eq!((names[0], names[names.len() - 1]), ("position", "evaluate vs methods"));
    /// ```
    pub fn fields(&self) -> Vec<(&'static str, f64)> {
        Quantity::ALL
            .iter()
            .map(|q| (q.name(), self.get(*q)))
            .chain([("evaluate vs methods", self.bundle)])
            .collect()
    }

    /// The larger value of each field over both (NaN wins).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{Discrepancy, Quantity};
    /// let mut a = Discrepancy::default();
    /// a.quantities[Quantity::Position.index()] = 1e-15;
    /// let b = Discrepancy { bundle: 1e-14, ..Discrepancy::default() };
    /// let m = a.max(b);
    /// assert_eq!((m.get(Quantity::Position), m.bundle), (1e-15, 1e-14));
    /// ```
    pub fn max(self, other: Self) -> Self {
        Self {
            quantities: core::array::from_fn(|k| worse(self.quantities[k], other.quantities[k])),
            bundle: worse(self.bundle, other.bundle),
        }
    }
}

/// The larger discrepancy, NaN counting as larger than any number (`f64::max` drops it).
fn worse(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// ‖a − b‖ / ‖b‖ over flattened entries, absolute where ‖b‖ = 0; NaN propagates. (The
/// tests' `nullspace_testkit::relative_error` divides by max(‖b‖, floor) instead, with
/// the floor each check chooses.)
fn relative_or_absolute(a: &[f64], b: &[f64]) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    let nb = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    if nb > 0.0 { d / nb } else { d }
}

/// The entries of one quantity of `arm` at `q`, flattened as the table's shape says
/// (row-major, matrix after matrix).
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, PlanarArm, Quantity, SVector, quantity_values};
/// let (arm, q) = (DhArm::paper(), SVector::from([0.3, 1.2, -0.7]));
/// let j = quantity_values(&arm, Quantity::Jacobian, &q);
/// assert_eq!(j.len(), Quantity::Jacobian.shape().len(3, 2));
/// assert_eq!(j[1], arm.jacobian(&q)[(0, 1)]); // row-major
/// ```
pub fn quantity_values<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    which: Quantity,
    q: &SVector<f64, N>,
) -> Vec<f64>
where
    A: PlanarArm<N, M, R> + ?Sized,
{
    use crate::arm::row_major as rows;
    match which {
        Quantity::Position => rows(&arm.position(q)),
        Quantity::Jacobian => rows(&arm.jacobian(q)),
        Quantity::TaskHessians => arm.task_hessians(q).iter().flat_map(rows).collect(),
        Quantity::DetJjt => vec![arm.det_jjt(q)],
        Quantity::Manipulability => vec![arm.manipulability(q)],
        Quantity::ManipulabilityGradient => rows(&arm.manipulability_gradient(q)),
        Quantity::ManipulabilityHessian => rows(&arm.manipulability_hessian(q)),
        Quantity::Criterion => vec![arm.criterion(q)],
        Quantity::CriterionGradient => rows(&arm.criterion_gradient(q)),
        Quantity::CriterionHessian => rows(&arm.criterion_hessian(q)),
        Quantity::NullBasis => rows(&arm.null_basis(q)),
        Quantity::AdjugateNullBasis => rows(&arm.adjugate_null_basis(q)),
        Quantity::OptimalityConstraint => rows(&arm.optimality_constraint(q).0),
        Quantity::ConstraintJacobian => rows(&arm.optimality_constraint(q).1),
        Quantity::AdjugateReducedHessian => rows(&arm.adjugate_reduced_hessian(q)),
    }
}

/// Every quantity of `arm` against its reference description at `q`.
///
/// # Errors
/// The [`DhError`] of the description, if a field parameter is not finite.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, Joint, PlanarArm, Quantity, SVector, compare_with_reference};
/// // An arm implemented another way than its description says: a wrong link length.
/// struct Mislabelled(DhArm<3, 2, 1>);
/// # impl PlanarArm<3, 2, 1> for Mislabelled {
/// #     fn joint_kinds(&self) -> [nullspace_runtime::JointKind; 3] { self.0.joint_kinds() }
/// #     fn position(&self, q: &SVector<f64, 3>) -> SVector<f64, 2> { self.0.position(q) }
/// #     fn jacobian(&self, q: &SVector<f64, 3>) -> nullspace_runtime::SMatrix<f64, 2, 3> { self.0.jacobian(q) }
/// #     fn task_hessians(&self, q: &SVector<f64, 3>) -> [nullspace_runtime::SMatrix<f64, 3, 3>; 2] { self.0.task_hessians(q) }
/// #     fn det_jjt(&self, q: &SVector<f64, 3>) -> f64 { self.0.det_jjt(q) }
/// #     fn manipulability(&self, q: &SVector<f64, 3>) -> f64 { self.0.manipulability(q) }
/// #     fn manipulability_gradient(&self, q: &SVector<f64, 3>) -> SVector<f64, 3> { self.0.manipulability_gradient(q) }
/// #     fn manipulability_hessian(&self, q: &SVector<f64, 3>) -> nullspace_runtime::SMatrix<f64, 3, 3> { self.0.manipulability_hessian(q) }
/// #     fn null_basis(&self, q: &SVector<f64, 3>) -> nullspace_runtime::SMatrix<f64, 3, 1> { self.0.null_basis(q) }
/// #     fn adjugate_null_basis(&self, q: &SVector<f64, 3>) -> nullspace_runtime::SMatrix<f64, 3, 1> { self.0.adjugate_null_basis(q) }
/// #     fn optimality_constraint(&self, q: &SVector<f64, 3>) -> (SVector<f64, 1>, nullspace_runtime::SMatrix<f64, 1, 3>) { self.0.optimality_constraint(q) }
/// #     fn adjugate_reduced_hessian(&self, q: &SVector<f64, 3>) -> nullspace_runtime::SMatrix<f64, 1, 1> { self.0.adjugate_reduced_hessian(q) }
/// # }
/// impl nullspace_runtime::ToDhArm<3, 2, 1> for Mislabelled {
///     fn to_dh_arm(&self) -> Result<DhArm<3, 2, 1>, nullspace_runtime::DhError> {
///         let j = [Joint::revolute(3.0), Joint::revolute(2.5), Joint::revolute(2.1)]; // not 2.0
///         DhArm::new(nullspace_runtime::Task::Position, j)
///     }
/// }
/// let d = compare_with_reference(&Mislabelled(DhArm::paper()), &SVector::from([0.3, 1.2, -0.7])).unwrap();
/// assert!(d.get(Quantity::Position) > 1e-3 && d.worst() > 1e-3); // caught
/// assert_eq!(d.bundle, 0.0); // evaluate agrees with its own methods
/// ```
pub fn compare_with_reference<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    q: &SVector<f64, N>,
) -> Result<Discrepancy, DhError>
where
    A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
{
    let reference = arm.to_dh_arm()?;
    let quantities = Quantity::ALL.map(|k| {
        relative_or_absolute(
            &quantity_values(arm, k, q),
            &quantity_values(&reference, k, q),
        )
    });
    // The bundle against the methods, quantity by quantity.
    let e = arm.evaluate(q);
    let bundle = Quantity::ALL
        .iter()
        .filter_map(|&k| {
            Some(relative_or_absolute(
                &e.values(k)?,
                &quantity_values(arm, k, q),
            ))
        })
        .fold(0.0, worse);
    Ok(Discrepancy { quantities, bundle })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DhArm, JointKind};
    use nalgebra::SMatrix;

    /// The reference, but with a NaN in ∇H: what a defective generated body would return.
    struct NanGradient(DhArm<3, 2, 1>);

    impl PlanarArm<3, 2, 1> for NanGradient {
        fn joint_kinds(&self) -> [JointKind; 3] {
            self.0.joint_kinds()
        }
        fn position(&self, q: &SVector<f64, 3>) -> SVector<f64, 2> {
            self.0.position(q)
        }
        fn jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
            self.0.jacobian(q)
        }
        fn task_hessians(&self, q: &SVector<f64, 3>) -> [SMatrix<f64, 3, 3>; 2] {
            self.0.task_hessians(q)
        }
        fn det_jjt(&self, q: &SVector<f64, 3>) -> f64 {
            self.0.det_jjt(q)
        }
        fn manipulability(&self, q: &SVector<f64, 3>) -> f64 {
            self.0.manipulability(q)
        }
        fn manipulability_gradient(&self, q: &SVector<f64, 3>) -> SVector<f64, 3> {
            let mut g = self.0.manipulability_gradient(q);
            g[1] = f64::NAN;
            g
        }
        fn manipulability_hessian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
            self.0.manipulability_hessian(q)
        }
        fn null_basis(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 3, 1> {
            self.0.null_basis(q)
        }
        fn adjugate_null_basis(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 3, 1> {
            self.0.adjugate_null_basis(q)
        }
        fn optimality_constraint(
            &self,
            q: &SVector<f64, 3>,
        ) -> (SVector<f64, 1>, SMatrix<f64, 1, 3>) {
            self.0.optimality_constraint(q)
        }
        fn adjugate_reduced_hessian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 1, 1> {
            self.0.adjugate_reduced_hessian(q)
        }
    }

    impl ToDhArm<3, 2, 1> for NanGradient {
        fn to_dh_arm(&self) -> Result<DhArm<3, 2, 1>, DhError> {
            Ok(self.0.clone())
        }
    }

    #[test]
    fn nan_is_the_worst_discrepancy() {
        let q = SVector::from([0.3, 1.2, -0.7]);
        let d = compare_with_reference(&NanGradient(DhArm::paper()), &q).unwrap();
        assert!(d.get(Quantity::ManipulabilityGradient).is_nan());
        assert!(d.worst().is_nan(), "a NaN read as agreement: {d:?}");
        let merged = Discrepancy::default().max(d);
        assert!(merged.get(Quantity::ManipulabilityGradient).is_nan() && merged.worst().is_nan());
        assert!(Discrepancy::default().max(Discrepancy::default()).worst() == 0.0);
    }
}
