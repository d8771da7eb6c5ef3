//! The vocabulary of criteria, without allocation: the built-in measures, the
//! functions and operators an expression may use, and the postfix steps that
//! carry an expression into `no_std` code.

/// A built-in measure: the terms a criterion expression can name.
///
/// The singular-value measures are those of J for a position task and of J's
/// position rows J_xy for a pose task (the orientation row has other units).
///
/// # Example
/// ```
/// use nullspace_core::Measure;
/// assert_eq!(Measure::from_name("inverse_condition"), Some(Measure::InverseCondition));
/// assert!(Measure::JointLimits.needs_limits());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Measure {
    /// Yoshikawa's manipulability sqrt(det(J Jᵀ)) (Eq. 15), the default.
    Manipulability,
    /// σ_min/σ_max of J (of J_xy for a pose task), in [0, 1].
    InverseCondition,
    /// σ_min of J (of J_xy for a pose task).
    MinSingularValue,
    /// Liégeois's −Σ((θᵢ − θ̄ᵢ)/(hiᵢ − loᵢ))² over the joints with limits, θ̄ the midpoint.
    JointLimits,
    /// −Σ (hiᵢ − loᵢ)²/(4(hiᵢ − θᵢ)(θᵢ − loᵢ)), −1 per joint at the midpoint and
    /// unbounded below toward a limit (Zghal et al.); not finite at or beyond one.
    JointLimitBarrier,
}

impl Measure {
    /// Every measure, in the order the docs list them.
    pub const ALL: [Measure; 5] = [
        Measure::Manipulability,
        Measure::InverseCondition,
        Measure::MinSingularValue,
        Measure::JointLimits,
        Measure::JointLimitBarrier,
    ];

    /// The name an expression uses for it.
    ///
    /// # Example
    /// ```
    /// assert_eq!(nullspace_core::Measure::JointLimitBarrier.name(), "joint_limit_barrier");
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            Measure::Manipulability => "manipulability",
            Measure::InverseCondition => "inverse_condition",
            Measure::MinSingularValue => "min_singular_value",
            Measure::JointLimits => "joint_limits",
            Measure::JointLimitBarrier => "joint_limit_barrier",
        }
    }

    /// The measure of that name.
    pub fn from_name(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether it reads the joints' limits.
    pub const fn needs_limits(self) -> bool {
        matches!(self, Measure::JointLimits | Measure::JointLimitBarrier)
    }
}

/// Its name, as an expression writes it.
impl core::fmt::Display for Measure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A function a criterion expression can apply (as a Rust method: `x.sqrt()`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    /// √x.
    Sqrt,
    /// sin x.
    Sin,
    /// cos x.
    Cos,
    /// eˣ.
    Exp,
    /// ln x.
    Ln,
}

impl Function {
    /// Every function.
    pub const ALL: [Function; 5] = [
        Function::Sqrt,
        Function::Sin,
        Function::Cos,
        Function::Exp,
        Function::Ln,
    ];

    /// Its method name.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Function;
    /// assert_eq!(Function::from_name("ln"), Some(Function::Ln));
    /// assert_eq!(Function::Ln.name(), "ln");
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            Function::Sqrt => "sqrt",
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Exp => "exp",
            Function::Ln => "ln",
        }
    }

    /// The function of that method name.
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// a + b.
    Add,
    /// a − b.
    Sub,
    /// a · b.
    Mul,
    /// a / b.
    Div,
}

/// One step of a criterion in postfix order, with no allocation: how the derive
/// writes a criterion into `no_std` code (`Criterion::postfix` and `Criterion::from_postfix`, with the `alloc` feature).
///
/// # Example
/// ```
/// use nullspace_core::{Criterion, Measure, Op};
/// let c = Criterion::Measure(Measure::Manipulability) - Criterion::Joint(1).powi(2);
/// let ops = c.postfix();
/// assert_eq!(ops[1], Op::Joint(1));
/// assert_eq!(Criterion::from_postfix(&ops), Some(c));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// Push a number.
    Const(f64),
    /// Push θᵢ.
    Joint(usize),
    /// Push parameter k.
    Param(usize),
    /// Push a measure.
    Measure(Measure),
    /// Negate the top.
    Neg,
    /// Combine the top two (the lower one is the left operand).
    Binary(BinOp),
    /// Raise the top to an integer power.
    Powi(i32),
    /// Apply a function to the top.
    Call(Function),
}
