//! The derive's compiled `evaluate` per configuration, one call after another and as
//! [`nullspace::evaluate_batch`] on every core, for `python/examples/speed.py` to set
//! beside the Python package's batched evaluation (prints JSON: ns per configuration).
//!
//! Run: `cargo run --release --example evaluate_speed`

use std::hint::black_box;
use std::time::Instant;

use nullspace::{PlanarArm, SVector};

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
struct Paper;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.0 }, revolute { a: 0.9 }, revolute { a: 0.8 }, revolute { a: 0.7 },
    revolute { a: 0.6 }, revolute { a: 0.5 }, revolute { a: 0.4 },
)]
struct SevenR;

/// Best of five passes over `k` configurations: ns per `evaluate` in a loop, and per
/// configuration of `evaluate_batch`.
fn time<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + Sync),
) -> (f64, f64) {
    let k = 200_000;
    let qs: Vec<SVector<f64, N>> = (0..k)
        .map(|i| SVector::from_fn(|j, _| ((i * N + j) as f64 * 0.618).sin() * 3.0))
        .collect();
    let best = |f: &dyn Fn()| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_nanos() as f64 / k as f64
            })
            .fold(f64::INFINITY, f64::min)
    };
    let one = best(&|| {
        for q in &qs {
            black_box(arm.evaluate(black_box(q)));
        }
    });
    let batch = best(&|| {
        black_box(nullspace::evaluate_batch(arm, black_box(&qs)));
    });
    (one, batch)
}

fn main() {
    let (paper, paper_batch) = time(&Paper);
    let (seven, seven_batch) = time(&SevenR);
    println!(
        "{{\"paper\": {paper:.1}, \"seven_r\": {seven:.1}, \"paper_batch\": {paper_batch:.1}, \"seven_r_batch\": {seven_batch:.1}, \"threads\": {}}}",
        std::thread::available_parallelism().map_or(1, usize::from)
    );
}
