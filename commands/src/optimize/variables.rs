//! The design variables of `optimize`: a link length `aK`, an offset `thetaK` (K the
//! joint's 1-based place, as in the TOML) or a parameter of the description, each with
//! its bounds.

use nullspace_codegen::spec::Value;
use nullspace_interp::description::Description;

use crate::error::Error;

/// What a variable sets in the description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    /// Joint k's link length a (0-based k).
    Length(usize),
    /// Joint k's offset θ (0-based k).
    Offset(usize),
    /// The description's parameter k (0-based, `spec.params` order).
    Parameter(usize),
}

/// One design variable and its bounds.
///
/// # Example
/// ```
/// use nullspace_commands::optimize::{Knob, Variable};
/// let d = nullspace_interp::description::parse("arm.toml",
///     &"[[joint]]\nkind = \"revolute\"\na = 1.0\n".repeat(3)).unwrap();
/// let v = Variable::parse(&d, "a2=1.5:3.5").unwrap();
/// assert_eq!((v.knob, v.lo, v.hi), (Knob::Length(1), 1.5, 3.5));
/// let e = Variable::parse(&d, "a4=1:2").unwrap_err();
/// assert_eq!(e.to_string(), "vary: `a4`: the arm has joints 1 to 3");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// As given: `a2`, `theta3` or a parameter's name.
    pub name: String,
    /// What it sets.
    pub knob: Knob,
    /// Smallest value.
    pub lo: f64,
    /// Largest value.
    pub hi: f64,
}

impl Variable {
    /// `NAME=LO:HI`, checked against the description: a joint that exists, a parameter it
    /// has, finite bounds with LO < HI.
    ///
    /// # Errors
    /// [`Error::Invalid`] (`vary`) saying what is wrong.
    pub fn parse(d: &Description, text: &str) -> Result<Self, Error> {
        let bad = |m: String| Error::invalid("vary", m);
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| bad(format!("`{text}`: give NAME=LO:HI, as in a2=1.5:3.5")))?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| bad(format!("`{range}`: give the bounds as LO:HI")))?;
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("`{name}`: `{s}` is not a finite number")))
        };
        Self::new(d, name.trim(), number(lo)?, number(hi)?)
    }

    /// A variable from its parts, as Python gives them: the name checked against the
    /// description, finite bounds with `lo` < `hi`.
    ///
    /// # Errors
    /// [`Error::Invalid`] (`vary`) saying what is wrong.
    pub fn new(d: &Description, name: &str, lo: f64, hi: f64) -> Result<Self, Error> {
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(Error::invalid(
                "vary",
                format!("`{name}`: the bounds {lo} and {hi} must be finite"),
            ));
        }
        if lo >= hi {
            return Err(Error::invalid(
                "vary",
                format!("`{name}`: LO ({lo}) must be below HI ({hi})"),
            ));
        }
        Ok(Self {
            name: name.to_string(),
            knob: knob(d, name)?,
            lo,
            hi,
        })
    }

    /// The value at `u` ∈ [0, 1] of the way from `lo` to `hi`.
    pub fn at(&self, u: f64) -> f64 {
        self.lo + (self.hi - self.lo) * u
    }
}

/// The knob a name turns: `aK`, `thetaK`, or a parameter.
fn knob(d: &Description, name: &str) -> Result<Knob, Error> {
    let n = d.spec.n();
    let joint = |rest: &str| -> Option<Result<usize, Error>> {
        let k: usize = rest.parse().ok()?;
        Some(if (1..=n).contains(&k) {
            Ok(k - 1)
        } else {
            Err(Error::invalid(
                "vary",
                format!("`{name}`: the arm has joints 1 to {n}"),
            ))
        })
    };
    if let Some(k) = d.spec.params.iter().position(|p| p == name) {
        return Ok(Knob::Parameter(k));
    }
    if let Some(k) = name.strip_prefix("theta").and_then(joint) {
        return k.map(Knob::Offset);
    }
    if let Some(k) = name.strip_prefix('a').and_then(joint) {
        return k.map(Knob::Length);
    }
    let params = if d.spec.params.is_empty() {
        String::new()
    } else {
        format!(" or a parameter ({})", d.spec.params.join(", "))
    };
    Err(Error::invalid(
        "vary",
        format!("`{name}`: name a link length aK, an offset thetaK{params}"),
    ))
}

/// The description with each variable set to its value (a length or offset given as a
/// parameter becomes a constant, as `sweep --link` makes it).
///
/// # Errors
/// [`Error::Invalid`] (`vary`) when two variables set the same thing.
pub fn apply(d: &Description, vars: &[Variable], x: &[f64]) -> Result<Description, Error> {
    let mut out = d.clone();
    for (i, (v, &value)) in vars.iter().zip(x).enumerate() {
        if vars[..i].iter().any(|w| w.knob == v.knob) {
            return Err(Error::invalid(
                "vary",
                format!("`{}` is given twice", v.name),
            ));
        }
        match v.knob {
            Knob::Length(k) => out.spec.joints[k].a = Value::Const(value),
            Knob::Offset(k) => out.spec.joints[k].theta = Value::Const(value),
            Knob::Parameter(k) => out.values[k] = Some(value),
        }
    }
    Ok(out)
}
