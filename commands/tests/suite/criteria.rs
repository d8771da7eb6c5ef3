//! Every criterion on 25 random designs: the expressions the derive would emit (run by
//! the interpreter over the same graph) against the num-dual reference interpreting
//! the criterion, at 200 regular configurations per design and criterion (1,000 with
//! NULLSPACE_LONG_TESTS=1: the longer run took 94 s of the test suite's 133).

use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
use nullspace_interp::Interpreted;
use nullspace_runtime::{
    Criterion, DhArm, Function, Measure, PlanarArm, Quantity, SVector, ToDhArm,
    compare_with_reference, minors,
};
use nullspace_testkit::uniform;
use proptest::test_runner::TestRunner;

const DESIGNS: usize = 25;
fn configs() -> usize {
    if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() {
        1000
    } else {
        200
    }
}

/// The built-in measures and three expressions over them, joints and constants.
fn criteria() -> Vec<Criterion> {
    let m = Criterion::Measure;
    let mut all: Vec<Criterion> = Measure::ALL.into_iter().map(m).collect();
    all.push(
        m(Measure::Manipulability)
            - Criterion::Const(0.1) * (Criterion::Joint(1).powi(2) + Criterion::Joint(2).powi(2)),
    );
    all.push(
        m(Measure::InverseCondition).call(Function::Ln)
            + Criterion::Const(0.5) * Criterion::Joint(2).call(Function::Cos),
    );
    all.push(
        (m(Measure::MinSingularValue) * m(Measure::Manipulability)).call(Function::Sqrt)
            / (Criterion::Const(1.0) + (-m(Measure::JointLimits)).call(Function::Exp))
            - Criterion::Const(0.05) * m(Measure::JointLimitBarrier),
    );
    all
}

/// A random arm of n joints: lengths, offsets, a prismatic joint now and then, and
/// limits on about half the joints (at least one).
fn design(runner: &mut TestRunner, n: usize, task: Task) -> ArmSpec {
    let joints: Vec<JointSpec> = (0..n)
        .map(|k| {
            let prismatic = k > 0 && uniform(runner, 0.0, 1.0) < 0.2;
            JointSpec {
                kind: if prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                a: Value::Const(uniform(runner, 0.3, 1.5)),
                theta: Value::Const(uniform(runner, -0.8, 0.8)),
            }
        })
        .collect();
    let mut limits: Vec<Option<(f64, f64)>> = (0..n)
        .map(|k| {
            let lo = if joints[k].kind == JointKind::Prismatic {
                uniform(runner, -0.2, 0.0)
            } else {
                uniform(runner, -3.0, -0.5)
            };
            let hi = if joints[k].kind == JointKind::Prismatic {
                uniform(runner, 0.3, 1.0)
            } else {
                uniform(runner, 0.5, 3.0)
            };
            (uniform(runner, 0.0, 1.0) < 0.5).then_some((lo, hi))
        })
        .collect();
    if limits.iter().all(Option::is_none) {
        limits[n - 1] = Some((-2.0, 2.0));
    }
    ArmSpec {
        task,
        joints,
        params: vec![],
        criterion: Criterion::default(),
        limits,
    }
}

/// A configuration away from kinematic singularities, Eq. 11's poles, equal singular
/// values and the last 2 % of every limited joint's range.
fn regular<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    runner: &mut TestRunner,
) -> SVector<f64, N> {
    loop {
        let q = SVector::<f64, N>::from_fn(|k, _| match (arm.limits()[k], arm.joints()[k].kind) {
            (Some((lo, hi)), _) => lo + (hi - lo) * uniform(runner, 0.02, 0.98),
            (None, nullspace_runtime::JointKind::Revolute) => uniform(runner, -3.1, 3.1),
            (None, nullspace_runtime::JointKind::Prismatic) => uniform(runner, -0.2, 1.0),
        });
        let j = arm.jacobian(&q);
        let jm = minors::minor_ratio(&j);
        if minors::kinematic_ratio(&j) >= 1e-2
            && jm >= 1e-2
            && minors::position_inverse_condition(&j) <= 0.99
            && arm.null_basis(&q).norm() <= 50.0
        {
            return q;
        }
    }
}

/// The worst relative differences (value and gradient; second order) of one design
/// over every criterion.
fn check<const N: usize, const M: usize, const R: usize>(
    runner: &mut TestRunner,
    task: Task,
) -> (f64, f64) {
    let mut spec = design(runner, N, task);
    let mut worst = (0.0f64, 0.0f64);
    for c in criteria() {
        spec.criterion = c;
        let arm = Interpreted::<N, M, R>::new(&spec, vec![]).unwrap();
        let reference = arm.to_dh_arm().unwrap();
        assert_eq!(reference.criterion_expr(), &spec.criterion);
        for _ in 0..configs() {
            let q = regular(&reference, runner);
            let d = compare_with_reference(&arm, &q).unwrap();
            let first = [
                Quantity::Criterion,
                Quantity::CriterionGradient,
                Quantity::OptimalityConstraint,
            ]
            .map(|k| d.get(k));
            let second = [
                Quantity::CriterionHessian,
                Quantity::ConstraintJacobian,
                Quantity::AdjugateReducedHessian,
            ]
            .map(|k| d.get(k));
            // (a NaN fails these, so the maxima below are of numbers)
            assert!(
                first.iter().all(|&v| v <= 1e-10) && second.iter().all(|&v| v <= 1e-9),
                "{}: {first:?} {second:?} at {q:?}",
                spec.criterion
            );
            let (first, second) = (
                first.into_iter().fold(0.0, f64::max),
                second.into_iter().fold(0.0, f64::max),
            );
            worst = (worst.0.max(first), worst.1.max(second));
            if second > 1e-10 {
                println!(
                    "n = {N}, m = {M}, {}: {first:.1e} {second:.1e}",
                    spec.criterion
                );
            }
        }
    }
    worst
}

#[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
#[test]
fn every_criterion_agrees_on_25_random_designs() {
    let mut runner = TestRunner::deterministic();
    let mut worst = (0.0f64, 0.0f64);
    for d in 0..DESIGNS {
        let w = match d % 6 {
            0 => check::<3, 2, 1>(&mut runner, Task::Position),
            1 => check::<4, 2, 2>(&mut runner, Task::Position),
            2 => check::<4, 3, 1>(&mut runner, Task::Pose),
            3 => check::<5, 2, 3>(&mut runner, Task::Position),
            4 => check::<5, 3, 2>(&mut runner, Task::Pose),
            _ => check::<6, 3, 3>(&mut runner, Task::Pose),
        };
        worst = (worst.0.max(w.0), worst.1.max(w.1));
    }
    println!(
        "{DESIGNS} designs × {} criteria × {} configurations: worst relative difference {:.1e} (H, ∇H, g), {:.1e} (∇²H, y, ZᵀBZ)",
        criteria().len(),
        configs(),
        worst.0,
        worst.1
    );
}

/// The TOML key reads the criterion as the derive does: parameters named only by the
/// criterion are parameters, limits come from the joints, errors carry line and column.
#[test]
fn toml_criteria_are_read_like_the_attribute() {
    let joints = "[[joint]]\nkind = \"revolute\"\na = 1.0\nlimits = [-2.0, 2.0]\n".repeat(3);
    let text = format!(
        "criterion = \"manipulability - w * joint_limits\"\n{joints}[parameters]\nw = 0.1\n"
    );
    let d = nullspace_interp::description::parse("arm.toml", &text).unwrap();
    assert_eq!(
        d.spec.criterion.to_string(),
        "manipulability - p0 * joint_limits"
    );
    assert_eq!(
        (d.spec.params.clone(), d.values.clone()),
        (vec!["w".to_string()], vec![Some(0.1)])
    );
    assert_eq!(d.spec.limit(2), Some((-2.0, 2.0)));
    let arm = Interpreted::<3, 2, 1>::new(&d.spec, vec![0.1]).unwrap();
    let q = SVector::from([0.2, 1.0, -0.5]);
    // limits (−2, 2) on all three joints: widths 4, midpoints 0
    let limits = -((0.2f64 / 4.0).powi(2) + (1.0f64 / 4.0).powi(2) + (0.5f64 / 4.0).powi(2));
    let expected = arm.manipulability(&q) - 0.1 * limits;
    assert!((arm.criterion(&q) - expected).abs() < 1e-14);

    for (criterion, message) in [
        ("q[3]", "q[3] is out of range"),
        ("manipulability.abs()", "method `abs` is not supported"),
        ("v * manipulability", "unknown name `v`"),
        ("q[0] +", "is not an expression"),
    ] {
        let text = format!("criterion = \"{criterion}\"\n{joints}");
        let e = nullspace_interp::description::parse("arm.toml", &text).unwrap_err();
        assert_eq!((e.line, e.column), (1, 13), "{e}");
        assert!(e.message.contains(message), "{e}");
    }
    let text = format!(
        "criterion = \"joint_limits\"\n{}",
        "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)
    );
    let e = nullspace_interp::description::parse("arm.toml", &text).unwrap_err();
    assert!(e.message.contains("needs limits"), "{e}");
    let text = joints.replacen("limits = [-2.0, 2.0]", "limits = [2.0, -2.0]", 1);
    let e = nullspace_interp::description::parse("arm.toml", &text).unwrap_err();
    assert!(e.message.contains("lower then upper") && e.line == 4, "{e}");
}

/// Grammar-based fuzzing of the criterion language: random expressions through the TOML
/// reader, the model builder (the interpreted arm is the derive's graph) and the num-dual
/// reference. Valid ones never panic and agree with the reference through the safe layer
/// (both defined and within 1e-9, or both undefined); invalid ones are refused with a
/// located, typed error. A few hundred cases always, 10⁴ with NULLSPACE_LONG_TESTS=1.
mod fuzz {
    use nullspace_commands::analyze::values;
    use nullspace_interp::Interpreted;
    use nullspace_interp::description::parse;
    use nullspace_runtime::{DhArm, SVector, SafeArm, ToDhArm, Tolerances};
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

    /// A runner with a fixed seed (CI runs the cases that ran here) for `short` cases, or
    /// 10⁴ with NULLSPACE_LONG_TESTS.
    fn runner(short: u32) -> TestRunner {
        let config = Config {
            cases: cases(short),
            ..Config::default()
        };
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
    }

    fn cases(short: u32) -> u32 {
        if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() {
            10_000
        } else {
            short
        }
    }

    /// Numbers, joints, measures and the parameter `w`; `extreme` adds the numbers and
    /// exponents that overflow (1e300, exp(700), powi(±50)).
    fn leaf(extreme: bool) -> impl Strategy<Value = String> {
        let names = [
            "manipulability",
            "inverse_condition",
            "min_singular_value",
            "joint_limits",
            "joint_limit_barrier",
            "w",
            "self.w",
        ];
        let mut numbers = vec!["0.0", "1.0", "0.5", "2.5", "3"];
        if extreme {
            numbers.extend(["1e-3", "1e3", "700.0", "1e300"]);
        }
        prop_oneof![
            (0usize..3).prop_map(|i| format!("q[{i}]")),
            prop::sample::select(names.to_vec()).prop_map(String::from),
            prop::sample::select(numbers).prop_map(String::from),
        ]
    }

    /// Valid expressions. With `extreme`, any operator over any operand (overflow and
    /// catastrophic conditioning included: sin(w⁵⁰) or sin(1e9 + q) are right to 1e-4 at
    /// best, so only definedness is compared). Without, the operands of functions and
    /// powers are well-conditioned: a leaf under up to three of sqrt, sin, cos, ln, then
    /// at most one exp or powi — nested functions, but no huge argument under a sine.
    fn valid(extreme: bool) -> BoxedStrategy<String> {
        let functions = vec!["sqrt", "sin", "cos", "exp", "ln"];
        let exponents = vec![-50, -3, -1, 0, 1, 2, 3, 50];
        let binary = |inner: BoxedStrategy<String>| {
            (
                inner.clone(),
                prop::sample::select(vec!["+", "-", "*", "/"]),
                inner,
            )
                .prop_map(|(a, o, b)| format!("({a}) {o} ({b})"))
        };
        if extreme {
            return leaf(true)
                .prop_recursive(5, 32, 2, move |inner| {
                    let inner = inner.boxed();
                    prop_oneof![
                        inner.clone().prop_map(|a| format!("-{a}")),
                        inner.clone().prop_map(|a| format!("({a})")),
                        binary(inner.clone()),
                        (inner.clone(), prop::sample::select(exponents.clone()))
                            .prop_map(|(a, k)| format!("({a}).powi({k})")),
                        (inner, prop::sample::select(functions.clone()))
                            .prop_map(|(a, f)| format!("({a}).{f}()")),
                    ]
                })
                .boxed();
        }
        let tame = prop::collection::vec(
            prop::sample::select(vec!["sqrt", "sin", "cos", "ln"]),
            0..=3,
        );
        let last = prop::sample::select(vec![
            "",
            ".exp()",
            ".powi(-3)",
            ".powi(-1)",
            ".powi(2)",
            ".powi(3)",
        ]);
        let operand = (leaf(false), tame, last)
            .prop_map(|(l, fs, last)| {
                let inner = fs.iter().fold(l, |acc, f| format!("({acc}).{f}()"));
                format!("({inner}){last}")
            })
            .boxed();
        operand
            .prop_recursive(5, 32, 2, move |inner| {
                let inner = inner.boxed();
                prop_oneof![
                    inner.clone().prop_map(|a| format!("-{a}")),
                    inner.clone().prop_map(|a| format!("({a})")),
                    binary(inner),
                ]
            })
            .boxed()
    }

    /// A valid expression with one construct the grammar refuses.
    fn invalid() -> impl Strategy<Value = String> {
        let wrap: Vec<fn(&str) -> String> = vec![
            |a| format!("({a}) % 2.0"),
            |a| format!("({a}) ^ 2"),
            |a| format!("if true {{ {a} }} else {{ 0.0 }}"),
            |a| format!("foo({a})"),
            |a| format!("({a}).tan()"),
            |a| format!("({a}) + q[3]"),
            |a| format!("({a}) * q[1.5]"),
            |a| format!("({a}) + \"s\""),
            |a| format!("({a}).powi(2.5)"),
            |a| format!("({a}).powi(q[0])"),
            |a| format!("({a}) + unknown_name"),
            |a| format!("({a}) && true"),
            |a| format!("({a}) + self.nope"),
            |a| format!("|x| {a}"),
            |a| format!("[{a}]"),
            |a| format!("({a}) +"),
            |a| format!("({a}).sqrt(1.0)"),
            |a| format!("({a}) as f32"),
            |_| String::new(),
        ];
        (valid(true), prop::sample::select(wrap)).prop_map(|(a, f)| f(&a))
    }

    fn toml(criterion: &str) -> String {
        let joint = "[[joint]]\nkind = \"revolute\"\na = 1.0\nlimits = [-2.5, 2.5]\n";
        let criterion = criterion.replace('\\', "\\\\").replace('"', "\\\"");
        // [parameters] only where the criterion reads `w` (an unused parameter is refused)
        let reads_w = criterion
            .split(|ch: char| !(ch.is_alphanumeric() || ch == '_'))
            .any(|word| word == "w");
        let parameters = if reads_w {
            "[parameters]\nw = 0.7\n"
        } else {
            ""
        };
        format!(
            "criterion = \"{criterion}\"\n{}{parameters}",
            joint.repeat(3)
        )
    }

    /// The interpreted arm of a criterion (the derive's graph) and its num-dual reference.
    fn arms(c: &str) -> Result<(Interpreted<3, 2, 1>, DhArm<3, 2, 1>), TestCaseError> {
        let fail = |e: &dyn std::fmt::Display| TestCaseError::fail(format!("{c}: {e}"));
        let d = parse("arm.toml", &toml(c)).map_err(|e| fail(&e))?;
        let values = values(&d, "arm.toml").map_err(|e| fail(&e))?;
        let arm = Interpreted::<3, 2, 1>::new(&d.spec, values)
            .ok_or_else(|| fail(&"not a 3-joint position arm"))?;
        let reference = arm.to_dh_arm().map_err(|e| fail(&e))?;
        Ok((arm, reference))
    }

    /// Whether rounding alone decides the value at q: a move of 1e-13 in one joint changes
    /// H, ∇H or ∇²H by more than 1e-9 of their size (a pole that cancellation leaves at
    /// 1e-16 from q, say). Two correct evaluations differ there by more than any tolerance,
    /// so such points are counted, not compared.
    fn ill_conditioned(reference: &DhArm<3, 2, 1>, q: &SVector<f64, 3>) -> bool {
        use nullspace_runtime::PlanarArm;
        let at = |q: &SVector<f64, 3>| {
            let mut v = vec![reference.criterion(q)];
            v.extend(reference.criterion_gradient(q).iter());
            v.extend(reference.criterion_hessian(q).iter());
            v
        };
        let base = at(q);
        let scale = base.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        (0..3).any(|i| {
            let mut moved = *q;
            moved[i] += 1e-13 * (1.0 + q[i].abs());
            let other = at(&moved);
            base.iter().zip(&other).any(|(a, b)| {
                // NaN on one side only is a change too
                let close = (a - b).abs() <= 1e-9 * scale;
                (a.is_finite() || b.is_finite()) && !close
            })
        })
    }

    const CONFIGURATIONS: [[f64; 3]; 3] = [[0.3, 1.2, -0.7], [-1.1, 0.4, 2.0], [0.0, -2.2, 0.9]];

    fn agree(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn valid_criteria_agree_with_the_reference_or_are_undefined_on_both_sides() {
        let mut runner = runner(300);
        let counts = std::cell::Cell::new((0usize, 0usize, 0usize));
        runner
            .run(&valid(false), |c| {
                let (arm, reference) = arms(&c)?;
                let tol = Tolerances::default();
                for q in CONFIGURATIONS {
                    let q = SVector::from(q);
                    if ill_conditioned(&reference, &q) {
                        let (d, u, s) = counts.get();
                        counts.set((d, u, s + 1));
                        continue;
                    }
                    let (a, b) = (
                        arm.try_criterion_hessian(&q, &tol),
                        reference.try_criterion_hessian(&q, &tol),
                    );
                    let (ga, gb) = (
                        arm.try_criterion_gradient(&q, &tol),
                        reference.try_criterion_gradient(&q, &tol),
                    );
                    let (ha, hb) = (
                        arm.try_criterion(&q, &tol),
                        reference.try_criterion(&q, &tol),
                    );
                    match (ha, hb) {
                        (Ok(x), Ok(y)) => {
                            prop_assert!(
                                x.is_finite() && y.is_finite(),
                                "{c}: a success is finite"
                            );
                            prop_assert!(agree(x, y), "{c} at {q}: {x} vs {y}");
                            let (d, u, s) = counts.get();
                            counts.set((d + 1, u, s));
                        }
                        (Err(_), Err(_)) => {
                            let (d, u, s) = counts.get();
                            counts.set((d, u + 1, s));
                        }
                        // at the edge of a domain (ln or sqrt of a value that rounds to 0
                        // one way and the other way) one side may still decide: counted
                        _ => {
                            let (d, u, s) = counts.get();
                            counts.set((d, u, s + 1));
                        }
                    }
                    if let (Ok(x), Ok(y)) = (ga, gb) {
                        prop_assert!(x.iter().all(|v| v.is_finite()), "{c}");
                        // relative to the vector: the reference's θ1 derivative of a θ1-invariant
                        // term is rounding noise of its other entries, the generated one 0
                        let scale = x.amax().max(y.amax()).max(1.0);
                        prop_assert!((x - y).amax() <= 1e-9 * scale, "{c} ∇H at {q}: {x} vs {y}");
                    }
                    if let (Ok(x), Ok(y)) = (a, b) {
                        prop_assert!(x.iter().all(|v| v.is_finite()), "{c}");
                        // second derivatives of deep expressions lose a few more digits
                        let scale = x.amax().max(y.amax()).max(1.0);
                        prop_assert!((x - y).amax() <= 1e-8 * scale, "{c} ∇²H at {q}: {x} vs {y}");
                    }
                }
                Ok(())
            })
            .unwrap();
        let (defined, undefined, split) = counts.get();
        println!(
            "values: {defined} defined on both sides, {undefined} undefined on both, {split} split or ill-conditioned"
        );
        assert!(
            split * 20 <= defined + undefined + split,
            "{split} split decisions"
        );
        assert!(defined > 0 && undefined > 0, "the cases cover both");
    }

    /// Overflowing numbers and exponents (where rounding alone moves sin(w⁵⁰) by 1e-4, so
    /// values are not compared): no panic, and every success on either side is finite.
    #[test]
    fn extreme_criteria_never_succeed_with_a_non_finite_value() {
        let mut runner = runner(200);
        runner
            .run(&valid(true), |c| {
                let (arm, reference) = arms(&c)?;
                let tol = Tolerances::default();
                for q in CONFIGURATIONS {
                    let q = SVector::from(q);
                    for h in [
                        arm.try_criterion(&q, &tol),
                        reference.try_criterion(&q, &tol),
                    ]
                    .into_iter()
                    .flatten()
                    {
                        prop_assert!(h.is_finite(), "{c}");
                    }
                    for g in [
                        arm.try_criterion_gradient(&q, &tol),
                        reference.try_criterion_gradient(&q, &tol),
                    ]
                    .into_iter()
                    .flatten()
                    {
                        prop_assert!(g.iter().all(|v| v.is_finite()), "{c}");
                    }
                    for b in [
                        arm.try_criterion_hessian(&q, &tol),
                        reference.try_criterion_hessian(&q, &tol),
                    ]
                    .into_iter()
                    .flatten()
                    {
                        prop_assert!(b.iter().all(|v| v.is_finite()), "{c}");
                    }
                }
                Ok(())
            })
            .unwrap();
    }

    #[test]
    fn invalid_criteria_are_located_errors() {
        let mut runner = runner(200);
        runner
            .run(&invalid(), |c| {
                match parse("arm.toml", &toml(&c)) {
                    Ok(_) => return Err(TestCaseError::fail(format!("accepted: {c}"))),
                    Err(e) => {
                        let message = e.to_string();
                        prop_assert!(message.contains("arm.toml:1:"), "not located: {message}");
                    }
                }
                Ok(())
            })
            .unwrap();
    }
}
