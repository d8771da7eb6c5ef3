//! J̇ and the bias acceleration J̇θ̇, generated, against the num-dual reference (1e-10),
//! against central differences of J along q(t) = q + t·θ̇, and J̇θ̇ against the second
//! difference of f along the same path (θ̈ = 0), on arms that are not the paper's.

use nullspace::{PlanarArm, SVector, ToDhArm};
use proptest::prelude::*;

use super::arms;
use arms::{FourR, PoseArm};

fn check<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + ToDhArm<N, M, R>),
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let (jd, bias) = (arm.jacobian_dot(&q, &qd), arm.bias_acceleration(&q, &qd));
    prop_assert!(jd.iter().chain(bias.iter()).all(|x| x.is_finite()));
    let reference = arm.to_dh_arm().unwrap();
    let scale = 1.0 + qd.norm() * (1.0 + qd.norm());
    prop_assert!((jd - reference.jacobian_dot(&q, &qd)).norm() <= 1e-10 * scale);
    prop_assert!((bias - reference.bias_acceleration(&q, &qd)).norm() <= 1e-10 * scale);
    // J̇ is the derivative of J along the path
    let h = 1e-6;
    let fd = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
    prop_assert!((jd - fd).norm() <= 1e-6 * scale, "{} vs {}", jd, fd);
    // J̇θ̇ is f̈ at θ̈ = 0
    let h = 1e-4;
    let fdd = (arm.position(&(q + qd * h)) - arm.position(&q) * 2.0 + arm.position(&(q - qd * h)))
        / (h * h);
    prop_assert!((bias - fdd).norm() <= 1e-5 * scale, "{} vs {}", bias, fdd);
    // J̇θ̇ = J̇ · θ̇
    prop_assert!((bias - jd * qd).norm() <= 1e-12 * scale);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn pose_arm(q in prop::array::uniform5(-3.0f64..3.0), qd in prop::array::uniform5(-2.0f64..2.0), l4 in 0.3f64..1.5) {
        let mut q = SVector::from(q);
        q[1] = 0.5 + q[1] / 6.0;
        check(&PoseArm { l4 }, q, SVector::from(qd))?;
    }

    #[test]
    fn four_r(q in prop::array::uniform4(-3.0f64..3.0), qd in prop::array::uniform4(-2.0f64..2.0)) {
        check(&FourR, SVector::from(q), SVector::from(qd))?;
    }
}

#[test]
fn at_rest_there_is_no_bias() {
    let q = SVector::from([0.3, 0.4, -1.0, 0.2]);
    let zero = SVector::<f64, 4>::zeros();
    assert_eq!(
        FourR.bias_acceleration(&q, &zero),
        SVector::<f64, 2>::zeros()
    );
    assert_eq!(
        FourR.jacobian_dot(&q, &zero),
        nullspace::SMatrix::<f64, 2, 4>::zeros()
    );
}
