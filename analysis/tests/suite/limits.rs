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

/// The paper's circle, except that its velocity is not finite after t = 0.4.
struct Broken;

impl nullspace_analysis::Trajectory<2> for Broken {
    fn position(&self, t: f64) -> SVector<f64, 2> {
        Circle { r: 1.0, c: 3.0 }.position(t)
    }
    fn velocity(&self, t: f64) -> SVector<f64, 2> {
        if t > 0.4 {
            SVector::from([f64::NAN, 0.0])
        } else {
            Circle { r: 1.0, c: 3.0 }.velocity(t)
        }
    }
    fn duration(&self) -> f64 {
        1.0
    }
}

#[test]
fn a_failure_no_margin_explains_is_stalled_not_a_singularity() {
    use nullspace_analysis::Trajectory;
    // the global maximum: far from every singularity along the circle
    let start = SVector::from([-1.52148, 1.95101, 1.35324]);
    let arm = DhArm::paper();
    for method in [
        Method::ExtendedJacobian { gain: 10.0 },
        Method::GradientProjection { gain: 10.0, k: 0.0 },
    ] {
        let run = track(&arm, &Broken, &method, &start, &TrackOptions::default()).unwrap();
        assert_eq!(run.outcome, Outcome::Stalled, "{method:?}");
        assert_eq!(run.outcome.name(), "stalled");
        // the end is one finite state, at its own time, before the failure
        assert!(run.t_end <= 0.4 && run.t_end > 0.3, "t = {}", run.t_end);
        assert!(run.theta_end.iter().all(|v| v.is_finite()));
        let last = run.samples.last().unwrap();
        assert_eq!((last.t, last.theta), (run.t_end, run.theta_end));
        let tip = arm.position(&run.theta_end);
        assert!((tip - Broken.position(run.t_end)).norm() < 1e-6);
        // the margins there are far from their thresholds (the algorithmic margin is
        // the extended Jacobian's; gradient projection has none)
        assert!(last.sigma_j > 1e-2, "{last:?}");
        match method {
            Method::ExtendedJacobian { .. } => assert!(last.algorithmic_margin > 1e-2),
            Method::GradientProjection { .. } => assert!(last.algorithmic_margin.is_nan()),
        }
    }
}

/// A criterion that is not 2π-periodic (Liégeois's, on joints with limits) is a function
/// of the coordinates in (−π, π], not of the configuration: every point reported is a
/// zero of g where it is reported, the traced loops' (r = 1) and the sampled surface's
/// (r = 2) alike. Newton used to converge 2π away and the point was wrapped off g = 0.
#[test]
fn critical_points_of_a_criterion_that_is_not_periodic_are_critical_where_reported() {
    use nullspace_analysis::{critical_points_from, manifold_samples};
    use nullspace_runtime::{Joint, Task};
    let liegeois = Criterion::Measure(Measure::JointLimits);
    let three = DhArm::<3, 2, 1>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::revolute(2.0),
            Joint::revolute(1.5),
        ],
    )
    .unwrap()
    .with_limits([None, Some((-2.6, 2.6)), Some((-2.6, 2.6))])
    .unwrap()
    .with_criterion(liegeois.clone())
    .unwrap();
    let four = DhArm::<4, 2, 2>::new(Task::Position, [1.2, 1.0, 0.8, 0.6].map(Joint::revolute))
        .unwrap()
        .with_limits([None, Some((-2.5, 2.5)), Some((-2.0, 2.8)), None])
        .unwrap()
        .with_criterion(liegeois)
        .unwrap();
    fn on_g<const N: usize, const R: usize>(arm: &DhArm<N, 2, R>, theta: &SVector<f64, N>) {
        let g = arm.optimality_constraint(theta).0.norm();
        assert!(g < 1e-8, "g = {g} at the reported {theta:?}");
        assert!(
            theta.iter().all(|v| v.abs() <= std::f64::consts::PI),
            "{theta:?}"
        );
    }
    let x = SVector::from([2.5, 0.5]);
    let loops = components(
        &three,
        &torus_seeds(&three, &x, 48),
        &x,
        &TraceOptions::default(),
    )
    .unwrap();
    let points = critical_points(&three, &x, &loops, 1e-9, &Tolerances::default()).unwrap();
    assert!(!points.is_empty());
    for p in &points {
        on_g(&three, &p.theta);
    }
    let x = SVector::from([1.7, 0.4]);
    let seeds = manifold_samples(&four, &x, 512, 1.0);
    let points = critical_points_from(&four, &x, &seeds, 1e-9, &Tolerances::default()).unwrap();
    assert!(points.len() >= 2, "{}", points.len());
    for p in &points {
        on_g(&four, &p.theta);
    }
}
