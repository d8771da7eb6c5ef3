//! Generated solvers against the num-dual reference and the trig floor, per n:
//! the bundle (`evaluate`), single methods, and n `sin_cos` calls on black-boxed inputs.
//!
//! With the CasADi peer (benches/casadi_peer.py, then compiled here with `cc`), each
//! group also times CasADi's C for the same bundle, after checking that it computes the
//! same numbers.
//!
//! With the Pinocchio peer (benches/peer/pinocchio.cpp, compiled here against the `pin`
//! wheel's headers), each position group also times Pinocchio's frame Jacobian and
//! kinematic Hessian beside `jacobian` and `jacobian` + `task_hessians`, after the same
//! kind of check.
//!
//! Run: `sh benches/peers.sh` (optional: both peers in target/peers), then
//! `cargo bench -p nullspace-benches --bench kinematics`, which ends with a table of the ratios (or says which
//! peer was skipped and why); more columns: `python3 benches/report.py`. Both sides on
//! the native target: `RUSTFLAGS="-C target-cpu=native" cargo bench -p nullspace-benches --bench kinematics`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nullspace::lanes::{F64x4, lane, pack};
use nullspace::{DhArm, Evaluation, JointKind, PlanarArm, SVector, ToDhArm};

#[path = "peer/casadi.rs"]
mod casadi;
#[path = "peer/pinocchio.rs"]
mod pinocchio;
#[path = "peer/summary.rs"]
mod summary;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(revolute { a: 3.00 }, revolute { a: 2.50 }, revolute { a: 2.00 })]
struct Position3;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
)]
struct Position4;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
)]
struct Position6;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
)]
struct Position7;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
)]
struct Position8;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
    revolute { a: 0.60 },
    revolute { a: 0.55 },
)]
struct Position10;

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
    revolute { a: 0.60 },
    revolute { a: 0.55 },
    revolute { a: 0.50 },
    revolute { a: 0.45 },
)]
struct Position12;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
)]
struct Pose4;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
)]
struct Pose6;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
)]
struct Pose7;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
)]
struct Pose8;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
    revolute { a: 0.60 },
    revolute { a: 0.55 },
)]
struct Pose10;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.00 },
    revolute { a: 0.95 },
    revolute { a: 0.90 },
    revolute { a: 0.85 },
    revolute { a: 0.80 },
    revolute { a: 0.75 },
    revolute { a: 0.70 },
    revolute { a: 0.65 },
    revolute { a: 0.60 },
    revolute { a: 0.55 },
    revolute { a: 0.50 },
    revolute { a: 0.45 },
)]
struct Pose12;

/// A generic arm (every length a field of type T) for lanes against scalar: the same
/// body at F64x4 and at f64, built from an array of lengths.
macro_rules! lanes_arm {
    ($name:ident, $n:literal: $($a:ident),*) => {
        #[derive(PlanarArm, Clone, Copy)]
        #[joints($(revolute { a: $a }),*)]
        struct $name<T> {
            $($a: T),*
        }

        impl<T> $name<T> {
            fn new([$($a),*]: [T; $n]) -> Self {
                $name { $($a),* }
            }
        }
    };
}

lanes_arm!(Lanes3, 3: a0, a1, a2);
lanes_arm!(Lanes7, 7: a0, a1, a2, a3, a4, a5, a6);
lanes_arm!(Lanes12, 12: a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11);

/// The largest difference, relative where |b| > 1; a NaN on either side is infinitely
/// far, so it can never read as agreement.
fn worst_difference(ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    ours.iter()
        .zip(theirs)
        .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
        .fold(
            0.0f64,
            |w, e| if e.is_nan() { f64::INFINITY } else { w.max(e) },
        )
}

/// A configuration away from singularities.
fn config<const N: usize>() -> SVector<f64, N> {
    SVector::from_fn(|k, _| 0.3 + 0.45 * k as f64)
}

/// Four configurations: the timed one and three others, for checks and for four lanes.
fn configs<const N: usize>() -> [SVector<f64, N>; 4] {
    let q = config::<N>();
    [
        q,
        q.map(|x| x + 0.1),
        q.map(|x| x - 0.2),
        q.map(|x| 0.5 * x),
    ]
}

/// The bundle in benches/casadi_peer.py's layout: f, J, ∇²F_i, D, H, ∇H, ∇²H, Z, with
/// matrices row by row.
fn flatten<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R, f64>,
) -> Vec<f64> {
    let mut v: Vec<f64> = e.position.iter().copied().collect();
    v.extend(e.jacobian.transpose().iter());
    for h in &e.task_hessians {
        v.extend(h.transpose().iter());
    }
    v.extend([e.det_jjt, e.manipulability]);
    v.extend(e.manipulability_gradient.iter());
    v.extend(e.manipulability_hessian.transpose().iter());
    v.extend(e.null_basis.transpose().iter());
    v
}

fn bench_arm<const N: usize, const M: usize, const R: usize, A>(
    c: &mut Criterion,
    name: &str,
    arm: &A,
    peer: Option<&casadi::Casadi>,
) where
    A: PlanarArm<N, M, R> + ToDhArm<N, M, R>,
{
    let reference: DhArm<N, M, R> = arm.to_dh_arm().unwrap();
    let q = config::<N>();
    let mut g = c.benchmark_group(name);
    g.bench_function(BenchmarkId::new("generated_bundle", N), |b| {
        b.iter(|| black_box(arm).evaluate(black_box(&q)))
    });
    let ours = flatten(&arm.evaluate(&q));
    let mut casadi = peer.and_then(|p| p.bundle(name, ours.len()));
    if let Some(bundle) = &mut casadi {
        // the same numbers first: a peer that computes something else is not timed
        let theirs = bundle.call(q.as_slice()).to_vec();
        let worst = worst_difference(&ours, &theirs);
        assert!(
            worst <= 1e-9,
            "{name}: CasADi's bundle differs from ours by {worst:e}"
        );
        g.bench_function(BenchmarkId::new("casadi_bundle", N), |b| {
            b.iter(|| black_box(bundle.call(black_box(q.as_slice()))[0]))
        });
    }
    g.bench_function(BenchmarkId::new("generated_jacobian", N), |b| {
        b.iter(|| black_box(arm).jacobian(black_box(&q)))
    });
    g.bench_function(
        BenchmarkId::new("generated_manipulability_hessian", N),
        |b| b.iter(|| black_box(arm).manipulability_hessian(black_box(&q))),
    );
    g.bench_function(
        BenchmarkId::new("generated_optimality_constraint", N),
        |b| b.iter(|| black_box(arm).optimality_constraint(black_box(&q))),
    );
    g.bench_function(BenchmarkId::new("generated_map_cell", N), |b| {
        b.iter(|| black_box(arm).map_cell(black_box(&q)))
    });
    // four configurations per call: the time per call, four cells
    let qs = configs::<N>();
    g.bench_function(BenchmarkId::new("generated_map_cells4", N), |b| {
        b.iter(|| black_box(arm).map_cells4(black_box(&qs)))
    });
    g.bench_function(BenchmarkId::new("reference_bundle", N), |b| {
        b.iter(|| black_box(&reference).evaluate(black_box(&q)))
    });
    let trig = || {
        let q = black_box(q);
        let mut acc = 0.0;
        for k in 0..N {
            let (s, c) = q[k].sin_cos();
            acc += s + c;
        }
        black_box(acc);
    };
    g.bench_function(BenchmarkId::new("trig_floor", N), |b| b.iter(trig));
    g.finish();
    if let Some(bundle) = &mut casadi {
        summary::paired(
            (name, "casadi_bundle", N),
            "bundle / CasADi",
            || {
                black_box(black_box(arm).evaluate(black_box(&q)));
            },
            || {
                black_box(bundle.call(black_box(q.as_slice()))[0]);
            },
        );
    }
    summary::paired(
        (name, "trig_floor", N),
        "bundle / trig",
        || {
            black_box(black_box(arm).evaluate(black_box(&q)));
        },
        trig,
    );
}

/// Pinocchio's frame Jacobian and kinematic Hessian of the same chain beside `jacobian`
/// and `jacobian` + `task_hessians`, after checking at four configurations that both
/// compute the same numbers (rows x, y of Pinocchio's LOCAL_WORLD_ALIGNED tensors).
fn bench_pinocchio<const N: usize, const R: usize, A>(
    c: &mut Criterion,
    name: &str,
    arm: &A,
    pin: &pinocchio::Pinocchio,
) where
    A: PlanarArm<N, 2, R> + ToDhArm<N, 2, R>,
{
    let reference: DhArm<N, 2, R> = arm.to_dh_arm().unwrap();
    let joints = reference.joints();
    if joints
        .iter()
        .any(|j| j.kind != JointKind::Revolute || j.theta != 0.0)
    {
        return; // the shim builds plain revolute chains only
    }
    let a: Vec<f64> = joints.iter().map(|j| j.a).collect();
    let mut chain = pin.chain(&a).expect("the shim's symbols");
    for q in configs::<N>() {
        chain.jacobian_hessian(q.as_slice());
        let (j, h) = (arm.jacobian(&q), arm.task_hessians(&q));
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        for i in 0..2 {
            for c in 0..N {
                ours.push(j[(i, c)]);
                theirs.push(chain.j(i, c));
                for k in 0..N {
                    ours.push(h[i][(c, k)]);
                    theirs.push(chain.h(i, c, k));
                }
            }
        }
        let worst = worst_difference(&ours, &theirs);
        assert!(
            worst <= 1e-9,
            "{name}: Pinocchio's J and kinematic Hessian differ from ours by {worst:e}"
        );
        chain.jacobian(q.as_slice());
        let worst = worst_difference(
            &j.iter().copied().collect::<Vec<_>>(),
            &(0..N)
                .flat_map(|c| [chain.j(0, c), chain.j(1, c)])
                .collect::<Vec<_>>(),
        );
        assert!(
            worst <= 1e-9,
            "{name}: Pinocchio's computeFrameJacobian differs from ours by {worst:e}"
        );
    }
    let q = config::<N>();
    // the group of bench_arm again: one folder per arm for benches/report.py
    let mut g = c.benchmark_group(name);
    g.bench_function(BenchmarkId::new("pinocchio_jacobian", N), |b| {
        b.iter(|| chain.jacobian(black_box(q.as_slice())))
    });
    g.bench_function(BenchmarkId::new("generated_jacobian_hessians", N), |b| {
        b.iter(|| {
            let arm = black_box(arm);
            let q = black_box(&q);
            (arm.jacobian(q), arm.task_hessians(q))
        })
    });
    g.bench_function(BenchmarkId::new("pinocchio_jacobian_hessians", N), |b| {
        b.iter(|| chain.jacobian_hessian(black_box(q.as_slice())))
    });
    g.finish();
    summary::paired(
        (name, "pinocchio_jacobian", N),
        "J / Pinocchio",
        || {
            black_box(black_box(arm).jacobian(black_box(&q)));
        },
        || chain.jacobian(black_box(q.as_slice())),
    );
    summary::paired(
        (name, "pinocchio_jacobian_hessians", N),
        "(J, ∇²F) / Pinocchio",
        || {
            let arm = black_box(arm);
            let q = black_box(&q);
            black_box((arm.jacobian(q), arm.task_hessians(q)));
        },
        || chain.jacobian_hessian(black_box(q.as_slice())),
    );
}

/// One generic body at f64 (one configuration a call) and at F64x4 (four a call): the
/// bundle and single methods; the ratio per configuration is lanes / 4 over scalar.
fn bench_lanes<const N: usize, const R: usize, S, W>(c: &mut Criterion, scalar: &S, wide: &W)
where
    S: PlanarArm<N, 2, R, f64>,
    W: PlanarArm<N, 2, R, F64x4>,
{
    let qs = configs::<N>();
    let q = qs[0];
    let q4: SVector<F64x4, N> =
        SVector::from_fn(|k, _| pack([qs[0][k], qs[1][k], qs[2][k], qs[3][k]]));
    // the lanes compute what the scalar body computes (the bundle's J and ∇²H, lane 0)
    let (e, e4) = (scalar.evaluate(&q), wide.evaluate(&q4));
    let lane0: Vec<f64> = e4
        .manipulability_hessian
        .iter()
        .chain(e4.jacobian.iter())
        .map(|&x| lane(x, 0))
        .collect();
    let one: Vec<f64> = e
        .manipulability_hessian
        .iter()
        .chain(e.jacobian.iter())
        .copied()
        .collect();
    let worst = worst_difference(&lane0, &one);
    assert!(
        worst <= 1e-9,
        "lanes_{N}: lane 0 differs from the scalar body by {worst:e}"
    );
    let mut g = c.benchmark_group(format!("lanes_{N}"));
    macro_rules! both {
        ($($method:ident as $name:literal),*) => {$(
            g.bench_function(BenchmarkId::new(concat!("scalar_", $name), N), |b| {
                b.iter(|| black_box(scalar).$method(black_box(&q)))
            });
            g.bench_function(BenchmarkId::new(concat!("lanes_", $name), N), |b| {
                b.iter(|| black_box(wide).$method(black_box(&q4)))
            });
        )*};
    }
    both!(
        evaluate as "bundle",
        jacobian as "jacobian",
        manipulability_hessian as "manipulability_hessian",
        optimality_constraint as "optimality_constraint"
    );
    g.finish();
}

fn kinematics(c: &mut Criterion) {
    summary::start();
    let peer = match casadi::Casadi::load() {
        Ok(p) => {
            eprintln!("CasADi peer: cc {}", p.cflags);
            Some(p)
        }
        Err(why) => {
            eprintln!("CasADi peer skipped: {why}");
            None
        }
    };
    let peer = peer.as_ref();
    let pin = match pinocchio::Pinocchio::load() {
        Ok(p) => {
            eprintln!(
                "Pinocchio peer: c++ {} with {}",
                pinocchio::CXXFLAGS,
                p.prefix.display()
            );
            Some(p)
        }
        Err(why) => {
            eprintln!("Pinocchio peer skipped: {why}");
            None
        }
    };
    if let Some(pin) = &pin {
        bench_pinocchio::<3, 1, _>(c, "position_3", &Position3, pin);
        bench_pinocchio::<7, 5, _>(c, "position_7", &Position7, pin);
        bench_pinocchio::<12, 10, _>(c, "position_12", &Position12, pin);
    }
    bench_arm::<3, 2, 1, _>(c, "position_3", &Position3, peer);
    bench_arm::<4, 2, 2, _>(c, "position_4", &Position4, peer);
    bench_arm::<6, 2, 4, _>(c, "position_6", &Position6, peer);
    bench_arm::<7, 2, 5, _>(c, "position_7", &Position7, peer);
    bench_arm::<8, 2, 6, _>(c, "position_8", &Position8, peer);
    bench_arm::<10, 2, 8, _>(c, "position_10", &Position10, peer);
    bench_arm::<12, 2, 10, _>(c, "position_12", &Position12, peer);
    bench_arm::<4, 3, 1, _>(c, "pose_4", &Pose4, peer);
    bench_arm::<6, 3, 3, _>(c, "pose_6", &Pose6, peer);
    bench_arm::<7, 3, 4, _>(c, "pose_7", &Pose7, peer);
    bench_arm::<8, 3, 5, _>(c, "pose_8", &Pose8, peer);
    bench_arm::<10, 3, 7, _>(c, "pose_10", &Pose10, peer);
    bench_arm::<12, 3, 9, _>(c, "pose_12", &Pose12, peer);
    // the lengths of Position3 and of the longer position arms
    let l3 = [3.0, 2.5, 2.0];
    let l7: [f64; 7] = std::array::from_fn(|k| 1.0 - 0.05 * k as f64);
    let l12: [f64; 12] = std::array::from_fn(|k| 1.0 - 0.05 * k as f64);
    bench_lanes::<3, 1, _, _>(c, &Lanes3::new(l3), &Lanes3::new(l3.map(F64x4::splat)));
    bench_lanes::<7, 5, _, _>(c, &Lanes7::new(l7), &Lanes7::new(l7.map(F64x4::splat)));
    bench_lanes::<12, 10, _, _>(c, &Lanes12::new(l12), &Lanes12::new(l12.map(F64x4::splat)));
    summary::print();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_millis(800));
    targets = kinematics
}
criterion_main!(benches);
