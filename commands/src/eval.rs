//! `nullspace eval`: every quantity at one configuration, as a table or JSON: the
//! quickest way to check a design by hand. The names, symbols, equations and shapes
//! are the quantity table's ([`Quantity`]); the basis-independent quantities an
//! analysis reads (σ(J), λ, an orthonormal Z with its g and ZᵀBZ, the principal
//! curvatures) and, given θ̇, J̇ and J̇θ̇ follow.

use std::fmt::Write as _;

use nullspace_runtime::{
    Dim, Evaluation, NullBasis, Optimality, PlanarArm, Quantity, SMatrix, SVector, linalg, minors,
    quantity_values,
};
use serde_json::{Value as Json, json};

use crate::analyze::{check_supported, with_arm};
use crate::description::Description;
use crate::error::Error;
use nullspace_interp::{ArmWork, Interpreted};

/// H/‖J‖^m below which the quantities that divide by H are reported as undefined.
const KINEMATIC: f64 = 1e-12;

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
    /// let rows = nullspace_commands::eval::evaluate(&d, "paper.toml", &[0.0, 1.0, -0.5], None, Some(&["manipulability_hessian"])).unwrap();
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

/// The quantities at one configuration, and why some are undefined there.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    /// Every quantity asked for, in the order of [`names`].
    pub entries: Vec<Entry>,
    /// Why the quantities that divide by H are undefined (a kinematic singularity).
    pub reason: Option<String>,
}

/// The table quantity's array shape: a `Dim::One` count or column is dropped.
fn dims_of(k: Quantity, n: usize, m: usize) -> Vec<usize> {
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

fn flat<const A: usize, const B: usize>(m: &SMatrix<f64, A, B>) -> Vec<f64> {
    (0..A)
        .flat_map(|i| (0..B).map(move |j| m[(i, j)]))
        .collect()
}

/// The names [`evaluate`] reports, in order: the quantity table's, then the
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

const EXTRA: [&str; 6] = [
    "singular_values",
    "lambda",
    "orthonormal_null_basis",
    "g",
    "reduced_hessian",
    "principal_curvatures",
];
const VELOCITY: [&str; 2] = ["jacobian_dot", "bias_acceleration"];

/// The quantities named in `want` (all when `None`) at `q`, with `qd` J̇ and J̇θ̇ too.
fn row<const N: usize, const M: usize, const R: usize>(
    arm: &Interpreted<N, M, R>,
    q: &[f64],
    qd: Option<&[f64]>,
    want: Option<&[&str]>,
) -> Evaluated {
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
    let mut push = |name: &'static str,
                    symbol: &'static str,
                    dims: &[usize],
                    values: &dyn Fn() -> Option<Vec<f64>>| {
        if wanted(name) {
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
                dims: dims.to_vec(),
                values: values(),
            });
        }
    };
    if EXTRA.iter().any(|n| wanted(n)) {
        // an orthonormal Z, so that ZᵀBZ's eigenvalues are the principal curvatures and a
        // hand check needs no Gram matrix
        let o = Optimality::new(&e, NullBasis::Pivoted);
        let z = linalg::orthonormal_columns(&o.z).filter(|_| !singular);
        let zbz = z.map(|z| z.transpose() * o.b * z);
        push("singular_values", "σ(J), descending", &[M], &|| {
            Some(
                linalg::singular_values(&e.jacobian)
                    .iter()
                    .copied()
                    .collect(),
            )
        });
        push("lambda", "λ (Eq. 9)", &[M], &|| {
            defined(o.lambda.iter().copied().collect())
        });
        push(
            "orthonormal_null_basis",
            "Z, orthonormal (n×r)",
            &[N, R],
            &|| z.and_then(|z| defined(flat(&z))),
        );
        push("g", "g = Zᵀ∇H, Z orthonormal (Eq. 7)", &[R], &|| {
            z.and_then(|z| {
                defined(
                    (z.transpose() * e.criterion_gradient)
                        .iter()
                        .copied()
                        .collect(),
                )
            })
        });
        push(
            "reduced_hessian",
            "ZᵀBZ, Z orthonormal (Eq. 10)",
            &[R, R],
            &|| zbz.and_then(|m| defined(flat(&m))),
        );
        push(
            "principal_curvatures",
            "principal curvatures: eig ZᵀBZ, ascending",
            &[R],
            &|| {
                zbz.and_then(|m| {
                    defined(linalg::symmetric_eigenvalues(&m).iter().copied().collect())
                })
            },
        );
    }
    if let Some(qd) = qd {
        let qd = SVector::<f64, N>::from_column_slice(qd);
        push(
            "jacobian_dot",
            "J̇ = Σ θ̇_k ∂J/∂θ_k",
            &[M, N],
            &|| finite(flat(&arm.jacobian_dot(&q, &qd))),
        );
        push(
            "bias_acceleration",
            "J̇θ̇ (the task acceleration at θ̈ = 0)",
            &[M],
            &|| finite(arm.bias_acceleration(&q, &qd).iter().copied().collect()),
        );
    }
    let reason = reason(ratio);
    Evaluated {
        entries: out,
        reason,
    }
}

/// Whether H/‖J‖^m = `ratio` is a kinematic singularity, where what divides by H is
/// undefined.
fn singular(ratio: f64) -> bool {
    ratio.is_nan() || ratio <= KINEMATIC
}

/// Why the quantities that divide by H are undefined, at a kinematic singularity.
fn reason(ratio: f64) -> Option<String> {
    singular(ratio).then(|| {
        format!("a kinematic singularity (H/‖J‖^m = {ratio:.3e}): λ, the orthonormal Z, g and ZᵀBZ are undefined there")
    })
}

/// The bundle's quantity `k` of `e` into `out`, row-major; NaN throughout unless every
/// entry is finite (as [`row`] reports it).
fn put_bundle<const N: usize, const M: usize, const R: usize>(
    e: &Evaluation<N, M, R>,
    k: Quantity,
    out: &mut [f64],
) {
    if !e.write_values(k, out) || !out.iter().all(|x| x.is_finite()) {
        out.fill(f64::NAN);
    }
}

/// `eval`'s work on one arm type: `rows` configurations of n values each, row-major.
struct Eval<'a> {
    q: &'a [f64],
    qd: Option<&'a [f64]>,
    want: Option<&'a [&'a str]>,
}

impl ArmWork for Eval<'_> {
    type Output = Result<Vec<Evaluated>, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let k = self.q.len() / N;
        let one = |i: usize| {
            let qd = self.qd.map(|v| &v[i * N..(i + 1) * N]);
            row(arm, &self.q[i * N..(i + 1) * N], qd, self.want)
        };
        Ok(if k == 1 {
            vec![one(0)]
        } else {
            use rayon::prelude::*;
            (0..k).into_par_iter().map(one).collect()
        })
    }
}

/// The quantities at k configurations as one table: each row the entries of every
/// quantity in turn (row-major, NaN where undefined), as a numpy caller wants them.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Each quantity's name and array shape ([`Entry::dims`]), in column order.
    pub columns: Vec<(&'static str, Vec<usize>)>,
    /// k rows of the columns' total size, row-major.
    pub values: Vec<f64>,
    /// Each row's reason for what is undefined there.
    pub reasons: Vec<Option<String>>,
}

impl Table {
    /// The length of a row: the columns' total size.
    pub fn width(&self) -> usize {
        self.columns
            .iter()
            .map(|(_, d)| d.iter().product::<usize>())
            .sum()
    }
}

/// `evaluate_table`'s work: each row written into its place in one buffer.
struct Fill<'a> {
    q: &'a [f64],
    qd: Option<&'a [f64]>,
    want: Option<&'a [&'a str]>,
}

impl ArmWork for Fill<'_> {
    type Output = Result<Table, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        use rayon::prelude::*;
        let at = |i: usize| {
            let qd = self.qd.map(|v| &v[i * N..(i + 1) * N]);
            row(arm, &self.q[i * N..(i + 1) * N], qd, self.want)
        };
        let first = at(0);
        let columns: Vec<(&'static str, Vec<usize>)> = first
            .entries
            .iter()
            .map(|e| (e.name, e.dims.clone()))
            .collect();
        let width: usize = columns
            .iter()
            .map(|(_, d)| d.iter().product::<usize>())
            .sum();
        let put = |row: Evaluated, out: &mut [f64]| {
            let mut start = 0;
            for e in row.entries {
                let size: usize = e.dims.iter().product();
                let cell = &mut out[start..start + size];
                match e.values {
                    Some(v) => cell.copy_from_slice(&v),
                    None => cell.fill(f64::NAN),
                }
                start += size;
            }
            row.reason
        };
        let k = self.q.len() / N;
        let mut values = vec![0.0; k * width];
        let mut reasons = vec![None; k];
        // Bundle quantities only: each row straight from `evaluate` into its place, the
        // same numbers without a vector per entry.
        let bundle: Option<Vec<(Quantity, usize)>> = first
            .entries
            .iter()
            .map(|e| {
                let q = Quantity::ALL.into_iter().find(|q| q.name() == e.name)?;
                q.in_bundle().then(|| (q, e.dims.iter().product()))
            })
            .collect();
        // (with every quantity asked for, the analysis's are too: `bundle` is None)
        if let Some(bundle) = bundle
            && width > 0
        {
            values
                .par_chunks_mut(width)
                .zip(reasons.par_iter_mut())
                .enumerate()
                .for_each(|(i, (out, reason))| {
                    let q = SVector::<f64, N>::from_column_slice(&self.q[i * N..(i + 1) * N]);
                    let e = arm.evaluate(&q);
                    let mut start = 0;
                    for &(k, size) in &bundle {
                        put_bundle(&e, k, &mut out[start..start + size]);
                        start += size;
                    }
                    *reason = self::reason(minors::kinematic_ratio(&e.jacobian));
                });
        } else if width > 0 {
            reasons[0] = put(first, &mut values[..width]);
            values[width..]
                .par_chunks_mut(width)
                .zip(reasons[1..].par_iter_mut())
                .enumerate()
                .for_each(|(i, (out, reason))| *reason = put(at(i + 1), out));
        }
        Ok(Table {
            columns,
            values,
            reasons,
        })
    }
}

/// The one check of configurations, for every caller (the command line's one θ, Python's
/// arrays, the tables): `q` and `qd` hold whole rows of `n` finite values each, as many
/// rows of one as of the other; with `rows`, exactly that many.
///
/// # Errors
/// [`Error::Invalid`] naming `q` or `qd`.
///
/// # Example
/// ```
/// use nullspace_commands::eval::check_configurations;
/// assert!(check_configurations(3, &[0.0; 6], None, None).is_ok());
/// let e = check_configurations(3, &[0.0; 6], None, Some(1)).unwrap_err();
/// assert_eq!(e.to_string(), "q: 6 values, but the arm has 3 joints: give one value per joint");
/// let e = check_configurations(3, &[0.0, f64::NAN, 0.0], None, None).unwrap_err();
/// assert_eq!(e.to_string(), "q: NaN is not finite");
/// ```
pub fn check_configurations(
    n: usize,
    q: &[f64],
    qd: Option<&[f64]>,
    rows: Option<usize>,
) -> Result<(), Error> {
    for (field, v) in [("q", Some(q)), ("qd", qd)] {
        let Some(v) = v else { continue };
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(Error::Invalid {
                field,
                message: format!("{x} is not finite"),
            });
        }
        let whole = !v.is_empty() && v.len() % n == 0;
        if !whole || rows.is_some_and(|k| v.len() != k * n) {
            return Err(Error::Invalid {
                field,
                message: format!(
                    "{} values, but the arm has {n} joints: give {}",
                    v.len(),
                    match rows {
                        Some(1) => "one value per joint".to_string(),
                        Some(k) => format!("{k} rows of {n}"),
                        None => format!("rows of {n}"),
                    }
                ),
            });
        }
    }
    if let Some(qd) = qd
        && qd.len() != q.len()
    {
        return Err(Error::Invalid {
            field: "qd",
            message: format!("{} rows, but q has {}", qd.len() / n, q.len() / n),
        });
    }
    Ok(())
}

/// The quantities at k configurations as one [`Table`], the rows computed in parallel;
/// `q`, `qd` and `want` as for [`evaluate`].
///
/// # Errors
/// As [`evaluate`].
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let t = nullspace_commands::eval::evaluate_table(&d, "paper.toml", &[0.0, 1.0, -0.5, 0.0, 0.0, 0.0], None, Some(&["jacobian", "lambda"])).unwrap();
/// assert_eq!(t.columns, vec![("jacobian", vec![2, 3]), ("lambda", vec![2])]);
/// assert_eq!(t.values.len(), 2 * t.width());
/// assert!(t.values[8 + 6].is_nan() && t.reasons[1].is_some()); // λ at a singularity
/// ```
pub fn evaluate_table(
    d: &Description,
    file: &str,
    q: &[f64],
    qd: Option<&[f64]>,
    want: Option<&[&str]>,
) -> Result<Table, Error> {
    check_arguments(d, q, qd, want)?;
    with_arm(d, file, Fill { q, qd, want })
}

/// Every configuration whole and finite ([`check_configurations`]), every name known.
fn check_arguments(
    d: &Description,
    q: &[f64],
    qd: Option<&[f64]>,
    want: Option<&[&str]>,
) -> Result<(), Error> {
    check_configurations(d.spec.n(), q, qd, None)?;
    if let Some(w) = want {
        let known = names(qd.is_some());
        if let Some(bad) = w.iter().find(|n| !known.contains(n)) {
            return Err(Error::Invalid {
                field: "quantities",
                message: format!(
                    "no quantity is named `{bad}`{}; the names: {}",
                    if VELOCITY.contains(bad) {
                        " without qd"
                    } else {
                        ""
                    },
                    known.join(", ")
                ),
            });
        }
    }
    Ok(())
}

/// The quantities of the described arm at each configuration of `q` (`k` rows of n
/// values, row-major; with `qd`, of the same shape, J̇ and J̇θ̇ too), in parallel for
/// more than one row; only those named in `want` when given (see [`names`]).
///
/// # Errors
/// [`Error::Invalid`] when `q` or `qd` is not a whole number of rows of one value per
/// joint ([`check_configurations`]), or `want` names no quantity [`names`] has;
/// as [`with_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let rows = nullspace_commands::eval::evaluate(&d, "paper.toml", &[0.0, 1.0, -0.5, 0.0, 0.0, 0.0], None, Some(&["manipulability"])).unwrap();
/// assert_eq!(rows.len(), 2);
/// assert!(rows[0].entries[0].values.as_ref().unwrap()[0] > 0.0);
/// assert_eq!(rows[1].entries[0].values, Some(vec![0.0])); // stretched out
/// ```
pub fn evaluate(
    d: &Description,
    file: &str,
    q: &[f64],
    qd: Option<&[f64]>,
    want: Option<&[&str]>,
) -> Result<Vec<Evaluated>, Error> {
    check_arguments(d, q, qd, want)?;
    with_arm(d, file, Eval { q, qd, want })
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
/// [`Error::Invalid`] when `q` or `qd` does not have one value per joint or is not
/// finite ([`check_configurations`]); as [`with_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// let text = nullspace_commands::eval::eval(&d, "paper.toml", &[0.0, 1.0, -0.5], None, false).unwrap();
/// assert!(text.contains("∇²H (Eq. 10)") && text.contains("ZᵀBZ"));
/// let json: serde_json::Value = serde_json::from_str(&nullspace_commands::eval::eval(&d, "paper.toml", &[0.0, 0.0, 0.0], None, true).unwrap()).unwrap();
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
) -> Result<String, Error> {
    check_supported(d, file)?;
    check_configurations(d.spec.n(), q, qd, Some(1))?;
    let Evaluated {
        entries,
        reason: why,
    } = evaluate(d, file, q, qd, None)?
        .pop()
        .ok_or(Error::Internal {
            step: "evaluating one configuration",
            detail: "no row".into(),
        })?;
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
            let _ = writeln!(s, "\n{}: undefined", e.label());
            continue;
        };
        let _ = writeln!(s, "\n{}:", e.label());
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
