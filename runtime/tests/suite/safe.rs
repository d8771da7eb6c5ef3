//! The safe layer and `DhArm` validation: typed errors, never a NaN in an `Ok`.

use nalgebra::SVector;
use nullspace_runtime::{
    DhArm, DhError, EvalError, Joint, NullBasis, PlanarArm, SafeArm, Task, Tolerances,
};
use proptest::prelude::*;
use std::f64::consts::PI;

fn tol() -> Tolerances {
    Tolerances::default()
}

#[test]
fn stretched_and_folded_paper_arm_are_kinematic_singularities() {
    let arm = DhArm::paper();
    for q in [
        [0.4, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [-2.0, PI, 0.0],
        [1.0, 0.0, PI],
        [0.3, PI, PI],
    ] {
        let q = SVector::from(q);
        for result in [
            arm.try_manipulability_gradient(&q, &tol()).map(|_| ()),
            arm.try_manipulability_hessian(&q, &tol()).map(|_| ()),
            arm.try_evaluate(&q, &tol()).map(|_| ()),
            arm.try_optimality(&q, NullBasis::Unit, &tol()).map(|_| ()),
        ] {
            assert!(
                matches!(result, Err(EvalError::KinematicSingularity { .. })),
                "{q}: {result:?}"
            );
        }
        // H itself is defined there, and zero up to the rounding of J Jᵀ (formed
        // directly by the reference: its error is about sqrt(ε)·‖J‖²).
        let j = arm.try_jacobian(&q).unwrap();
        assert!(arm.try_manipulability(&q).unwrap() <= 1e-6 * j.norm_squared());
    }
}

#[test]
fn raw_methods_return_non_finite_values_where_documented() {
    // θ1 = θ2 = θ3 = 0 makes every minor of J exactly zero: D = 0.
    let arm = DhArm::paper();
    let q = SVector::from([0.0, 0.0, 0.0]);
    assert_eq!(arm.det_jjt(&q), 0.0);
    assert_eq!(arm.manipulability(&q), 0.0);
    assert!(
        arm.manipulability_gradient(&q)
            .iter()
            .any(|v| !v.is_finite())
    );
    assert!(
        arm.manipulability_hessian(&q)
            .iter()
            .any(|v| !v.is_finite())
    );
}

/// Two prismatic joints along x make J_m exactly singular while J keeps full rank.
#[test]
fn pole_of_eq11_is_an_error_only_for_eq11() {
    let arm = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::prismatic(1.0),
            Joint::prismatic(1.0),
            Joint::revolute(1.0),
        ],
    )
    .unwrap();
    let q = SVector::from([0.0, 0.0, 0.5]);
    assert!(
        arm.null_basis(&q).iter().any(|v| !v.is_finite()),
        "raw Eq. 11 is not finite on its pole"
    );
    assert!(matches!(
        arm.try_null_basis(&q, &tol()),
        Err(EvalError::SingularMinor { .. })
    ));
    assert!(matches!(
        arm.try_evaluate(&q, &tol()),
        Err(EvalError::SingularMinor { .. })
    ));
    assert!(matches!(
        arm.try_optimality(&q, NullBasis::Eq11, &tol()),
        Err(EvalError::SingularMinor { .. })
    ));
    for basis in [NullBasis::Adjugate, NullBasis::Unit] {
        let o = arm.try_optimality(&q, basis, &tol()).unwrap();
        assert!(o.z.iter().all(|v| v.is_finite()) && o.z.norm() > 0.5);
    }
}

#[test]
fn the_paper_arm_near_its_pole_of_eq11() {
    // l2 sin θ2 = −l3 sin(θ2 + θ3) with θ2 + θ3 = −π/2: det J_m ≈ 0, J full rank.
    let arm = DhArm::paper();
    let t2 = (0.8f64).asin();
    let q = SVector::from([0.7, t2, -PI / 2.0 - t2]);
    assert!(matches!(
        arm.try_null_basis(&q, &tol()),
        Err(EvalError::SingularMinor { .. })
    ));
    assert!(arm.try_optimality(&q, NullBasis::Unit, &tol()).is_ok());
}

#[test]
fn non_finite_joint_coordinates_are_rejected() {
    let arm = DhArm::paper();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let q = SVector::from([0.1, bad, 0.2]);
        let expect = |r: Result<(), EvalError>| {
            assert!(
                matches!(r, Err(EvalError::NonFiniteInput { joint: 1, .. })),
                "{r:?}"
            )
        };
        expect(arm.try_position(&q).map(|_| ()));
        expect(arm.try_jacobian(&q).map(|_| ()));
        expect(arm.try_task_hessians(&q).map(|_| ()));
        expect(arm.try_manipulability(&q).map(|_| ()));
        expect(arm.try_manipulability_gradient(&q, &tol()).map(|_| ()));
        expect(arm.try_manipulability_hessian(&q, &tol()).map(|_| ()));
        expect(arm.try_null_basis(&q, &tol()).map(|_| ()));
        expect(arm.try_evaluate(&q, &tol()).map(|_| ()));
        expect(arm.try_optimality(&q, NullBasis::Unit, &tol()).map(|_| ()));
    }
}

#[test]
fn every_invalid_description_has_its_error() {
    let ok = Joint::revolute(1.0);
    let err =
        DhArm::<3, 2, 1>::new(Task::Position, [ok, Joint::revolute(f64::NAN), ok]).unwrap_err();
    assert!(matches!(err, DhError::NonFiniteLength { joint: 1, .. }));
    let err = DhArm::<3, 2, 1>::new(Task::Position, [ok, ok, Joint::prismatic(f64::INFINITY)])
        .unwrap_err();
    assert!(matches!(err, DhError::NonFiniteLength { joint: 2, .. }));
    let err = DhArm::<3, 2, 1>::new(Task::Position, [ok.with_theta(f64::NEG_INFINITY), ok, ok])
        .unwrap_err();
    assert!(matches!(err, DhError::NonFiniteAngle { joint: 0, .. }));
    let err = DhArm::<3, 2, 1>::new(Task::Pose, [ok; 3]).unwrap_err();
    assert_eq!(
        err,
        DhError::TaskDimension {
            task: Task::Pose,
            required: 3,
            m: 2
        }
    );
    let err = DhArm::<4, 3, 1>::new(Task::Position, [ok; 4]).unwrap_err();
    assert_eq!(
        err,
        DhError::TaskDimension {
            task: Task::Position,
            required: 2,
            m: 3
        }
    );
    let err = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::prismatic(1.0); 4]).unwrap_err();
    assert_eq!(err, DhError::OrientationUncontrolled);
    // Messages name the joint and the value.
    let msg = DhError::NonFiniteLength {
        joint: 1,
        value: f64::NAN,
    }
    .to_string();
    assert!(msg.contains("joint 1") && msg.contains("NaN"), "{msg}");
}

/// Angles drawn from a set rich in exact singularities (0, ±π) and generic values.
fn hostile_angle() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(PI), Just(-PI), Just(PI / 2.0), -3.2f64..3.2]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]
    /// Every safe call returns finite values or a typed error, singular or not.
    #[test]
    fn safe_layer_never_returns_non_finite_values(q in prop::array::uniform3(hostile_angle()), a in prop::array::uniform3(prop_oneof![Just(0.0), 0.1f64..3.0])) {
        let arm = DhArm::<3, 2, 1>::new(Task::Position, a.map(Joint::revolute)).unwrap();
        let q = SVector::from(q);
        let t = tol();
        if let Ok(v) = arm.try_manipulability_gradient(&q, &t) { prop_assert!(v.iter().all(|x| x.is_finite())); }
        if let Ok(v) = arm.try_manipulability_hessian(&q, &t) { prop_assert!(v.iter().all(|x| x.is_finite())); }
        if let Ok(v) = arm.try_null_basis(&q, &t) { prop_assert!(v.iter().all(|x| x.is_finite())); }
        if let Ok(e) = arm.try_evaluate(&q, &t) { prop_assert!(e.manipulability_hessian.iter().all(|x| x.is_finite())); }
        for basis in [NullBasis::Eq11, NullBasis::Adjugate, NullBasis::Unit] {
            if let Ok(o) = arm.try_optimality(&q, basis, &t) {
                prop_assert!(o.reduced_hessian.iter().chain(o.y.iter()).chain(o.g.iter()).all(|x| x.is_finite()));
            }
        }
    }
}

/// An arm whose J has equal singular values (rows orthonormal) and whose
/// singular-value criterion is therefore not differentiable: what the safe layer reports.
struct Isotropic;

impl nullspace_runtime::PlanarArm<3, 2, 1> for Isotropic {
    fn joint_kinds(&self) -> [nullspace_runtime::JointKind; 3] {
        [nullspace_runtime::JointKind::Revolute; 3]
    }
    fn position(&self, _: &SVector<f64, 3>) -> SVector<f64, 2> {
        SVector::zeros()
    }
    fn jacobian(&self, _: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 2, 3> {
        nalgebra::SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    }
    fn task_hessians(&self, _: &SVector<f64, 3>) -> [nalgebra::SMatrix<f64, 3, 3>; 2] {
        [nalgebra::SMatrix::zeros(); 2]
    }
    fn det_jjt(&self, _: &SVector<f64, 3>) -> f64 {
        1.0
    }
    fn manipulability(&self, _: &SVector<f64, 3>) -> f64 {
        1.0
    }
    fn manipulability_gradient(&self, _: &SVector<f64, 3>) -> SVector<f64, 3> {
        SVector::zeros()
    }
    fn manipulability_hessian(&self, _: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 3, 3> {
        nalgebra::SMatrix::zeros()
    }
    // the inverse condition number at σ_min = σ_max: 1, with an undefined derivative
    fn criterion(&self, _: &SVector<f64, 3>) -> f64 {
        1.0
    }
    fn criterion_gradient(&self, _: &SVector<f64, 3>) -> SVector<f64, 3> {
        SVector::from_element(f64::NAN)
    }
    fn null_basis(&self, _: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 3, 1> {
        nalgebra::SMatrix::from([[0.0, 0.0, -1.0]])
    }
    fn adjugate_null_basis(&self, q: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 3, 1> {
        self.null_basis(q)
    }
    fn optimality_constraint(
        &self,
        _: &SVector<f64, 3>,
    ) -> (SVector<f64, 1>, nalgebra::SMatrix<f64, 1, 3>) {
        (
            SVector::from_element(f64::NAN),
            nalgebra::SMatrix::from_element(f64::NAN),
        )
    }
    fn adjugate_reduced_hessian(&self, _: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 1, 1> {
        nalgebra::SMatrix::from_element(f64::NAN)
    }
}

#[test]
fn equal_singular_values_are_named() {
    let q = SVector::zeros();
    let e = Isotropic.try_criterion_gradient(&q, &tol()).unwrap_err();
    assert_eq!(e, EvalError::EqualSingularValues { ratio: 1.0 });
    assert!(e.to_string().contains("σ_min = σ_max"));
    // finite values pass through
    assert_eq!(Isotropic.try_criterion(&q, &tol()), Ok(1.0));
    let e = Isotropic
        .try_optimality(&q, NullBasis::Unit, &tol())
        .unwrap_err();
    assert!(matches!(e, EvalError::EqualSingularValues { .. }), "{e}");
}
