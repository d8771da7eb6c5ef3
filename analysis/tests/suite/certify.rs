//! Certificates of the critical points against the seeded search, on the paper's arm and
//! on arms that are not: every point the search finds lies in exactly one certified box
//! with the same Morse index, and no box is left without a point where the search is
//! given enough seeds; given too few, the certificate holds what the search missed.

use nalgebra::SVector;
use nullspace_analysis::{
    AnalysisError, CertifyOptions, CriticalPoint, SystemCertificate, certify_algorithmic_points,
    certify_critical_points, critical_points_from, manifold_samples,
};
use nullspace_codegen::spec::ArmSpec;
use nullspace_interp::Interpreted;
use nullspace_runtime::{Joint, JointKind, PlanarArm, Task, Tolerances};

fn arm<const N: usize, const M: usize, const R: usize>(
    task: Task,
    joints: &[Joint],
    limits: Vec<Option<(f64, f64)>>,
) -> Interpreted<N, M, R> {
    let mut spec = ArmSpec::of_joints(task, joints);
    spec.limits = limits;
    Interpreted::new(&spec, vec![]).expect("dimensions match")
}

/// Whether θ2…θn of `q` lie in the box (revolute coordinates modulo 2π).
fn in_box<const N: usize>(
    c: &SystemCertificate,
    k: usize,
    q: &SVector<f64, N>,
    kinds: &[JointKind],
) -> bool {
    let b = &c.boxes[k];
    (1..N).all(|j| {
        let (lo, hi) = (b.lo[j - 1], b.hi[j - 1]);
        if kinds[j] == JointKind::Prismatic {
            return lo <= q[j] && q[j] <= hi;
        }
        let turn = std::f64::consts::TAU;
        let v = lo + (q[j] - lo).rem_euclid(turn);
        v <= hi
    })
}

/// Each found point in exactly one box, with the box's proven index; returns for each
/// box how many found points it holds.
fn match_points<const N: usize>(
    c: &SystemCertificate,
    found: &[CriticalPoint<N>],
    kinds: &[JointKind],
) -> Vec<usize> {
    let mut held = vec![0; c.boxes.len()];
    for p in found {
        let homes: Vec<usize> = (0..c.boxes.len())
            .filter(|&k| in_box(c, k, &p.theta, kinds))
            .collect();
        assert_eq!(homes.len(), 1, "{:?} lies in boxes {homes:?}", p.theta);
        let b = &c.boxes[homes[0]];
        assert_eq!(b.index, Some(p.index), "index at {:?}", p.theta);
        assert!(
            (b.criterion - p.h).abs() <= 1e-9 * p.h.abs().max(1.0),
            "criterion {} in the box, {} found",
            b.criterion,
            p.h
        );
        held[homes[0]] += 1;
    }
    held
}

fn search<const N: usize, const M: usize, const R: usize>(
    a: &Interpreted<N, M, R>,
    x: &SVector<f64, M>,
    seeds: usize,
) -> Vec<CriticalPoint<N>> {
    let seeds = manifold_samples(a, x, seeds, 1.0);
    critical_points_from(a, x, &seeds, 1e-9, &Tolerances::default()).unwrap()
}

/// The certificate equals the search: as many boxes as points, one point in each.
fn agrees<const N: usize, const R: usize>(
    joints: [Joint; N],
    limits: Vec<Option<(f64, f64)>>,
    x: [f64; 2],
) -> SystemCertificate {
    agrees_on::<N, 2, R>(Task::Position, joints, limits, x)
}

/// The same for any task: a pose target is (x, y, φ).
fn agrees_on<const N: usize, const M: usize, const R: usize>(
    task: Task,
    joints: [Joint; N],
    limits: Vec<Option<(f64, f64)>>,
    x: [f64; M],
) -> SystemCertificate {
    let a = arm::<N, M, R>(task, &joints, limits);
    let x = SVector::from(x);
    let c = certify_critical_points(&a, &x, &CertifyOptions::default()).unwrap();
    assert!(c.is_complete(), "{c:?}");
    assert!(c.indices_proven(), "{c:?}");
    let kinds: Vec<JointKind> = joints.iter().map(|j| j.kind).collect();
    // the search does not stop at limits (only a barrier criterion does); the
    // certificate's domain is within them
    let found: Vec<_> = search(&a, &x, 512)
        .into_iter()
        .filter(|p| {
            a.joint_limits()
                .iter()
                .zip(p.theta.iter())
                .all(|(l, v)| l.is_none_or(|(lo, hi)| lo <= *v && *v <= hi))
        })
        .collect();
    let held = match_points(&c, &found, &kinds);
    assert!(held.iter().all(|&h| h == 1), "points per box {held:?}");
    c
}

#[test]
fn the_papers_arm_is_certified_with_its_twelve_points() {
    let c = agrees::<3, 1>(
        [
            Joint::revolute(3.0),
            Joint::revolute(2.5),
            Joint::revolute(2.0),
        ],
        vec![],
        [2.0, 0.0],
    );
    assert_eq!(c.boxes.len(), 12);
    assert_eq!(c.undecided_volume, 0.0);
    // one loop: six maxima, six minima
    let maxima = c.boxes.iter().filter(|b| b.index == Some(1)).count();
    assert_eq!(maxima, 6);
}

#[test]
fn a_3r_arm_that_is_not_the_papers() {
    let c = agrees::<3, 1>(
        [
            Joint::revolute(1.0),
            Joint::revolute(2.0),
            Joint::revolute(1.5),
        ],
        vec![],
        [2.5, 0.5],
    );
    assert!(!c.boxes.is_empty());
}

#[test]
fn an_arm_with_a_prismatic_joint_and_limits() {
    let c = agrees::<3, 1>(
        [
            Joint::revolute(1.0),
            Joint::prismatic(0.5).with_theta(0.4),
            Joint::revolute(0.8),
        ],
        vec![None, Some((0.0, 1.5)), None],
        [1.6, 0.3],
    );
    assert_eq!(c.domain[0], (0.0, 1.5));
    assert!(!c.boxes.is_empty());
}

#[test]
fn a_4r_arm_near_the_edge_of_its_workspace() {
    agrees::<4, 2>(
        [
            Joint::revolute(1.2),
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.6),
        ],
        vec![],
        [3.45, 0.0],
    );
}

fn paper() -> Interpreted<3, 2, 1> {
    arm::<3, 2, 1>(
        Task::Position,
        &[
            Joint::revolute(3.0),
            Joint::revolute(2.5),
            Joint::revolute(2.0),
        ],
        vec![],
    )
}

#[test]
fn given_too_few_seeds_the_search_misses_points_the_certificate_holds() {
    let a = paper();
    let x = SVector::from([2.0, 0.0]);
    let found = search(&a, &x, 3);
    let c = certify_critical_points(&a, &x, &CertifyOptions::default()).unwrap();
    let kinds = [JointKind::Revolute; 3];
    let held = match_points(&c, &found, &kinds);
    let missed = held.iter().filter(|&&h| h == 0).count();
    assert!(found.len() < 12 && missed == 12 - found.len(), "{held:?}");
}

#[test]
fn a_budget_too_small_leaves_boxes_undecided_and_says_so() {
    let a = arm::<4, 2, 2>(Task::Position, &[Joint::revolute(1.0); 4], vec![]);
    let c = certify_critical_points(
        &a,
        &SVector::from([3.2, 0.0]),
        &CertifyOptions {
            seconds: 0.05,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!c.is_complete() && c.undecided_boxes > 0 && c.undecided_volume > 0.0);
    // what is undecided is not counted as proven empty
    let whole: f64 = c.domain.iter().map(|(lo, hi)| hi - lo).product();
    assert!((c.excluded_volume + c.undecided_volume - whole).abs() < 1e-9 * whole);
    assert_eq!(c.verified, None, "what was claimed still passes");
}

/// Pose tasks, on the quotient by the base rotation with the tip's invariants along and
/// across the last link: a 4R arm (r = 1) and an R-P-R-R-R arm (r = 2), every point the
/// search finds in one proven box with its index, and no box without one.
#[test]
fn pose_arms_are_certified() {
    let c = agrees_on::<4, 3, 1>(
        Task::Pose,
        [
            Joint::revolute(1.0),
            Joint::revolute(0.8),
            Joint::revolute(0.7),
            Joint::revolute(0.5),
        ],
        vec![],
        [1.5, 0.5, 0.3],
    );
    assert!(c.boxes.len() >= 4, "{} points", c.boxes.len());
    let c = agrees_on::<5, 3, 2>(
        Task::Pose,
        super::any_arm::rprr_joints(),
        vec![None, Some((0.2, 1.2)), None, None, None],
        [1.6, 0.7, 0.4],
    );
    assert!(!c.boxes.is_empty());
}

#[test]
fn what_cannot_be_certified_is_a_typed_error() {
    // a pose task's algorithmic singular points (a curve at r = 1) have no system yet
    let pose = arm::<4, 3, 1>(Task::Pose, &[Joint::revolute(1.0); 4], vec![]);
    let e = certify_algorithmic_points(&pose, &Default::default());
    assert!(matches!(e, Err(AnalysisError::NotCertifiable(_))), "{e:?}");
    let slide = arm::<3, 2, 1>(
        Task::Position,
        &[
            Joint::prismatic(1.0),
            Joint::revolute(1.0),
            Joint::revolute(1.0),
        ],
        vec![],
    );
    let e = certify_critical_points(&slide, &SVector::from([1.0, 0.5]), &Default::default());
    assert!(matches!(e, Err(AnalysisError::NotCertifiable(_))), "{e:?}");
    // a criterion of θ1: the quotient by the base rotation would be wrong (with the
    // joint-limit criterion and limits on joint 1 it once certified 3 points where the
    // search found 4, none of them in a box); one of θ2 alone is certified
    let of_joint = |k: usize| {
        let mut spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 3]);
        spec.criterion = nullspace_runtime::Criterion::Joint(k);
        Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap()
    };
    let x = SVector::from([1.5, 0.5]);
    let e = certify_critical_points(&of_joint(0), &x, &Default::default());
    assert!(matches!(e, Err(AnalysisError::NotCertifiable(_))), "{e:?}");
    let c = certify_critical_points(&of_joint(1), &x, &Default::default()).unwrap();
    assert!(c.is_complete() && !c.boxes.is_empty(), "{c:?}");
    let three = arm::<3, 2, 1>(Task::Position, &[Joint::revolute(1.0); 3], vec![]);
    let e = certify_critical_points(&three, &SVector::from([f64::NAN, 0.5]), &Default::default());
    assert!(matches!(e, Err(AnalysisError::NonFinite { .. })), "{e:?}");
    let o = CertifyOptions {
        min_width: 0.0,
        ..Default::default()
    };
    let e = certify_critical_points(&three, &SVector::from([1.0, 0.5]), &o);
    assert!(matches!(e, Err(AnalysisError::InvalidOption(_))), "{e:?}");
}

/// The algorithmic singular points of a 3R arm: the certificate's boxes hold exactly the
/// study's points (found on the θ2–θ3 map), and the band is small.
fn algorithmic_agrees(links: [f64; 3], x: [f64; 2], band: f64) -> SystemCertificate {
    use nullspace_analysis::{Study, StudyOptions};
    let a = arm::<3, 2, 1>(Task::Position, &links.map(Joint::revolute), vec![]);
    let reach = links.iter().sum();
    let mut study = Study::run(
        &a,
        &StudyOptions {
            target: x,
            map_grid: 128,
            ..StudyOptions::paper(reach)
        },
    )
    .unwrap();
    let o = CertifyOptions {
        singular_band: band,
        ..Default::default()
    };
    let c = study.certify(&a, &o).unwrap().algorithmic.clone().unwrap();
    assert!(c.system.is_complete(), "{:?}", c.system);
    assert_eq!(c.unexplained, Vec::<usize>::new());
    assert!(
        c.found_by_search.iter().all(Option::is_some),
        "{:?}",
        c.found_by_search
    );
    assert_eq!(c.system.boxes.len(), study.algorithmic.len());
    let whole: f64 = c.system.domain.iter().map(|(lo, hi)| hi - lo).product();
    assert!(c.system.band_volume < 1e-2 * whole);
    // each is on the MCL of its radius with ZᵀBZ = 0 there, to the box's width
    for b in &c.system.boxes {
        assert!(b.radius >= 0.0 && b.index.is_none());
    }
    c.system
}

#[test]
fn the_papers_algorithmic_singular_points_are_certified() {
    let c = algorithmic_agrees([3.0, 2.5, 2.0], [2.0, 0.0], 1e-4);
    assert_eq!(c.boxes.len(), 10);
}

#[test]
fn halving_the_band_keeps_the_algorithmic_singular_points() {
    let a = paper();
    let at = |band: f64| {
        nullspace_analysis::certify_algorithmic_points(
            &a,
            &CertifyOptions {
                singular_band: band,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (wide, narrow) = (at(1e-3), at(5e-4));
    assert!(narrow.band_volume < wide.band_volume);
    assert!(wide.is_complete() && narrow.is_complete());
    assert!(!wide.boxes.is_empty());
    let mids = |c: &SystemCertificate| -> Vec<Vec<i64>> {
        let mut v: Vec<Vec<i64>> = c
            .boxes
            .iter()
            .map(|b| b.theta.iter().map(|t| (t * 1e6).round() as i64).collect())
            .collect();
        v.sort();
        v
    };
    assert_eq!(mids(&wide), mids(&narrow));
}
