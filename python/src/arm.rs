//! `nullspace._native.Arm`: a validated description, evaluated with numpy arrays.

use nullspace_analysis::{CertifyOptions, Circle, StudyPath};
use nullspace_commands::analyze::{self, Request};
use nullspace_commands::{Error, eval, optimize};
use nullspace_interp::description::{self, Description};
use nullspace_interp::parts;
use nullspace_runtime::JointKind;
use nullspace_runtime::Value;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::error::to_py;
use crate::interrupt::{interruptible, interruptible_with};
use crate::study::Study;

/// A joint value as Python sees it: a number, or the name of a parameter.
#[derive(IntoPyObject, FromPyObject)]
pub enum Number {
    /// A literal.
    Value(f64),
    /// A parameter's name.
    Name(String),
}

/// A joint as Python sees it: `(kind, a, theta, limits)`.
type JointTuple = (&'static str, Number, Number, Option<(f64, f64)>);

/// A sweep's row as Python sees it (the CLI's CSV columns after the design number).
type DesignRow = (
    Vec<f64>,
    Option<f64>,
    Option<f64>,
    Option<f64>,
    Option<&'static str>,
    Option<f64>,
    Option<bool>,
    Option<String>,
);

/// What `optimize` returns: the optimum's arm, its variables' values, its objective, each
/// term's value and the trace `(restart, evaluation, x, objective)`.
type Optimized = (
    Arm,
    Vec<f64>,
    f64,
    Vec<(&'static str, Option<f64>)>,
    Vec<(usize, usize, Vec<f64>, f64)>,
);

/// A keyword joint as `from_parts` takes it: `(kind, a, theta, limits)`.
type JointParts = (String, Number, Option<Number>, Option<Vec<f64>>);

/// What `evaluate` returns: the columns' names and shapes, the values, the reasons.
type Evaluated<'py> = (
    Vec<(&'static str, Vec<usize>)>,
    Bound<'py, PyArray2<f64>>,
    Vec<Option<String>>,
);

/// A parsed, validated arm description (the TOML the CLI reads).
#[pyclass(frozen, module = "nullspace._native", name = "Arm")]
pub struct Arm {
    pub(crate) d: Description,
    pub(crate) file: String,
}

#[pymethods]
impl Arm {
    /// Parses `text`, naming it `file` in errors.
    #[new]
    fn new(py: Python<'_>, text: &str, file: &str) -> PyResult<Self> {
        let d = description::parse(file, text).map_err(|e| to_py(py, e.into()))?;
        Ok(Self {
            d,
            file: file.to_string(),
        })
    }

    /// Builds the arm from keyword parts (no TOML in between): joints as
    /// `(kind, a, theta, limits)`, parameters as `(name, value)`. An error is a
    /// `DescriptionError` whose `field` names the keyword (`joints[1].a`).
    #[staticmethod]
    #[pyo3(signature = (name, task, criterion, joints, parameters))]
    fn from_parts(
        py: Python<'_>,
        name: String,
        task: String,
        criterion: Option<String>,
        joints: Vec<JointParts>,
        parameters: Vec<(String, f64)>,
    ) -> PyResult<Self> {
        let number = |n: Number| match n {
            Number::Value(v) => parts::Number::Value(v),
            Number::Name(s) => parts::Number::Name(s),
        };
        let parts = parts::Parts {
            name: Some(name),
            task: Some(task),
            joints: joints
                .into_iter()
                .map(|(kind, a, theta, limits)| parts::JointParts {
                    kind,
                    a: number(a),
                    theta: theta.map(number),
                    limits,
                })
                .collect(),
            parameters,
            criterion,
        };
        let d = parts::build(&parts).map_err(|e| crate::error::of_parts(py, e))?;
        Ok(Self {
            d,
            file: "<arm>".to_string(),
        })
    }

    /// The planar chain of a URDF file from `base` to `tip`, and its plane as a dict
    /// (base, tip, joints, origin, x, y, normal, phi_offset, normal_offset, text).
    #[staticmethod]
    #[pyo3(signature = (text, file, base=None, tip=None, task=None))]
    fn from_urdf<'py>(
        py: Python<'py>,
        text: &str,
        file: &str,
        base: Option<String>,
        tip: Option<String>,
        task: Option<String>,
    ) -> PyResult<(Self, Bound<'py, pyo3::types::PyDict>)> {
        let options = nullspace_interp::urdf::UrdfOptions { base, tip, task };
        let (d, plane) =
            nullspace_interp::urdf::parse(file, text, &options).map_err(|e| to_py(py, e.into()))?;
        let dict = pyo3::types::PyDict::new(py);
        dict.set_item("base", &plane.base)?;
        dict.set_item("tip", &plane.tip)?;
        dict.set_item("joints", &plane.joints)?;
        dict.set_item("origin", plane.origin.to_vec())?;
        dict.set_item("x", plane.x.to_vec())?;
        dict.set_item("y", plane.y.to_vec())?;
        dict.set_item("normal", plane.normal.to_vec())?;
        dict.set_item("phi_offset", plane.phi_offset)?;
        dict.set_item("normal_offset", plane.normal_offset)?;
        dict.set_item("text", plane.to_string())?;
        Ok((
            Self {
                d,
                file: file.to_string(),
            },
            dict,
        ))
    }

    /// The struct name `codegen` writes.
    #[getter]
    fn name(&self) -> &str {
        &self.d.name
    }

    /// `"position"` or `"pose"`.
    #[getter]
    fn task(&self) -> String {
        self.d.spec.task.to_string()
    }

    /// The criterion as an expression (`"manipulability"` by default).
    #[getter]
    fn criterion(&self) -> String {
        self.d
            .spec
            .criterion
            .with_names(&self.d.spec.params)
            .to_string()
    }

    /// Joints n.
    #[getter]
    fn n(&self) -> usize {
        self.d.spec.n()
    }

    /// Task coordinates m.
    #[getter]
    fn m(&self) -> usize {
        self.d.spec.m()
    }

    /// Each joint as `(kind, a, theta, limits)`.
    #[getter]
    fn joints(&self) -> Vec<JointTuple> {
        let value = |v: Value| match v {
            Value::Const(c) => Number::Value(c),
            Value::Param(k) => Number::Name(self.d.spec.params[usize::from(k)].clone()),
        };
        self.d
            .spec
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                let kind = match j.kind {
                    JointKind::Revolute => "revolute",
                    JointKind::Prismatic => "prismatic",
                };
                (kind, value(j.a), value(j.theta), self.d.spec.limit(k))
            })
            .collect()
    }

    /// Each parameter's name and value (`None` where none is given).
    #[getter]
    fn parameters(&self) -> Vec<(String, Option<f64>)> {
        self.d
            .spec
            .params
            .iter()
            .cloned()
            .zip(self.d.values.iter().copied())
            .collect()
    }

    /// The description as TOML.
    fn to_toml(&self) -> String {
        description::to_toml(&self.d)
    }

    /// The Rust source `nullspace codegen` writes, its header quoting this call.
    fn codegen(&self, py: Python<'_>) -> PyResult<String> {
        let request = nullspace_commands::codegen::Request {
            provenance: format!("`Arm.codegen()` on {}", self.file),
        };
        nullspace_commands::codegen::generate(&self.d, &request)
            .map_err(|e| to_py(py, Error::Codegen(e)))
    }

    /// Refuses `rows` configurations whose copy and table of values would not fit in
    /// memory (before Python copies them): `ResourceError` with the estimate.
    #[pyo3(signature = (rows, with_qd, quantities=None))]
    fn check_rows(
        &self,
        py: Python<'_>,
        rows: usize,
        with_qd: bool,
        quantities: Option<Vec<String>>,
    ) -> PyResult<()> {
        let want: Option<Vec<&str>> = quantities
            .as_ref()
            .map(|v| v.iter().map(String::as_str).collect());
        eval::check_rows_fit(&self.d, rows, with_qd, want.as_deref()).map_err(|e| to_py(py, e))
    }

    /// The quantities at each row of `q` (k × n), in parallel with the GIL released:
    /// their names and array shapes, the values (k × their total size, NaN where
    /// undefined) and each row's reason for what is undefined.
    #[pyo3(signature = (q, qd=None, quantities=None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        qd: Option<PyReadonlyArray2<'py, f64>>,
        quantities: Option<Vec<String>>,
    ) -> PyResult<Evaluated<'py>> {
        let n = self.d.spec.n();
        // a row of another width is refused by its shape (the flat check would miscount it)
        for (field, a) in [("q", Some(&q)), ("qd", qd.as_ref())] {
            if let Some(a) = a
                && a.shape()[1] != n
            {
                let message = format!(
                    "shape {:?}, but the arm has {n} joints: give ({n},) or (k, {n})",
                    a.shape()
                );
                return Err(to_py(py, Error::Invalid { field, message }));
            }
        }
        let q = q.as_slice()?;
        let qd = qd.as_ref().map(|a| a.as_slice()).transpose()?;
        let want: Option<Vec<&str>> = quantities
            .as_ref()
            .map(|v| v.iter().map(String::as_str).collect());
        let request = eval::Request {
            q,
            qd,
            quantities: want.as_deref(),
        };
        let (d, file) = (&self.d, self.file.as_str());
        let work = || eval::table(d, file, &request);
        // a thread of its own only for a batch of at least one block, the unit the table
        // stops at (spawning one costs more than evaluating a few rows)
        let table = if q.len() / self.d.spec.n().max(1) >= eval::ROWS_PER_BLOCK {
            interruptible(py, work)?
        } else {
            py.detach(work)
        }
        .map_err(|e| to_py(py, e))?;
        let (k, width) = (table.reasons.len(), table.width());
        let array = table.values.into_pyarray(py).reshape([k, width])?;
        let (columns, reasons) = (table.columns, table.reasons);
        Ok((columns, array, reasons))
    }

    /// A copy with link k's length (1-based) set to each given value, as `sweep --link`
    /// sets it (a parameter's link becomes a constant).
    fn with_lengths(&self, py: Python<'_>, lengths: Vec<(usize, f64)>) -> PyResult<Self> {
        let mut d = self.d.clone();
        let n = d.spec.n();
        for (k, a) in lengths {
            if k == 0 || k > n || !a.is_finite() {
                let message = format!("link {k} = {a}: give links 1 to {n} and finite lengths");
                return Err(to_py(
                    py,
                    Error::Invalid {
                        field: "designs",
                        message,
                    },
                ));
            }
            d.spec.joints[k - 1].a = Value::Const(a);
        }
        Ok(Self {
            d,
            file: self.file.clone(),
        })
    }

    /// This arm as one design of a sweep: `(lengths, sfs_fraction, sfs_half_width,
    /// start_h, outcome, t_end, closed, error)`, the CLI's CSV row (GIL released).
    /// Defaults are the CLI's (`sweep::Request::default()`).
    #[pyo3(signature = (circle=None, phi=None, grid=None))]
    fn design(
        &self,
        py: Python<'_>,
        circle: Option<(f64, f64)>,
        phi: Option<f64>,
        grid: Option<usize>,
    ) -> PyResult<DesignRow> {
        let defaults = nullspace_commands::sweep::Request::default();
        let request = nullspace_commands::sweep::Request {
            circle: circle.map_or(defaults.circle, |(r, c)| Circle { r, c }),
            phi: phi.unwrap_or(defaults.phi),
            grid: grid.unwrap_or(defaults.grid),
            ..defaults
        };
        let (d, file) = (&self.d, self.file.as_str());
        let row = py
            .detach(|| nullspace_commands::sweep::design(d, file, &request))
            .map_err(|e| to_py(py, e))?;
        Ok((
            row.lengths,
            row.sfs_fraction,
            row.sfs_half_width,
            row.start_h,
            row.outcome.map(|o| o.name()),
            row.t_end,
            row.closed,
            row.error,
        ))
    }

    /// The design optimum of [`optimize::Request`] with these keywords (its defaults for
    /// those not given), with the GIL released and Ctrl-C watched.
    #[pyo3(signature = (vary, objective=None, circle=None, line=None, phi=None, max_total_length=None, within_reach=false, restarts=None, iterations=None, seed=None, grid=None, method=None))]
    #[allow(clippy::too_many_arguments)]
    fn optimize(
        &self,
        py: Python<'_>,
        vary: Vec<(String, f64, f64)>,
        objective: Option<String>,
        circle: Option<(f64, f64)>,
        line: Option<[f64; 4]>,
        phi: Option<f64>,
        max_total_length: Option<f64>,
        within_reach: bool,
        restarts: Option<usize>,
        iterations: Option<u64>,
        seed: Option<usize>,
        grid: Option<usize>,
        method: Option<String>,
    ) -> PyResult<Optimized> {
        let err = |e: Error| to_py(py, e);
        let defaults = optimize::Request::default();
        let vary = vary
            .iter()
            .map(|(name, lo, hi)| optimize::Variable::new(&self.d, name, *lo, *hi))
            .collect::<Result<_, _>>()
            .map_err(err)?;
        let objective = match objective {
            Some(text) => optimize::Objective::parse(&text).map_err(err)?,
            None => defaults.objective,
        };
        let request = optimize::Request {
            vary,
            objective,
            task: optimize::Task {
                path: path_of(circle, line, defaults.task.path).map_err(err)?,
                phi: phi.unwrap_or(defaults.task.phi),
                grid: grid.unwrap_or(defaults.task.grid),
                ..defaults.task
            },
            max_total_length,
            within_reach,
            restarts: restarts.unwrap_or(defaults.restarts),
            iterations: iterations.unwrap_or(defaults.iterations),
            seed: seed.unwrap_or(defaults.seed),
            method: match method.as_deref() {
                None => defaults.method,
                Some(name) => analyze::named("method", optimize::METHODS, name).map_err(err)?,
            },
        };
        let (d, file) = (&self.d, self.file.as_str());
        let best = interruptible(py, || optimize::optimize(d, file, &request))?.map_err(err)?;
        let terms = optimize::Term::ALL
            .iter()
            .zip(best.terms)
            .map(|((_, name), v)| (*name, v))
            .collect();
        let trace = best
            .trace
            .into_iter()
            .map(|r| (r.restart, r.evaluation, r.x, r.objective))
            .collect();
        let arm = Self {
            d: best.design,
            file: self.file.clone(),
        };
        Ok((arm, best.x, best.objective, terms, trace))
    }

    /// The study of [`Request`] with these keywords (the request's defaults for those not
    /// given), run with the GIL released; `provenance` is the call as the report quotes it.
    #[pyo3(signature = (provenance, target=None, circle=None, line=None, grid=None, slice=None, starts=None, basis=None, certify=false, seconds=None, time_limit=None, progress=None))]
    #[allow(clippy::too_many_arguments)]
    fn analyze(
        &self,
        py: Python<'_>,
        provenance: String,
        target: Option<Vec<f64>>,
        circle: Option<(f64, f64)>,
        line: Option<[f64; 4]>,
        grid: Option<usize>,
        slice: Option<[usize; 2]>,
        starts: Option<String>,
        basis: Option<String>,
        certify: bool,
        seconds: Option<f64>,
        time_limit: Option<f64>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Study> {
        let defaults = Request::default();
        let path = path_of(circle, line, defaults.path).map_err(|e| to_py(py, e))?;
        let starts = match starts.as_deref() {
            None => defaults.starts,
            Some(name) => {
                analyze::named("starts", analyze::STARTS, name).map_err(|e| to_py(py, e))?
            }
        };
        let basis = match basis.as_deref() {
            None => defaults.basis,
            Some(name) => {
                analyze::named("basis", analyze::BASES, name).map_err(|e| to_py(py, e))?
            }
        };
        let request = Request {
            target,
            path,
            grid: grid.unwrap_or(defaults.grid),
            slice,
            starts,
            basis,
            certify: certify.then(|| {
                let defaults = CertifyOptions::default();
                CertifyOptions {
                    seconds: seconds.unwrap_or(defaults.seconds),
                    ..defaults
                }
            }),
            // the figures and animations are written by `Study.write`, which says how
            animations: None,
            provenance,
            time_limit,
        };
        let (d, file) = (&self.d, self.file.as_str());
        // `progress(what, done, total)` from the calling thread, as the step changes
        let latest = crate::study::Progress::default();
        let shared = latest.clone();
        let mut tick = |py: Python<'_>| -> PyResult<()> {
            let step = latest.lock().ok().and_then(|mut s| s.take());
            match (&progress, step) {
                (Some(f), Some(step)) => f.call1(py, step).map(drop),
                _ => Ok(()),
            }
        };
        interruptible_with(py, || Study::run(d, file, request, shared), &mut tick)?
            .map_err(|e| to_py(py, e))
    }
}

/// The path of the `circle` or `line` keyword, `default` for neither.
fn path_of(
    circle: Option<(f64, f64)>,
    line: Option<[f64; 4]>,
    default: StudyPath,
) -> Result<StudyPath, Error> {
    Ok(match (circle, line) {
        (Some(_), Some(_)) => {
            return Err(Error::Invalid {
                field: "line",
                message: "give circle or line, not both".into(),
            });
        }
        (Some((r, c)), None) => StudyPath::Circle(Circle { r, c }),
        (None, Some([x0, y0, x1, y1])) => StudyPath::Line {
            from: [x0, y0],
            to: [x1, y1],
        },
        (None, None) => default,
    })
}
