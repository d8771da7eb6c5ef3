//! `nullspace eval`: every quantity at one configuration, as a table or JSON: the
//! quickest way to check a design by hand. The names, symbols, equations and shapes
//! are the quantity table's ([`Quantity`]); the basis-independent quantities an
//! analysis reads (σ(J), λ, an orthonormal Z with its g and ZᵀBZ, the principal
//! curvatures) and, given θ̇, J̇ and J̇θ̇ follow.

use std::fmt::Write as _;

use nullspace_runtime::{
    Dim, NullBasis, Optimality, PlanarArm, Quantity, SMatrix, SVector, linalg, minors,
    quantity_values,
};
use serde_json::{Value as Json, json};

use crate::analyze::with_arm;
use crate::description::Description;
use crate::error::CliError;
use nullspace_interp::{ArmWork, Interpreted};

/// H/‖J‖^m below which the quantities that divide by H are reported as undefined.
const KINEMATIC: f64 = 1e-12;

/// One named quantity: `count` matrices of `rows` × `cols`, row-major, or undefined.
struct Entry {
    name: &'static str,
    symbol: String,
    shape: [usize; 3],
    values: Option<Vec<f64>>,
}

impl Entry {
    /// A scalar as a number, a vector as an array, a matrix as an array of rows, several
    /// matrices (the task Hessians) as an array of those.
    fn json(&self) -> Json {
        let Some(v) = &self.values else {
            return Json::Null;
        };
        let [count, rows, cols] = self.shape;
        let matrix = |m: &[f64]| -> Json {
            if rows == 1 || cols == 1 {
                json!(m)
            } else {
                json!(m.chunks(cols).collect::<Vec<_>>())
            }
        };
        match (count, rows * cols) {
            (1, 1) => json!(v[0]),
            (1, _) => matrix(v),
            _ => Json::Array(v.chunks(rows * cols).map(matrix).collect()),
        }
    }
}

fn shape_of(k: Quantity, n: usize, m: usize) -> [usize; 3] {
    let s = k.shape();
    [s.count, s.rows, s.cols].map(|d: Dim| d.of(n, m))
}

fn flat<const A: usize, const B: usize>(m: &SMatrix<f64, A, B>) -> Vec<f64> {
    (0..A)
        .flat_map(|i| (0..B).map(move |j| m[(i, j)]))
        .collect()
}

/// `eval`'s work on one arm type.
struct Eval<'a> {
    q: &'a [f64],
    qd: Option<&'a [f64]>,
}

impl ArmWork for Eval<'_> {
    type Output = Result<(Vec<Entry>, Option<String>), CliError>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        for (flag, v) in [("--q", Some(self.q)), ("--qd", self.qd)] {
            if let Some(v) = v
                && v.len() != N
            {
                return Err(CliError::Usage(format!(
                    "{flag} has {} values but the arm has {N} joints",
                    v.len()
                )));
            }
        }
        let q = SVector::<f64, N>::from_column_slice(self.q);
        let finite = |v: Vec<f64>| v.iter().all(|x| x.is_finite()).then_some(v);
        // The table, each quantity wherever it is finite (the criterion's derivatives are
        // defined at kinematic singularities for a joint-limit criterion, say).
        let mut out: Vec<Entry> = Quantity::ALL
            .iter()
            .map(|&k| Entry {
                name: k.name(),
                symbol: match k.equation() {
                    Some(eq) => format!("{} (Eq. {eq})", k.symbol()),
                    None => k.symbol().to_string(),
                },
                shape: shape_of(k, N, M),
                values: finite(quantity_values(arm, k, &q)),
            })
            .collect();

        let e = arm.evaluate(&q);
        let ratio = minors::kinematic_ratio(&e.jacobian);
        let singular = ratio.is_nan() || ratio <= KINEMATIC;
        // an orthonormal Z, so that ZᵀBZ's eigenvalues are the principal curvatures and a
        // hand check needs no Gram matrix
        let o = Optimality::new(&e, NullBasis::Pivoted);
        let z = linalg::orthonormal_columns(&o.z).filter(|_| !singular);
        let defined = |v: Vec<f64>| finite(v).filter(|_| !singular);
        let entry = |name, symbol: &str, shape, values| Entry {
            name,
            symbol: symbol.to_string(),
            shape,
            values,
        };
        out.push(entry(
            "singular_values",
            "σ(J), descending",
            [1, M, 1],
            Some(
                linalg::singular_values(&e.jacobian)
                    .iter()
                    .copied()
                    .collect(),
            ),
        ));
        out.push(entry(
            "lambda",
            "λ (Eq. 9)",
            [1, M, 1],
            defined(o.lambda.iter().copied().collect()),
        ));
        let (zo, g, zbz, curvatures) = match z {
            Some(z) => {
                let zbz = z.transpose() * o.b * z;
                (
                    defined(flat(&z)),
                    defined(
                        (z.transpose() * e.criterion_gradient)
                            .iter()
                            .copied()
                            .collect(),
                    ),
                    defined(flat(&zbz)),
                    defined(
                        linalg::symmetric_eigenvalues(&zbz)
                            .iter()
                            .copied()
                            .collect(),
                    ),
                )
            }
            None => (None, None, None, None),
        };
        out.extend([
            entry(
                "orthonormal_null_basis",
                "Z, orthonormal (n×r)",
                [1, N, R],
                zo,
            ),
            entry("g", "g = Zᵀ∇H, Z orthonormal (Eq. 7)", [1, R, 1], g),
            entry(
                "reduced_hessian",
                "ZᵀBZ, Z orthonormal (Eq. 10)",
                [1, R, R],
                zbz,
            ),
            entry(
                "principal_curvatures",
                "principal curvatures: eig ZᵀBZ, ascending",
                [1, R, 1],
                curvatures,
            ),
        ]);
        if let Some(qd) = self.qd {
            let qd = SVector::<f64, N>::from_column_slice(qd);
            out.push(entry(
                "jacobian_dot",
                "J̇ = Σ θ̇_k ∂J/∂θ_k",
                [1, M, N],
                finite(flat(&arm.jacobian_dot(&q, &qd))),
            ));
            out.push(entry(
                "bias_acceleration",
                "J̇θ̇ (the task acceleration at θ̈ = 0)",
                [1, M, 1],
                finite(arm.bias_acceleration(&q, &qd).iter().copied().collect()),
            ));
        }
        let why = singular.then(|| {
            format!("a kinematic singularity (H/‖J‖^m = {ratio:.3e}): λ, the orthonormal Z, g and ZᵀBZ are undefined there")
        });
        Ok((out, why))
    }
}

/// A number as people read it: plain decimals from 10⁻³ to 10⁵, about seven significant
/// digits without trailing zeros; scientific notation outside.
fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        // (a ≥ 1e-3, so the logarithm is above −4 and the decimals at most 9)
        let decimals = (6 - a.log10().floor() as i32).clamp(0, 9) as usize;
        let s = format!("{v:.decimals$}");
        // 0.1, not 0.1000000
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.6e}")
    }
}

/// The quantities of the described arm at `q` (and with `qd`, J̇ and J̇θ̇), as text or
/// (with `json`) a JSON object whose undefined entries are `null` and named under
/// `"undefined"`.
///
/// # Errors
/// [`CliError::Usage`] when `q` or `qd` does not have one value per joint or is not
/// finite; as [`with_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_cli::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let text = nullspace_cli::eval::eval(&d, "paper.toml", &[0.0, 1.0, -0.5], None, false).unwrap();
/// assert!(text.contains("∇²H (Eq. 10)") && text.contains("ZᵀBZ"));
/// let json: serde_json::Value = serde_json::from_str(&nullspace_cli::eval::eval(&d, "paper.toml", &[0.0, 0.0, 0.0], None, true).unwrap()).unwrap();
/// assert_eq!(json["manipulability"], serde_json::json!(0.0)); // stretched out
/// assert_eq!(json["jacobian"][0], serde_json::json!([0.0, 0.0, 0.0])); // rows
/// assert!(json["criterion_gradient"].is_null() && json["reason"].is_string());
/// ```
pub fn eval(
    d: &Description,
    file: &str,
    q: &[f64],
    qd: Option<&[f64]>,
    json: bool,
) -> Result<String, CliError> {
    for (flag, v) in [("--q", Some(q)), ("--qd", qd)] {
        if let Some(x) = v.and_then(|v| v.iter().find(|x| !x.is_finite())) {
            return Err(CliError::Usage(format!("{flag}: {x} is not finite")));
        }
    }
    let (entries, why) = with_arm(d, file, Eval { q, qd })?;
    if json {
        let mut object = serde_json::Map::new();
        object.insert("theta".into(), json!(q));
        if let Some(qd) = qd {
            object.insert("theta_dot".into(), json!(qd));
        }
        for e in &entries {
            object.insert(e.name.into(), e.json());
        }
        let undefined: Vec<&str> = entries
            .iter()
            .filter(|e| e.values.is_none())
            .map(|e| e.name)
            .collect();
        object.insert("undefined".into(), json!(undefined));
        object.insert("reason".into(), json!(why));
        return Ok(serde_json::to_string_pretty(&Json::Object(object)).unwrap_or_default() + "\n");
    }
    let mut s = String::new();
    let list = |v: &[f64]| v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ");
    let _ = writeln!(s, "θ = ({})", list(q));
    if let Some(qd) = qd {
        let _ = writeln!(s, "θ̇ = ({})", list(qd));
    }
    for e in &entries {
        let Some(v) = &e.values else {
            let _ = writeln!(s, "\n{}: undefined", e.symbol);
            continue;
        };
        let _ = writeln!(s, "\n{}:", e.symbol);
        let [_, rows, cols] = e.shape;
        // a vector prints as one row
        let width = if rows == 1 || cols == 1 {
            v.len()
        } else {
            cols
        };
        for (i, matrix) in v.chunks(rows * cols).enumerate() {
            if v.len() > rows * cols {
                let _ = writeln!(s, "  [{}]", i + 1);
            }
            for row in matrix.chunks(width) {
                let cells: Vec<String> =
                    row.iter().map(|x| format!("{:>14}", number(*x))).collect();
                let _ = writeln!(s, "{}", cells.join(""));
            }
        }
    }
    if let Some(why) = why {
        let _ = writeln!(s, "\nnote: {why}");
    }
    Ok(s)
}
