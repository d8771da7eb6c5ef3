//! Size and cost of the generated bundle per n: graph nodes, operations and `let`
//! bindings of `evaluate`, and the expansion time (spec → tokens, median of 5).
//!
//! Run: `cargo run --release -p nullspace-codegen --example stats`

use std::time::Instant;

fn main() {
    println!(
        "{:>3} {:>5} {:>8} {:>8} {:>8} {:>12}",
        "n", "task", "nodes", "ops", "lets", "expand [ms]"
    );
    for task in ["position", "pose"] {
        let mut points = Vec::new();
        for n in [3, 4, 5, 6, 7, 8, 10, 12, 14, 16]
            .into_iter()
            .filter(|&n| task == "position" || n > 3)
        {
            let attrs = format!("#[joints({})]\n", vec!["revolute { a: 1.0 }"; n].join(", "));
            let src = format!("#[arm(task = {task})]\n{attrs}struct Arm;");
            let input: syn::DeriveInput = syn::parse_str(&src).unwrap();
            let mut times = Vec::new();
            let mut stats = Default::default();
            for _ in 0..5 {
                let t = Instant::now();
                let (tokens, s) = nullspace_codegen::expand_with_stats(&input);
                times.push(t.elapsed().as_secs_f64() * 1e3);
                std::hint::black_box(tokens);
                stats = s;
            }
            times.sort_by(f64::total_cmp);
            let s: nullspace_codegen::Stats = stats;
            println!(
                "{n:>3} {task:>5} {:>8} {:>8} {:>8} {:>12.2}",
                s.nodes, s.bundle_ops, s.bundle_lets, times[2]
            );
            if n >= 4 {
                points.push(((n as f64).ln(), (s.bundle_ops as f64).ln()));
            }
        }
        println!(
            "{task}: operations grow like n^{:.2} (least squares on log-log, n = 4..16)",
            slope(&points)
        );
    }
}

/// The least-squares slope of y on x.
fn slope(points: &[(f64, f64)]) -> f64 {
    let k = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / k, b + y / k));
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    sxy / sxx
}
