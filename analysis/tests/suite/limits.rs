//! Joint limits in the analysis: tracking stops where a joint reaches one, and a
//! criterion undefined beyond them (the barrier) has its critical points inside.

use nalgebra::SVector;
use nullspace_analysis::{
    Circle, Method, Outcome, TraceOptions, TrackOptions, components, critical_points, torus_seeds,
    track,
};
use nullspace_runtime::{Criterion, DhArm, Measure, PlanarArm, Tolerances};

#[test]
fn tracking_stops_at_a_joint_limit() {
    // the paper's global maximum, with joint 2 allowed only ±0.05 rad around it
    let start = SVector::from([-1.52148, 1.95101, 1.35324]);
    let arm = DhArm::paper()
        .with_limits([None, Some((start[1] - 0.05, start[1] + 0.05)), None])
        .unwrap();
    // the circle of Eq. 18 by the extended Jacobian
    let circle = |arm: &DhArm<3, 2, 1>| {
        let method = Method::ExtendedJacobian { gain: 10.0 };
        track(
            arm,
            &Circle { r: 1.0, c: 3.0 },
            &method,
            &start,
            &TrackOptions::default(),
        )
        .unwrap()
    };
    let run = circle(&arm);
    assert_eq!(run.outcome, Outcome::JointLimit);
    assert!(run.t_end > 0.0 && run.t_end < 1.0, "t = {}", run.t_end);
    let (lo, hi) = arm.limits()[1].unwrap();
    let end = run.theta_end[1];
    assert!(
        !(lo < end && end < hi) && (end - lo).abs().min((end - hi).abs()) < 0.01,
        "θ2 = {end}"
    );
    // without the limit the same run completes
    assert_eq!(circle(&DhArm::paper()).outcome, Outcome::Completed);
}

#[test]
fn barrier_critical_points_lie_inside_the_limits() {
    let limits = (-2.618, 2.618);
    let arm = DhArm::paper()
        .with_limits([None, Some(limits), Some(limits)])
        .unwrap()
        .with_criterion(Criterion::Measure(Measure::JointLimitBarrier))
        .unwrap();
    let x = SVector::from([2.0, 0.0]);
    let manifolds = components(
        &arm,
        &torus_seeds(&arm, &x, 48),
        &x,
        &TraceOptions::default(),
    )
    .unwrap();
    let points = critical_points(&arm, &x, &manifolds, 1e-9, &Tolerances::default()).unwrap();
    assert!(!points.is_empty());
    for p in &points {
        for k in 1..3 {
            assert!(
                limits.0 < p.theta[k] && p.theta[k] < limits.1,
                "{:?}",
                p.theta
            );
        }
        let (g, _) = arm.optimality_constraint(&p.theta);
        assert!(g[0].abs() < 1e-9 && p.h.is_finite(), "g = {g}, H = {}", p.h);
    }
}
