//! Every error variant reached on purpose: for each variant of the runtime's, the
//! analysis's, the dispatch's, the plots', the validation's, the code generator's and the
//! commands' errors, an input aimed at it, the variant it gives and the message the user
//! reads, which must say what to change. The variants are read from the sources, so a
//! variant added without a row here fails the test. `-- --nocapture` prints the table.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use nullspace_analysis::{
    AnalysisError, CertifyOptions, Slice, Study, StudyOptions, TraceOptions, TrackOptions,
    invertible_workspace, trace,
};
use nullspace_commands::analyze::{self, Request, with_described_arm};
use nullspace_commands::error::Error;
use nullspace_commands::eval;
use nullspace_interp::description::{Description, parse};
use nullspace_interp::{ArmWork, DispatchError, Interpreted};
use nullspace_runtime::{DhArm, DhError, EvalError, Joint, SVector, SafeArm, Task, Tolerances};

/// One variant: how it was reached and what the user read (`Err`: it was not reached).
struct Row {
    variant: &'static str,
    how: &'static str,
    message: Result<String, String>,
    /// Words the message must hold: what to change, or where.
    hint: &'static str,
}

fn row(
    variant: &'static str,
    how: &'static str,
    hint: &'static str,
    message: Result<String, String>,
) -> Row {
    Row {
        variant,
        how,
        message,
        hint,
    }
}

/// The variant's message if `r` is the error `is` accepts; what came instead otherwise.
fn expect<T: std::fmt::Debug, E: std::fmt::Debug + std::fmt::Display>(
    r: Result<T, E>,
    is: impl Fn(&E) -> bool,
) -> Result<String, String> {
    match r {
        Err(e) if is(&e) => Ok(e.to_string()),
        Err(e) => Err(format!("another error: {e:?}")),
        Ok(v) => Err(format!("no error: {v:?}")),
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn arm(text: &str) -> Description {
    parse("arm.toml", text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn joints(kinds: &[(&str, f64, f64)]) -> String {
    kinds
        .iter()
        .map(|(kind, a, theta)| {
            format!(
                "[[joint]]\nkind = \"{kind}\"\na = {a:?}\ntheta = {theta:?}\nlimits = [-2.0, 2.0]\n"
            )
        })
        .collect()
}

fn paper() -> Description {
    nullspace_commands::load(&root().join("examples/paper.toml")).unwrap()
}

/// A directory of its own for one row.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nullspace-errors-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `analyze` with a quick request: the paper's settings but a 16² map and no animations.
fn analyze_with(d: &Description, request: Request, out: &Path) -> Result<analyze::Analysis, Error> {
    // (a quick map unless the row is about the map)
    let grid = if request.grid == Request::default().grid {
        16
    } else {
        request.grid
    };
    let request = Request {
        grid,
        animations: None,
        ..request
    };
    analyze::analyze(d, "arm.toml", &request, out, &mut |_| {})
}

/// `$body` on the described arm's interpreted type `$arm` (any shape); `$body` captures
/// nothing.
macro_rules! on_arm {
    ($d:expr, |$arm:ident| $body:expr) => {{
        struct Work;
        impl ArmWork for Work {
            type Output = Result<Result<String, String>, Error>;
            fn on<const N: usize, const M: usize, const R: usize>(
                self,
                $arm: &Interpreted<N, M, R>,
            ) -> Self::Output {
                Ok($body)
            }
        }
        with_described_arm($d, "arm.toml", Work).unwrap()
    }};
}

fn analysis_rows() -> Vec<Row> {
    let d = paper();
    let target = |t: Vec<f64>| Request {
        target: Some(t),
        ..Request::default()
    };
    let mut rows = vec![
        row(
            "AnalysisError::Unreachable",
            "`analyze` on the paper's arm (reach 7.5) at the target (9, 0)",
            "give a target inside the arm's workspace",
            expect(
                analyze_with(&d, target(vec![9.0, 0.0]), &scratch("unreachable")),
                |e| matches!(e, Error::Analysis(AnalysisError::Unreachable { .. })),
            ),
        ),
        row(
            "AnalysisError::DegenerateTarget",
            "`analyze` at the base, (0, 0), of an arm with a revolute base",
            "give a target away from the base",
            expect(
                analyze_with(&d, target(vec![0.0, 0.0]), &scratch("degenerate")),
                |e| matches!(e, Error::Analysis(AnalysisError::DegenerateTarget { .. })),
            ),
        ),
        row(
            "AnalysisError::Interrupted",
            "`analyze` with the watched flag raised (Python's Ctrl-C)",
            "interrupted",
            expect(
                nullspace_analysis::interrupt::watching(Arc::new(AtomicBool::new(true)), || {
                    analyze_with(&d, Request::default(), &scratch("interrupted"))
                }),
                |e| matches!(e, Error::Analysis(AnalysisError::Interrupted)),
            ),
        ),
        row(
            "AnalysisError::NonFinite",
            "`Study::run` with the target (NaN, 0) (the commands refuse it sooner, as `Invalid`)",
            "target",
            expect(
                Study::run(
                    &DhArm::paper(),
                    &StudyOptions {
                        target: [f64::NAN, 0.0],
                        ..StudyOptions::paper(7.5)
                    },
                ),
                |e| matches!(e, AnalysisError::NonFinite { .. }),
            ),
        ),
        row(
            "AnalysisError::InvalidOption",
            "`trace` with a step of 0",
            "step",
            expect(
                trace(
                    &DhArm::paper(),
                    &SVector::from([0.0, 1.0, 1.0]),
                    &SVector::from([2.0, 0.0]),
                    &TraceOptions {
                        step: 0.0,
                        ..TraceOptions::default()
                    },
                ),
                |e| matches!(e, AnalysisError::InvalidOption(_)),
            ),
        ),
        row(
            "AnalysisError::NeedsSlice",
            "a θ2–θ3 map of a 4-joint arm",
            "give a Slice",
            expect(Slice::<4>::theta23(), |e| {
                matches!(e, AnalysisError::NeedsSlice { n: 4 })
            }),
        ),
        row(
            "AnalysisError::NeedsLoop",
            "`trace` on a 4-joint position arm (r = 2)",
            "sample it with manifold_samples",
            expect(
                trace(
                    &DhArm::<4, 2, 2>::new(Task::Position, [Joint::revolute(1.0); 4]).unwrap(),
                    &SVector::from([0.0, 1.0, 1.0, 1.0]),
                    &SVector::from([2.0, 0.0]),
                    &TraceOptions::default(),
                ),
                |e| matches!(e, AnalysisError::NeedsLoop { r: 2 }),
            ),
        ),
        row(
            "AnalysisError::NotCertifiable",
            "`analyze --certify` on an arm whose base joint is prismatic",
            "revolute first joint",
            expect(
                analyze_with(
                    &arm(&joints(&[
                        ("prismatic", 1.0, 0.0),
                        ("revolute", 1.0, 0.0),
                        ("revolute", 1.0, 0.0),
                    ])),
                    Request {
                        target: Some(vec![1.5, 0.5]),
                        certify: Some(CertifyOptions::default()),
                        ..Request::default()
                    },
                    &scratch("certify"),
                ),
                |e| matches!(e, Error::Analysis(AnalysisError::NotCertifiable(_))),
            ),
        ),
    ];
    let pose = DhArm::<4, 3, 1>::new(Task::Pose, [Joint::revolute(1.0); 4]).unwrap();
    rows.push(row(
        "AnalysisError::NeedsPositionTask",
        "the invertible workspace of a pose arm",
        "position task",
        expect(
            invertible_workspace(
                &pose,
                &SVector::from([0.0, 1.0, 1.0, 1.0]),
                4.0,
                &TrackOptions::default(),
            ),
            |e| matches!(e, AnalysisError::NeedsPositionTask { m: 3 }),
        ),
    ));
    rows.push(row(
        "AnalysisError::Eval",
        "`self_motion` at (3.5, 0), the image of the paper's arm folded at θ3 = π (the study says `DegenerateTarget`, below)",
        "kinematic singularity",
        expect(
            nullspace_analysis::self_motion(
                &DhArm::paper(),
                &SVector::from([3.5, 0.0]),
                &StudyOptions::paper(7.5),
            ),
            |e| matches!(e, AnalysisError::Eval(_)),
        ),
    ));
    rows.push(row(
        "AnalysisError::DegenerateTarget",
        "`analyze` at (3.5, 0), on the image of a singular configuration",
        "move the target off the image",
        expect(
            analyze_with(&d, target(vec![3.5, 0.0]), &scratch("singular-image")),
            |e| matches!(e, Error::Analysis(AnalysisError::DegenerateTarget { .. })),
        ),
    ));
    rows
}

fn eval_rows() -> Vec<Row> {
    let tol = Tolerances::default();
    /// `try_evaluate` at `q` (the first three joints; the others 0): the error's
    /// variant and message.
    struct TryAt(Vec<f64>);
    impl ArmWork for TryAt {
        type Output = Result<Result<String, String>, Error>;
        fn on<const N: usize, const M: usize, const R: usize>(
            self,
            arm: &Interpreted<N, M, R>,
        ) -> Self::Output {
            let q = SVector::<f64, N>::from_iterator(self.0.iter().copied().chain([0.0; 8]));
            Ok(match arm.try_evaluate(&q, &Tolerances::default()) {
                Ok(_) => Err("no error".to_string()),
                Err(e) => Ok(format!("{e:?}|{e}")),
            })
        }
    }
    let at =
        |d: &Description, q: &[f64]| with_described_arm(d, "arm.toml", TryAt(q.to_vec())).unwrap();
    // the typed error through the interpreted arm; the message is `eval`'s reason for
    // the same row, which is what the user reads
    let typed = |d: &Description, q: &[f64], variant: &str| -> Result<String, String> {
        let got = at(d, q)?;
        let (debug, _) = got.split_once('|').unwrap();
        if !debug.starts_with(variant) {
            return Err(format!("another error: {debug}"));
        }
        let rows = eval::at(
            d,
            "arm.toml",
            &eval::Request {
                q,
                ..eval::Request::default()
            },
        )
        .map_err(|e| e.to_string())?;
        rows[0]
            .reason
            .clone()
            .ok_or_else(|| "eval gives no reason".to_string())
    };
    let d = paper();
    let barrier =
        nullspace_commands::load(&root().join("examples/paper_joint_limit_barrier.toml")).unwrap();
    let limit = barrier.spec.limits[1].unwrap().1;
    // a prismatic base along x, then links of 1 and 0 stretched along x: J's columns are
    // (1, 0), (0, 1) and 0 exactly, so J Jᵀ = I and σ_min = σ_max
    let isotropic = arm(&format!(
        "criterion = \"min_singular_value\"\n{}",
        joints(&[
            ("prismatic", 1.0, 0.0),
            ("revolute", 1.0, 0.0),
            ("revolute", 0.0, 0.0)
        ])
    ));
    let huge = arm(&joints(&[
        ("revolute", 1e200, 0.0),
        ("revolute", 1e200, 0.0),
        ("revolute", 1e200, 0.0),
    ]));
    let nan = SVector::from([f64::NAN, 0.0, 0.0]);
    vec![
        row(
            "EvalError::NonFiniteInput",
            "`try_evaluate` at θ = (NaN, 0, 0) (`eval` refuses it sooner, as `Invalid` q)",
            "joint 0",
            expect(DhArm::paper().try_evaluate(&nan, &tol), |e| {
                matches!(e, EvalError::NonFiniteInput { joint: 0, .. })
            }),
        ),
        row(
            "EvalError::KinematicSingularity",
            "`eval` of the paper's arm stretched out, θ = 0",
            "kinematic singularity",
            typed(&d, &[0.0; 3], "KinematicSingularity"),
        ),
        row(
            "EvalError::SingularMinor",
            "`try_evaluate` where the tip is on link 1's line, θ = (0, 0.5, asin(−1.25 sin 0.5) − 0.5): Eq. 11's minor vanishes while D > 0 (`eval` uses a smooth basis there)",
            "use a smooth null basis",
            at(&d, &[0.0, 0.5, (-1.25 * 0.5f64.sin()).asin() - 0.5]).and_then(|m| {
                let (debug, message) = m.split_once('|').unwrap();
                if debug.starts_with("SingularMinor") {
                    Ok(message.to_string())
                } else {
                    Err(debug.to_string())
                }
            }),
        ),
        row(
            "EvalError::JointLimit",
            "`eval` of examples/paper_joint_limit_barrier.toml with joint 2 at its upper limit",
            "at or beyond its limits",
            typed(&barrier, &[0.3, limit, 0.5], "JointLimit"),
        ),
        row(
            "EvalError::EqualSingularValues",
            "`eval` with min_singular_value of a P-R-R arm (a = 1, 1, 0) at θ = (0.5, 0, 0), where J Jᵀ = I exactly",
            "not differentiable here",
            typed(&isotropic, &[0.5, 0.0, 0.0], "EqualSingularValues"),
        ),
        row(
            "EvalError::NonFiniteOutput",
            "`eval` of an arm with links of 1e200: D overflows",
            "not finite",
            typed(&huge, &[0.3, 1.0, 0.5], "NonFiniteOutput"),
        ),
    ]
}

fn dispatch_rows() -> Vec<Row> {
    let many = nullspace_interp::MAX_INTERPRETED_JOINTS + 1;
    let long = arm(&joints(&vec![("revolute", 1.0, 0.0); many]));
    let with_param = arm(&format!(
        "{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n",
        joints(&[("revolute", 1.0, 0.0), ("revolute", 1.0, 0.0)])
    ));
    struct Nothing;
    impl ArmWork for Nothing {
        type Output = ();
        fn on<const N: usize, const M: usize, const R: usize>(self, _: &Interpreted<N, M, R>) {}
    }
    vec![
        row(
            "DispatchError::Unsupported",
            "the interpreter asked for an arm of MAX_INTERPRETED_JOINTS + 1 joints",
            "up to",
            expect(
                nullspace_interp::with_arm(&long.spec, vec![], Nothing),
                |e| matches!(e, DispatchError::Unsupported { .. }),
            ),
        ),
        row(
            "DispatchError::Parameters",
            "the interpreter given no value for an arm with one parameter",
            "give one value per parameter",
            expect(
                nullspace_interp::with_arm(&with_param.spec, vec![], Nothing),
                |e| {
                    matches!(
                        e,
                        DispatchError::Parameters {
                            given: 0,
                            expected: 1
                        }
                    )
                },
            ),
        ),
    ]
}

fn command_rows() -> Vec<Row> {
    let d = paper();
    let bad = |request: Request| analyze_with(&d, request, &scratch("invalid"));
    let many = nullspace_interp::MAX_INTERPRETED_JOINTS + 1;
    let long = arm(&joints(&vec![("revolute", 1.0, 0.0); many]));
    let with_param = arm(&format!(
        "{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n",
        joints(&[("revolute", 1.0, 0.0), ("revolute", 1.0, 0.0)])
    ));
    // an output directory under a file cannot be made
    let file = scratch("write").join("a-file");
    std::fs::write(&file, "").unwrap();
    // a figure's path taken by a directory: the study runs, its figure cannot be written
    let taken = scratch("plot");
    std::fs::create_dir_all(taken.join("fig3_sfs.png")).unwrap();
    let bad_toml = scratch("description").join("arm.toml");
    std::fs::write(&bad_toml, "[[joint]]\nkind = \"revolut\"\na = 1.0\n").unwrap();
    let invalid = |field: &'static str| move |e: &Error| matches!(e, Error::Invalid { field: f, .. } if *f == field);
    vec![
        row(
            "Error::Read",
            "`load` of a file that does not exist",
            "cannot read",
            expect(
                nullspace_commands::load(Path::new("/no/such/arm.toml")),
                |e| matches!(e, Error::Read { .. }),
            ),
        ),
        row(
            "Error::Description",
            "`load` of a TOML file with the joint kind `revolut`",
            "arm.toml:2:8",
            expect(nullspace_commands::load(&bad_toml), |e| {
                matches!(e, Error::Description(_))
            }),
        ),
        row(
            "Error::Unsupported",
            "`analyze` of an arm of MAX_INTERPRETED_JOINTS + 1 joints",
            "`nullspace codegen` takes up to",
            expect(
                analyze_with(&long, Request::default(), &scratch("long")),
                |e| matches!(e, Error::Unsupported { .. }),
            ),
        ),
        row(
            "Error::Unsupported",
            "`analyze` of an arm whose parameter has no value",
            "[parameters]",
            expect(
                analyze_with(&with_param, Request::default(), &scratch("param")),
                |e| matches!(e, Error::Unsupported { .. }),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with the target (2, 0, 0.5) for a position task",
            "give (x, y)",
            expect(
                bad(Request {
                    target: Some(vec![2.0, 0.0, 0.5]),
                    ..Request::default()
                }),
                invalid("target"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with the target (inf, 0)",
            "not finite",
            expect(
                bad(Request {
                    target: Some(vec![f64::INFINITY, 0.0]),
                    ..Request::default()
                }),
                invalid("target"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with a circle of radius −1",
            "the radius must be positive",
            expect(
                bad(Request {
                    path: nullspace_analysis::StudyPath::Circle(nullspace_analysis::Circle {
                        r: -1.0,
                        c: 3.0,
                    }),
                    ..Request::default()
                }),
                invalid("circle"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with a line from a point to itself",
            "distinct",
            expect(
                bad(Request {
                    path: nullspace_analysis::StudyPath::Line {
                        from: [2.0, 0.0],
                        to: [2.0, 0.0],
                    },
                    ..Request::default()
                }),
                invalid("line"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with a 3² map",
            "is not in",
            expect(
                bad(Request {
                    grid: 3,
                    ..Request::default()
                }),
                invalid("grid"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with the slice 0,2",
            "numbered from 1",
            expect(
                bad(Request {
                    slice: Some([0, 2]),
                    ..Request::default()
                }),
                invalid("slice"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with animations of 1 frame",
            "frames is not in",
            expect(
                analyze::analyze(
                    &d,
                    "arm.toml",
                    &Request {
                        grid: 16,
                        animations: Some(1),
                        ..Request::default()
                    },
                    &scratch("frames"),
                    &mut |_| {},
                ),
                invalid("animations"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with a certificate budget of 0 s",
            "positive number of seconds",
            expect(
                bad(Request {
                    certify: Some(CertifyOptions {
                        seconds: 0.0,
                        ..CertifyOptions::default()
                    }),
                    ..Request::default()
                }),
                invalid("certify"),
            ),
        ),
        row(
            "Error::Invalid",
            "`eval` with 4 values for 3 joints",
            "rows of 3",
            expect(
                eval::at(
                    &d,
                    "arm.toml",
                    &eval::Request {
                        q: &[0.0; 4],
                        ..eval::Request::default()
                    },
                ),
                invalid("q"),
            ),
        ),
        row(
            "Error::Invalid",
            "`eval` of the quantity `jacobean`",
            "the names:",
            expect(
                eval::at(
                    &d,
                    "arm.toml",
                    &eval::Request {
                        q: &[0.0; 3],
                        quantities: Some(&["jacobean"]),
                        ..eval::Request::default()
                    },
                ),
                invalid("quantities"),
            ),
        ),
        row(
            "Error::Invalid",
            "`analyze` with a 16384² map",
            "would need about 19.3 GB of memory",
            expect(
                bad(Request {
                    grid: 16384,
                    ..Request::default()
                }),
                invalid("grid"),
            ),
        ),
        row(
            "Error::TooLarge",
            "`eval`'s check of 2⁴⁰ rows (Python's `evaluate` of a (2**40, 3) view, before its copy)",
            "rows at a time",
            expect(eval::check_rows_fit(&d, 1 << 40, false, None), |e| {
                matches!(e, Error::TooLarge { field: "q", .. })
            }),
        ),
        row(
            "Error::Write",
            "`analyze` into a directory below a file",
            "cannot write",
            expect(
                analyze_with(&d, Request::default(), &file.join("out")),
                |e| matches!(e, Error::Write { .. }),
            ),
        ),
        row(
            "Error::Plot",
            "`analyze` into a directory where a directory holds the name fig3_sfs.png",
            "fig3_sfs.png",
            expect(analyze_with(&d, Request::default(), &taken), |e| {
                matches!(e, Error::Plot(_))
            }),
        ),
        row(
            "Error::Analysis",
            "`analyze` at an unreachable target (the analysis's own error, wrapped)",
            "analysis failed",
            expect(
                analyze_with(
                    &d,
                    Request {
                        target: Some(vec![0.0, 9.0]),
                        ..Request::default()
                    },
                    &scratch("analysis"),
                ),
                |e| matches!(e, Error::Analysis(_)),
            ),
        ),
    ]
}

fn validation_rows() -> Vec<Row> {
    let r = Joint::revolute(1.0);
    let v = |task: Task, joints: &[Joint]| nullspace_runtime::validate(task, joints);
    use nullspace_runtime::{Criterion, Measure};
    let check = |c: Criterion| c.check(3, &[None; 3], 1);
    vec![
        row(
            "DhError::NoJoints",
            "`validate` of no joints",
            "describe each one",
            expect(v(Task::Position, &[]), |e| matches!(e, DhError::NoJoints)),
        ),
        row(
            "DhError::NotRedundant",
            "`validate` of two joints for a position task",
            "at least 3 joints",
            expect(v(Task::Position, &[r, r]), |e| {
                matches!(e, DhError::NotRedundant { .. })
            }),
        ),
        row(
            "DhError::TooManyJoints",
            "`validate` of MAX_JOINTS + 1 joints",
            "at most",
            expect(
                v(Task::Position, &vec![r; nullspace_runtime::MAX_JOINTS + 1]),
                |e| matches!(e, DhError::TooManyJoints { .. }),
            ),
        ),
        row(
            "DhError::NonFiniteLength",
            "`validate` with a = NaN",
            "joint 0",
            expect(v(Task::Position, &[Joint::revolute(f64::NAN), r, r]), |e| {
                matches!(e, DhError::NonFiniteLength { .. })
            }),
        ),
        row(
            "DhError::NonFiniteAngle",
            "`validate` with theta = inf",
            "joint 1",
            expect(
                v(
                    Task::Position,
                    &[r, Joint::revolute(1.0).with_theta(f64::INFINITY), r],
                ),
                |e| matches!(e, DhError::NonFiniteAngle { .. }),
            ),
        ),
        row(
            "DhError::OrientationUncontrolled",
            "`validate` of a pose task with prismatic joints only",
            "at least one revolute joint",
            expect(v(Task::Pose, &[Joint::prismatic(1.0); 4]), |e| {
                matches!(e, DhError::OrientationUncontrolled)
            }),
        ),
        row(
            "DhError::BadLimits",
            "`DhArm::with_limits` with limits (2, 1)",
            "lo < hi",
            expect(
                DhArm::paper().with_limits([Some((2.0, 1.0)), None, None]),
                |e| matches!(e, DhError::BadLimits { .. }),
            ),
        ),
        row(
            "DhError::NoLimits",
            "a criterion of joint_limits on an arm without limits",
            "give limits",
            expect(check(Criterion::Measure(Measure::JointLimits)), |e| {
                matches!(e, DhError::NoLimits { .. })
            }),
        ),
        row(
            "DhError::CriterionJoint",
            "a criterion reading q[9] on 3 joints",
            "q[0] to q[2]",
            expect(check(Criterion::Joint(9)), |e| {
                matches!(e, DhError::CriterionJoint { .. })
            }),
        ),
        row(
            "DhError::CriterionParam",
            "a criterion reading parameter 4 of an arm with 1",
            "does not have",
            expect(check(Criterion::Param(4)), |e| {
                matches!(e, DhError::CriterionParam { .. })
            }),
        ),
        row(
            "DhError::CriterionConstant",
            "a criterion with the constant NaN",
            "not finite",
            expect(check(Criterion::Const(f64::NAN)), |e| {
                matches!(e, DhError::CriterionConstant { .. })
            }),
        ),
        row(
            "DhError::TaskDimension",
            "`DhArm::<3, 2, 1>::new` with a pose task",
            "coordinates",
            expect(DhArm::<3, 2, 1>::new(Task::Pose, [r; 3]), |e| {
                matches!(e, DhError::TaskDimension { .. })
            }),
        ),
    ]
}

fn codegen_and_plot_rows() -> Vec<Row> {
    use nullspace_codegen::{SpecError, expand_spec};
    let mut spec = arm(&joints(&[("revolute", 1.0, 0.0); 3])).spec;
    let ident: syn::Ident = syn::parse_quote!(Arm);
    let mut named = spec.clone();
    named.params = vec!["not an identifier".into()];
    spec.joints[0].a = nullspace_runtime::Value::Const(f64::NAN);
    let d = paper();
    let study = on_arm!(&d, |arm| {
        let track = TrackOptions {
            rtol: 1e-6,
            atol: 1e-8,
            max_step: 0.05,
            ..TrackOptions::default()
        };
        let study = Study::run(
            arm,
            &StudyOptions {
                map_grid: 16,
                track,
                ..StudyOptions::paper(7.5)
            },
        )
        .unwrap();
        let summary = study.summary(None);
        // the report embeds figures read from its directory: one that is not there
        let r = nullspace_plot::report::html(
            &summary,
            "",
            &scratch("report"),
            &["fig3_sfs".into()],
            &[],
            "",
        );
        expect(r, |e| matches!(e, nullspace_plot::PlotError::Read { .. }))
    });
    let io = nullspace_plot::write_task_paths(&[(0.0, 0.0)], &[], Path::new("/proc/no/such"), "x");
    vec![
        row(
            "SpecError::Invalid",
            "`expand_spec` of a spec with a = NaN (the description refuses it sooner)",
            "not finite",
            expect(expand_spec(&ident, &spec), |e| {
                matches!(e, SpecError::Invalid(_))
            }),
        ),
        row(
            "SpecError::NotAnIdentifier",
            "`expand_spec` of a spec with the parameter `not an identifier`",
            "name a parameter as a Rust field is named",
            expect(expand_spec(&ident, &named), |e| {
                matches!(e, SpecError::NotAnIdentifier(_))
            }),
        ),
        row(
            "PlotError::Read",
            "a report whose figure is not in its directory",
            "cannot read",
            study,
        ),
        row(
            "PlotError::Io",
            "the task-space figure written under /proc",
            "/proc/no/such",
            expect(io, |e| matches!(e, nullspace_plot::PlotError::Io { .. })),
        ),
    ]
}

/// Variants not reached in the table's test, and why (one is reached in a test of its
/// own): each is still listed, so that the table is the whole of every enum.
const UNREACHABLE: &[(&str, &str)] = &[
    (
        "Error::Codegen",
        "the description applies the code generator's rules before it runs (`SpecError` above is reached through `expand_spec`)",
    ),
    (
        "Error::Internal",
        "serialising the study's own types, which hold no map with non-string keys",
    ),
    (
        "PlotError::Draw",
        "plotters' bitmap backend fails only on a drawing area it was not given; every figure's data is finite by then",
    ),
    (
        "PlotError::NoFont",
        "reached in `the_font_is_refused` below, in a process of its own (NULLSPACE_FONT is read once per process): \"no font for the labels: not a TrueType font\"",
    ),
];

/// The variants of `enum` in `file`: the lines of its body indented by four spaces that
/// start with a capital.
fn variants(file: &str, name: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let start = text
        .find(&format!("pub enum {name} {{"))
        .unwrap_or_else(|| panic!("{name} in {file}"));
    let body = &text[start..];
    let end = body.find("\n}").unwrap();
    body[..end]
        .lines()
        .filter(|l| l.starts_with("    ") && !l.starts_with("     "))
        .filter_map(|l| {
            let word: String = l
                .trim()
                .chars()
                .take_while(|c| c.is_alphanumeric())
                .collect();
            word.starts_with(|c: char| c.is_ascii_uppercase())
                .then(|| format!("{name}::{word}"))
        })
        .collect()
}

#[test]
fn every_error_variant_is_reached_on_purpose() {
    let rows: Vec<Row> = [
        analysis_rows(),
        eval_rows(),
        dispatch_rows(),
        command_rows(),
        validation_rows(),
        codegen_and_plot_rows(),
    ]
    .into_iter()
    .flatten()
    .collect();
    let mut failures = Vec::new();
    println!("| variant | how reached | message |\n|---|---|---|");
    for r in &rows {
        match &r.message {
            Ok(m) if m.contains(r.hint) => println!(
                "| `{}` | {} | {} |",
                r.variant,
                r.how,
                m.replace('|', "\\|")
            ),
            Ok(m) => failures.push(format!(
                "{}: the message lacks `{}`: {m}",
                r.variant, r.hint
            )),
            Err(e) => failures.push(format!("{} ({}): {e}", r.variant, r.how)),
        }
    }
    for (v, why) in UNREACHABLE {
        println!("| `{v}` | not in this table: {why} | |");
    }
    let enums = [
        ("analysis/src/error.rs", "AnalysisError"),
        ("runtime/src/safe.rs", "EvalError"),
        ("interp/src/dispatch.rs", "DispatchError"),
        ("commands/src/error.rs", "Error"),
        ("core/src/validate.rs", "DhError"),
        ("macros/codegen/src/lib.rs", "SpecError"),
        ("plot/src/lib.rs", "PlotError"),
    ];
    for (file, name) in enums {
        let all = variants(file, name);
        assert!(all.len() >= 2, "{name}: {all:?}");
        for v in all {
            let covered =
                rows.iter().any(|r| r.variant == v) || UNREACHABLE.iter().any(|(u, _)| *u == v);
            if !covered {
                failures.push(format!("{v}: no row reaches it"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `PlotError::NoFont`, in a process of its own: the font is read once per process, so
/// this test runs the test binary again with only `font_child`, and NULLSPACE_FONT
/// naming a file that is not a font.
#[test]
fn the_font_is_refused() {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "errors::font_child",
            "--nocapture",
            "--include-ignored",
        ])
        .env("NULLSPACE_FONT", root().join("Cargo.toml"))
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("NoFont: no font for the labels: not a TrueType font"),
        "{text}"
    );
}

#[test]
#[ignore = "run by the_font_is_refused in a process of its own"]
fn font_child() {
    if std::env::var_os("NULLSPACE_FONT").is_none() {
        return; // (run alone, as `cargo test -- --ignored` does: nothing to refuse)
    }
    match nullspace_plot::write_task_paths(&[(0.0, 0.0), (1.0, 0.0)], &[], &scratch("font"), "x") {
        Err(e @ nullspace_plot::PlotError::NoFont { .. }) => println!("NoFont: {e}"),
        other => panic!("{other:?}"),
    }
}
