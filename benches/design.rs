//! Design objectives per second (`optimize`'s unit of work): each objective of one design
//! at n = 3 (the paper's arm and circle), 4 and 6 (all-revolute arms on circles inside
//! their annuli), single-threaded, with the defaults of `nullspace optimize`.
//!
//! Run: `cargo bench -p nullspace-benches --bench design`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nullspace_analysis::{Circle, StudyPath};
use nullspace_commands::optimize::{Objective, Request, Variable, objective_at};
use nullspace_interp::description::{Description, parse};

/// An all-revolute arm of these lengths, and a circle (r, c) inside its reach.
fn arm(lengths: &[f64]) -> Description {
    let text: String = lengths
        .iter()
        .map(|a| format!("[[joint]]\nkind = \"revolute\"\na = {a}\n"))
        .collect();
    parse("arm.toml", &text).unwrap()
}

fn objectives(c: &mut Criterion) {
    let single = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let cases = [
        (vec![3.0, 2.5, 2.0], (1.0, 3.0)),
        (vec![1.2, 1.0, 0.8, 0.6], (0.3, 2.0)),
        (vec![1.0, 0.9, 0.8, 0.7, 0.6, 0.5], (0.5, 2.5)),
    ];
    let mut g = c.benchmark_group("design_objective");
    g.sample_size(10);
    for (lengths, (r, centre)) in cases {
        let d = arm(&lengths);
        let n = lengths.len();
        let last = lengths[n - 1];
        for objective in ["two_stage_margin", "invertible_range", "sfs_fraction"] {
            let request = Request {
                vary: vec![Variable::new(&d, &format!("a{n}"), 0.5 * last, 1.5 * last).unwrap()],
                objective: Objective::parse(objective).unwrap(),
                task: nullspace_commands::optimize::Task {
                    path: StudyPath::Circle(Circle { r, c: centre }),
                    ..Request::default().task
                },
                ..Request::default()
            };
            g.bench_function(BenchmarkId::new(objective, n), |b| {
                b.iter(|| {
                    single.install(|| {
                        objective_at(black_box(&d), "arm.toml", &request, &[last]).unwrap()
                    })
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, objectives);
criterion_main!(benches);
