//! How a planar arm is described: joints base to tip, each revolute or prismatic, and a task.

use core::fmt;

/// How a joint moves.
///
/// # Example
/// ```
/// use nullspace_core::{Joint, JointKind};
/// assert_eq!(Joint::prismatic(0.5).kind, JointKind::Prismatic);
/// assert_eq!(JointKind::Revolute.to_string(), "revolute");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum JointKind {
    /// The joint variable adds to the link's angle; `theta` is a constant offset \[rad\].
    Revolute,
    /// The joint variable adds to the link's length; `theta` is its fixed angle \[rad\].
    Prismatic,
}

impl fmt::Display for JointKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        })
    }
}

/// Parses the name the derive and the TOML key use; a refusal says what was meant where
/// it can tell (`"rotary"` → revolute).
///
/// # Example
/// ```
/// use nullspace_core::JointKind;
/// assert_eq!("prismatic".parse(), Ok(JointKind::Prismatic));
/// let e = "slider".parse::<JointKind>().unwrap_err();
/// assert_eq!(e.to_string(), "expected `revolute` or `prismatic` (a sliding joint is `prismatic`)");
/// ```
impl core::str::FromStr for JointKind {
    type Err = UnknownJointKind;
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        match name {
            "revolute" => Ok(JointKind::Revolute),
            "prismatic" => Ok(JointKind::Prismatic),
            _ => Err(UnknownJointKind {
                hint: match name {
                    "spherical" | "fixed" | "helical" | "cylindrical" => {
                        " (planar arms have revolute and prismatic joints)"
                    }
                    "rotary" | "hinge" | "r" | "R" => " (a rotating joint is `revolute`)",
                    "linear" | "slider" | "p" | "P" => " (a sliding joint is `prismatic`)",
                    _ => "",
                },
            }),
        }
    }
}

/// A name that is not a [`JointKind`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("expected `revolute` or `prismatic`{hint}")]
pub struct UnknownJointKind {
    /// What the name may have meant, as a parenthesis after a space, or "".
    pub hint: &'static str,
}

/// What the end effector must do.
///
/// # Example
/// ```
/// use nullspace_core::Task;
/// assert_eq!((Task::Position.dim(), Task::Pose.dim()), (2, 3));
/// assert_eq!(Task::Pose.to_string(), "pose");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum Task {
    /// Position (x, y): M = 2.
    Position,
    /// Position and orientation (x, y, φ): M = 3.
    Pose,
}

impl Task {
    /// The number of task coordinates M.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Task;
    /// assert_eq!(Task::Pose.dim(), 3);
    /// ```
    pub const fn dim(self) -> usize {
        match self {
            Task::Position => 2,
            Task::Pose => 3,
        }
    }
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Task::Position => "position",
            Task::Pose => "pose",
        })
    }
}

/// Parses the name the derive and the TOML key use.
///
/// # Example
/// ```
/// use nullspace_core::Task;
/// assert_eq!("pose".parse(), Ok(Task::Pose));
/// assert!("orientation".parse::<Task>().is_err());
/// ```
impl core::str::FromStr for Task {
    type Err = UnknownTask;
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        match name {
            "position" => Ok(Task::Position),
            "pose" => Ok(Task::Pose),
            _ => Err(UnknownTask),
        }
    }
}

/// A name that is not a [`Task`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("expected `position` (x, y) or `pose` (x, y, φ)")]
pub struct UnknownTask;

/// A link length or angle of a description that is compiled: folded into the code,
/// or read at run time from a field of the arm.
///
/// # Example
/// ```
/// use nullspace_core::{Joint, JointKind, Literal, Value};
/// let j = Joint { kind: JointKind::Revolute, a: Value::Param(0), theta: Value::Const(0.1) };
/// assert_eq!((j.a.literal(), j.theta.literal()), (None, Some(0.1)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A literal, folded at compile time.
    Const(f64),
    /// Runtime parameter k (the k-th field named by the description).
    Param(u16),
}

/// One planar Denavit–Hartenberg joint and the link after it, with values of type `V`:
/// numbers (`f64`, the runtime's `DhArm`) or [`Value`]s (a description to compile).
///
/// # Example
/// ```
/// use nullspace_core::{Joint, JointKind};
/// let offset = Joint::revolute(2.5).with_theta(0.1);
/// assert_eq!((offset.kind, offset.a, offset.theta), (JointKind::Revolute, 2.5, 0.1));
/// // The same joint as a description to compile: every value a literal.
/// assert_eq!(offset.map(nullspace_core::Value::Const).a, nullspace_core::Value::Const(2.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Joint<V = f64> {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Link length a \[m\] (for a prismatic joint, its length at zero extension).
    pub a: V,
    /// Constant angle offset (revolute) or fixed angle (prismatic) \[rad\], relative to the previous link.
    pub theta: V,
}

impl Joint<f64> {
    /// A revolute joint with link length `a` and no offset.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::{Joint, JointKind};
    /// assert_eq!(Joint::revolute(2.5), Joint { kind: JointKind::Revolute, a: 2.5, theta: 0.0 });
    /// ```
    pub const fn revolute(a: f64) -> Self {
        Self {
            kind: JointKind::Revolute,
            a,
            theta: 0.0,
        }
    }

    /// A prismatic joint with length `a` at zero extension, along the previous link.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::{Joint, JointKind};
    /// assert_eq!(Joint::prismatic(0.5), Joint { kind: JointKind::Prismatic, a: 0.5, theta: 0.0 });
    /// ```
    pub const fn prismatic(a: f64) -> Self {
        Self {
            kind: JointKind::Prismatic,
            a,
            theta: 0.0,
        }
    }

    /// The same joint with angle offset (revolute) or fixed angle (prismatic) `theta`.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Joint;
    /// let j = Joint::prismatic(1.0).with_theta(0.3);
    /// assert_eq!((j.a, j.theta), (1.0, 0.3));
    /// ```
    pub const fn with_theta(self, theta: f64) -> Self {
        Self { theta, ..self }
    }
}

impl<V> Joint<V> {
    /// The joint with `f` applied to both values, e.g. parameters replaced by numbers.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::{Joint, JointKind, Value};
    /// let described = Joint { kind: JointKind::Revolute, a: Value::Param(0), theta: Value::Const(0.0) };
    /// let params = [2.5];
    /// let j = described.map(|v| match v { Value::Const(c) => c, Value::Param(k) => params[k as usize] });
    /// assert_eq!(j, Joint::revolute(2.5));
    /// ```
    pub fn map<W>(self, mut f: impl FnMut(V) -> W) -> Joint<W> {
        Joint {
            kind: self.kind,
            a: f(self.a),
            theta: f(self.theta),
        }
    }
}
