//! An arm from typed parts: the one validation that both front ends go through, the TOML
//! reader ([`description::parse`](crate::description::parse)) and Python's keyword arms.
//! An error names the part it is about ([`Field`]); each front end places it in its own
//! terms: the TOML reader on the line and column of that part, Python as a keyword path.

use nullspace_codegen::spec::{ArmSpec, DhError, JointKind, JointSpec, MAX_JOINTS, Task, Value};

use crate::description::Description;

/// A joint's `a` or `theta`: a number, or the name of a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Number {
    /// A constant.
    Value(f64),
    /// A parameter's name (a field of the generated struct).
    Name(String),
}

/// One joint as given: the words of the TOML's `[[joint]]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct JointParts {
    /// `"revolute"` or `"prismatic"`.
    pub kind: String,
    /// The link length.
    pub a: Number,
    /// The offset or fixed angle (0 if not given).
    pub theta: Option<Number>,
    /// Joint limits, lower then upper (two numbers).
    pub limits: Option<Vec<f64>>,
}

/// An arm as given, before validation.
///
/// # Example
/// ```
/// use nullspace_interp::parts::{build, Field, JointParts, Number, Parts};
/// let joint = |a: f64| JointParts { kind: "revolute".into(), a: Number::Value(a), theta: None, limits: None };
/// let parts = Parts { joints: vec![joint(3.0), joint(2.5), joint(2.0)], ..Parts::default() };
/// assert_eq!(build(&parts).unwrap().spec.n(), 3);
///
/// let mut bad = parts.clone();
/// bad.joints[1].kind = "hinge".into();
/// let e = build(&bad).unwrap_err();
/// assert_eq!(e.field, Field::Kind(1));
/// assert!(e.to_string().starts_with("joints[1].kind: unknown joint kind `hinge`"));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parts {
    /// The struct name for generated code ("Arm" if not given).
    pub name: Option<String>,
    /// `"position"` (if not given) or `"pose"`.
    pub task: Option<String>,
    /// Base to tip.
    pub joints: Vec<JointParts>,
    /// Values of named parameters.
    pub parameters: Vec<(String, f64)>,
    /// What is maximised, as the derive's `#[arm(criterion = ...)]` reads it.
    pub criterion: Option<String>,
}

/// The part an error is about; it shows as a keyword path (`joints[1].a`, 0-based).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Field {
    /// `name`.
    Name,
    /// `task` (also for too few joints: the task sets how many are needed).
    Task,
    /// The whole of joint k.
    Joint(usize),
    /// Joint k's `kind`.
    Kind(usize),
    /// Joint k's `a`.
    A(usize),
    /// Joint k's `theta`.
    Theta(usize),
    /// Joint k's `limits`.
    Limits(usize),
    /// `criterion`.
    Criterion,
    /// The parameter of this name.
    Parameter(String),
    /// The value given for the parameter of this name.
    ParameterValue(String),
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Name => f.write_str("name"),
            Self::Task => f.write_str("task"),
            Self::Joint(k) => write!(f, "joints[{k}]"),
            Self::Kind(k) => write!(f, "joints[{k}].kind"),
            Self::A(k) => write!(f, "joints[{k}].a"),
            Self::Theta(k) => write!(f, "joints[{k}].theta"),
            Self::Limits(k) => write!(f, "joints[{k}].limits"),
            Self::Criterion => f.write_str("criterion"),
            Self::Parameter(p) | Self::ParameterValue(p) => write!(f, "parameters[{p:?}]"),
        }
    }
}

/// Why [`build`] refused the parts: which part, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct PartsError {
    /// The part.
    pub field: Field,
    /// What is wrong and how to fix it.
    pub message: String,
}

const LIMITS_HINT: &str =
    "`limits` takes two finite numbers, lower then upper: `limits = [-1.5, 2.0]`";

/// Validates `parts` into a description, reporting the first error (in the order the
/// parts are written: name, task, then joint by joint, the criterion, the parameters).
///
/// # Errors
/// [`PartsError`] naming the part.
pub fn build(parts: &Parts) -> Result<Description, PartsError> {
    let err = |field: Field, message: String| PartsError { field, message };
    let name = match &parts.name {
        None => "Arm".to_string(),
        Some(n) => {
            if !nullspace_codegen::is_identifier(n) {
                return Err(err(
                    Field::Name,
                    format!("`{n}` is not a Rust identifier: name the struct like `PaperArm`"),
                ));
            }
            n.clone()
        }
    };
    let task = match &parts.task {
        None => Task::Position,
        Some(t) => t
            .parse::<Task>()
            .map_err(|e| err(Field::Task, format!("unknown task `{t}`: {e}")))?,
    };

    let mut params: Vec<String> = Vec::new();
    let mut value = |v: &Number, field: Field| -> Result<Value, PartsError> {
        match v {
            Number::Value(x) => Ok(Value::Const(*x)),
            Number::Name(name) => {
                if !nullspace_codegen::is_identifier(name) {
                    return Err(err(
                        field,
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
    for (k, j) in parts.joints.iter().enumerate() {
        let kind = j.kind.parse::<JointKind>().map_err(|e| {
            err(
                Field::Kind(k),
                format!("unknown joint kind `{}`: {e}", j.kind),
            )
        })?;
        let a = value(&j.a, Field::A(k))?;
        let theta = match &j.theta {
            Some(t) => value(t, Field::Theta(k))?,
            None => Value::Const(0.0),
        };
        joints.push(JointSpec { kind, a, theta });
        limits.push(match j.limits.as_deref() {
            None => None,
            Some(&[lo, hi]) => Some((lo, hi)),
            Some(_) => return Err(err(Field::Limits(k), LIMITS_HINT.into())),
        });
    }
    // the shared rule (finite, lo < hi), placed on the joint's `limits`
    if let Err(e @ DhError::BadLimits { joint, .. }) = nullspace_runtime::check_limits(&limits) {
        return Err(err(Field::Limits(joint), format!("{e} ({LIMITS_HINT})")));
    }
    if limits.iter().all(Option::is_none) {
        limits.clear();
    }
    // The shared rules (nullspace_core::check), each error placed on what it names.
    if let Err(e) = nullspace_runtime::validate(task, &joints) {
        let field = match &e {
            DhError::TooManyJoints { .. } => Field::Joint(MAX_JOINTS),
            DhError::NonFiniteLength { joint, .. } => Field::A(*joint),
            DhError::NonFiniteAngle { joint, .. } => Field::Theta(*joint),
            _ => Field::Task,
        };
        let hint = match e {
            DhError::NoJoints | DhError::NotRedundant { .. } => " ([[joint]] tables, base to tip)",
            _ => "",
        };
        return Err(err(field, format!("{e}{hint}")));
    }

    // names in the criterion are parameters too (the parameters give their values)
    let keys: Vec<String> = parts.parameters.iter().map(|(k, _)| k.clone()).collect();
    let criterion = match &parts.criterion {
        None => Default::default(),
        Some(c) => criterion(c, &joints, &limits, &mut params, &keys)
            .map_err(|m| err(Field::Criterion, m))?,
    };
    let mut values = vec![None; params.len()];
    for (key, v) in &parts.parameters {
        let Some(k) = params.iter().position(|p| p == key) else {
            return Err(err(
                Field::Parameter(key.clone()),
                format!(
                    "parameter `{key}` is not used by any joint or the criterion{}",
                    if params.is_empty() {
                        String::new()
                    } else {
                        format!(" (the joints use: {})", params.join(", "))
                    }
                ),
            ));
        };
        if !v.is_finite() {
            return Err(err(
                Field::ParameterValue(key.clone()),
                format!("parameter `{key}` must be finite"),
            ));
        }
        values[k] = Some(*v);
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

/// The `criterion` string read as the derive reads `#[arm(criterion = ...)]`; names
/// other than measures are the description's parameters.
fn criterion(
    c: &str,
    joints: &[JointSpec],
    limits: &[Option<(f64, f64)>],
    params: &mut Vec<String>,
    keys: &[String],
) -> Result<nullspace_codegen::spec::Criterion, String> {
    // bounded before the parser recurses into it (a 10 000-deep nesting overflowed the stack)
    let shown = shorten(c);
    let tokens: proc_macro2::TokenStream = c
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
