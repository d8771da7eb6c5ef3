//! `nullspace eval`: every quantity at one configuration, as a table or JSON: the
//! quickest way to check a design by hand. The names, symbols, equations and shapes
//! are the quantity table's ([`Quantity`](nullspace_runtime::Quantity)); the basis-independent quantities an
//! analysis reads (σ(J), λ, an orthonormal Z with its g and ZᵀBZ, the principal
//! curvatures) and, given θ̇, J̇ and J̇θ̇ follow.

use std::fmt::Write as _;

use serde_json::{Value as Json, json};

use crate::analyze::{check_supported, with_described_arm};
use crate::error::Error;
use nullspace_interp::description::Description;
use nullspace_interp::{ArmWork, Interpreted};

mod quantities;
mod table;

pub use quantities::{Entry, Quantities, names};
use quantities::{VELOCITY, row};
pub use table::{ROWS_PER_BLOCK, Table, check_rows_fit, table};

/// What `eval` is asked, from the command line's `--q`/`--qd` or Python's arrays alike:
/// k configurations, their velocities, and which quantities. The default asks for
/// nothing (no configuration), which [`Request::check`] refuses.
///
/// # Example
/// ```
/// use nullspace_commands::eval::Request;
/// let q = [0.0, 1.0, -0.5];
/// assert!(Request { q: &q, ..Request::default() }.check(3).is_ok());
/// let e = Request { q: &q, quantities: Some(&["jacobean"]), ..Request::default() }.check(3).unwrap_err();
/// assert!(e.to_string().starts_with("quantities: no quantity is named `jacobean`"), "{e}");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Request<'a> {
    /// k configurations of one value per joint each, row-major (radians; a prismatic
    /// joint's extension).
    pub q: &'a [f64],
    /// Joint velocities θ̇ of the same shape: J̇ and J̇θ̇ follow.
    pub qd: Option<&'a [f64]>,
    /// Only these quantities (see [`names`]); every one when `None`.
    pub quantities: Option<&'a [&'a str]>,
}

impl Request<'_> {
    /// Every configuration whole and finite ([`check_configurations`]), every name known,
    /// for an arm of `n` joints.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `q`, `qd` or `quantities`.
    pub fn check(&self, n: usize) -> Result<(), Error> {
        check_configurations(n, self.q, self.qd, None)?;
        let Some(w) = self.quantities else {
            return Ok(());
        };
        let known = names(self.qd.is_some());
        match w.iter().find(|n| !known.contains(n)) {
            None => Ok(()),
            Some(bad) => Err(Error::Invalid {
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
            }),
        }
    }

    /// Row `i`'s configuration and velocities, for an arm of `n` joints.
    fn row(&self, n: usize, i: usize) -> (&[f64], Option<&[f64]>) {
        let at = i * n..(i + 1) * n;
        (&self.q[at.clone()], self.qd.map(|v| &v[at]))
    }
}

/// `eval`'s work on one arm type: every row of the request.
struct Eval<'a>(Request<'a>);

impl ArmWork for Eval<'_> {
    type Output = Result<Vec<Quantities>, Error>;
    fn on<const N: usize, const M: usize, const R: usize>(
        self,
        arm: &Interpreted<N, M, R>,
    ) -> Self::Output {
        let r = self.0;
        let one = |i: usize| {
            let (q, qd) = r.row(N, i);
            row(arm, q, qd, r.quantities)
        };
        Ok(nullspace_runtime::parallel::map(r.q.len() / N, one))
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

/// The quantities of the described arm at each configuration of the request (with
/// `qd`, J̇ and J̇θ̇ too), in parallel for more than one row; only those it names when
/// it names some (see [`names`]).
///
/// # Errors
/// [`Error::Invalid`] as [`Request::check`] finds it; as [`with_described_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// use nullspace_commands::eval::{Request, at};
/// let q = [0.0, 1.0, -0.5, 0.0, 0.0, 0.0];
/// let rows = at(&d, "paper.toml", &Request { q: &q, qd: None, quantities: Some(&["manipulability"]) }).unwrap();
/// assert_eq!(rows.len(), 2);
/// assert!(rows[0].entries[0].values.as_ref().unwrap()[0] > 0.0);
/// assert_eq!(rows[1].entries[0].values, Some(vec![0.0])); // stretched out
/// ```
pub fn at(d: &Description, file: &str, request: &Request) -> Result<Vec<Quantities>, Error> {
    request.check(d.spec.n())?;
    with_described_arm(d, file, Eval(*request))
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

/// The quantities of the described arm at the request's one configuration (and with
/// `qd`, J̇ and J̇θ̇), as text or (with `json`) a JSON object whose undefined entries are
/// `null` and named under `"undefined"`.
///
/// # Errors
/// [`Error::Invalid`] when the request does not hold exactly one configuration, or as
/// [`Request::check`] finds it; as [`with_described_arm`] otherwise.
///
/// # Example
/// ```
/// let d = nullspace_commands::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/paper.toml"))).unwrap();
/// use nullspace_commands::eval::{Request, render};
/// let text = render(&d, "paper.toml", &Request { q: &[0.0, 1.0, -0.5], ..Request::default() }, false).unwrap();
/// assert!(text.contains("∇²H (Eq. 10)") && text.contains("ZᵀBZ"));
/// let json = render(&d, "paper.toml", &Request { q: &[0.0; 3], ..Request::default() }, true).unwrap();
/// let json: serde_json::Value = serde_json::from_str(&json).unwrap();
/// assert_eq!(json["manipulability"], serde_json::json!(0.0)); // stretched out
/// assert_eq!(json["jacobian"][0], serde_json::json!([0.0, 0.0, 0.0])); // rows
/// assert!(json["criterion_gradient"].is_null() && json["reason"].is_string());
/// ```
pub fn render(d: &Description, file: &str, request: &Request, json: bool) -> Result<String, Error> {
    check_supported(d, file)?;
    let (q, qd) = (request.q, request.qd);
    check_configurations(d.spec.n(), q, qd, Some(1))?;
    let Quantities {
        entries,
        reason: why,
    } = at(d, file, request)?.pop().ok_or(Error::Internal {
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
