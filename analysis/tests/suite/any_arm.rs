//! The analysis on arms that are not the paper's: r = 2 (4R position), r = 1 pose
//! (4R), r = 2 pose with a prismatic joint. Critical points are checked by independent
//! means (second differences of H along the manifold), tracking by its tolerances.

use nalgebra::{SMatrix, SVector};
use nullspace_analysis::{
    CriticalPoint, FnTrajectory, Method, Outcome, TrackOptions, Trajectory, critical_points_from,
    manifold_samples, track,
};
use nullspace_runtime::{
    DhArm, Extremum, Joint, NullBasis, Optimality, PlanarArm, Task, Tolerances, task_error,
};

fn four_r() -> DhArm<4, 2, 2> {
    DhArm::new(
        Task::Position,
        [
            Joint::revolute(1.2),
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.6),
        ],
    )
    .unwrap()
}

/// An R-P-R-R-R pose arm's joints (r = 2), which the certificate tests use too.
pub(crate) fn rprr_joints() -> [Joint; 5] {
    [
        Joint::revolute(1.0),
        Joint::prismatic(0.5).with_theta(0.3),
        Joint::revolute(0.9),
        Joint::revolute(0.7),
        Joint::revolute(0.4),
    ]
}

fn pose_rprr() -> DhArm<5, 3, 2> {
    DhArm::new(Task::Pose, rprr_joints()).unwrap()
}

/// An orthonormal basis of null(J): the library's one (its J·Z = 0 and ZᵀZ = I are the
/// runtime's tests), from the adjugate columns.
fn orthonormal_null<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, R> {
    nullspace_runtime::linalg::orthonormal_columns(&arm.adjugate_null_basis(q))
        .expect("the adjugate basis has full rank at these points")
}

/// Moves from q along the null direction u by arc length s, then back onto f = x
/// (minimum-norm Newton): a point of the manifold at distance ≈ s.
fn along<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    x: &SVector<f64, M>,
    q: &SVector<f64, N>,
    u: &SVector<f64, N>,
    s: f64,
) -> SVector<f64, N> {
    let mut p = q + u * s;
    for _ in 0..20 {
        let e = task_error(x, &arm.position(&p));
        let j = arm.jacobian(&p);
        p += j.transpose() * (j * j.transpose()).try_inverse().unwrap() * e;
    }
    p
}

/// The class of every critical point agrees with second differences of H along the
/// manifold in the principal directions: each principal curvature κ_k against
/// (H(+s) − 2H + H(−s))/s², and the Morse index with the count of negative ones.
fn check_by_differences<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    x: &SVector<f64, M>,
    points: &[CriticalPoint<N>],
) {
    assert!(!points.is_empty());
    let kinds: Vec<String> = points
        .iter()
        .map(|c| format!("{}(H={:.3})", c.kind, c.h))
        .collect();
    println!("{} critical points: {}", points.len(), kinds.join(", "));
    for c in points {
        let q = c.theta;
        assert!(task_error(x, &arm.position(&q)).norm() < 1e-10, "on f = x");
        assert!(arm.optimality_constraint(&q).0.norm() < 1e-9, "g = 0");
        // principal directions: eigenvectors of ZᵀBZ in an orthonormal Z
        let z = orthonormal_null(arm, &q);
        let e = arm.evaluate(&q);
        let b = Optimality::new(&e, NullBasis::Adjugate).b;
        let zbz = z.transpose() * b * z;
        let eig = nalgebra::DMatrix::from_column_slice(R, R, zbz.as_slice()).symmetric_eigen();
        let mut measured: Vec<f64> = (0..R)
            .map(|k| {
                let u =
                    z * SVector::<f64, R>::from_column_slice(eig.eigenvectors.column(k).as_slice());
                let s = 1e-3;
                let (hp, hm) = (
                    arm.manipulability(&along(arm, x, &q, &u, s)),
                    arm.manipulability(&along(arm, x, &q, &u, -s)),
                );
                (hp - 2.0 * c.h + hm) / (s * s)
            })
            .collect();
        measured.sort_by(f64::total_cmp);
        for (k, (&kappa, &fd)) in c.eigenvalues.iter().zip(&measured).enumerate() {
            assert!(
                (kappa - fd).abs() < 1e-3 * (1.0 + fd.abs()),
                "κ_{k} = {kappa}, second difference {fd} at {q:?}"
            );
        }
        let negative = measured.iter().filter(|&&v| v < 0.0).count();
        assert_eq!(c.index, negative);
        let expected = match negative {
            n if n == R => Extremum::Maximum,
            0 => Extremum::Minimum,
            _ => Extremum::Saddle,
        };
        assert_eq!(c.kind, expected, "{c:?}");
    }
}

#[test]
fn critical_points_of_a_4r_position_arm() {
    let arm = four_r();
    let x = SVector::from([1.6, 0.9]);
    let seeds = manifold_samples(&arm, &x, 256, 1.0);
    let points = critical_points_from(&arm, &x, &seeds, 1e-9, &Tolerances::default()).unwrap();
    check_by_differences(&arm, &x, &points);
    // a surface with maxima and saddles both
    assert!(
        points
            .iter()
            .any(|c| c.kind == Extremum::Maximum && c.global_max)
    );
    assert!(
        points
            .iter()
            .any(|c| c.kind == Extremum::Saddle && c.index == 1)
    );
}

#[test]
fn critical_points_of_a_pose_arm_with_a_prismatic_joint() {
    let arm = pose_rprr();
    let x = SVector::from([1.4, 0.8, 0.6]);
    let seeds = manifold_samples(&arm, &x, 256, 1.0);
    let points = critical_points_from(&arm, &x, &seeds, 1e-9, &Tolerances::default()).unwrap();
    check_by_differences(&arm, &x, &points);
}

/// The extended Jacobian method for r = 2: from a maximum of H on the manifold of the
/// path's start, every accepted step stays on the path and on the MCL (‖g‖ ≤ 1e-6).
fn tracks_within_tolerances<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + Sync),
    path: &dyn Trajectory<M>,
) -> Outcome {
    let x0 = path.position(0.0);
    let seeds = manifold_samples(arm, &x0, 256, 1.0);
    let points = critical_points_from(arm, &x0, &seeds, 1e-9, &Tolerances::default()).unwrap();
    let start = points.iter().find(|c| c.global_max).expect("a maximum");
    let opts = TrackOptions {
        rtol: 1e-8,
        atol: 1e-10,
        max_step: 0.01,
        ..TrackOptions::default()
    };
    let run = track(
        arm,
        path,
        &Method::ExtendedJacobian { gain: 10.0 },
        &start.theta,
        &opts,
    )
    .unwrap();
    assert!(run.samples.len() > 10);
    println!(
        "{}: t_end = {:.3}, {} samples",
        run.outcome,
        run.t_end,
        run.samples.len()
    );
    for s in &run.samples {
        assert!(s.error <= 1e-6, "‖f − x_d‖ = {:e} at t = {}", s.error, s.t);
        assert!(s.g <= 1e-6, "‖g‖ = {:e} at t = {}", s.g, s.t);
    }
    run.outcome
}

#[test]
fn tracking_for_r_2_position_and_pose() {
    let arm = four_r();
    let circle = FnTrajectory {
        f: |t: f64| {
            let a = std::f64::consts::TAU * t;
            SVector::from([1.6 + 0.3 * (a.cos() - 1.0), 0.9 + 0.3 * a.sin()])
        },
        duration: 1.0,
    };
    let outcome = tracks_within_tolerances(&arm, &circle);
    assert!(matches!(
        outcome,
        Outcome::Completed | Outcome::AlgorithmicSingularity | Outcome::KinematicSingularity
    ));
    // a pose path: a line with a turning end effector
    let line = FnTrajectory {
        f: |t: f64| SVector::from([1.4 - 0.3 * t, 0.8 + 0.2 * t, 0.6 + 0.4 * t]),
        duration: 1.0,
    };
    tracks_within_tolerances(&pose_rprr(), &line);
}

/// The algorithmic singular points of a 4R position arm: a finite set (r + 1 = n − 1
/// equations on the θ1-quotient), each with g = 0, ZᵀBZ and J_e singular, and each
/// algorithmic stop of an invertible-workspace sweep (found by tracking, another method)
/// at the radius of one of them.
#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn algorithmic_points_of_a_4r_arm() {
    use nullspace_analysis::algorithmic_points;
    let arm = four_r();
    let points = algorithmic_points(&arm, 3000, 1.0).unwrap();
    println!(
        "{} algorithmic singular points, radii {:?}",
        points.len(),
        points.iter().map(|p| p.radius).collect::<Vec<_>>()
    );
    assert!(!points.is_empty());
    for p in &points {
        let q = SVector::<f64, 4>::from_fn(|i, _| if i == 0 { 0.0 } else { p.theta[i - 1] });
        let e = arm.evaluate(&q);
        let o = Optimality::new(&e, NullBasis::Adjugate);
        assert!(o.g.norm() < 1e-8 * (1.0 + e.manipulability_gradient.norm()));
        let k = o.principal_curvatures();
        assert!(k.iter().any(|v| v.abs() < 1e-6 * o.b.norm()), "{k}");
        // J_e = [J ; y] is singular there (Eq. 14) while J is not
        let je = o.extended_jacobian(&e.jacobian);
        let sv = nullspace_runtime::linalg::singular_values(&je);
        assert!(sv[3] < 1e-6 * sv[0], "σ(J_e) = {sv}");
    }
    // where the invertible workspace of a maximum ends at an algorithmic singularity,
    // it ends at the radius of one of these points
    use nullspace_analysis::{RadialStop, invertible_workspace};
    let x = SVector::from([1.6, 0.0]);
    let seeds = manifold_samples(&arm, &x, 256, 1.0);
    let starts = critical_points_from(&arm, &x, &seeds, 1e-9, &Tolerances::default()).unwrap();
    let opts = TrackOptions {
        rtol: 1e-8,
        atol: 1e-10,
        max_step: 0.01,
        ..TrackOptions::default()
    };
    let mut checked = 0;
    for c in starts.iter().filter(|c| c.kind == Extremum::Maximum) {
        let w = invertible_workspace(&arm, &c.theta, 3.6, &opts).unwrap();
        for (radius, stop) in [w.inner, w.outer] {
            // (near the base, |x| < 0.5, the sweep's direction x/|x| degenerates; one stop
            // there at |x| ≈ 0.068 matches no point found: noted, not asserted)
            if stop == RadialStop::Algorithmic && radius > 0.5 {
                checked += 1;
                assert!(
                    points.iter().any(|p| (p.radius - radius).abs() < 1e-3),
                    "stopped at |x| = {radius}, not an algorithmic radius"
                );
            }
        }
    }
    assert!(checked > 0);
}

/// The two-stage method on arms that are not the paper's: from the global maximum of H
/// on the first manifold, the extended Jacobian method runs on the path.
#[test]
fn two_stage_for_any_arm() {
    use nullspace_analysis::two_stage;
    let opts = TrackOptions {
        rtol: 1e-8,
        atol: 1e-10,
        max_step: 0.01,
        ..TrackOptions::default()
    };
    let circle = FnTrajectory {
        f: |t: f64| {
            let a = std::f64::consts::TAU * t;
            SVector::from([2.0 - 0.3 * a.cos(), -0.3 * a.sin()])
        },
        duration: 1.0,
    };
    let (start, run) = two_stage(&four_r(), &circle, 10.0, &opts).unwrap();
    assert!(start.global_max && start.kind == Extremum::Maximum && start.index == 2);
    assert_eq!((run.outcome, run.closed), (Outcome::Completed, Some(true)));
    let pose = DhArm::<4, 3, 1>::new(
        Task::Pose,
        [
            Joint::revolute(1.0),
            Joint::revolute(1.0),
            Joint::revolute(0.7),
            Joint::revolute(0.4),
        ],
    )
    .unwrap();
    let line = FnTrajectory {
        f: |t: f64| SVector::from([1.5 - 0.3 * t, 0.5 + 0.4 * t, 0.3]),
        duration: 1.0,
    };
    let (start, run) = two_stage(&pose, &line, 10.0, &opts).unwrap();
    assert!(start.global_max);
    assert_eq!(run.outcome, Outcome::Completed);
    assert!(run.samples.iter().all(|s| s.error <= 1e-6 && s.g <= 1e-6));
}

/// Morse theory, checked: on every closed component of an r = 2 manifold, Σ(−1)^index over
/// the critical points found equals χ = V − E + F of the component's mesh, computed from
/// the level set alone. Position and pose tasks, revolute and prismatic joints, targets
/// whose manifolds have different topologies (χ = 2, −2, −4, −6).
#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn morse_counts_match_the_mesh_on_r_2_manifolds() {
    use nullspace_analysis::{StudyOptions, self_motion};
    fn check<const N: usize, const M: usize, const R: usize>(
        arm: &(impl PlanarArm<N, M, R> + Sync),
        x: SVector<f64, M>,
        chis: &mut Vec<i64>,
    ) {
        let options = StudyOptions {
            samples: 256,
            ..StudyOptions::paper(4.0)
        };
        let s = self_motion(arm, &x, &options).unwrap();
        let mesh = s.mesh.expect("r = 2 with a revolute base is meshed");
        assert!(mesh.resolved, "{x:?}: the mesh changes under refinement");
        for (k, c) in mesh.components.iter().enumerate() {
            assert!(c.closed, "{x:?}: component {k} reaches the box");
            let morse: i64 = s
                .points
                .iter()
                .filter(|p| p.component == Some(k))
                .map(|p| if p.index % 2 == 0 { 1 } else { -1 })
                .sum();
            assert_eq!(morse, c.euler_characteristic(), "{x:?}: component {k}");
            chis.push(morse);
        }
        assert!(s.points.iter().all(|p| p.component.is_some()), "{x:?}");
    }
    let mut chis = Vec::new();
    for x in [[1.7, 0.0], [1.0, 0.3], [3.0, 0.2]] {
        check(&four_r(), SVector::from(x), &mut chis);
    }
    let rprr = DhArm::<4, 2, 2>::new(
        Task::Position,
        [
            Joint::revolute(1.0),
            Joint::prismatic(0.8).with_theta(0.3),
            Joint::revolute(0.8),
            Joint::revolute(0.6),
        ],
    )
    .unwrap();
    check(&rprr, SVector::from([0.5, 0.2]), &mut chis);
    let five_r = DhArm::<5, 3, 2>::new(
        Task::Pose,
        [
            Joint::revolute(1.0),
            Joint::revolute(0.9),
            Joint::revolute(0.8),
            Joint::revolute(0.6),
            Joint::revolute(0.3),
        ],
    )
    .unwrap();
    for x in [[1.5, 0.5, 0.3], [0.5, 0.2, 1.0]] {
        check(&five_r, SVector::from(x), &mut chis);
    }
    check(&pose_rprr(), SVector::from([1.4, 0.8, 0.6]), &mut chis);
    chis.sort_unstable();
    chis.dedup();
    assert!(chis.len() >= 3, "topologies seen: {chis:?}");
}

/// The algorithmic set of a pose task is a family of curves: each sample has g = 0 and a
/// singular J_e = [J ; y] (the y Z = ZᵀBZ argument, checked through J_e's singular values
/// rather than the determinant Newton solved for) with J regular, and carries its radius
/// and heading φ − arg x, both checked against the chain summed here link by link (not
/// through the arm's forward kinematics).
#[test]
fn algorithmic_curves_of_a_pose_arm_are_sampled() {
    use nullspace_analysis::{algorithmic_points, wrap};
    let lengths = [1.0, 1.0, 0.7, 0.4];
    let arm = DhArm::<4, 3, 1>::new(Task::Pose, lengths.map(Joint::revolute)).unwrap();
    let points = algorithmic_points(&arm, 400, 1.0).unwrap();
    assert!(points.len() > 20, "{}", points.len());
    let q_of = |p: &nullspace_analysis::AlgorithmicPoint| {
        SVector::<f64, 4>::from_fn(|i, _| if i == 0 { 0.0 } else { p.theta[i - 1] })
    };
    for p in &points {
        let q = q_of(p);
        let e = arm.evaluate(&q);
        let o = Optimality::new(&e, NullBasis::Unit);
        assert!(o.g.norm() < 1e-7 * (1.0 + e.manipulability_gradient.norm()));
        let sv = nullspace_runtime::linalg::singular_values(&o.extended_jacobian(&e.jacobian));
        assert!(sv[3] < 1e-6 * sv[0], "σ(J_e) = {sv}");
        let sj = nullspace_runtime::linalg::singular_values(&e.jacobian);
        assert!(sj[2] > 1e-4 * sj[0], "J is regular there: {sj}");
        let (mut phi, mut x, mut y) = (0.0f64, 0.0f64, 0.0f64);
        for (a, t) in lengths.iter().zip(q.iter()) {
            phi += t;
            (x, y) = (x + a * phi.cos(), y + a * phi.sin());
        }
        assert!((p.radius - (x * x + y * y).sqrt()).abs() < 1e-12);
        let heading = p.heading.expect("a pose arm's point has a heading");
        assert!(wrap(heading - (phi - y.atan2(x))).abs() < 1e-12);
    }
}
