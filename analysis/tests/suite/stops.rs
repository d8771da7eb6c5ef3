//! Tracking stops that hang on no step size: coarse runs (rtol 1e-6, steps up to half the
//! task) stop where fine ones (1e-9, steps of 0.01) do, at an algorithmic singularity the
//! coarse steps would otherwise chatter at for the whole step budget, and at a stall.
//! Found by comparing the two on the paper's arm from every critical point projected onto
//! five circles (120 pairs).

use nalgebra::SVector;
use nullspace_analysis::{Circle, Method, Outcome, TrackOptions, Tracking, track};
use nullspace_runtime::DhArm;

fn run(start: [f64; 3], rtol: f64, max_step: f64) -> Tracking<3> {
    let opts = TrackOptions {
        rtol,
        atol: rtol * 1e-2,
        max_step,
        ..TrackOptions::default()
    };
    let task = Circle { r: 1.5, c: 3.5 };
    let method = Method::ExtendedJacobian { gain: 10.0 };
    track(
        &DhArm::paper(),
        &task,
        &method,
        &SVector::from(start),
        &opts,
    )
    .unwrap()
}

fn agree(start: [f64; 3], outcome: Outcome, t_end: f64) {
    let fine = run(start, 1e-9, 0.01);
    let coarse = run(start, 1e-6, 0.5);
    for (what, r) in [("fine", &fine), ("coarse", &coarse)] {
        assert_eq!(r.outcome, outcome, "{what}: {:?} at {}", r.outcome, r.t_end);
        assert!((r.t_end - t_end).abs() < 5e-5, "{what}: at {}", r.t_end);
        // well inside the default 200 000 (the coarse runs took them all before)
        assert!(r.samples.len() < 5000, "{what}: {} steps", r.samples.len());
    }
}

#[test]
fn a_coarse_run_stops_at_the_algorithmic_singularity_a_fine_one_does() {
    // before: the coarse run chattered at t = 0.2049 with the margin at 3e-3, three times
    // the threshold, until the step limit
    agree(
        [-0.8420610974663192, 2.000076547083319, -1.184003503023879],
        Outcome::AlgorithmicSingularity,
        0.204895,
    );
}

#[test]
fn a_coarse_run_stalls_where_a_fine_one_does() {
    // before: 94 000 steps to the step limit at t = 0.0059
    agree(
        [
            -0.0072680143467331116,
            0.9138116643357383,
            4.037358946254606,
        ],
        Outcome::Stalled,
        0.004494,
    );
}
