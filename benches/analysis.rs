//! Analysis throughput: the SFS map of the paper's arm (ZᵀBZ sign, g and D on an N×N
//! grid) single-threaded and on every core, and extended-Jacobian tracking of Eq. 18.
//!
//! Run: `cargo bench -p nullspace-benches --bench analysis`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nullspace::PlanarArm;
use nullspace::analysis::{
    Circle, MapOptions, Method, Slice, TorusMap, TrackOptions, track, two_stage,
};

#[derive(PlanarArm)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
struct Paper;

fn maps(c: &mut Criterion) {
    let mut g = c.benchmark_group("sfs_map");
    g.sample_size(10);
    let single = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let all = rayon::ThreadPoolBuilder::new().build().unwrap();
    for n in [256usize, 1024] {
        let opts = MapOptions {
            grid: n,
            ..MapOptions::default()
        };
        for (label, pool) in [("1_thread", &single), ("all_threads", &all)] {
            g.bench_function(BenchmarkId::new(label, n), |b| {
                b.iter(|| {
                    pool.install(|| {
                        TorusMap::compute(black_box(&Paper), Slice::theta23().unwrap(), &opts)
                            .unwrap()
                    })
                })
            });
        }
    }
    g.finish();
}

fn tracking(c: &mut Criterion) {
    let task = Circle { r: 1.0, c: 3.0 };
    let opts = TrackOptions::default();
    let (start, _) = two_stage(&Paper, &task, 10.0, &opts).unwrap();
    let mut g = c.benchmark_group("tracking");
    g.sample_size(10);
    g.bench_function("extended_jacobian_circle", |b| {
        b.iter(|| {
            track(
                black_box(&Paper),
                &task,
                &Method::ExtendedJacobian { gain: 10.0 },
                &start.theta,
                &opts,
            )
            .unwrap()
        })
    });
    g.bench_function("two_stage_circle", |b| {
        b.iter(|| two_stage(black_box(&Paper), &task, 10.0, &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, maps, tracking);
criterion_main!(benches);
