//! `nullspace._native.Arm`: a validated description, evaluated with numpy arrays.

use clap::Parser as _;
use nullspace_cli::description::{self, Description};
use nullspace_cli::error::CliError;
use nullspace_cli::eval;
use nullspace_runtime::JointKind;
use nullspace_runtime::Value;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::error::to_py;
use crate::study::Study;

/// A joint value as Python sees it: a number, or the name of a parameter.
#[derive(IntoPyObject)]
pub enum Number {
    /// A literal.
    Value(f64),
    /// A parameter's name.
    Name(String),
}

/// A joint as Python sees it: `(kind, a, theta, limits)`.
type JointTuple = (&'static str, Number, Number, Option<(f64, f64)>);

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

    /// The Rust source `nullspace codegen` writes.
    fn codegen(&self, py: Python<'_>) -> PyResult<String> {
        nullspace_cli::codegen::generate(&self.d, &self.file)
            .map_err(|e| to_py(py, CliError::Codegen(e)))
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
        let shape = |a: &PyReadonlyArray2<'py, f64>, what: &str| -> PyResult<()> {
            let s = a.shape();
            if s[1] != n || s[0] == 0 {
                return Err(to_py(
                    py,
                    CliError::Usage(format!(
                        "{what} has shape {s:?} but the arm has {n} joints: give ({n},) or (k, {n}) with k ≥ 1"
                    )),
                ));
            }
            Ok(())
        };
        shape(&q, "q")?;
        if let Some(qd) = &qd {
            shape(qd, "qd")?;
        }
        let q = q.as_slice()?;
        let qd = qd.as_ref().map(|a| a.as_slice()).transpose()?;
        let want: Option<Vec<&str>> = quantities
            .as_ref()
            .map(|v| v.iter().map(String::as_str).collect());
        let (d, file) = (&self.d, self.file.as_str());
        let table = py
            .detach(|| eval::evaluate_table(d, file, q, qd, want.as_deref()))
            .map_err(|e| to_py(py, e))?;
        let (k, width) = (table.reasons.len(), table.width());
        let array = table.values.into_pyarray(py).reshape([k, width])?;
        let (columns, reasons) = (table.columns, table.reasons);
        Ok((columns, array, reasons))
    }

    /// The study `nullspace analyze FILE ARGS...` runs (GIL released), for the CLI's
    /// analyze options in `args` (`--out` and `--quiet` excepted).
    fn analyze(&self, py: Python<'_>, args: Vec<String>) -> PyResult<Study> {
        // (`--out` is required by the command line and unused here: `Study.write` takes it)
        let argv = [
            "nullspace",
            "analyze",
            self.file.as_str(),
            "--out",
            "-",
            "--quiet",
        ]
        .into_iter()
        .map(String::from)
        .chain(args);
        let command_line = argv.clone().collect::<Vec<_>>().join(" ");
        let cli = nullspace_cli::args::Cli::try_parse_from(argv).map_err(|e| {
            // clap's first line, without its usage text
            let text = e.to_string();
            let first = text.lines().next().unwrap_or_default();
            to_py(
                py,
                CliError::Usage(first.trim_start_matches("error: ").to_string()),
            )
        })?;
        let request = nullspace_cli::analyze_request(&cli.command, command_line)
            .ok_or_else(|| to_py(py, CliError::Usage("not an analyze command".into())))?;
        let (d, file) = (&self.d, self.file.as_str());
        py.detach(|| Study::run(d, file, request))
            .map_err(|e| to_py(py, e))
    }
}
