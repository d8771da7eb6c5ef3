//! Section IV of the paper, checked by independent means: critical points against
//! f(θ) = x and g = 0 and against d²H/dl² measured along the traced manifold; tracking
//! against its own invariants; every outcome class; typed errors for bad inputs.

use nullspace::analysis::*;
use nullspace::{Extremum, NullBasis, Optimality, PlanarArm, SVector, Tolerances};

#[derive(PlanarArm)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
struct Paper;

fn paper_points() -> (Vec<Manifold<3>>, Vec<CriticalPoint<3>>) {
    let x0 = SVector::from([2.0, 0.0]);
    let seeds = torus_seeds(&Paper, &x0, 96);
    let manifolds = components(&Paper, &seeds, &x0, &TraceOptions::default()).unwrap();
    let points = critical_points(&Paper, &x0, &manifolds, 1e-9, &Tolerances::default()).unwrap();
    (manifolds, points)
}

/// d²H/dl² by central differences of H along the manifold, in pseudo-arclength.
fn measured_curvature(q: &SVector<f64, 3>) -> f64 {
    let x = Paper.position(q);
    let u = Optimality::new(&Paper.evaluate(q), NullBasis::Unit)
        .z
        .column(0)
        .into_owned();
    let h = 1e-3;
    let at = |s: f64| {
        let mut p = q + u * s;
        for _ in 0..30 {
            let mut a = nullspace::SMatrix::<f64, 3, 3>::zeros();
            a.fixed_view_mut::<2, 3>(0, 0)
                .copy_from(&Paper.jacobian(&p));
            a.fixed_view_mut::<1, 3>(2, 0).copy_from(&u.transpose());
            let r = x - Paper.position(&p);
            let rhs = SVector::from([r[0], r[1], s - u.dot(&(p - q))]);
            p += nullspace_runtime::linalg::solve(&a, &rhs).unwrap();
        }
        Paper.manipulability(&p)
    };
    (at(h) + at(-h) - 2.0 * at(0.0)) / (h * h)
}

#[test]
fn critical_points_are_on_the_manifold_and_the_mcl_and_classified_by_measured_curvature() {
    let (manifolds, points) = paper_points();
    assert_eq!(manifolds.len(), 1);
    assert_eq!(manifolds[0].stop, TraceStop::Closed);
    assert_eq!(points.len(), 12, "six mirror pairs");
    let x0 = SVector::from([2.0, 0.0]);
    for c in &points {
        assert!((Paper.position(&c.theta) - x0).norm() < 1e-10);
        let o = Optimality::new(&Paper.evaluate(&c.theta), NullBasis::Unit);
        assert!(o.g[0].abs() < 1e-10, "g = {}", o.g[0]);
        let fd = measured_curvature(&c.theta);
        assert!(
            (fd - c.curvature).abs() < 1e-4 * (1.0 + fd.abs()),
            "{fd} vs {}",
            c.curvature
        );
        let expected = if fd < 0.0 {
            Extremum::Maximum
        } else {
            Extremum::Minimum
        };
        assert_eq!(c.kind, expected);
    }
    // Mirror images (θ → −θ) have equal H: the global maximum is a tied pair.
    let global: Vec<_> = points.iter().filter(|c| c.global_max).collect();
    assert_eq!(global.len(), 2);
    assert!(
        (global[0].theta + global[1].theta).norm() < 1e-8,
        "a mirror pair"
    );
    let best = points.iter().find(|c| c.global_max).unwrap();
    assert!(points.iter().all(|c| c.h <= best.h + 1e-12));
    // the manifold's own samples never beat the global maximum
    assert!(
        manifolds[0]
            .points
            .iter()
            .all(|q| Paper.manipulability(q) <= best.h + 1e-9)
    );
}

#[test]
fn tracking_keeps_its_invariants_and_every_outcome_appears() {
    let (_, points) = paper_points();
    let task = Circle { r: 1.0, c: 3.0 };
    let opts = TrackOptions::default();
    let mut outcomes = std::collections::HashSet::new();
    for c in &points {
        let run = track(
            &Paper,
            &task,
            &Method::ExtendedJacobian { gain: 10.0 },
            &c.theta,
            &opts,
        )
        .unwrap();
        outcomes.insert(run.outcome);
        for s in &run.samples {
            assert!(s.error <= 1e-6, "‖f − x_d‖ = {} at t = {}", s.error, s.t);
            assert!(s.g.abs() <= 1e-6, "|g| = {} at t = {}", s.g, s.t);
        }
        // the invertible workspace predicts the outcome
        let w = invertible_workspace(&Paper, &c.theta, 7.5, &opts).unwrap();
        assert_eq!(
            w.covers(2.0, 4.0),
            run.outcome == Outcome::Completed,
            "start {:?}: {w:?} vs {:?}",
            c.theta,
            run.outcome
        );
        if run.outcome == Outcome::Completed {
            assert_eq!(
                run.closed,
                Some(true),
                "a completed extended-Jacobian cycle is conservative"
            );
            assert_eq!(c.kind, Extremum::Maximum);
        }
        let gp = track(
            &Paper,
            &task,
            &Method::GradientProjection { gain: 10.0, k: 1.0 },
            &c.theta,
            &opts,
        )
        .unwrap();
        assert_eq!(gp.outcome, Outcome::Completed);
        assert_eq!(
            gp.closed,
            Some(false),
            "gradient projection does not return to its start"
        );
        assert!(gp.samples.iter().all(|s| s.error <= 1e-6));
    }
    assert!(outcomes.contains(&Outcome::Completed));
    assert!(outcomes.contains(&Outcome::KinematicSingularity));
    assert!(outcomes.contains(&Outcome::AlgorithmicSingularity));
    // the two-stage method starts from the global maximum and completes the cycle
    let (best, run) = two_stage(&Paper, &task, 10.0, &opts).unwrap();
    assert!(best.global_max);
    assert_eq!((run.outcome, run.closed), (Outcome::Completed, Some(true)));
}

#[test]
fn step_limit_is_an_outcome() {
    let (_, points) = paper_points();
    let opts = TrackOptions {
        max_steps: 10,
        ..TrackOptions::default()
    };
    let run = track(
        &Paper,
        &Circle { r: 1.0, c: 3.0 },
        &Method::ExtendedJacobian { gain: 10.0 },
        &points[0].theta,
        &opts,
    )
    .unwrap();
    assert_eq!(run.outcome, Outcome::StepLimit);
    assert!(run.t_end > 0.0 && run.t_end < 1.0);
}

#[test]
fn every_iterative_routine_stops_at_its_limits_with_what_it_has() {
    use std::time::Duration;
    let x0 = SVector::from([2.0, 0.0]);
    let seed = SVector::from([0.0, 1.0, 1.0]);
    // continuation: steps and time
    let m = trace(
        &Paper,
        &seed,
        &x0,
        &TraceOptions {
            max_steps: 5,
            ..TraceOptions::default()
        },
    )
    .unwrap();
    assert_eq!((m.stop, m.points.len()), (TraceStop::MaxSteps, 6));
    let m = trace(
        &Paper,
        &seed,
        &x0,
        &TraceOptions {
            time_limit: Some(Duration::ZERO),
            ..TraceOptions::default()
        },
    )
    .unwrap();
    assert_eq!((m.stop, m.points.len()), (TraceStop::TimeLimit, 1));
    // tracking: time (steps are tested above)
    let run = track(
        &Paper,
        &Circle { r: 1.0, c: 3.0 },
        &Method::ExtendedJacobian { gain: 10.0 },
        &m.points[0],
        &TrackOptions {
            time_limit: Some(Duration::ZERO),
            ..TrackOptions::default()
        },
    )
    .unwrap();
    assert_eq!((run.outcome, run.samples.len()), (Outcome::TimeLimit, 1));
    // Newton: the iteration limit, with the best residual so far
    match project(
        &Paper,
        &SVector::from([0.0, 0.2, 0.2]),
        &x0,
        &NewtonOptions {
            max_iterations: 1,
            ..NewtonOptions::default()
        },
    ) {
        Err(AnalysisError::Unreachable {
            residual: Some(residual),
            ..
        }) => {
            assert!(residual.is_finite() && residual > 0.0)
        }
        other => panic!("{other:?}"),
    }
    // grids: the largest accepted size
    let too_big = MapOptions {
        grid: GRID_SIDES.end() + 1,
        ..MapOptions::default()
    };
    assert!(matches!(
        TorusMap::compute(&Paper, Slice::theta23().unwrap(), &too_big),
        Err(AnalysisError::InvalidOption(_))
    ));
}

#[test]
fn maps_and_algorithmic_singular_points() {
    let map = TorusMap::compute(
        &Paper,
        Slice::theta23().unwrap(),
        &MapOptions {
            grid: 128,
            ..Default::default()
        },
    )
    .unwrap();
    let sfs = map.sfs_fraction();
    assert!(sfs > 0.5 && sfs < 0.65, "{sfs}");
    let alg = algorithmic_singular_points(&Paper, &map);
    assert!(!alg.is_empty());
    let slice = Slice::<3>::theta23().unwrap();
    for &(a, b) in &alg {
        // on the MCL and on an inflection curve, to Newton accuracy: Eq. 14 holds there
        let o = Optimality::new(&Paper.evaluate(&slice.at(a, b)), NullBasis::Unit);
        assert!(
            o.g[0].abs() < 1e-8 && o.reduced_hessian[(0, 0)].abs() < 1e-8,
            "{:?}",
            (o.g, o.reduced_hessian)
        );
        assert!(o.eq14()[(0, 0)].abs() < 1e-7);
    }
    // mirror symmetry of the torus map: (θ2, θ3) → (−θ2, −θ3)
    for &(a, b) in &alg {
        assert!(
            alg.iter()
                .any(|&(c, d)| (c + a).abs() < 1e-6 && (d + b).abs() < 1e-6)
        );
    }
    // the kinematic singular points of the 3R arm: θ2, θ3 ∈ {0, π}, to grid accuracy
    for (a, b) in map.kinematic_singular_points() {
        let near = |v: f64| v.abs() < 0.1 || (v.abs() - std::f64::consts::PI).abs() < 0.1;
        assert!(near(a) && near(b), "({a}, {b})");
    }
    assert!(!map.mcl().is_empty() && !map.inflection().is_empty() && !map.manifold(2.0).is_empty());
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let far = SVector::from([9.0, 0.0]);
    assert!(matches!(
        project(
            &Paper,
            &SVector::from([0.0, 1.0, 1.0]),
            &far,
            &NewtonOptions::default()
        ),
        Err(AnalysisError::Unreachable { .. })
    ));
    assert!(torus_seeds(&Paper, &far, 64).is_empty());
    let nan = SVector::from([f64::NAN, 0.0, 0.0]);
    assert!(matches!(
        track(
            &Paper,
            &Circle { r: 1.0, c: 3.0 },
            &Method::ExtendedJacobian { gain: 1.0 },
            &nan,
            &TrackOptions::default()
        ),
        Err(AnalysisError::NonFinite { .. })
    ));
    assert!(matches!(
        TorusMap::compute(
            &Paper,
            Slice::theta23().unwrap(),
            &MapOptions {
                grid: 0,
                ..Default::default()
            }
        ),
        Err(AnalysisError::InvalidOption(_))
    ));
    assert!(matches!(
        Slice::<4>::theta23(),
        Err(AnalysisError::NeedsSlice { n: 4 })
    ));
    let bad = TraceOptions {
        step: 0.0,
        ..TraceOptions::default()
    };
    assert!(matches!(
        trace(
            &Paper,
            &SVector::from([0.0, 1.0, 1.0]),
            &SVector::from([2.0, 0.0]),
            &bad
        ),
        Err(AnalysisError::InvalidOption(_))
    ));
    assert!(matches!(
        invertible_workspace(
            &Paper,
            &SVector::from([0.0, 1.0, 1.0]),
            f64::INFINITY,
            &TrackOptions::default()
        ),
        Err(AnalysisError::InvalidOption(_))
    ));
}
