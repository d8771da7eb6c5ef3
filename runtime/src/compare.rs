//! Checking any arm against its num-dual reference in one call.

use nalgebra::{SMatrix, SVector};

use crate::{DhError, PlanarArm, ToDhArm};

/// Relative discrepancies ‖a − b‖_F / ‖b‖_F (absolute where ‖b‖ = 0) between an
/// arm's quantities and those of its [`DhArm`](crate::DhArm) reference, at one configuration.
///
/// # Example
/// ```
/// use nullspace_runtime::{compare_with_reference, DhArm, SVector};
/// let d = compare_with_reference(&DhArm::paper(), &SVector::from([0.1, 0.7, -0.3])).unwrap();
/// assert_eq!(d.worst(), 0.0); // the reference agrees with itself
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Discrepancy {
    /// f.
    pub position: f64,
    /// J.
    pub jacobian: f64,
    /// ∇²F_i, all together.
    pub task_hessians: f64,
    /// D = det(J Jᵀ).
    pub det_jjt: f64,
    /// H.
    pub manipulability: f64,
    /// ∇H.
    pub gradient: f64,
    /// ∇²H.
    pub hessian: f64,
    /// Eq. 11's Z.
    pub null_basis: f64,
    /// The adjugate basis.
    pub adjugate: f64,
    /// g (adjugate basis).
    pub g: f64,
    /// y (adjugate basis).
    pub y: f64,
    /// Z_adjᵀ B Z_adj.
    pub curvature: f64,
    /// `evaluate` against the individual methods of the same arm.
    pub bundle: f64,
}

impl Discrepancy {
    /// The largest of all; NaN if any is NaN (a NaN is the worst disagreement, never agreement).
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, SVector, compare_with_reference};
    /// let d = compare_with_reference(&DhArm::paper(), &SVector::from([0.1, 0.7, -0.4])).unwrap();
    /// assert_eq!(d.worst(), 0.0); // the reference against itself
    /// ```
    pub fn worst(&self) -> f64 {
        self.fields().into_iter().map(|(_, v)| v).fold(0.0, worse)
    }

    /// Every discrepancy with its name.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::{DhArm, SVector, compare_with_reference};
    /// let d = compare_with_reference(&DhArm::paper(), &SVector::from([0.1, 0.7, -0.4])).unwrap();
    /// assert_eq!(d.fields()[0].0, "position");
    /// ```
    pub fn fields(&self) -> [(&'static str, f64); 13] {
        [
            ("position", self.position),
            ("jacobian", self.jacobian),
            ("task_hessians", self.task_hessians),
            ("det_jjt", self.det_jjt),
            ("manipulability", self.manipulability),
            ("manipulability_gradient", self.gradient),
            ("manipulability_hessian", self.hessian),
            ("null_basis", self.null_basis),
            ("adjugate_null_basis", self.adjugate),
            ("g", self.g),
            ("y", self.y),
            ("adjugate_curvature", self.curvature),
            ("evaluate vs methods", self.bundle),
        ]
    }

    /// The largest value of each field over both.
    ///
    /// # Example
    /// ```
    /// use nullspace_runtime::Discrepancy;
    /// let a = Discrepancy { position: 1e-15, ..Discrepancy::default() };
    /// let b = Discrepancy { jacobian: 1e-14, ..Discrepancy::default() };
    /// assert_eq!(a.max(b).worst(), 1e-14);
    /// ```
    pub fn max(self, other: Self) -> Self {
        let f = worse;
        Self {
            position: f(self.position, other.position),
            jacobian: f(self.jacobian, other.jacobian),
            task_hessians: f(self.task_hessians, other.task_hessians),
            det_jjt: f(self.det_jjt, other.det_jjt),
            manipulability: f(self.manipulability, other.manipulability),
            gradient: f(self.gradient, other.gradient),
            hessian: f(self.hessian, other.hessian),
            null_basis: f(self.null_basis, other.null_basis),
            adjugate: f(self.adjugate, other.adjugate),
            g: f(self.g, other.g),
            y: f(self.y, other.y),
            curvature: f(self.curvature, other.curvature),
            bundle: f(self.bundle, other.bundle),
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

fn rel<const A: usize, const B: usize>(a: &SMatrix<f64, A, B>, b: &SMatrix<f64, A, B>) -> f64 {
    let d = (a - b).norm();
    let nb = b.norm();
    if nb > 0.0 { d / nb } else { d }
}

fn rel_all<const A: usize, const B: usize>(
    a: &[SMatrix<f64, A, B>],
    b: &[SMatrix<f64, A, B>],
) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm_squared())
        .sum::<f64>()
        .sqrt();
    let nb: f64 = b.iter().map(|y| y.norm_squared()).sum::<f64>().sqrt();
    if nb > 0.0 { d / nb } else { d }
}

/// Every quantity of `arm` against its reference description at `q`.
///
/// # Errors
/// The [`DhError`] of the description, if a field parameter is not finite.
///
/// # Example
/// ```
/// use nullspace_runtime::{DhArm, SVector, compare_with_reference};
/// // Any `PlanarArm + ToDhArm`, e.g. a derived struct; here the reference itself.
/// let d = compare_with_reference(&DhArm::paper(), &SVector::from([0.3, 1.2, -0.7])).unwrap();
/// assert!(d.worst() < 1e-12);
/// ```
pub fn compare_with_reference<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    q: &SVector<f64, N>,
) -> Result<Discrepancy, DhError>
where
    A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
{
    let reference = arm.to_dh_arm()?;
    let (e, r) = (arm.evaluate(q), reference.evaluate(q));
    let (g, y) = arm.optimality_constraint(q);
    let (rg, ry) = reference.optimality_constraint(q);
    let one = |a: f64, b: f64| {
        if b != 0.0 {
            (a - b).abs() / b.abs()
        } else {
            (a - b).abs()
        }
    };
    let bundle = [
        rel(&e.position, &arm.position(q)),
        rel(&e.jacobian, &arm.jacobian(q)),
        rel_all(&e.task_hessians, &arm.task_hessians(q)),
        (e.det_jjt - arm.det_jjt(q)).abs(),
        (e.manipulability - arm.manipulability(q)).abs(),
        rel(&e.manipulability_gradient, &arm.manipulability_gradient(q)),
        rel(&e.manipulability_hessian, &arm.manipulability_hessian(q)),
        rel(&e.null_basis, &arm.null_basis(q)),
    ]
    .into_iter()
    .fold(0.0, worse);
    Ok(Discrepancy {
        position: rel(&e.position, &r.position),
        jacobian: rel(&e.jacobian, &r.jacobian),
        task_hessians: rel_all(&e.task_hessians, &r.task_hessians),
        det_jjt: one(e.det_jjt, r.det_jjt),
        manipulability: one(e.manipulability, r.manipulability),
        gradient: rel(&e.manipulability_gradient, &r.manipulability_gradient),
        hessian: rel(&e.manipulability_hessian, &r.manipulability_hessian),
        null_basis: rel(&e.null_basis, &r.null_basis),
        adjugate: rel(
            &arm.adjugate_null_basis(q),
            &reference.adjugate_null_basis(q),
        ),
        g: rel(&g, &rg),
        y: rel(&y, &ry),
        curvature: rel(&arm.adjugate_curvature(q), &reference.adjugate_curvature(q)),
        bundle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DhArm, JointKind};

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
        fn adjugate_curvature(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 1, 1> {
            self.0.adjugate_curvature(q)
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
        assert!(d.gradient.is_nan());
        assert!(d.worst().is_nan(), "a NaN read as agreement: {d:?}");
        let merged = Discrepancy::default().max(d);
        assert!(merged.gradient.is_nan() && merged.worst().is_nan());
        assert!(Discrepancy::default().max(Discrepancy::default()).worst() == 0.0);
    }
}
