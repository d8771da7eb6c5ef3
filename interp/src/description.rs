//! An arm described in TOML, in the vocabulary of the derive's attributes, validated
//! into the codegen's [`ArmSpec`]; every error carries its line and column.
//!
//! ```toml
//! name = "PaperArm"      # the struct `codegen` writes (default "Arm")
//! task = "position"      # or "pose"
//!
//! [[joint]]
//! kind = "revolute"      # or "prismatic"
//! a = 3.0                # link length: a number, or the name of a parameter
//! theta = 0.0            # offset or fixed angle (default 0)
//!
//! limits = [-2.0, 2.0]  # joint limits (lo, hi), read by the joint-limit criteria
//!
//! [parameters]           # values of named parameters (fields of the struct)
//! l2 = 2.5
//! ```
//!
//! A top-level `criterion = "inverse_condition"` (any expression the derive's
//! `#[arm(criterion = ...)]` takes, as a string) chooses what is maximised.
//!
//! The TOML is read into [`Parts`], validated by [`parts::build`] (as Python's keyword
//! arms are), and an error placed on the line and column of the part it names.

use std::collections::BTreeMap;
use std::ops::Range;

use nullspace_codegen::spec::{ArmSpec, Value};

use crate::parts::{self, Field, JointParts, Number, Parts};
use serde::Deserialize;
use toml::Spanned;

/// A description error: where, and what.
///
/// # Example
/// ```
/// let e = nullspace_interp::description::parse("arm.toml", "task = \"pose\"\n").unwrap_err();
/// assert_eq!(e.to_string(), format!("arm.toml:1:8: {}", e.message));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct DescriptionError {
    /// The file, as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong and how to fix it.
    pub message: String,
}

/// A validated description.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// assert_eq!((d.name.as_str(), d.spec.n()), ("Arm", 3));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// The struct name for generated code.
    pub name: String,
    /// The spec the derive would build from the same attributes.
    pub spec: ArmSpec,
    /// The value of each parameter, in `spec.params` order; `None` if not given.
    pub values: Vec<Option<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<Spanned<String>>,
    task: Option<Spanned<String>>,
    #[serde(default)]
    joint: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    parameters: BTreeMap<Spanned<String>, Spanned<f64>>,
    criterion: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    kind: Spanned<String>,
    a: Spanned<Number>,
    theta: Option<Spanned<Number>>,
    limits: Option<Spanned<Vec<f64>>>,
}

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Number;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or the name of a parameter as a string")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Number, E> {
                Ok(Number::Value(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Number, E> {
                Ok(Number::Value(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<Number, E> {
                Ok(Number::Name(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Parses and validates `text` (the contents of `file`); reports the first error, on the
/// line and column of what it is about.
///
/// # Example
/// ```
/// let d = nullspace_interp::description::parse("arm.toml", r#"
/// [[joint]]
/// kind = "revolute"
/// a = 3.0
/// [[joint]]
/// kind = "revolute"
/// a = "l2"
/// [[joint]]
/// kind = "revolute"
/// a = 2.0
/// [parameters]
/// l2 = 2.5
/// "#).unwrap();
/// assert_eq!((d.spec.n(), d.spec.params.clone(), d.values.clone()), (3, vec!["l2".to_string()], vec![Some(2.5)]));
///
/// let e = nullspace_interp::description::parse("arm.toml", "[[joint]]\nkind = \"revolut\"\na = 1.0\n").unwrap_err();
/// assert_eq!((e.line, e.column), (2, 8));
/// ```
pub fn parse(file: &str, text: &str) -> Result<Description, DescriptionError> {
    let at = |span: Range<usize>, message: String| {
        let (line, column) = line_column(text, span.start);
        DescriptionError {
            file: file.to_string(),
            line,
            column,
            message,
        }
    };
    let raw: Raw = toml::from_str(text).map_err(|e| {
        let message = e.message().to_string();
        at(e.span().unwrap_or(0..0), message)
    })?;
    let parts = Parts {
        name: raw.name.as_ref().map(|n| n.get_ref().clone()),
        task: raw.task.as_ref().map(|t| t.get_ref().clone()),
        joints: raw
            .joint
            .iter()
            .map(|j| {
                let j = j.get_ref();
                JointParts {
                    kind: j.kind.get_ref().clone(),
                    a: j.a.get_ref().clone(),
                    theta: j.theta.as_ref().map(|t| t.get_ref().clone()),
                    limits: j.limits.as_ref().map(|l| l.get_ref().clone()),
                }
            })
            .collect(),
        parameters: raw
            .parameters
            .iter()
            .map(|(k, v)| (k.get_ref().clone(), *v.get_ref()))
            .collect(),
        criterion: raw.criterion.as_ref().map(|c| c.get_ref().clone()),
    };
    parts::build(&parts).map_err(|e| at(span_of(&raw, &e.field), e.message))
}

/// The bytes of a description file as text, or where they stop being UTF-8.
///
/// # Errors
/// [`DescriptionError`] at the line and column of the first byte that is not UTF-8.
///
/// # Example
/// ```
/// use nullspace_interp::description::decode;
/// assert_eq!(decode("arm.toml", b"task = \"pose\"\n").unwrap(), "task = \"pose\"\n");
/// let e = decode("arm.toml", b"a = 1\nb = \"\xff\"\n").unwrap_err();
/// assert_eq!(e.to_string(), "arm.toml:2:6: the file is not UTF-8 text: byte 0xff at byte offset 11");
/// ```
pub fn decode<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str, DescriptionError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        // the valid part is text, so its lines and columns count as the editor's
        let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let (line, column) = line_column(valid, at);
        DescriptionError {
            file: file.to_string(),
            line,
            column,
            message: format!(
                "the file is not UTF-8 text: byte {:#04x} at byte offset {at}",
                bytes[at]
            ),
        }
    })
}

/// Where in the text `field` is written (where it would be, if it is not).
fn span_of(raw: &Raw, field: &Field) -> Range<usize> {
    let joint = |k: usize| raw.joint.get(k);
    let whole = |k: usize| joint(k).map_or(0..0, Spanned::span);
    match field {
        Field::Name => raw.name.as_ref().map_or(0..0, Spanned::span),
        Field::Task => raw.task.as_ref().map_or(0..0, Spanned::span),
        Field::Criterion => raw.criterion.as_ref().map_or(0..0, Spanned::span),
        Field::Joint(k) => whole(*k),
        Field::Kind(k) => joint(*k).map_or(0..0, |j| j.get_ref().kind.span()),
        Field::A(k) => joint(*k).map_or(0..0, |j| j.get_ref().a.span()),
        Field::Theta(k) => joint(*k)
            .and_then(|j| j.get_ref().theta.as_ref().map(Spanned::span))
            .unwrap_or_else(|| whole(*k)),
        Field::Limits(k) => joint(*k)
            .and_then(|j| j.get_ref().limits.as_ref().map(Spanned::span))
            .unwrap_or_default(),
        Field::Parameter(p) | Field::ParameterValue(p) => raw
            .parameters
            .iter()
            .find(|(key, _)| key.get_ref() == p)
            .map_or(0..0, |(key, v)| {
                if matches!(field, Field::Parameter(_)) {
                    key.span()
                } else {
                    v.span()
                }
            }),
    }
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

impl Description {
    /// Every parameter's value, or the name of the first one without a value.
    ///
    /// # Example
    /// ```
    /// let d = nullspace_interp::description::parse("arm.toml",
    ///     &format!("{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n", "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(2))).unwrap();
    /// assert_eq!(d.parameter_values(), Err("l3".to_string())); // no [parameters] value
    /// ```
    pub fn parameter_values(&self) -> Result<Vec<f64>, String> {
        self.values
            .iter()
            .zip(&self.spec.params)
            .map(|(v, name)| v.ok_or_else(|| name.clone()))
            .collect()
    }

    /// The joints with every parameter replaced by its value (`values` in `spec.params` order).
    ///
    /// # Example
    /// ```
    /// let d = nullspace_interp::description::parse("arm.toml",
    ///     &format!("{}[[joint]]\nkind = \"revolute\"\na = \"l3\"\n", "[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(2))).unwrap();
    /// assert_eq!(d.joints_with(&[2.0])[2].a, 2.0);
    /// ```
    pub fn joints_with(&self, values: &[f64]) -> Vec<nullspace_runtime::Joint> {
        // (a parameter without a value reads as NaN; the commands refuse those first)
        let v = |x: Value| match x {
            Value::Const(c) => c,
            Value::Param(k) => values.get(k as usize).copied().unwrap_or(f64::NAN),
        };
        self.spec.joints.iter().map(|j| j.map(v)).collect()
    }
}

/// The description as TOML that [`parse`] reads back to the same description.
///
/// # Example
/// ```
/// let text = "name = \"Two\"\ntask = \"position\"\ncriterion = \"inverse_condition\"\n\n[[joint]]\nkind = \"revolute\"\na = 1.0\n\n[[joint]]\nkind = \"prismatic\"\na = \"l\"\ntheta = 0.5\nlimits = [0.0, 1.0]\n\n[[joint]]\nkind = \"revolute\"\na = 1.0\n\n[parameters]\nl = 0.5\n";
/// let d = nullspace_interp::description::parse("arm.toml", text).unwrap();
/// let again = nullspace_interp::description::to_toml(&d);
/// assert_eq!(nullspace_interp::description::parse("arm.toml", &again).unwrap(), d);
/// ```
pub fn to_toml(d: &Description) -> String {
    use std::fmt::Write as _;
    // a TOML basic string: JSON's escapes are TOML's
    let quoted = |s: &str| serde_json::to_string(s).unwrap_or_default();
    let value = |v: Value| match v {
        Value::Const(c) => format!("{c:?}"),
        Value::Param(k) => quoted(&d.spec.params[usize::from(k)]),
    };
    let mut s = String::new();
    let _ = writeln!(s, "name = {}", quoted(&d.name));
    let _ = writeln!(s, "task = {}", quoted(&d.spec.task.to_string()));
    if d.spec.criterion != Default::default() {
        let criterion = d.spec.criterion.with_names(&d.spec.params).to_string();
        let _ = writeln!(s, "criterion = {}", quoted(&criterion));
    }
    for (k, j) in d.spec.joints.iter().enumerate() {
        let _ = write!(
            s,
            "\n[[joint]]\nkind = {}\na = {}\n",
            quoted(&j.kind.to_string()),
            value(j.a)
        );
        if j.theta != Value::Const(0.0) {
            let _ = writeln!(s, "theta = {}", value(j.theta));
        }
        if let Some((lo, hi)) = d.spec.limit(k) {
            let _ = writeln!(s, "limits = [{lo:?}, {hi:?}]");
        }
    }
    let given: Vec<(&String, f64)> = d
        .spec
        .params
        .iter()
        .zip(&d.values)
        .filter_map(|(p, v)| v.map(|v| (p, v)))
        .collect();
    if !given.is_empty() {
        s.push_str("\n[parameters]\n");
        for (p, v) in given {
            let _ = writeln!(s, "{} = {v:?}", quoted(p));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: &str = "[[joint]]\nkind = \"revolute\"\na = 1.0\n";

    /// Each part an error can name lands on the line and column where it is written,
    /// with the message `parts::build` gives for it.
    #[test]
    fn each_field_is_placed_where_it_is_written() {
        let cases: Vec<(String, Field, (usize, usize))> = vec![
            (
                format!("name = \"a b\"\n{}", R.repeat(3)),
                Field::Name,
                (1, 8),
            ),
            (
                format!("task = \"up\"\n{}", R.repeat(3)),
                Field::Task,
                (1, 8),
            ),
            (R.to_string(), Field::Task, (1, 1)), // not redundant, no `task` written
            (
                format!("{R}{R}[[joint]]\nkind = \"hinge\"\na = 1.0\n"),
                Field::Kind(2),
                (8, 8),
            ),
            (
                format!("{R}[[joint]]\nkind = \"revolute\"\na = \"1x\"\n{R}"),
                Field::A(1),
                (6, 5),
            ),
            (format!("{R}{R}{R}theta = nan\n"), Field::Theta(2), (10, 9)),
            (
                format!("{R}{R}{R}limits = [1.0]\n"),
                Field::Limits(2),
                (10, 10),
            ),
            (
                format!("{R}limits = [2.0, 1.0]\n{R}{R}"),
                Field::Limits(0),
                (4, 10),
            ),
            (R.repeat(17), Field::Joint(16), (49, 1)),
            (
                format!("criterion = \"q[9]\"\n{}", R.repeat(3)),
                Field::Criterion,
                (1, 13),
            ),
            (
                format!("{}[parameters]\nzz = 1.0\n", R.repeat(3)),
                Field::Parameter("zz".into()),
                (11, 1),
            ),
            (
                format!("{R}{R}[[joint]]\nkind = \"revolute\"\na = \"l\"\n[parameters]\nl = inf\n"),
                Field::ParameterValue("l".into()),
                (11, 5),
            ),
        ];
        for (text, field, (line, column)) in cases {
            let e = parse("arm.toml", &text).unwrap_err();
            assert_eq!((e.line, e.column), (line, column), "{field}: {e}\n{text}");
            // and the error is about that field: its span starts there
            let raw: Raw = toml::from_str(&text).unwrap();
            assert_eq!(span_of(&raw, &field).start, {
                let mut at = 0;
                for (k, l) in text.split_inclusive('\n').enumerate() {
                    if k + 1 == line {
                        at += l.char_indices().nth(column - 1).map_or(0, |(b, _)| b);
                        break;
                    }
                    at += l.len();
                }
                at
            });
        }
    }
}
