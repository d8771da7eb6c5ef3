//! `nullspace eval`: every quantity at one configuration, as a table or JSON: the
//! quickest way to check a design by hand.

use std::fmt::Write as _;

use nullspace_runtime::{NullBasis, Optimality, PlanarArm, SMatrix, SVector, linalg, minors};
use serde_json::{Value as Json, json};

use crate::analyze::{ArmWork, with_arm};
use crate::description::Description;
use crate::error::CliError;
use crate::interpreted::Interpreted;

/// H/‖J‖^m below which the quantities that divide by H are reported as undefined.
const KINEMATIC: f64 = 1e-12;

/// One named quantity: its rows.
struct Entry {
    name: &'static str,
    symbol: &'static str,
    rows: Option<Vec<Vec<f64>>>,
}

fn rows<const A: usize, const B: usize>(m: &SMatrix<f64, A, B>) -> Vec<Vec<f64>> {
    (0..A)
        .map(|i| (0..B).map(|j| m[(i, j)]).collect())
        .collect()
}

fn column<const A: usize>(v: &SVector<f64, A>) -> Vec<Vec<f64>> {
    vec![v.iter().copied().collect()]
}

/// Modified Gram–Schmidt on the columns.
fn orthonormal<const N: usize, const R: usize>(mut z: SMatrix<f64, N, R>) -> SMatrix<f64, N, R> {
    for k in 0..R {
        for l in 0..k {
            let zl = z.column(l).into_owned();
            let p = zl.dot(&z.column(k));
            z.column_mut(k).axpy(-p, &zl, 1.0);
        }
        let n = z.column(k).norm();
        z.column_mut(k).scale_mut(1.0 / n);
    }
    z
}

/// `eval`'s work on one arm type.
struct Eval<'a> {
    q: &'a [f64],
}

impl ArmWork for Eval<'_> {
    type Output = (Vec<Entry>, Option<String>);
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Result<Self::Output, CliError> {
        if self.q.len() != N {
            return Err(CliError::Usage(format!(
                "--q has {} values but the arm has {N} joints",
                self.q.len()
            )));
        }
        let q = SVector::<f64, N>::from_column_slice(self.q);
        let e = arm.evaluate(&q);
        let ratio = minors::kinematic_ratio(&e.jacobian);
        let singular = ratio.is_nan() || ratio <= KINEMATIC;
        // the criterion's derivatives are shown wherever they are finite (a joint-limit
        // criterion is defined at kinematic singularities too)
        let finite_rows = |v: Vec<Vec<f64>>| v.iter().flatten().all(|x| x.is_finite()).then_some(v);
        let mut out = vec![
            Entry {
                name: "f",
                symbol: "f(θ)",
                rows: Some(column(&e.position)),
            },
            Entry {
                name: "jacobian",
                symbol: "J",
                rows: Some(rows(&e.jacobian)),
            },
            Entry {
                name: "singular_values",
                symbol: "σ(J)",
                rows: Some(column(&linalg::singular_values(&e.jacobian))),
            },
            Entry {
                name: "det_jjt",
                symbol: "D = det J Jᵀ",
                rows: Some(vec![vec![e.det_jjt]]),
            },
            Entry {
                name: "manipulability",
                symbol: "w = √D (manipulability)",
                rows: Some(vec![vec![e.manipulability]]),
            },
            Entry {
                name: "criterion",
                symbol: "H (the criterion)",
                rows: finite_rows(vec![vec![e.criterion]]),
            },
            Entry {
                name: "gradient",
                symbol: "∇H",
                rows: finite_rows(column(&e.criterion_gradient)),
            },
            Entry {
                name: "hessian",
                symbol: "∇²H",
                rows: finite_rows(rows(&e.criterion_hessian)),
            },
        ];
        // an orthonormal Z (Gram–Schmidt on the adjugate basis), so that ZᵀBZ's
        // eigenvalues are the principal curvatures and a hand check needs no Gram matrix
        let o = Optimality::new(&e, NullBasis::Adjugate);
        let z = orthonormal(o.z);
        let g = z.transpose() * e.criterion_gradient;
        let zbz = z.transpose() * o.b * z;
        let finite = z
            .iter()
            .chain(g.iter())
            .chain(zbz.iter())
            .all(|v| v.is_finite());
        let opt = |v: Vec<Vec<f64>>| (!singular && finite).then_some(v);
        let curvatures = linalg::symmetric_eigenvalues(&zbz)
            .iter()
            .copied()
            .collect();
        let entry = |name, symbol, rows| Entry { name, symbol, rows };
        out.extend([
            entry("null_basis", "Z (orthonormal, n×r)", opt(rows(&z))),
            entry("lambda", "λ (Eq. 9)", opt(column(&o.lambda))),
            entry("g", "g = Zᵀ∇H (Eq. 7)", opt(column(&g))),
            entry("reduced_hessian", "ZᵀBZ (Eq. 10)", opt(rows(&zbz))),
            entry(
                "principal_curvatures",
                "principal curvatures: eig ZᵀBZ, ascending",
                opt(vec![curvatures]),
            ),
        ]);
        let why = singular.then(|| {
            format!("a kinematic singularity (H/‖J‖^m = {ratio:.3e}): ∇H, ∇²H, Z, λ, g and ZᵀBZ are undefined there")
        });
        Ok((out, why))
    }
}

/// The quantities of the described arm at `q`, as text or (with `json`) a JSON object
/// whose undefined entries are `null` and named under `"undefined"`.
///
/// # Errors
/// [`CliError::Usage`] when `q` does not have one value per joint or is not finite;
/// as [`with_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let text = nullspace_cli::eval::eval(&d, "paper.toml", &[0.0, 1.0, -0.5], false).unwrap();
/// assert!(text.contains("∇²H") && text.contains("ZᵀBZ"));
/// let json: serde_json::Value = serde_json::from_str(&nullspace_cli::eval::eval(&d, "paper.toml", &[0.0, 0.0, 0.0], true).unwrap()).unwrap();
/// assert_eq!(json["manipulability"], serde_json::json!([[0.0]])); // stretched out
/// assert!(json["gradient"].is_null() && json["undefined"].as_array().unwrap().len() == 7);
/// ```
pub fn eval(d: &Description, file: &str, q: &[f64], json: bool) -> Result<String, CliError> {
    if let Some(v) = q.iter().find(|v| !v.is_finite()) {
        return Err(CliError::Usage(format!("--q: {v} is not finite")));
    }
    let (entries, why) = with_arm(d, file, Eval { q })?;
    if json {
        let mut object = serde_json::Map::new();
        object.insert("theta".into(), json!(q));
        let mut undefined = Vec::new();
        for e in &entries {
            object.insert(
                e.name.into(),
                e.rows.as_ref().map_or(Json::Null, |r| json!(r)),
            );
            if e.rows.is_none() {
                undefined.push(e.name);
            }
        }
        object.insert("undefined".into(), json!(undefined));
        object.insert("reason".into(), json!(why));
        return Ok(serde_json::to_string_pretty(&Json::Object(object)).unwrap_or_default() + "\n");
    }
    let mut s = String::new();
    let angles: Vec<String> = q.iter().map(|v| format!("{v}")).collect();
    let _ = writeln!(s, "θ = ({})", angles.join(", "));
    for e in &entries {
        match &e.rows {
            None => {
                let _ = writeln!(s, "\n{}: undefined", e.symbol);
            }
            Some(r) => {
                let _ = writeln!(s, "\n{}:", e.symbol);
                for row in r {
                    let cells: Vec<String> = row.iter().map(|v| format!("{v:>13.6e}")).collect();
                    let _ = writeln!(s, "  {}", cells.join(" "));
                }
            }
        }
    }
    if let Some(why) = why {
        let _ = writeln!(s, "\nnote: {why}");
    }
    Ok(s)
}
