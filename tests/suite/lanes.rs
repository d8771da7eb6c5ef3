//! Four configurations per call: a generic derived arm at `F64x4` against the same arm
//! at `f64`, lane by lane, over random designs and configurations (exactly singular ones
//! too), and wide's vectorised `sin_cos` against `f64::sin_cos` within the documented
//! 4 ulp (measured: 2).

use nullspace::lanes::{F64x4, VECTOR_SIN_COS_LIMIT, lane, pack};
use nullspace::{Evaluation, PlanarArm, Real, SVector};
use proptest::prelude::*;

use super::arms::GenericPoseArm;

/// A 4R position arm (r = 2) with every length a parameter.
#[derive(PlanarArm, Clone, Copy, Debug)]
#[joints(revolute { a: a1 }, revolute { a: a2 }, revolute { a: a3 }, revolute { a: a4 })]
struct FourR<T> {
    a1: T,
    a2: T,
    a3: T,
    a4: T,
}

/// Every output of the bundle, flattened, for lane `i` (or for an f64 evaluation).
fn flat<T: Real, const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R, T>,
    get: impl Fn(T) -> f64,
) -> Vec<f64> {
    let mut v: Vec<f64> = e.position.iter().map(|&x| get(x)).collect();
    v.extend(e.jacobian.iter().map(|&x| get(x)));
    for h in &e.task_hessians {
        v.extend(h.iter().map(|&x| get(x)));
    }
    v.extend([get(e.det_jjt), get(e.manipulability)]);
    v.extend(e.manipulability_gradient.iter().map(|&x| get(x)));
    v.extend(e.manipulability_hessian.iter().map(|&x| get(x)));
    v.extend(e.null_basis.iter().map(|&x| get(x)));
    v
}

/// Lane and scalar agree: the same NaN pattern everywhere, and finite values within
/// `tol` relative to the largest. Near a kinematic singularity (H < 1e-3 |J|^M) the
/// quantities past ∇²F_i amplify the lanes' 2-ulp `sin_cos` differences by the
/// conditioning, so there only f, J and ∇²F_i are compared by value.
fn agree<const N: usize, const M: usize, const R: usize>(
    lanes: &[f64],
    scalar_eval: &Evaluation<N, M, R, f64>,
    tol: f64,
) -> Result<(), TestCaseError> {
    let scalar = flat(scalar_eval, |x| x);
    prop_assert_eq!(lanes.len(), scalar.len());
    let regular = scalar_eval.manipulability > 1e-3 * scalar_eval.jacobian.norm().powi(M as i32);
    let by_value = if regular {
        scalar.len()
    } else {
        M + M * N + M * N * N
    };
    let scale = scalar[..by_value]
        .iter()
        .filter(|x| x.is_finite())
        .fold(1.0f64, |m, x| m.max(x.abs()));
    for (k, (a, b)) in lanes.iter().zip(&scalar).enumerate() {
        prop_assert_eq!(a.is_nan(), b.is_nan(), "entry {}: {} vs {}", k, a, b);
        if k >= by_value {
            continue;
        }
        if b.is_finite() {
            prop_assert!((a - b).abs() <= tol * scale, "entry {}: {} vs {}", k, a, b);
        } else if !b.is_nan() {
            prop_assert_eq!(a, b);
        }
    }
    Ok(())
}

fn lanes_of<const N: usize>(qs: &[[f64; N]; 4]) -> SVector<F64x4, N> {
    SVector::from_fn(|k, _| pack([qs[0][k], qs[1][k], qs[2][k], qs[3][k]]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn pose_arm_lanes_are_the_scalar_path(
        designs in prop::array::uniform4((0.3f64..2.0, -1.5f64..1.5, 0.3f64..2.0)),
        qs in prop::array::uniform4(prop::array::uniform5(-3.2f64..3.2)),
    ) {
        let wide_arm = GenericPoseArm {
            l1: pack(designs.map(|d| d.0)),
            phi: pack(designs.map(|d| d.1)),
            l4: pack(designs.map(|d| d.2)),
        };
        let e = wide_arm.evaluate(&lanes_of(&qs));
        for i in 0..4 {
            let arm = GenericPoseArm { l1: designs[i].0, phi: designs[i].1, l4: designs[i].2 };
            let scalar = arm.evaluate(&SVector::from(qs[i]));
            agree(&flat(&e, |x| lane(x, i)), &scalar, 1e-9)?;
        }
    }

    #[test]
    fn four_r_lanes_are_the_scalar_path(
        designs in prop::array::uniform4(prop::array::uniform4(0.3f64..2.0)),
        mut qs in prop::array::uniform4(prop::array::uniform4(-3.2f64..3.2)),
        singular in 0usize..4,
    ) {
        // one lane exactly singular: the arm stretched out (D = 0, H = 0)
        qs[singular] = [qs[singular][0], 0.0, 0.0, 0.0];
        let wide_arm = FourR {
            a1: pack(designs.map(|d| d[0])),
            a2: pack(designs.map(|d| d[1])),
            a3: pack(designs.map(|d| d[2])),
            a4: pack(designs.map(|d| d[3])),
        };
        let e = wide_arm.evaluate(&lanes_of(&qs));
        for i in 0..4 {
            let d = designs[i];
            let arm = FourR { a1: d[0], a2: d[1], a3: d[2], a4: d[3] };
            let scalar = arm.evaluate(&SVector::from(qs[i]));
            agree(&flat(&e, |x| lane(x, i)), &scalar, 1e-9)?;
        }
    }
}

/// Distance in units in the last place of the reference value.
fn ulps(a: f64, reference: f64) -> f64 {
    if a == reference {
        return 0.0;
    }
    let e = reference.abs().max(f64::MIN_POSITIVE);
    (a - reference).abs() / (2f64.powi(e.log2().floor() as i32) * f64::EPSILON)
}

#[test]
fn vector_sin_cos_is_within_four_ulp_up_to_the_limit() {
    let mut worst = 0.0f64;
    for (hi, count) in [
        (8.0 * std::f64::consts::PI, 400_000),
        (1e3, 100_000),
        (VECTOR_SIN_COS_LIMIT, 100_000),
    ] {
        for i in 0..count {
            let x = -hi + 2.0 * hi * (i as f64 + 0.37) / count as f64;
            let (s, c) = Real::sin_cos(F64x4::splat(x));
            let (rs, rc) = x.sin_cos();
            worst = worst.max(ulps(lane(s, 0), rs)).max(ulps(lane(c, 0), rc));
        }
    }
    assert!(worst.is_finite() && worst <= 4.0, "worst {worst} ulp");
}

#[test]
fn large_and_nan_lanes_take_the_scalar_sin_cos() {
    let x = [0.5, 3e9, f64::NAN, -1e12];
    let (s, c) = Real::sin_cos(pack(x));
    for (i, xi) in x.iter().enumerate() {
        let (rs, rc) = xi.sin_cos();
        assert_eq!(lane(s, i).to_bits(), rs.to_bits(), "lane {i}");
        assert_eq!(lane(c, i).to_bits(), rc.to_bits(), "lane {i}");
    }
}
