//! Accuracy of the generated arithmetic near kinematic singularities: the model is
//! evaluated in f64 (the same operations, in the same order, as the emitted code) and
//! in double-double (`twofloat`, ~1e-30 relative), along paths on which D = det(J Jᵀ)
//! falls from about 1 to 1e-12, and held to the error model of docs/accuracy.md:
//! relative error ≤ 100 u / (H/‖J‖^m), u = 2^-53. Prints one table per design.
//!
//! Tables: `cargo test -p nullspace-codegen --test suite errors_near -- --nocapture`

use nullspace_codegen::model::Model;
use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
use nullspace_codegen::sym::{Id, Real};
use twofloat::TwoFloat;

/// Double-double numbers for the interpreter.
#[derive(Clone, Copy)]
struct Dd(TwoFloat);

impl std::ops::Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        Dd(self.0 + o.0)
    }
}
impl std::ops::Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        Dd(self.0 * o.0)
    }
}
impl std::ops::Div for Dd {
    type Output = Dd;
    fn div(self, o: Dd) -> Dd {
        Dd(self.0 / o.0)
    }
}
impl std::ops::Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd(-self.0)
    }
}
impl Real for Dd {
    fn from_f64(c: f64) -> Self {
        Dd(TwoFloat::from(c))
    }
    fn powi(self, k: i32) -> Self {
        Dd(self.0.powi(k))
    }
    fn sin(self) -> Self {
        Dd(self.0.sin())
    }
    fn cos(self) -> Self {
        Dd(self.0.cos())
    }
    fn sqrt(self) -> Self {
        Dd(self.0.sqrt())
    }
}

fn spec(task: Task, lengths: &[f64]) -> ArmSpec {
    let joints = lengths
        .iter()
        .map(|&a| JointSpec {
            kind: JointKind::Revolute,
            a: Value::Const(a),
            theta: Value::Const(0.0),
        })
        .collect();
    ArmSpec {
        task,
        joints,
        params: vec![],
        criterion: Default::default(),
        limits: vec![],
    }
}

/// ‖a − b‖ / ‖b‖ with b in double-double.
fn rel(a: &[f64], b: &[TwoFloat]) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (TwoFloat::from(*x) - *y).hi().powi(2))
        .sum::<f64>()
        .sqrt();
    let n: f64 = b.iter().map(|y| y.hi().powi(2)).sum::<f64>().sqrt();
    d / n
}

/// Prints the table and checks the error model; returns the largest err·ratio/u seen.
fn table(name: &str, model: &Model, path: &dyn Fn(f64) -> Vec<f64>) -> f64 {
    let u = f64::EPSILON / 2.0;
    let mut worst: f64 = 0.0;
    println!("\n{name}");
    println!("| ε | D | H/‖J‖^m | D (Cauchy–Binet) | D (det J Jᵀ formed) | H | ∇H | ZᵀBZ |");
    println!("|---|---|---|---|---|---|---|---|");
    let m = model.m;
    for k in 0..=14 {
        let eps = 10f64.powf(-(k as f64) / 2.0);
        let q = path(eps);
        let f = model.graph.eval(&q, &[]);
        let qd: Vec<Dd> = q.iter().map(|&v| Dd(TwoFloat::from(v))).collect();
        let r: Vec<TwoFloat> = model
            .graph
            .eval_in(&qd, &[])
            .into_iter()
            .map(|d| d.0)
            .collect();
        let pick = |ids: &[Id]| {
            (
                ids.iter().map(|i| f[i.0 as usize]).collect::<Vec<_>>(),
                ids.iter().map(|i| r[i.0 as usize]).collect::<Vec<_>>(),
            )
        };
        let j: Vec<Id> = model.jacobian.iter().flatten().copied().collect();
        let (jf, _) = pick(&j);
        let n = model.n;
        // det(J Jᵀ) formed from the f64 J, as a naive implementation would
        let gram = |a: usize, b: usize| (0..n).map(|c| jf[a * n + c] * jf[b * n + c]).sum::<f64>();
        let naive = if m == 2 {
            gram(0, 0) * gram(1, 1) - gram(0, 1).powi(2)
        } else {
            let g = |a, b| gram(a, b);
            g(0, 0) * (g(1, 1) * g(2, 2) - g(1, 2) * g(2, 1))
                - g(0, 1) * (g(1, 0) * g(2, 2) - g(1, 2) * g(2, 0))
                + g(0, 2) * (g(1, 0) * g(2, 1) - g(1, 1) * g(2, 0))
        };
        let (d, dr) = pick(&[model.det_jjt]);
        let (h, hr) = pick(&[model.manipulability]);
        let (gr, grr) = pick(&model.gradient);
        let c: Vec<Id> = model.reduced_hessian.iter().flatten().copied().collect();
        let (cf, cr) = pick(&c);
        let jnorm = jf.iter().map(|v| v * v).sum::<f64>().sqrt();
        let ratio = h[0] / jnorm.powi(m as i32);
        for (what, e) in [
            ("D", rel(&d, &dr)),
            ("H", rel(&h, &hr)),
            ("∇H", rel(&gr, &grr)),
            ("ZᵀBZ", rel(&cf, &cr)),
        ] {
            worst = worst.max(e * ratio / u);
            assert!(
                e <= 100.0 * u / ratio,
                "{name}, ε = {eps:e}: {what} error {e:e} exceeds 100u/ratio with ratio {ratio:e}"
            );
        }
        println!(
            "| {eps:.0e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            dr[0].hi(),
            h[0] / jnorm.powi(m as i32),
            rel(&d, &dr),
            rel(&[naive], &dr),
            rel(&h, &hr),
            rel(&gr, &grr),
            rel(&cf, &cr),
        );
    }
    println!("largest error × ratio / u: {worst:.1}");
    worst
}

#[test]
fn errors_near_kinematic_singularities_follow_the_error_model() {
    let paper = Model::build(&spec(Task::Position, &[3.0, 2.5, 2.0]));
    table(
        "paper arm, stretched: θ = (0.3, ε, −0.7ε)",
        &paper,
        &|e| vec![0.3, e, -0.7 * e],
    );
    table(
        "paper arm, folded: θ = (0.3, π − ε, ε/2)",
        &paper,
        &|e| vec![0.3, std::f64::consts::PI - e, 0.5 * e],
    );
    let six = Model::build(&spec(Task::Position, &[1.0, 0.9, 0.8, 0.7, 0.6, 0.5]));
    table(
        "6R position arm, stretched: θ = (0.3, ε·w)",
        &six,
        &|e| vec![0.3, e, -0.5 * e, 0.8 * e, -0.3 * e, 0.6 * e],
    );
    let eight = Model::build(&spec(
        Task::Pose,
        &[1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65],
    ));
    table("8R pose arm, stretched: θ = (0.3, ε·w)", &eight, &|e| {
        vec![
            0.3,
            e,
            -0.5 * e,
            0.8 * e,
            -0.3 * e,
            0.6 * e,
            -0.9 * e,
            0.4 * e,
        ]
    });
}
