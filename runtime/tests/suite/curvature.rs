//! Settles the sign of B (Eq. 10) by measurement: d²H/dl² along traced
//! self-motion manifolds against uᵀBu, on and off the measure constraint locus.

use nalgebra::{SMatrix, SVector};
use nullspace_runtime::{
    Criterion, DhArm, Function, Joint, Measure, NullBasis, Optimality, PlanarArm, Task, linalg,
};

/// Newton on [f(θ) − x ; u·(θ − c) − s] = 0: the point of the manifold at
/// pseudo-arclength s from c along the unit tangent u.
fn point_at<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    x: &SVector<f64, M>,
    c: &SVector<f64, N>,
    u: &SVector<f64, N>,
    s: f64,
) -> SVector<f64, N> {
    let mut q = c + u * s;
    for _ in 0..50 {
        let mut a = SMatrix::<f64, N, N>::zeros();
        a.fixed_view_mut::<M, N>(0, 0).copy_from(&arm.jacobian(&q));
        a.fixed_view_mut::<1, N>(M, 0).copy_from(&u.transpose());
        let mut rhs = SVector::<f64, N>::zeros();
        rhs.fixed_view_mut::<M, 1>(0, 0)
            .copy_from(&(x - arm.position(&q)));
        rhs[M] = s - u.dot(&(q - c));
        let dq = linalg::solve(&a, &rhs).expect("bordered system is regular near the manifold");
        q += dq;
        if dq.norm() < 1e-15 * (1.0 + q.norm()) {
            break;
        }
    }
    assert!(
        (arm.position(&q) - x).norm() < 1e-12,
        "corrector converged onto f(θ) = x"
    );
    q
}

fn unit_tangent<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    nullspace_runtime::null_basis::compute::<N, M, R>(NullBasis::Unit, &arm.jacobian(q))
        .column(0)
        .into_owned()
}

/// d²H/dl² at c by central differences in pseudo-arclength (Richardson over h, 2h).
fn measured_curvature<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    c: &SVector<f64, N>,
) -> f64 {
    let x = arm.position(c);
    let u = unit_tangent(arm, c);
    let h0 = arm.criterion(c);
    let second = |h: f64| {
        let hp = arm.criterion(&point_at(arm, &x, c, &u, h));
        let hm = arm.criterion(&point_at(arm, &x, c, &u, -h));
        (hp + hm - 2.0 * h0) / (h * h)
    };
    let h = 2e-3;
    (4.0 * second(h) - second(2.0 * h)) / 3.0
}

struct Comparison {
    points: usize,
    on_mcl: usize,
    worst_minus: f64,
    worst_plus: f64,
}

/// Traces the manifold through q0, comparing at every point and at each MCL crossing.
fn compare_along<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    q0: SVector<f64, N>,
    steps: usize,
    step: f64,
) -> Comparison {
    let x = arm.position(&q0);
    let mut cmp = Comparison {
        points: 0,
        on_mcl: 0,
        worst_minus: 0.0,
        worst_plus: 0.0,
    };
    let mut check = |q: &SVector<f64, N>, on_mcl: bool| {
        let e = arm.evaluate(q);
        let o = Optimality::new(&e, NullBasis::Unit);
        let u = o.z.column(0).into_owned();
        let minus = o.reduced_hessian[(0, 0)];
        // The sign the paper prints: B = ∇²H + Σ λ_i ∇²F_i.
        let mut b_plus = e.criterion_hessian;
        for (h, l) in e.task_hessians.iter().zip(o.lambda.iter()) {
            b_plus += h * *l;
        }
        let plus = (u.transpose() * b_plus * u)[(0, 0)];
        let fd = measured_curvature(arm, q);
        // `f64::max` drops NaN: a NaN must fail here, not vanish from the worst case.
        assert!(
            minus.is_finite() && plus.is_finite() && fd.is_finite(),
            "non-finite curvature at {q:?}: ZᵀBZ = {minus}, printed sign {plus}, measured {fd}"
        );
        let scale = fd.abs().max(1e-3 * o.b.norm());
        cmp.worst_minus = cmp.worst_minus.max((minus - fd).abs() / scale);
        cmp.worst_plus = cmp.worst_plus.max((plus - fd).abs() / scale);
        cmp.points += 1;
        if on_mcl {
            cmp.on_mcl += 1;
            assert!(o.g[0].abs() < 1e-9, "bisection found g = 0");
            // Eq. 14 on the MCL: Z·y equals ZᵀBZ.
            let eq14 = o.eq14()[(0, 0)];
            assert!(
                (eq14 - minus).abs() <= 1e-8 * (1.0 + minus.abs()),
                "Zᵀyᵀ = {eq14}, ZᵀBZ = {minus}"
            );
        }
    };
    let mut q = q0;
    let mut g_prev = Optimality::new(&arm.evaluate(&q), NullBasis::Unit).g[0];
    for _ in 0..steps {
        let u = unit_tangent(arm, &q);
        let next = point_at(arm, &x, &q, &u, step);
        let g_next = Optimality::new(&arm.evaluate(&next), NullBasis::Unit).g[0];
        check(&next, false);
        if g_prev.signum() != g_next.signum() {
            // Bisect in pseudo-arclength between q and next for g = 0.
            let (mut lo, mut hi) = (0.0, step);
            let mut mid_q = next;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                mid_q = point_at(arm, &x, &q, &u, mid);
                let gm = Optimality::new(&arm.evaluate(&mid_q), NullBasis::Unit).g[0];
                if gm.signum() == g_prev.signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            check(&mid_q, true);
        }
        q = next;
        g_prev = g_next;
    }
    cmp
}

fn report(name: &str, c: &Comparison) {
    println!(
        "{name}: {} points ({} on the MCL); worst relative discrepancy: minus sign {:.2e}, printed plus sign {:.2e}",
        c.points, c.on_mcl, c.worst_minus, c.worst_plus
    );
    assert!(c.on_mcl >= 2, "{name}: the trace crossed the MCL");
    assert!(
        c.worst_minus < 1e-5,
        "{name}: ZᵀBZ with B = ∇²H − Σλ∇²F matches d²H/dl²"
    );
    assert!(
        c.worst_plus > 1e-2,
        "{name}: the printed sign is measurably wrong"
    );
}

#[test]
fn paper_arm_curvature_has_the_minus_sign() {
    let arm = DhArm::paper();
    let c = compare_along(&arm, SVector::from([0.2, 1.3, 0.9]), 400, 0.05);
    report("paper arm a = (3, 2.5, 2)", &c);
}

#[test]
fn other_position_arm_curvature_has_the_minus_sign() {
    let arm = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::revolute(1.7).with_theta(0.4),
            Joint::revolute(0.6),
        ],
    )
    .unwrap();
    let c = compare_along(&arm, SVector::from([-0.3, 0.8, 2.0]), 120, 0.04);
    report("position arm a = (1, 1.7, 0.6)", &c);
}

#[test]
fn pose_arm_curvature_has_the_minus_sign() {
    let arm = DhArm::<4, 3, 1>::new(
        Task::Pose,
        [
            Joint::revolute(1.2),
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.5),
        ],
    )
    .unwrap();
    let c = compare_along(&arm, SVector::from([0.1, 0.9, -0.7, 1.1]), 150, 0.04);
    report("pose arm a = (1.2, 1, 0.8, 0.5)", &c);
}

#[test]
fn prismatic_arm_curvature_has_the_minus_sign() {
    let arm = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::prismatic(0.8).with_theta(0.5),
            Joint::revolute(0.9),
        ],
    )
    .unwrap();
    let c = compare_along(&arm, SVector::from([0.3, 0.4, 1.2]), 100, 0.03);
    report("revolute-prismatic-revolute arm", &c);
}

/// Every built-in criterion and three expressions: d²H/dl² measured along the traced
/// manifold against ZᵀBZ built from that criterion's ∇²H and λ, on arms that are not
/// the paper's (position and pose).
#[test]
fn every_criterion_curvature_matches_the_trace() {
    let m = Criterion::Measure;
    let criteria = [
        m(Measure::InverseCondition),
        m(Measure::MinSingularValue),
        m(Measure::JointLimits),
        m(Measure::JointLimitBarrier),
        m(Measure::Manipulability) - Criterion::Const(0.1) * Criterion::Joint(1).powi(2),
        m(Measure::InverseCondition).call(Function::Ln) + Criterion::Joint(2).call(Function::Cos),
        (m(Measure::MinSingularValue) * m(Measure::Manipulability)).call(Function::Sqrt)
            / (Criterion::Const(1.0) + (-m(Measure::JointLimits)).call(Function::Exp)),
    ];
    let position = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::revolute(1.7).with_theta(0.4),
            Joint::revolute(0.6),
        ],
    )
    .unwrap()
    .with_limits([None, Some((-4.0, 4.5)), Some((-3.5, 4.0))])
    .unwrap();
    let pose = DhArm::<4, 3, 1>::new(Task::Pose, [1.2, 1.0, 0.8, 0.5].map(Joint::revolute))
        .unwrap()
        .with_limits([
            None,
            Some((-4.0, 4.0)),
            Some((-4.0, 3.0)),
            Some((-3.0, 4.0)),
        ])
        .unwrap();
    for c in criteria {
        let arm = position.clone().with_criterion(c.clone()).unwrap();
        let p = compare_along(&arm, SVector::from([-0.3, 0.8, 2.0]), 60, 0.03);
        let arm = pose.clone().with_criterion(c.clone()).unwrap();
        let q = compare_along(&arm, SVector::from([0.1, 0.9, -0.7, 1.1]), 60, 0.03);
        println!(
            "{c}: position {} points ({} on the MCL) worst {:.1e}; pose {} points ({} on the MCL) worst {:.1e}",
            p.points, p.on_mcl, p.worst_minus, q.points, q.on_mcl, q.worst_minus
        );
        assert!(
            p.worst_minus < 1e-5 && q.worst_minus < 1e-5,
            "{c}: ZᵀBZ matches d²H/dl²"
        );
    }
}
