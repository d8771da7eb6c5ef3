//! Completeness and the right singularities at r ≥ 2, by independent means: the critical
//! points found on arms of 4 to 7 joints against the Betti numbers of their polygon
//! spaces (counted here by brute force, not by the library) and the Morse inequalities;
//! tracking stops against an orthonormal null basis built here from the projector
//! I − J⁺J; stop times against a halved step; runs across det J_m = 0.

use nalgebra::{DMatrix, DVector};
use nullspace::analysis::*;
use nullspace::{PlanarArm, SVector};

#[derive(PlanarArm)]
#[joints(revolute { a: l1 }, revolute { a: l2 }, revolute { a: l3 }, revolute { a: l4 })]
struct Four {
    l1: f64,
    l2: f64,
    l3: f64,
    l4: f64,
}

#[derive(PlanarArm)]
#[joints(revolute { a: l1 }, revolute { a: 0.9 }, revolute { a: 0.8 }, revolute { a: 0.7 }, revolute { a: l5 })]
struct Five {
    l1: f64,
    l5: f64,
}

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 }, revolute { a: 0.9 }, revolute { a: 0.8 },
    revolute { a: 0.7 }, revolute { a: 0.6 }, revolute { a: 0.5 },
)]
struct Six;

#[derive(PlanarArm)]
#[joints(
    revolute { a: 1.0 }, revolute { a: 0.9 }, revolute { a: 0.8 }, revolute { a: 0.7 },
    revolute { a: 0.6 }, revolute { a: 0.5 }, revolute { a: 0.4 },
)]
struct Seven;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(revolute { a: 1.0 }, revolute { a: 0.9 }, revolute { a: 0.8 }, revolute { a: 0.7 }, revolute { a: 0.4 })]
struct FivePose;

const FOUR_R: Four = Four {
    l1: 1.2,
    l2: 1.0,
    l3: 0.8,
    l4: 0.6,
};

/// Farber–Schütz by brute force over every subset, independent of `polygon_betti`.
fn betti_by_subsets(sides: &[f64]) -> Vec<usize> {
    let n = sides.len();
    let total: f64 = sides.iter().sum();
    let longest = (0..n).fold(0, |b, i| if sides[i] > sides[b] { i } else { b });
    let r = n - 3;
    let short = |size: usize| {
        (0u32..1 << n)
            .filter(|m| m.count_ones() as usize == size && m >> longest & 1 == 1)
            .filter(|m| {
                let inside: f64 = (0..n).filter(|i| m >> i & 1 == 1).map(|i| sides[i]).sum();
                inside < total - inside
            })
            .count()
    };
    (0..=r).map(|k| short(k + 1) + short(r - k + 1)).collect()
}

fn options(reach: f64) -> StudyOptions {
    StudyOptions {
        mesh_grid: 32,
        ..StudyOptions::paper(reach)
    }
}

/// The critical points of a design meet the Morse inequalities and χ of its Betti
/// numbers, which the brute-force count confirms.
fn complete<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R> + Sync>(
    arm: &A,
    x: SVector<f64, M>,
    sides: &[f64],
) -> (Vec<usize>, Vec<usize>) {
    let s = self_motion(arm, &x, &options(sides.iter().sum())).unwrap();
    let b = s.betti.clone().unwrap();
    assert_eq!(b, betti_by_subsets(sides), "{sides:?}");
    let c = index_counts(s.points.iter(), R).unwrap();
    assert_eq!(
        morse_check(&b, &c),
        TopologyCheck::Consistent,
        "b = {b:?}, c = {c:?}"
    );
    if let Some(mesh) = s.mesh.as_ref().filter(|m| m.resolved) {
        // r = 2: the mesh's V − E + F against Farber–Schütz (where the mesh is resolved:
        // thin components need a finer grid than this one)
        let chi: i64 = mesh
            .components
            .iter()
            .map(|c| c.euler_characteristic())
            .sum();
        assert_eq!(chi, euler_characteristic(&b));
        assert_eq!(mesh.components.len(), b[0]);
    }
    println!("{sides:?}: b = {b:?}, c = {c:?}, {} round(s)", s.rounds);
    (b, c)
}

#[test]
fn four_joints_two_topologies() {
    let (b, _) = complete(
        &FOUR_R,
        SVector::from([1.7, 0.0]),
        &[1.2, 1.0, 0.8, 0.6, 1.7],
    );
    assert_eq!(b, [1, 4, 1]);
    // near the reach the manifold is a sphere
    let (b, _) = complete(
        &FOUR_R,
        SVector::from([0.0, 3.3]),
        &[1.2, 1.0, 0.8, 0.6, 3.3],
    );
    assert_eq!(b, [1, 0, 1]);
    let equal = Four {
        l1: 1.0,
        l2: 1.0,
        l3: 1.0,
        l4: 1.0,
    };
    let (b, _) = complete(
        &equal,
        SVector::from([0.3, 0.4]),
        &[1.0, 1.0, 1.0, 1.0, 0.5],
    );
    assert_eq!(b, [1, 8, 1], "genus 4");
    // three long links close up only as a near-triangle turning one way or the other:
    // two components, mirror images, each a torus
    let triangle = Four {
        l1: 3.0,
        l2: 3.0,
        l3: 3.0,
        l4: 0.5,
    };
    let (b, _) = complete(
        &triangle,
        SVector::from([0.4, 0.0]),
        &[3.0, 3.0, 3.0, 0.5, 0.4],
    );
    assert_eq!(b, [2, 4, 2]);
}

#[test]
fn five_joints_two_topologies() {
    let five = Five { l1: 1.0, l5: 0.6 };
    let sides = |x: f64| [1.0, 0.9, 0.8, 0.7, 0.6, x];
    // (2, 0) itself is not generic here: 2 + 1 = 0.9 + 0.8 + 0.7 + 0.6
    assert_eq!(
        complete(&five, SVector::from([2.1, 0.0]), &sides(2.1)).0,
        [1, 4, 4, 1]
    );
    assert_eq!(
        complete(&five, SVector::from([3.7, 0.0]), &sides(3.7)).0,
        [1, 0, 0, 1]
    );
}

#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn six_and_seven_joints() {
    let six = |x: f64| [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, x];
    assert_eq!(
        complete(&Six, SVector::from([2.0, 0.0]), &six(2.0)).0,
        [1, 6, 4, 6, 1]
    );
    assert_eq!(
        complete(&Six, SVector::from([4.2, 0.0]), &six(4.2)).0,
        [1, 0, 0, 0, 1]
    );
    let seven = |x: f64| [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, x];
    assert_eq!(
        complete(&Seven, SVector::from([4.6, 0.0]), &seven(4.6)).0,
        [1, 0, 0, 0, 0, 1]
    );
    assert_eq!(
        complete(&Seven, SVector::from([0.0, 4.0]), &seven(4.0)).0,
        [1, 1, 0, 0, 1, 1]
    );
}

/// The 7R arm at (2, 0), where every Betti number but b₀ and b₅ exceeds 1: complete only
/// after the third quadrupling of the seeds (634 points; 8192 seeds left Σ = −2), 7 s in
/// the test profile.
#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn seven_joints_with_every_betti_number() {
    let seven = [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 2.0];
    let (b, c) = complete(&Seven, SVector::from([2.0, 0.0]), &seven);
    assert_eq!(b, [1, 7, 12, 12, 7, 1]);
    assert!(c.iter().sum::<usize>() >= 600, "{c:?}");
}

#[test]
fn a_pose_arm_through_its_wrist() {
    // the wrist of (2, 0.5, φ = 0.3) is 0.4 back along φ
    let w: [f64; 2] = [2.0 - 0.4 * 0.3f64.cos(), 0.5 - 0.4 * 0.3f64.sin()];
    let sides = [1.0, 0.9, 0.8, 0.7, w[0].hypot(w[1])];
    let (b, _) = complete(&FivePose, SVector::from([2.0, 0.5, 0.3]), &sides);
    assert_eq!(b, [1, 4, 1]);
}

/// One point fewer than a complete set fails, and says which index lacks it.
#[test]
fn a_missing_point_fails_the_check() {
    let x = SVector::from([1.7, 0.0]);
    let s = self_motion(&FOUR_R, &x, &options(3.6)).unwrap();
    let b = s.betti.unwrap();
    let mut points = s.points;
    assert_eq!(
        morse_check(&b, &index_counts(points.iter(), 2).unwrap()),
        TopologyCheck::Consistent
    );
    for k in 0..points.len() {
        let mut fewer = points.clone();
        let gone = fewer.remove(k);
        let c = index_counts(fewer.iter(), 2).unwrap();
        let check = morse_check(&b, &c);
        assert!(
            check.to_string().contains("but χ = -2"),
            "without #{k} (index {}): {check}",
            gone.index
        );
    }
    // the least maximum's loss names index 2 where it is the only one left
    points.retain(|p| p.index != 2);
    let c = index_counts(points.iter(), 2).unwrap();
    assert!(
        morse_check(&b, &c)
            .to_string()
            .contains("index 2: 0 points found, b₂ = 1 needs at least 1")
    );
}

#[test]
fn non_generic_targets_and_prismatic_arms_are_not_checked() {
    let equal = Four {
        l1: 1.0,
        l2: 1.0,
        l3: 1.0,
        l4: 1.0,
    };
    // |x| = 2: 1 + 2 = 1 + 1 + 1, a folded polygon on the manifold
    let why = manifold_betti(&equal, &SVector::from([2.0, 0.0]));
    assert_eq!(why, Err(NoBetti::NotGeneric));
    assert!(NoBetti::NotGeneric.to_string().contains("not generic"));
    let why = manifold_betti(&Prismatic, &SVector::from([1.5, 0.5]));
    assert_eq!(why, Err(NoBetti::Prismatic));
    let s = self_motion(&Prismatic, &SVector::from([1.5, 0.5]), &options(3.0)).unwrap();
    assert!(s.betti.is_err());
}

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, prismatic { a: 0.5 }, revolute { a: 0.8 }, revolute { a: 0.6 })]
struct Prismatic;

/// An orthonormal basis of the null space of J: the unit eigenvectors of I − J⁺J with
/// eigenvalue 1 (no adjugate, no pivot).
fn orthonormal_null<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> DMatrix<f64> {
    let j = DMatrix::from_column_slice(M, N, arm.jacobian(q).as_slice());
    let p = DMatrix::identity(N, N) - j.clone().pseudo_inverse(1e-14).unwrap() * &j;
    let e = p.symmetric_eigen();
    let mut order: Vec<usize> = (0..N).collect();
    order.sort_by(|&a, &b| e.eigenvalues[b].total_cmp(&e.eigenvalues[a]));
    DMatrix::from_columns(
        &order[..R]
            .iter()
            .map(|&k| e.eigenvectors.column(k).into_owned())
            .collect::<Vec<_>>(),
    )
}

/// min |κ| / σ_max(BZ) at q with the basis above, B from λ by least squares.
fn curvature_ratio<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> f64 {
    let e = arm.evaluate(q);
    let j = DMatrix::from_column_slice(M, N, e.jacobian.as_slice());
    let grad = DVector::from_column_slice(e.criterion_gradient.as_slice());
    let lambda = j.transpose().svd(true, true).solve(&grad, 1e-14).unwrap();
    let mut b = DMatrix::from_column_slice(N, N, e.criterion_hessian.as_slice());
    for i in 0..M {
        b -= DMatrix::from_column_slice(N, N, e.task_hessians[i].as_slice()) * lambda[i];
    }
    let z = orthonormal_null(arm, q);
    let bz = &b * &z;
    let k = (z.transpose() * &bz).symmetric_eigen().eigenvalues;
    k.iter().map(|v| v.abs()).fold(f64::INFINITY, f64::min) / bz.singular_values().max()
}

/// Every start on the manifold of `x` tracked on the circle; each algorithmic stop has a
/// singular orthonormal ZᵀBZ where it stopped; the runs that start next to det J_m = 0
/// returned.
fn algorithmic_stops_are_genuine<
    const N: usize,
    const M: usize,
    const R: usize,
    A: PlanarArm<N, M, R> + Sync,
>(
    arm: &A,
    x: SVector<f64, M>,
    circle: (f64, f64),
    starts: usize,
) -> Vec<(SVector<f64, N>, Tracking<N>)> {
    let points = self_motion(arm, &x, &options(4.0)).unwrap().points;
    let path = HeldPath {
        path: StudyPath::Circle(Circle {
            r: circle.0,
            c: circle.1,
        }),
        phi: if M == 3 { x[2] } else { 0.0 },
    };
    let mut runs = Vec::new();
    let mut stops = 0;
    for p in points.iter().take(starts) {
        let run = track(
            arm,
            &path,
            &Method::ExtendedJacobian { gain: 10.0 },
            &p.theta,
            &TrackOptions::default(),
        )
        .unwrap();
        assert_ne!(run.outcome, Outcome::RepresentationalSingularity);
        if run.outcome == Outcome::AlgorithmicSingularity {
            stops += 1;
            let ratio = curvature_ratio(arm, &run.theta_end);
            assert!(
                ratio < 1.5e-3,
                "stop at t = {} with min |κ|/σ(BZ) = {ratio}",
                run.t_end
            );
        }
        runs.push((p.theta, run));
    }
    assert!(stops > 0, "no algorithmic stop to check");
    runs
}

fn det_jm<const N: usize, const M: usize, const R: usize, A: PlanarArm<N, M, R>>(
    arm: &A,
    q: &SVector<f64, N>,
) -> f64 {
    nullspace_runtime::minors::det_jm(&arm.jacobian(q))
}

#[test]
fn four_r_stops_are_the_arms_not_the_basis() {
    let runs = algorithmic_stops_are_genuine(&FOUR_R, SVector::from([1.7, 0.0]), (0.3, 2.0), 26);
    // starts #18/#19 sit next to det J_m = 0 (the fixed-pivot basis loses rank there):
    // they used to stop at t = 0.0192; now they return, crossing det J_m = 0 on the way
    let near: Vec<_> = runs
        .iter()
        .filter(|(q, _)| det_jm(&FOUR_R, q).abs() < 1e-2)
        .collect();
    assert_eq!(near.len(), 2);
    for (q, run) in &near {
        assert_eq!(run.outcome, Outcome::Completed);
        let signs: Vec<f64> = run
            .samples
            .iter()
            .map(|s| det_jm(&FOUR_R, &s.theta).signum())
            .collect();
        assert!(
            signs.contains(&1.0) && signs.contains(&-1.0),
            "no crossing of det J_m = 0"
        );
        // the paper's fixed pivot cannot start there, and says why
        let fixed = TrackOptions {
            basis: nullspace::NullBasis::Adjugate,
            ..TrackOptions::default()
        };
        let path = Circle { r: 0.3, c: 2.0 };
        let literal = track(
            &FOUR_R,
            &path,
            &Method::ExtendedJacobian { gain: 10.0 },
            q,
            &fixed,
        )
        .unwrap();
        assert_eq!(literal.outcome, Outcome::RepresentationalSingularity);
    }
}

#[test]
fn five_joint_pose_and_six_joint_stops_are_genuine() {
    algorithmic_stops_are_genuine(&FivePose, SVector::from([2.0, 0.5, 0.3]), (0.3, 2.0), 26);
    algorithmic_stops_are_genuine(&Six, SVector::from([2.0, 0.0]), (0.5, 2.5), 40);
}

/// Stops are located by bisection, not where a step happened to end.
#[test]
fn halving_the_step_moves_no_stop() {
    let points = self_motion(&FOUR_R, &SVector::from([1.7, 0.0]), &options(3.6))
        .unwrap()
        .points;
    let path = Circle { r: 0.3, c: 2.0 };
    let run = |q: &SVector<f64, 4>, max_step: f64| {
        let opts = TrackOptions {
            max_step,
            ..TrackOptions::default()
        };
        track(
            &FOUR_R,
            &path,
            &Method::ExtendedJacobian { gain: 10.0 },
            q,
            &opts,
        )
        .unwrap()
    };
    let mut compared = 0;
    for p in &points {
        let (a, b) = (run(&p.theta, 2e-3), run(&p.theta, 1e-3));
        assert_eq!(a.outcome, b.outcome);
        if a.outcome != Outcome::Completed {
            compared += 1;
            assert!(
                (a.t_end - b.t_end).abs() < 1e-6,
                "{} vs {}",
                a.t_end,
                b.t_end
            );
        }
    }
    assert!(compared >= 4);
}
