//! Generated solvers in other scalars: `f32` against `f64`, and num-dual's dual
//! numbers, whose derivatives with respect to link lengths and angles (field
//! parameters) are checked against central differences of the `f64` solver, and whose
//! derivatives with respect to joint angles against the generated ∇H.

use nullspace::nalgebra::{Const, U1};
use nullspace::num_dual::{Dual64, DualSVec64};
use nullspace::{PlanarArm, Real, SVector, compare_with_reference};
use proptest::prelude::*;

use super::arms::GenericPoseArm;

/// The paper's arm with its link lengths as parameters, in any scalar.
#[derive(PlanarArm, Clone, Copy, Debug)]
#[joints(revolute { a: l1 }, revolute { a: l2 }, revolute { a: l3 })]
struct Arm<T> {
    l1: T,
    l2: T,
    l3: T,
}

fn arm<T: Real>(l: [f64; 3]) -> Arm<T> {
    Arm {
        l1: T::from_f64(l[0]),
        l2: T::from_f64(l[1]),
        l3: T::from_f64(l[2]),
    }
}

fn lift<T: Real, const N: usize>(q: &SVector<f64, N>) -> SVector<T, N> {
    q.map(T::from_f64)
}

/// The scalar quantities whose parameter derivatives a design optimiser wants:
/// H, ∂H/∂θ_i, g (Eq. 7) and Z_adjᵀBZ_adj (Eq. 10), for an arm in any scalar.
fn design_outputs<T: Real>(arm: &Arm<T>, q: &SVector<T, 3>) -> [T; 6] {
    let h = arm.manipulability(q);
    let grad = arm.manipulability_gradient(q);
    let (g, _) = arm.optimality_constraint(q);
    let c = arm.adjugate_reduced_hessian(q);
    [h, grad[0], grad[1], grad[2], g[0], c[(0, 0)]]
}

fn regular() -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    (
        [0.5..3.5f64, 0.5..3.5f64, 0.5..3.5f64],
        [-3.1..3.1f64, -3.1..3.1f64, -3.1..3.1f64],
    )
        .prop_filter("away from kinematic singularities", |(l, q)| {
            let a = arm::<f64>(*l);
            let q = SVector::from(*q);
            a.manipulability(&q) > 0.05 * l.iter().product::<f64>().powf(2.0 / 3.0)
        })
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 200,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn close(a: f64, b: f64, rel: f64, scale: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(scale)
}

proptest! {
    #![proptest_config(config())]

    /// `Arm<f64>` is a full generated solver: it agrees with the num-dual reference.
    #[test]
    fn f64_instance_matches_the_reference((l, q) in regular()) {
        let d = compare_with_reference(&arm::<f64>(l), &q.into()).unwrap();
        prop_assert!(d.worst() < 1e-9, "{d:?}");
    }

    /// `Arm<f32>` computes the same quantities to f32 accuracy.
    #[test]
    fn f32_instance_matches_f64((l, q) in regular()) {
        // f64 on the same, f32-rounded, inputs: what is compared is the arithmetic,
        // not how the outputs' conditioning amplifies the inputs' rounding
        let (l, q) = (l.map(|v| f64::from(v as f32)), q.map(|v| f64::from(v as f32)));
        let q64 = SVector::from(q);
        let want = design_outputs(&arm::<f64>(l), &q64);
        let got = design_outputs(&arm::<f32>(l), &q64.map(|x| x as f32));
        let scale = want[0];
        for (g, w) in got.iter().zip(want) {
            prop_assert!(close(f64::from(*g), w, 1e-3, scale), "f32 {g} vs f64 {w}");
        }
    }

    /// d/dl_k of H, ∇H, g and ZᵀBZ from one `DualSVec64<3>` evaluation matches
    /// central differences of the f64 solver in each link length.
    #[test]
    fn link_length_derivatives_match_central_differences((l, q) in regular()) {
        let dual = Arm {
            l1: DualSVec64::<3>::from_re(l[0]).derivative(0),
            l2: DualSVec64::<3>::from_re(l[1]).derivative(1),
            l3: DualSVec64::<3>::from_re(l[2]).derivative(2),
        };
        let q = SVector::from(q);
        let out = design_outputs(&dual, &lift(&q));
        let value = design_outputs(&arm::<f64>(l), &q);
        for k in 0..3 {
            let h = 1e-5;
            let (mut lp, mut lm) = (l, l);
            lp[k] += h;
            lm[k] -= h;
            let (fp, fm) = (design_outputs(&arm::<f64>(lp), &q), design_outputs(&arm::<f64>(lm), &q));
            for i in 0..6 {
                prop_assert!(close(out[i].re, value[i], 1e-12, value[0]));
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                let ad = out[i].eps.unwrap_generic(Const::<3>, U1)[k];
                let scale = value.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                prop_assert!(close(ad, fd, 1e-5, scale), "output {i}, d/dl{}: dual {ad} vs differences {fd}", k + 1);
            }
        }
    }

    /// Dual numbers in the joint angles reproduce the generated ∇H, a second
    /// route to the same derivative.
    #[test]
    fn joint_derivatives_reproduce_the_gradient((l, q) in regular()) {
        let a64 = arm::<f64>(l);
        let q = SVector::from(q);
        let grad = a64.manipulability_gradient(&q);
        let dual = arm::<Dual64>(l);
        for i in 0..3 {
            let mut qd: SVector<Dual64, 3> = lift(&q);
            qd[i] = qd[i].derivative();
            let h = dual.manipulability(&qd);
            prop_assert!(close(h.eps, grad[i], 1e-10, a64.manipulability(&q)), "∂H/∂θ{i}: {} vs {}", h.eps, grad[i]);
        }
    }
}

/// The angle parameter of a prismatic joint and a link length of a pose arm,
/// through H and ZᵀBZ (r = 2: its trace and determinant).
#[test]
fn pose_arm_parameter_derivatives_match_central_differences() {
    let q = SVector::from([0.4, 0.7, -0.9, 1.1, 0.6]);
    let outputs = |a: &GenericPoseArm<Dual64>| {
        let qd = lift::<Dual64, 5>(&q);
        let c = a.adjugate_reduced_hessian(&qd);
        [a.manipulability(&qd), c.trace(), c.determinant()]
    };
    let base = [0.8, 0.3, 1.3];
    let make = |p: [f64; 3], k: Option<usize>| {
        let v = |i: usize| {
            let x = Dual64::from(p[i]);
            if k == Some(i) { x.derivative() } else { x }
        };
        GenericPoseArm {
            l1: v(0),
            phi: v(1),
            l4: v(2),
        }
    };
    for k in 0..3 {
        let ad = outputs(&make(base, Some(k)));
        let h = 1e-5;
        let (mut pp, mut pm) = (base, base);
        pp[k] += h;
        pm[k] -= h;
        let (fp, fm) = (outputs(&make(pp, None)), outputs(&make(pm, None)));
        for i in 0..3 {
            let fd = (fp[i].re - fm[i].re) / (2.0 * h);
            assert!(
                close(ad[i].eps, fd, 1e-6, ad[i].re.abs().max(1.0)),
                "output {i}, parameter {k}: dual {} vs differences {fd}",
                ad[i].eps
            );
        }
    }
}

/// With nothing seeded, every derivative part is exactly zero: constants enter as
/// `Real::from_f64`, with no derivative of their own.
#[test]
fn unseeded_parameters_have_no_derivative() {
    let dual = arm::<Dual64>([3.0, 2.5, 2.0]);
    let out = design_outputs(&dual, &lift(&SVector::from([0.1, 1.2, -0.7])));
    assert!(out.iter().all(|o| o.eps == 0.0 && o.re.is_finite()));
    // ∂H/∂θ1 is exactly zero (H does not depend on the base angle), the rest are not
    assert_eq!(out[1].re, 0.0);
    assert!(out.iter().enumerate().all(|(i, o)| i == 1 || o.re != 0.0));
}

proptest! {
    #![proptest_config(config())]

    /// The derived solver in `Interval`: over a random box, at random points of it, every
    /// f64 value of the same solver lies in the box's enclosure (H, ∇H, J, f).
    #[test]
    fn the_derived_solver_encloses_its_values_over_boxes(
        l in [0.5..3.5f64, 0.5..3.5f64, 0.5..3.5f64],
        centre in [-3.1..3.1f64, -3.1..3.1f64, -3.1..3.1f64],
        half in [0.0..0.3f64, 0.0..0.3f64, 0.0..0.3f64],
        at in proptest::collection::vec([-1.0..=1.0f64, -1.0..=1.0f64, -1.0..=1.0f64], 4),
    ) {
        use nullspace::Interval;
        let boxed = arm::<Interval>(l);
        let x = SVector::<Interval, 3>::from_fn(|k, _| {
            Interval::new(centre[k] - half[k], centre[k] + half[k])
        });
        let (f, j, h, g) = (
            boxed.position(&x),
            boxed.jacobian(&x),
            boxed.manipulability(&x),
            boxed.manipulability_gradient(&x),
        );
        let point = arm::<f64>(l);
        for t in at {
            let q = SVector::<f64, 3>::from_fn(|k, _| centre[k] + half[k] * t[k]);
            let inside = |e: Interval, v: f64| v.is_finite() && e.contains(v);
            prop_assert!((0..2).all(|i| inside(f[i], point.position(&q)[i])));
            prop_assert!(j.iter().zip(point.jacobian(&q).iter()).all(|(e, v)| inside(*e, *v)));
            prop_assert!(inside(h, point.manipulability(&q)), "H {:?} vs {}", h, point.manipulability(&q));
            prop_assert!(g.iter().zip(point.manipulability_gradient(&q).iter()).all(|(e, v)| inside(*e, *v)) || h.lo <= 0.0);
        }
    }
}
