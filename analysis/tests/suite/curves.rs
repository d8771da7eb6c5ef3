//! The algorithmic singular curves of pose tasks: traced whole, they do not change when
//! the seeds are permuted or the step halved; every sample is on the set; and for the
//! manipulability, which the last joint of a pose task does not change, every curve is
//! that joint's circle, which the tracer is not told.

use nalgebra::SVector;
use nullspace_analysis::{
    AlgorithmicCurve, AnalysisError, Circle, CurveOptions, CurveSearch, Starts, Study,
    StudyOptions, StudyPath, Torus,
};
use nullspace_codegen::spec::ArmSpec;
use nullspace_interp::Interpreted;
use nullspace_runtime::{
    Criterion, DhArm, Joint, Measure, NullBasis, Optimality, PlanarArm, Task, minors,
};

/// A 4R pose arm of unequal links with the inverse condition number: curves that are not
/// circles, some of them their own mirror images. Interpreted, as the command line runs it.
fn isotropic() -> Interpreted<4, 3, 1> {
    let mut spec = ArmSpec::of_joints(Task::Pose, &[1.0, 0.8, 0.7, 0.5].map(Joint::revolute));
    spec.criterion = Criterion::Measure(Measure::InverseCondition);
    Interpreted::new(&spec, vec![]).unwrap()
}

fn curves<const N: usize, const M: usize, const R: usize, A>(
    arm: &A,
    seeds: &[SVector<f64, N>],
    step: f64,
) -> Vec<AlgorithmicCurve>
where
    A: PlanarArm<N, M, R> + Sync,
{
    let options = CurveOptions {
        step,
        ..CurveOptions::default()
    };
    let mut search = CurveSearch::new(arm, &options).unwrap();
    search.add_seeds(arm, seeds).unwrap();
    search.curves
}

fn halton<const N: usize, const M: usize, const R: usize>(
    arm: &impl PlanarArm<N, M, R>,
    count: u32,
) -> Vec<SVector<f64, N>> {
    let torus = Torus::of_arm(arm);
    (1..=count).map(|k| torus.halton(k, 1, 1.0)).collect()
}

/// The same curves: count, kinds, lengths to `rel`, |x| ranges and first samples to 1e-6.
fn same(a: &[AlgorithmicCurve], b: &[AlgorithmicCurve], rel: f64, what: &str) {
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: {} against {} curves",
        a.len(),
        b.len()
    );
    for (i, (c, d)) in a.iter().zip(b).enumerate() {
        assert_eq!(
            (c.closed, &c.ends),
            (d.closed, &d.ends),
            "{what}: curve {i}"
        );
        assert!(
            (c.length - d.length).abs() <= rel * c.length,
            "{what}: curve {i} is {} long against {}",
            c.length,
            d.length
        );
        for k in 0..2 {
            assert!(
                (c.radius[k] - d.radius[k]).abs() <= 1e-6,
                "{what}: curve {i}: |x| {:?} against {:?}",
                c.radius,
                d.radius
            );
        }
        assert_eq!(c.samples.len(), d.samples.len(), "{what}: curve {i}");
        // the first sample: the same point, up to the wrap at ±π
        let (p, q) = (&c.samples[0].theta, &d.samples[0].theta);
        let apart = p
            .iter()
            .zip(q)
            .map(|(x, y)| nullspace_analysis::wrap(x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            apart < 1e-5,
            "{what}: curve {i} starts at {p:?} against {q:?}"
        );
    }
}

#[test]
fn curves_hang_on_neither_the_seeds_order_nor_the_step() {
    let arm = isotropic();
    let seeds = halton(&arm, 150);
    let base = curves(&arm, &seeds, 0.05);
    assert!(base.len() >= 6, "{} curves", base.len());
    assert!(base.iter().all(|c| c.closed));
    // the longest passes through the folded arm (0, π, 0, π), its own mirror image
    assert!(base.iter().any(|c| c.singular_crossings > 0));
    let mut reversed = seeds.clone();
    reversed.reverse();
    same(
        &base,
        &curves(&arm, &reversed, 0.05),
        1e-6,
        "seeds reversed",
    );
    // every other seed first: another curve's seed starts each trace
    let (even, odd): (Vec<_>, Vec<_>) = seeds.iter().enumerate().partition(|(i, _)| i % 2 == 0);
    let shuffled: Vec<_> = odd.into_iter().chain(even).map(|(_, q)| *q).collect();
    same(
        &base,
        &curves(&arm, &shuffled, 0.05),
        1e-6,
        "seeds shuffled",
    );
    same(&base, &curves(&arm, &seeds, 0.025), 1e-6, "step halved");
}

#[test]
fn every_sample_is_on_the_set() {
    let arm = isotropic();
    for c in curves(&arm, &halton(&arm, 60), 0.05) {
        for p in &c.samples {
            let q = SVector::<f64, 4>::from_fn(|i, _| if i == 0 { 0.0 } else { p.theta[i - 1] });
            if minors::kinematic_ratio(&arm.jacobian(&q)) < 1e-4 {
                // where the curve passes through a kinematic singularity Z is undefined
                assert!(c.singular_crossings > 0, "a sample at a singularity: {q}");
                continue;
            }
            let e = arm.evaluate(&q);
            let o = Optimality::new(&e, NullBasis::Pivoted);
            let frame = o.orthonormal().unwrap();
            let g = frame.z.transpose() * e.criterion_gradient;
            let k = frame.principal_curvatures[0];
            assert!(
                g.norm() <= 1e-8 * (1.0 + e.criterion_gradient.norm()),
                "g = {g} at {q}"
            );
            assert!(k.abs() <= 1e-7 * (1.0 + o.b.norm()), "κ = {k} at {q}");
            let x = arm.position(&q);
            assert!((x[0].hypot(x[1]) - p.radius).abs() < 1e-12);
        }
        // samples 0.05 rad of arc apart along the curve: consecutive ones a chord apart,
        // no longer than the arc
        for w in c.samples.windows(2) {
            let d: f64 = w[0]
                .theta
                .iter()
                .zip(&w[1].theta)
                .map(|(a, b)| nullspace_analysis::wrap(a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            // (within a step a sample's place is the Hermite parameter's, to ~1e-5 of it)
            assert!(
                (0.025..=0.05 * (1.0 + 1e-5)).contains(&d),
                "samples {d} apart"
            );
        }
    }
}

/// det(J Jᵀ) of a pose task does not change with the last joint (the tip is the wrist
/// moved by a shear of determinant 1), so neither do g and ZᵀBZ: each curve is a circle of
/// the last joint through a fixed wrist, of length 2π, its |x| from |ρ − a₄| to ρ + a₄.
#[test]
fn manipulability_curves_are_circles_of_the_last_joint() {
    let a4 = 0.5;
    let arm = DhArm::<4, 3, 1>::new(Task::Pose, [1.0, 0.8, 0.7, a4].map(Joint::revolute)).unwrap();
    let found = curves(&arm, &halton(&arm, 200), 0.05);
    assert!(found.len() >= 4, "{} curves", found.len());
    for c in &found {
        assert!(c.closed);
        assert!(
            (c.length - std::f64::consts::TAU).abs() < 1e-7,
            "{}",
            c.length
        );
        let [lo, hi] = c.wrist_radius.unwrap();
        assert!(hi - lo < 1e-9, "the wrist moves: {lo}..{hi}");
        assert!(
            (c.radius[0] - (lo - a4).abs()).abs() < 1e-9,
            "{:?}",
            c.radius
        );
        assert!((c.radius[1] - (lo + a4)).abs() < 1e-9, "{:?}", c.radius);
        // along it only θ4 turns
        let first = &c.samples[0].theta;
        for p in &c.samples {
            assert!((p.theta[0] - first[0]).abs() < 1e-7 && (p.theta[1] - first[1]).abs() < 1e-7);
        }
    }
}

#[test]
fn a_pose_study_reports_its_curves() {
    let arm = DhArm::<4, 3, 1>::new(Task::Pose, [1.0, 0.8, 0.7, 0.5].map(Joint::revolute)).unwrap();
    let options = StudyOptions {
        target: [1.5, 0.5],
        phi: 0.3,
        path: StudyPath::Circle(Circle { r: 0.3, c: 1.5 }),
        samples: 128,
        map_grid: 16,
        starts: Starts::Maxima,
        ..StudyOptions::paper(3.0)
    };
    let study = Study::run(&arm, &options).unwrap();
    assert!(!study.algorithmic_curves.is_empty());
    let samples: usize = study
        .algorithmic_curves
        .iter()
        .map(|c| c.samples.len())
        .sum();
    assert_eq!(study.algorithmic.len(), samples);
    let text = study.to_string();
    assert!(text.contains("algorithmic singular curves"), "{text}");
    assert!(text.contains("closed, length 6.28319"), "{text}");
}

#[test]
fn a_position_task_or_bad_steps_are_refused() {
    let paper = DhArm::paper();
    assert!(matches!(
        CurveSearch::new(&paper, &CurveOptions::default()),
        Err(AnalysisError::InvalidOption(_))
    ));
    let bad = CurveOptions {
        step: 0.0,
        ..CurveOptions::default()
    };
    assert!(matches!(
        CurveSearch::new(&isotropic(), &bad),
        Err(AnalysisError::InvalidOption(_))
    ));
}

/// Next to the folded configuration of a 5R pose arm a walk crept on at 1e-7 a step,
/// above the smallest step, for the whole step limit (minutes at 200,000 steps): it now
/// ends there, at the kinematic singularity or as stalled, never at the step limit.
#[test]
fn a_walk_creeping_at_a_singularity_ends_there() {
    let mut spec = ArmSpec::of_joints(Task::Pose, &[0.9, 0.8, 0.7, 0.6, 0.4].map(Joint::revolute));
    spec.criterion = Criterion::Measure(Measure::InverseCondition);
    let arm = Interpreted::<5, 3, 2>::new(&spec, vec![]).unwrap();
    let options = CurveOptions {
        max_steps: 20_000,
        ..CurveOptions::default()
    };
    // the seeds of a study of 64 samples (the creeping walk starts from one of the last 256)
    let search = CurveSearch::until_no_new_curve(&arm, 16, 1.0, 512, &options).unwrap();
    assert!(!search.curves.is_empty());
    for c in &search.curves {
        assert!(
            !c.ends.contains(&nullspace_analysis::CurveEnd::StepLimit),
            "a curve of {} samples ran to the step limit: {:?}",
            c.samples.len(),
            c.ends
        );
    }
}
