//! The quantities of one configuration: the table's (names, shapes, values), then the
//! basis-independent ones an analysis reads, and J̇, J̇θ̇ with θ̇.

use nullspace_runtime::{
    Dim, Evaluation, NullBasis, Optimality, PlanarArm, Quantity, SMatrix, SVector, SafeArm,
    Tolerances, linalg, minors, quantity_values,
};
use serde_json::{Value as Json, json};

use nullspace_interp::Interpreted;

/// H/‖J‖^m below which the quantities that divide by H are reported as undefined.
pub(super) const KINEMATIC: f64 = 1e-12;

/// One named quantity at one configuration: `count` matrices of `rows` × `cols`,
/// row-major, or undefined there.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The name (the quantity table's, then `singular_values`, `lambda`, ...).
    pub name: &'static str,
    /// Its symbol.
    pub symbol: &'static str,
    /// The paper's equation that defines it, if one does and the symbol does not say.
    pub equation: Option<u8>,
    /// `[count, rows, cols]`.
    pub shape: [usize; 3],
    /// Its array shape: `[]` a scalar, `[len]` a vector, `[rows, cols]` a matrix,
    /// `[m, n, n]` the task Hessians.
    pub dims: Vec<usize>,
    /// Its entries, row-major; `None` where it is undefined (not finite).
    pub values: Option<Vec<f64>>,
}

impl Entry {
    /// How the text report labels it: the symbol with the paper's equation.
    ///
    /// # Example
    /// ```
    /// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
    /// use nullspace_commands::eval::{Request, at};
    /// let want = Some(&["manipulability_hessian"][..]);
    /// let rows = at(&d, "paper.toml", &Request { q: &[0.0, 1.0, -0.5], qd: None, quantities: want }).unwrap();
    /// assert_eq!(rows[0].entries[0].label(), "∇²w (Eq. 10)"); // w: the manipulability
    /// ```
    pub fn label(&self) -> String {
        match self.equation {
            Some(eq) => format!("{} (Eq. {eq})", self.symbol),
            None => self.symbol.to_string(),
        }
    }

    /// A scalar as a number, a vector as an array, a matrix as an array of rows, several
    /// matrices (the task Hessians) as an array of those.
    pub(super) fn json(&self) -> Json {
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

/// The quantities at one configuration, and why some are undefined there.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantities {
    /// Every quantity asked for, in the order of [`names`].
    pub entries: Vec<Entry>,
    /// Why the quantities that divide by H are undefined (a kinematic singularity).
    pub reason: Option<String>,
}

/// The table quantity's array shape: a `Dim::One` count or column is dropped.
/// The dimensions of the quantity `name` for an arm of `n` joints and `m` task
/// coordinates: the table's shape ([`dims_of`]), or those of the analysis's quantities and
/// of J̇, J̇θ̇; what a row and the size of a table are both read from.
pub(super) fn dims(name: &str, n: usize, m: usize) -> Vec<usize> {
    let r = n - m;
    match name {
        "singular_values" | "lambda" | "bias_acceleration" => vec![m],
        "orthonormal_null_basis" => vec![n, r],
        "g" | "principal_curvatures" => vec![r],
        "reduced_hessian" => vec![r, r],
        "jacobian_dot" => vec![m, n],
        _ => Quantity::ALL
            .iter()
            .find(|k| k.name() == name)
            .map_or_else(Vec::new, |&k| dims_of(k, n, m)),
    }
}

pub(super) fn dims_of(k: Quantity, n: usize, m: usize) -> Vec<usize> {
    let s = k.shape();
    let mut d = Vec::new();
    if s.count != Dim::One {
        d.push(s.count.of(n, m));
    }
    if s.rows != Dim::One || s.cols != Dim::One {
        d.push(s.rows.of(n, m));
    }
    if s.cols != Dim::One {
        d.push(s.cols.of(n, m));
    }
    d
}

pub(super) fn flat<const A: usize, const B: usize>(m: &SMatrix<f64, A, B>) -> Vec<f64> {
    (0..A)
        .flat_map(|i| (0..B).map(move |j| m[(i, j)]))
        .collect()
}

/// The names [`at`](super::at) reports, in order: the quantity table's, then the
/// basis-independent quantities an analysis reads, then (given θ̇) J̇ and J̇θ̇.
///
/// # Example
/// ```
/// let names = nullspace_commands::eval::names(false);
/// assert_eq!(names[0], "position");
/// assert!(names.contains(&"principal_curvatures") && !names.contains(&"jacobian_dot"));
/// ```
pub fn names(with_velocity: bool) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = Quantity::ALL.iter().map(|k| k.name()).collect();
    v.extend(EXTRA);
    if with_velocity {
        v.extend(VELOCITY);
    }
    v
}

pub(super) const EXTRA: [&str; 6] = [
    "singular_values",
    "lambda",
    "orthonormal_null_basis",
    "g",
    "reduced_hessian",
    "principal_curvatures",
];
pub(super) const VELOCITY: [&str; 2] = ["jacobian_dot", "bias_acceleration"];

/// The quantities named in `want` (all when `None`) at `q`, with `qd` J̇ and J̇θ̇ too.
pub(super) fn row<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    q: &[f64],
    qd: Option<&[f64]>,
    want: Option<&[&str]>,
) -> Quantities {
    let wanted = |name: &str| want.is_none_or(|w| w.contains(&name));
    let q = SVector::<f64, N>::from_column_slice(q);
    let finite = |v: Vec<f64>| v.iter().all(|x| x.is_finite()).then_some(v);
    let e = arm.evaluate(&q);
    // The table, each quantity wherever it is finite (the criterion's derivatives are
    // defined at kinematic singularities for a joint-limit criterion, say); the bundle's
    // from one `evaluate`.
    let mut out: Vec<Entry> = Quantity::ALL
        .iter()
        .filter(|k| wanted(k.name()))
        .map(|&k| Entry {
            name: k.name(),
            symbol: k.symbol(),
            equation: k.equation(),
            shape: {
                let s = k.shape();
                [s.count, s.rows, s.cols].map(|d: Dim| d.of(N, M))
            },
            dims: dims_of(k, N, M),
            values: finite(e.values(k).unwrap_or_else(|| quantity_values(arm, k, &q))),
        })
        .collect();

    let ratio = minors::kinematic_ratio(&e.jacobian);
    let singular = singular(ratio);
    let defined = |v: Vec<f64>| finite(v).filter(|_| !singular);
    let mut push =
        |name: &'static str, symbol: &'static str, values: &dyn Fn() -> Option<Vec<f64>>| {
            if wanted(name) {
                let dims = dims(name, N, M);
                let shape = match *dims {
                    [] => [1, 1, 1],
                    [a] => [1, a, 1],
                    [a, b] => [1, a, b],
                    [c, a, b, ..] => [c, a, b],
                };
                out.push(Entry {
                    name,
                    symbol,
                    equation: None,
                    shape,
                    dims,
                    values: values(),
                });
            }
        };
    if EXTRA.iter().any(|n| wanted(n)) {
        // an orthonormal Z, so that ZᵀBZ's eigenvalues are the principal curvatures and a
        // hand check needs no Gram matrix
        let o = Optimality::new(&e, NullBasis::Pivoted);
        let frame = o.orthonormal().filter(|_| !singular);
        let (z, zbz) = (frame.map(|f| f.z), frame.map(|f| f.reduced_hessian));
        push("singular_values", "σ(J), descending", &|| {
            Some(
                linalg::singular_values(&e.jacobian)
                    .iter()
                    .copied()
                    .collect(),
            )
        });
        push("lambda", "λ (Eq. 9)", &|| {
            defined(o.lambda.iter().copied().collect())
        });
        push("orthonormal_null_basis", "Z, orthonormal (n×r)", &|| {
            z.and_then(|z| defined(flat(&z)))
        });
        push("g", "g = Zᵀ∇H, Z orthonormal (Eq. 7)", &|| {
            z.and_then(|z| {
                defined(
                    (z.transpose() * e.criterion_gradient)
                        .iter()
                        .copied()
                        .collect(),
                )
            })
        });
        push("reduced_hessian", "ZᵀBZ, Z orthonormal (Eq. 10)", &|| {
            zbz.and_then(|m| defined(flat(&m)))
        });
        push(
            "principal_curvatures",
            "principal curvatures: eig ZᵀBZ, ascending",
            &|| frame.and_then(|f| defined(f.principal_curvatures.iter().copied().collect())),
        );
    }
    if let Some(qd) = qd {
        let qd = SVector::<f64, N>::from_column_slice(qd);
        push("jacobian_dot", "J̇ = Σ θ̇_k ∂J/∂θ_k", &|| {
            finite(flat(&arm.jacobian_dot(&q, &qd)))
        });
        push(
            "bias_acceleration",
            "J̇θ̇ (the task acceleration at θ̈ = 0)",
            &|| finite(arm.bias_acceleration(&q, &qd).iter().copied().collect()),
        );
    }
    let reason = reason(arm, &q, &e);
    Quantities {
        entries: out,
        reason,
    }
}

/// Whether H/‖J‖^m = `ratio` is a kinematic singularity, where what divides by H is
/// undefined.
pub(super) fn singular(ratio: f64) -> bool {
    ratio.is_nan() || ratio <= KINEMATIC
}

/// Why quantities are undefined at `q`: at a kinematic singularity, those that divide by
/// H; elsewhere, where the criterion is not finite, the safe layer's cause (a joint at a
/// limit of the barrier, σ_min = σ_max of a singular-value criterion, an overflow).
pub(super) fn reason<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    q: &SVector<f64, N>,
    e: &Evaluation<N, M, R>,
) -> Option<String> {
    let ratio = minors::kinematic_ratio(&e.jacobian);
    if singular(ratio) && ratio.is_finite() {
        return Some(format!(
            "a kinematic singularity (H/‖J‖^m = {ratio:.3e}): λ, the orthonormal Z, g and ZᵀBZ are undefined there"
        ));
    }
    let criterion = [e.criterion]
        .iter()
        .chain(e.criterion_gradient.iter())
        .chain(e.criterion_hessian.iter())
        .all(|v| v.is_finite());
    if criterion && ratio.is_finite() {
        return None;
    }
    let tol = Tolerances::default();
    let cause = arm
        .try_criterion(q, &tol)
        .and(arm.try_criterion_gradient(q, &tol))
        .and(arm.try_criterion_hessian(q, &tol))
        .and(arm.try_evaluate(q, &tol))
        .err();
    Some(cause.map_or_else(
        || "the criterion is not finite here".to_string(),
        |c| c.to_string(),
    ))
}

/// The bundle's quantity `k` of `e` into `out`, row-major; NaN throughout unless every
/// entry is finite (as [`row`] reports it).
pub(super) fn put_bundle<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
    k: Quantity,
    out: &mut [f64],
) {
    if !e.write_values(k, out) || !out.iter().all(|x| x.is_finite()) {
        out.fill(f64::NAN);
    }
}
