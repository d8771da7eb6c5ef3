//! Codegen cost: spec → tokens (parse, validate, model, emit) for n = 3..12.
//!
//! Run: `cargo bench -p nullspace-benches --bench expand`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn expand(c: &mut Criterion) {
    let mut g = c.benchmark_group("expand");
    g.sample_size(10);
    for task in ["position", "pose"] {
        for n in [3usize, 4, 6, 8, 10, 12] {
            if task == "pose" && n < 4 {
                continue;
            }
            let attrs = format!("#[joints({})]\n", vec!["revolute { a: 1.0 }"; n].join(", "));
            let input: syn::DeriveInput =
                syn::parse_str(&format!("#[arm(task = {task})]\n{attrs}struct Arm;")).unwrap();
            g.bench_function(BenchmarkId::new(task, n), |b| {
                b.iter(|| nullspace_codegen::derive_planar_arm(std::hint::black_box(&input)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, expand);
criterion_main!(benches);
