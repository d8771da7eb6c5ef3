//! Certificates of the critical points on a few arms, timed: `cargo run --release -p nullspace-benches --example certify`
//! (`-- --pose` for the pose arms alone).
use nullspace_analysis::{CertifyOptions, certify_algorithmic_points, certify_critical_points};
use nullspace_codegen::spec::ArmSpec;
use nullspace_interp::Interpreted;
use nullspace_runtime::{Joint, SVector, Task};

fn show<const N: usize, const R: usize>(name: &str, links: [f64; N], x: [f64; 2]) {
    show_on::<N, 2, R>(name, Task::Position, links.map(Joint::revolute), x);
}

/// Any task: a pose target is (x, y, φ).
fn show_on<const N: usize, const M: usize, const R: usize>(
    name: &str,
    task: Task,
    joints: [Joint; N],
    x: [f64; M],
) {
    let spec = ArmSpec::of_joints(task, &joints);
    let arm = Interpreted::<N, M, R>::new(&spec, vec![]).expect("dims");
    let c = certify_critical_points(
        &arm,
        &SVector::from(x),
        &CertifyOptions {
            seconds: 120.0,
            ..Default::default()
        },
    )
    .expect("certify");
    let proven = c.boxes.iter().filter(|b| b.index.is_some()).count();
    let mut by_index = vec![0; R + 1];
    for b in &c.boxes {
        if let Some(k) = b.index {
            by_index[k] += 1;
        }
    }
    println!(
        "{name}: {} points, {proven} indices proven {by_index:?}, undecided {} boxes ({:.3e}), ambiguous {}, {} boxes, {:.3} s, check {:?}",
        c.boxes.len(),
        c.undecided_boxes,
        c.undecided_volume,
        c.ambiguous,
        c.boxes_processed,
        c.seconds,
        c.verified
    );
}

fn algorithmic<const N: usize, const R: usize>(name: &str, links: [f64; N]) {
    let spec = ArmSpec::of_joints(Task::Position, &links.map(Joint::revolute));
    let arm = Interpreted::<N, 2, R>::new(&spec, vec![]).expect("dims");
    let band: f64 = std::env::var("BAND")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1e-6);
    let o = CertifyOptions {
        seconds: 120.0,
        singular_band: band,
        ..Default::default()
    };
    let c = certify_algorithmic_points(&arm, &o).expect("certify");
    let whole: f64 = c.domain.iter().map(|(lo, hi)| hi - lo).product();
    println!(
        "{name}: {} algorithmic singular points, undecided {} boxes, band {:.2e} of the volume, ambiguous {}, {} boxes, {:.3} s, check {:?}",
        c.boxes.len(),
        c.undecided_boxes,
        c.band_volume / whole,
        c.ambiguous,
        c.boxes_processed,
        c.seconds,
        c.verified
    );
    for b in &c.boxes {
        let t: Vec<String> = b.theta[1..].iter().map(|v| format!("{v:.5}")).collect();
        println!("  θ2… = ({}), |f| = {:.5}", t.join(", "), b.radius);
    }
}

fn pose() {
    show_on::<4, 3, 1>(
        "pose 4R (1, 0.8, 0.7, 0.5) at (1.5, 0.5, 0.3)",
        Task::Pose,
        [1.0, 0.8, 0.7, 0.5].map(Joint::revolute),
        [1.5, 0.5, 0.3],
    );
    show_on::<5, 3, 2>(
        "pose 5R (1, 0.9, 0.8, 0.7, 0.4) at (2.2, 0.6, 0.5)",
        Task::Pose,
        [1.0, 0.9, 0.8, 0.7, 0.4].map(Joint::revolute),
        [2.2, 0.6, 0.5],
    );
    show_on::<6, 3, 3>(
        "pose 6R (1, 0.9, 0.8, 0.7, 0.6, 0.4) at (2.8, 0.6, 0.5)",
        Task::Pose,
        [1.0, 0.9, 0.8, 0.7, 0.6, 0.4].map(Joint::revolute),
        [2.8, 0.6, 0.5],
    );
}

fn main() {
    if std::env::args().any(|a| a == "--pose") {
        pose();
        return;
    }
    algorithmic::<3, 1>("paper (3, 2.5, 2)", [3.0, 2.5, 2.0]);
    if std::env::args().any(|a| a == "--algorithmic") {
        algorithmic::<4, 2>("4R (1.2, 1, 0.8, 0.6)", [1.2, 1.0, 0.8, 0.6]);
        return;
    }
    show::<3, 1>("paper (3, 2.5, 2) at (2, 0)", [3.0, 2.5, 2.0], [2.0, 0.0]);
    show::<4, 2>("4R (1, 1, 1, 1) at (3.2, 0)", [1.0; 4], [3.2, 0.0]);
    show::<4, 2>(
        "4R (1.2, 1, 0.8, 0.6) at (2.9, 0)",
        [1.2, 1.0, 0.8, 0.6],
        [2.9, 0.0],
    );
    show::<5, 3>(
        "5R (1.3, 1.1, 0.9, 0.8, 0.7) at (4.6, 0)",
        [1.3, 1.1, 0.9, 0.8, 0.7],
        [4.6, 0.0],
    );
    show::<5, 3>("5R (1, 1, 1, 1, 1) at (4.3, 0)", [1.0; 5], [4.3, 0.0]);
    pose();
    if std::env::args().any(|a| a == "--all") {
        show::<4, 2>(
            "4R (1.5, 0.7, 1.1, 0.4) at (1.7, 0)",
            [1.5, 0.7, 1.1, 0.4],
            [1.7, 0.0],
        );
    }
}
