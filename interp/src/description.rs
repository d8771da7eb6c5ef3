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

use std::collections::BTreeMap;
use std::ops::Range;

use nullspace_codegen::spec::{ArmSpec, DhError, JointKind, JointSpec, MAX_JOINTS, Task, Value};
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
    a: Spanned<RawValue>,
    theta: Option<Spanned<RawValue>>,
    limits: Option<Spanned<Vec<f64>>>,
}

enum RawValue {
    Number(f64),
    Name(String),
}

impl<'de> Deserialize<'de> for RawValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = RawValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or the name of a parameter as a string")
            }
            fn visit_f64<E>(self, v: f64) -> Result<RawValue, E> {
                Ok(RawValue::Number(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<RawValue, E> {
                Ok(RawValue::Number(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<RawValue, E> {
                Ok(RawValue::Name(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Parses and validates `text` (the contents of `file`); reports the first error.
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

    let name = match &raw.name {
        None => "Arm".to_string(),
        Some(n) => {
            if syn::parse_str::<syn::Ident>(n.get_ref()).is_err() {
                return Err(at(
                    n.span(),
                    format!(
                        "`{}` is not a Rust identifier: name the struct like `PaperArm`",
                        n.get_ref()
                    ),
                ));
            }
            n.get_ref().clone()
        }
    };
    let task = match &raw.task {
        None => Task::Position,
        Some(t) => t
            .get_ref()
            .parse::<Task>()
            .map_err(|e| at(t.span(), format!("unknown task `{}`: {e}", t.get_ref())))?,
    };
    let task_span = raw.task.as_ref().map_or(0..0, |t| t.span());

    let mut params: Vec<String> = Vec::new();
    let mut value = |v: &Spanned<RawValue>| -> Result<Value, DescriptionError> {
        match v.get_ref() {
            RawValue::Number(x) => Ok(Value::Const(*x)),
            RawValue::Name(name) => {
                if syn::parse_str::<syn::Ident>(name).is_err() {
                    return Err(at(
                        v.span(),
                        format!(
                            "parameter name `{name}` is not a Rust identifier (it becomes a struct field)"
                        ),
                    ));
                }
                let k = params.iter().position(|p| p == name).unwrap_or_else(|| {
                    params.push(name.clone());
                    params.len() - 1
                });
                Ok(Value::Param(k as u16))
            }
        }
    };
    let mut joints = Vec::new();
    let mut limits = Vec::new();
    for j in &raw.joint {
        let j = j.get_ref();
        let kind = j.kind.get_ref().parse::<JointKind>().map_err(|e| {
            at(
                j.kind.span(),
                format!("unknown joint kind `{}`: {e}", j.kind.get_ref()),
            )
        })?;
        let a = value(&j.a)?;
        let theta = match &j.theta {
            Some(t) => value(t)?,
            None => Value::Const(0.0),
        };
        joints.push(JointSpec { kind, a, theta });
        limits.push(match &j.limits {
            None => None,
            Some(l) => match l.get_ref().as_slice() {
                &[lo, hi] => Some((lo, hi)),
                _ => return Err(at(l.span(), LIMITS_HINT.into())),
            },
        });
    }
    // the shared rule (finite, lo < hi), placed on the joint's `limits`
    if let Err(e @ DhError::BadLimits { joint, .. }) = nullspace_runtime::check_limits(&limits) {
        let span = raw.joint[joint]
            .get_ref()
            .limits
            .as_ref()
            .map(Spanned::span);
        return Err(at(span.unwrap_or_default(), format!("{e} ({LIMITS_HINT})")));
    }
    if limits.iter().all(Option::is_none) {
        limits.clear();
    }
    // The shared rules (nullspace_core::check), each error placed on what it names.
    if let Err(e) = nullspace_runtime::validate(task, &joints) {
        let joint_span = |k: usize| raw.joint[k].span();
        let span = match &e {
            DhError::TooManyJoints { .. } => joint_span(MAX_JOINTS),
            DhError::NonFiniteLength { joint, .. } => raw.joint[*joint].get_ref().a.span(),
            DhError::NonFiniteAngle { joint, .. } => raw.joint[*joint]
                .get_ref()
                .theta
                .as_ref()
                .map_or(joint_span(*joint), |t| t.span()),
            _ => task_span,
        };
        let hint = match e {
            DhError::NoJoints | DhError::NotRedundant { .. } => " ([[joint]] tables, base to tip)",
            _ => "",
        };
        return Err(at(span, format!("{e}{hint}")));
    }

    // names in the criterion are parameters too (the [parameters] table gives their values)
    let keys: Vec<String> = raw.parameters.keys().map(|k| k.get_ref().clone()).collect();
    let criterion = match &raw.criterion {
        None => Default::default(),
        Some(c) => {
            criterion(c, &joints, &limits, &mut params, &keys).map_err(|m| at(c.span(), m))?
        }
    };
    let mut values = vec![None; params.len()];
    for (key, v) in &raw.parameters {
        let Some(k) = params.iter().position(|p| p == key.get_ref()) else {
            return Err(at(
                key.span(),
                format!(
                    "parameter `{}` is not used by any joint or the criterion{}",
                    key.get_ref(),
                    if params.is_empty() {
                        String::new()
                    } else {
                        format!(" (the joints use: {})", params.join(", "))
                    }
                ),
            ));
        };
        if !v.get_ref().is_finite() {
            return Err(at(
                v.span(),
                format!("parameter `{}` must be finite", key.get_ref()),
            ));
        }
        values[k] = Some(*v.get_ref());
    }
    Ok(Description {
        name,
        spec: ArmSpec {
            task,
            joints,
            params,
            criterion,
            limits,
        },
        values,
    })
}

const LIMITS_HINT: &str =
    "`limits` takes two finite numbers, lower then upper: `limits = [-1.5, 2.0]`";

/// The `criterion` string read as the derive reads `#[arm(criterion = ...)]`; names
/// other than measures are the description's parameters.
fn criterion(
    c: &Spanned<String>,
    joints: &[JointSpec],
    limits: &[Option<(f64, f64)>],
    params: &mut Vec<String>,
    keys: &[String],
) -> Result<nullspace_codegen::spec::Criterion, String> {
    // bounded before the parser recurses into it (a 10 000-deep nesting overflowed the stack)
    let shown = shorten(c.get_ref());
    let tokens: proc_macro2::TokenStream = c
        .get_ref()
        .parse()
        .map_err(|e| format!("criterion `{shown}` is not an expression: {e}"))?;
    nullspace_codegen::criterion::check_size(&tokens)
        .map_err(|m| format!("criterion `{shown}`: {m}"))?;
    let expr: syn::Expr = syn::parse2(tokens)
        .map_err(|e| format!("criterion `{shown}` is not an expression: {e}"))?;
    let mut known: Vec<String> = params.clone();
    known.extend(keys.iter().filter(|k| !params.contains(k)).cloned());
    let mut field = |id: &syn::Ident| {
        let name = id.to_string();
        if let Some(k) = params.iter().position(|p| *p == name) {
            return Some(k);
        }
        keys.contains(&name).then(|| {
            params.push(name);
            params.len() - 1
        })
    };
    let parsed = nullspace_codegen::criterion::parse(&expr, joints.len(), &mut field, &known)
        .map_err(|errors| {
            let all: Vec<String> = errors.iter().map(ToString::to_string).collect();
            format!("criterion `{shown}`: {}", all.join("; "))
        })?;
    parsed
        .check(joints.len(), limits, params.len())
        .map_err(|e| format!("criterion `{shown}`: {e}"))?;
    Ok(parsed)
}

/// The criterion as an error quotes it: whole up to 80 characters, else its ends.
fn shorten(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    if chars.len() <= 80 {
        return s.to_string();
    }
    let head: String = chars[..40].iter().collect();
    let tail: String = chars[chars.len() - 20..].iter().collect();
    format!("{head} … {tail}")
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
