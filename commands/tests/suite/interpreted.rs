//! The interpreted model that `analyze` and `sweep` run on, against the num-dual
//! reference built from the same description.

use std::path::Path;

use nullspace_interp::Interpreted;
use nullspace_runtime::{DhArm, PlanarArm, SVector, Task};
use proptest::prelude::*;

/// ‖a − b‖ / max(‖b‖, 1).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    nullspace_testkit::relative_error(a, b, 1.0)
}

fn check<const N: usize, const M: usize, const R: usize>(
    toml: &str,
    task: Task,
    q: [f64; N],
) -> Result<(), TestCaseError> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = nullspace_commands::load(&root.join(toml)).unwrap();
    let values = d.parameter_values().unwrap();
    let arm = Interpreted::<N, M, R>::new(&d.spec, values.clone()).unwrap();
    let joints: [nullspace_runtime::Joint; N] = d.joints_with(&values).try_into().unwrap();
    let reference = DhArm::<N, M, R>::new(task, joints).unwrap();
    let q = SVector::from(q);
    let (a, b) = (arm.evaluate(&q), reference.evaluate(&q));
    prop_assume!(b.manipulability > 1e-3 * b.jacobian.norm().powi(M as i32));
    prop_assert!(rel(a.position.as_slice(), b.position.as_slice()) < 1e-13);
    prop_assert!(rel(a.jacobian.as_slice(), b.jacobian.as_slice()) < 1e-13);
    prop_assert!(
        rel(
            a.manipulability_gradient.as_slice(),
            b.manipulability_gradient.as_slice()
        ) < 1e-10
    );
    prop_assert!(
        rel(
            a.manipulability_hessian.as_slice(),
            b.manipulability_hessian.as_slice()
        ) < 1e-9
    );
    let (c, d) = (
        arm.adjugate_reduced_hessian(&q),
        reference.adjugate_reduced_hessian(&q),
    );
    prop_assert!(rel(c.as_slice(), d.as_slice()) < 1e-9, "{c} vs {d}");
    let (g, y) = arm.optimality_constraint(&q);
    let (g2, y2) = reference.optimality_constraint(&q);
    prop_assert!(
        rel(g.as_slice(), g2.as_slice()) < 1e-10 && rel(y.as_slice(), y2.as_slice()) < 1e-9
    );
    if arm.joint_kinds()[0] == nullspace_runtime::JointKind::Revolute {
        invariant_under_base_rotation(&arm, &q)?;
    }
    Ok(())
}

/// A base rotation changes nothing the analysis uses, to the last bit: those quantities
/// come from the arm seen from its first link, so θ1 does not enter them at all, and
/// their θ1 derivatives are exactly zero.
fn invariant_under_base_rotation<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    q: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let mut turned = *q;
    turned[0] += 1.234;
    let (a, b) = (arm.evaluate(q), arm.evaluate(&turned));
    prop_assert_eq!(a.det_jjt.to_bits(), b.det_jjt.to_bits());
    prop_assert_eq!(a.manipulability_gradient, b.manipulability_gradient);
    prop_assert_eq!(a.manipulability_hessian, b.manipulability_hessian);
    prop_assert_eq!(
        arm.optimality_constraint(q),
        arm.optimality_constraint(&turned)
    );
    prop_assert_eq!(
        arm.adjugate_reduced_hessian(q),
        arm.adjugate_reduced_hessian(&turned)
    );
    prop_assert_eq!(a.manipulability_gradient[0], 0.0);
    prop_assert!(a.manipulability_hessian.row(0).iter().all(|&v| v == 0.0));
    prop_assert!(
        arm.optimality_constraint(q)
            .1
            .column(0)
            .iter()
            .all(|&v| v == 0.0)
    );
    // while the task coordinates do turn
    prop_assert!(a.position != b.position);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn paper_arm(q in prop::array::uniform3(-3.2..3.2f64)) {
        check::<3, 2, 1>("examples/paper.toml", Task::Position, q)?;
    }

    #[test]
    fn pose_arm_with_parameters(q in prop::array::uniform5(-3.2..3.2f64)) {
        check::<5, 3, 2>("commands/tests/data/pose_arm.toml", Task::Pose, q)?;
    }
}

#[test]
fn dimensions_must_match() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = nullspace_commands::load(&root.join("examples/paper.toml")).unwrap();
    assert!(Interpreted::<4, 2, 2>::new(&d.spec, vec![]).is_none());
    assert!(Interpreted::<3, 2, 1>::new(&d.spec, vec![1.0]).is_none());
}

/// A soak of the whole analysis: random designs (3 to 7 joints, position and pose tasks,
/// prismatic joints, limits, every built-in criterion and expressions over them, lengths
/// from 1e-3 to 1e3, targets inside, on the edge of and outside the workspace, at the base
/// and on the image of a folded configuration) through
/// the study with a small budget. No panic, no design past the time bound, every failure
/// a typed `AnalysisError`, and study.json written whole or not at all. 30 designs always,
/// 1000 with NULLSPACE_LONG_TESTS=1; the counts by outcome and the slowest design are
/// printed.
mod soak {
    use std::collections::BTreeMap;
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    use nullspace_analysis::{Circle, Starts, Study, StudyOptions, StudyPath, TrackOptions};
    use nullspace_commands::analyze::with_described_arm;
    use nullspace_commands::error::Error;
    use nullspace_interp::description::parse;
    use nullspace_interp::{ArmWork, Interpreted};

    /// Each study's time limit: most designs take a few seconds, but the algorithmic
    /// curves of a 7R pose arm take minutes (design 14: 164 s in release), and a study
    /// cut short by its limit is a result too (the stage under way stops).
    const LIMIT: f64 = 60.0;

    /// Far above the limit: a design past it hangs.
    const BOUND: Duration = Duration::from_secs(240);

    /// A xorshift generator: the designs are the same on every run.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn pick<'a>(&mut self, of: &[&'a str]) -> &'a str {
            of[(self.next() * of.len() as f64) as usize % of.len()]
        }
    }

    /// A design as TOML, its reach, where its target lies, and its last link's length.
    fn design(rng: &mut Rng) -> (String, f64, &'static str, usize, usize, f64) {
        let pose = rng.next() < 0.3;
        let (m, n) = if pose {
            (3, 4 + (rng.next() * 4.0) as usize % 4)
        } else {
            (2, 3 + (rng.next() * 5.0) as usize % 5)
        };
        let scale = 10f64.powf(-3.0 + 6.0 * rng.next());
        let mut text = format!("task = \"{}\"\n", if pose { "pose" } else { "position" });
        let criteria = [
            "manipulability",
            "inverse_condition",
            "min_singular_value",
            "joint_limits",
            "joint_limit_barrier",
            "manipulability - 0.1 * (q[1].powi(2) + q[2].powi(2))",
            "inverse_condition.ln() + 0.5 * q[2].cos()",
            "(min_singular_value * manipulability).sqrt() / (1.0 + (-joint_limits).exp())",
        ];
        text += &format!("criterion = \"{}\"\n", rng.pick(&criteria));
        let mut reach = 0.0;
        let mut last = 0.0;
        for k in 0..n {
            let prismatic = k > 0 && k + 1 < n && rng.next() < 0.2;
            let a = scale * (0.2 + rng.next());
            last = a;
            reach += a;
            let limits = if prismatic {
                (0.0, a)
            } else {
                (-2.5 - rng.next(), 2.5 + rng.next())
            };
            // limits on every joint: the joint-limit criteria need them
            text += &format!(
                "\n[[joint]]\nkind = \"{}\"\na = {a}\ntheta = {}\nlimits = [{}, {}]\n",
                if prismatic { "prismatic" } else { "revolute" },
                rng.next() - 0.5,
                limits.0,
                limits.1
            );
            if prismatic {
                reach += a;
            }
        }
        let place = rng.pick(&["inside", "inside", "edge", "outside", "base", "folded"]);
        (text, reach, place, n, m, last)
    }

    struct Run {
        options: StudyOptions,
        out: std::path::PathBuf,
    }

    impl ArmWork for Run {
        type Output = Result<bool, Error>;
        fn on<const N: usize, const M: usize, const R: usize>(
            self,
            arm: &Interpreted<N, M, R>,
        ) -> Self::Output {
            let study = Study::run(arm, &self.options)?;
            if let Some(partial) = &study.partial {
                // what was left undone is named
                assert!(!partial.not_done.is_empty());
            }
            let json = serde_json::to_vec(&study.summary(None)).map_err(|e| Error::Internal {
                step: "serialising",
                detail: e.to_string(),
            })?;
            nullspace_commands::output::write_atomic(&self.out, &json)?;
            Ok(study.partial.is_some())
        }
    }

    #[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
    #[test]
    fn random_designs_through_the_whole_analysis() {
        let count = if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() {
            1000
        } else {
            30
        };
        let dir = std::env::temp_dir().join(format!("nullspace-soak-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
        let mut slowest = (Duration::ZERO, String::new());
        for k in 0..count {
            let (text, reach, place, n, m, last) = design(&mut rng);
            let radius = match place {
                "inside" => 0.5 * reach,
                "edge" => reach * (1.0 - 1e-12),
                // the base, and the image of the arm stretched but for its last link
                // folded back (a kinematic singularity of an all-revolute arm)
                "base" => 0.0,
                "folded" => reach - 2.0 * last,
                _ => 1.5 * reach,
            };
            let angle = std::f64::consts::TAU * rng.next();
            let target = [radius * angle.cos(), radius * angle.sin()];
            let d = parse("soak.toml", &text).unwrap_or_else(|e| panic!("design {k}: {e}\n{text}"));
            let out = dir.join(format!("{k}.json"));
            let track = TrackOptions {
                rtol: 1e-6,
                atol: 1e-8,
                max_step: 0.05,
                max_steps: 5000,
                time_limit: Some(Duration::from_secs(5)),
                ..TrackOptions::default()
            };
            let options = StudyOptions {
                target,
                path: StudyPath::Circle(Circle {
                    r: 0.1 * reach,
                    c: radius + 0.1 * reach,
                }),
                samples: 64,
                mesh_grid: 12,
                map_grid: 16,
                seed_grid: 32,
                track,
                starts: Starts::Maxima,
                time_limit: Some(LIMIT),
                ..StudyOptions::paper(reach)
            };
            let (tx, rx) = mpsc::channel();
            let work = Run {
                options,
                out: out.clone(),
            };
            let started = Instant::now();
            let label = format!("design {k} (n = {n}, m = {m}, target {place})");
            std::thread::spawn(move || {
                let r = with_described_arm(&d, "soak.toml", work);
                let _ = tx.send(r);
            });
            let result = match rx.recv_timeout(BOUND) {
                Ok(r) => r,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    panic!("{label} ran past {BOUND:?}:\n{text}")
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => panic!("{label} panicked:\n{text}"),
            };
            let took = started.elapsed();
            if took > slowest.0 {
                slowest = (took, label.clone());
            }
            let key = match &result {
                Ok(cut) => {
                    let json: serde_json::Value =
                        serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
                    assert!(
                        json["critical_points"].is_array(),
                        "{label}: study.json whole"
                    );
                    if *cut {
                        "study written, cut short by the time limit".to_string()
                    } else {
                        "study written".to_string()
                    }
                }
                Err(Error::Analysis(e)) => {
                    assert!(!out.exists(), "{label}: no study.json after {e}");
                    let debug = format!("{e:?}");
                    let variant = debug.split([' ', '{', '(']).next().unwrap_or("");
                    format!("AnalysisError::{variant}")
                }
                Err(e) => panic!("{label}: not an analysis error: {e}\n{text}"),
            };
            *outcomes.entry(key).or_default() += 1;
        }
        println!("{count} designs; slowest {:.1?}: {}", slowest.0, slowest.1);
        for (k, v) in &outcomes {
            println!("  {v:>5}  {k}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(outcomes.get("study written").copied().unwrap_or(0) > 0);
    }
}
