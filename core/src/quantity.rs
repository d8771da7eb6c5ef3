//! The table of what a `PlanarArm` computes, kept as data (as egg keeps its rewrite
//! rules): code generation, the fallback impl, the interpreter, the comparison with
//! the reference and the safe layer iterate it instead of listing quantities by hand.
//!
//! Adding a quantity: a variant and its row in [`Quantity::info`] here, its
//! expressions in the codegen's model, its reference value and its trait method in the
//! runtime. Every exhaustive `match` on [`Quantity`] then tells the compiler what is left.

/// A dimension of a quantity's shape, resolved for an arm by [`Dim::of`].
///
/// # Example
/// ```
/// use nullspace_core::Dim;
/// assert_eq!([Dim::One, Dim::N, Dim::M, Dim::R].map(|d| d.of(4, 3)), [1, 4, 3, 1]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dim {
    /// 1.
    One,
    /// The number of joints n.
    N,
    /// The number of task coordinates m.
    M,
    /// The redundancy r = n − m.
    R,
}

impl Dim {
    /// The size for an arm with `n` joints and `m` task coordinates.
    ///
    /// # Example
    /// ```
    /// assert_eq!(nullspace_core::Dim::R.of(7, 2), 5);
    /// ```
    pub const fn of(self, n: usize, m: usize) -> usize {
        match self {
            Dim::One => 1,
            Dim::N => n,
            Dim::M => m,
            Dim::R => n - m,
        }
    }
}

/// `count` matrices of `rows` × `cols`, flattened row-major, one matrix after another.
/// A scalar is 1 × 1 × 1, a vector 1 × len × 1.
///
/// # Example
/// ```
/// use nullspace_core::Quantity;
/// // ∇²F_i of a 3-joint position arm: two 3×3 Hessians.
/// assert_eq!(Quantity::TaskHessians.shape().len(3, 2), 18);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shape {
    /// How many matrices (more than one only for the task Hessians).
    pub count: Dim,
    /// Rows of each.
    pub rows: Dim,
    /// Columns of each.
    pub cols: Dim,
}

impl Shape {
    const fn new(count: Dim, rows: Dim, cols: Dim) -> Self {
        Self { count, rows, cols }
    }

    /// The number of scalars.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// assert_eq!(Quantity::NullBasis.shape().len(5, 2), 15);
    /// ```
    pub const fn len(&self, n: usize, m: usize) -> usize {
        self.count.of(n, m) * self.rows.of(n, m) * self.cols.of(n, m)
    }

    /// Whether it is one number.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// assert!(Quantity::Manipulability.shape().is_scalar());
    /// ```
    pub const fn is_scalar(&self) -> bool {
        matches!(
            (self.count, self.rows, self.cols),
            (Dim::One, Dim::One, Dim::One)
        )
    }
}

/// One quantity that generated code (and the reference) computes.
///
/// The order is the trait's: methods returning several quantities take them in this
/// order, as a tuple.
///
/// # Example
/// ```
/// use nullspace_core::Quantity;
/// let g = Quantity::OptimalityConstraint;
/// assert_eq!((g.name(), g.symbol(), g.equation()), ("optimality_constraint", "g = Zᵀ∇H", Some(7)));
/// // g and y come from one method, as a tuple
/// assert_eq!(Quantity::ConstraintJacobian.method(), g.method());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Quantity {
    /// f(θ).
    Position,
    /// J = ∂f/∂θ.
    Jacobian,
    /// ∇²F_i, one n×n Hessian per task coordinate.
    TaskHessians,
    /// D = det(J Jᵀ).
    DetJjt,
    /// Yoshikawa's w = sqrt(D) (the paper's H).
    Manipulability,
    /// ∇w.
    ManipulabilityGradient,
    /// ∇²w.
    ManipulabilityHessian,
    /// The criterion H(θ) being maximised (Eq. 5): manipulability unless chosen.
    Criterion,
    /// Its gradient (Eq. 6).
    CriterionGradient,
    /// Its Hessian (Eq. 10).
    CriterionHessian,
    /// Z of Eq. 11.
    NullBasis,
    /// det(J_m)·Z, smooth.
    AdjugateNullBasis,
    /// g = Z_adjᵀ∇H.
    OptimalityConstraint,
    /// y = ∂g/∂θ.
    ConstraintJacobian,
    /// Z_adjᵀ B Z_adj, the reduced Hessian in the adjugate basis.
    AdjugateReducedHessian,
}

/// What the table says of one quantity.
struct Info {
    name: &'static str,
    method: &'static str,
    symbol: &'static str,
    equation: Option<u8>,
    shape: Shape,
    bundle: bool,
}

const fn info(
    name: &'static str,
    method: &'static str,
    symbol: &'static str,
    equation: Option<u8>,
    shape: Shape,
    bundle: bool,
) -> Info {
    Info {
        name,
        method,
        symbol,
        equation,
        shape,
        bundle,
    }
}

use Dim::{M, N, One, R};

/// One `rows` × `cols` matrix.
const fn mat(rows: Dim, cols: Dim) -> Shape {
    Shape::new(One, rows, cols)
}

impl Quantity {
    /// Every quantity, in the trait's order.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// assert!(Quantity::ALL.windows(2).all(|w| w[0] < w[1]));
    /// ```
    pub const ALL: [Quantity; 15] = [
        Quantity::Position,
        Quantity::Jacobian,
        Quantity::TaskHessians,
        Quantity::DetJjt,
        Quantity::Manipulability,
        Quantity::ManipulabilityGradient,
        Quantity::ManipulabilityHessian,
        Quantity::Criterion,
        Quantity::CriterionGradient,
        Quantity::CriterionHessian,
        Quantity::NullBasis,
        Quantity::AdjugateNullBasis,
        Quantity::OptimalityConstraint,
        Quantity::ConstraintJacobian,
        Quantity::AdjugateReducedHessian,
    ];

    /// The table.
    const fn info(self) -> Info {
        match self {
            Quantity::Position => info("position", "position", "f(θ)", Some(16), mat(M, One), true),
            Quantity::Jacobian => info("jacobian", "jacobian", "J", Some(3), mat(M, N), true),
            Quantity::TaskHessians => info(
                "task_hessians",
                "task_hessians",
                "∇²F_i",
                Some(4),
                Shape::new(M, N, N),
                true,
            ),
            Quantity::DetJjt => info(
                "det_jjt",
                "det_jjt",
                "D = det(J Jᵀ)",
                None,
                mat(One, One),
                true,
            ),
            Quantity::Manipulability => info(
                "manipulability",
                "manipulability",
                "w = √D",
                Some(15),
                mat(One, One),
                true,
            ),
            Quantity::ManipulabilityGradient => info(
                "manipulability_gradient",
                "manipulability_gradient",
                "∇w",
                Some(6),
                mat(N, One),
                true,
            ),
            Quantity::ManipulabilityHessian => info(
                "manipulability_hessian",
                "manipulability_hessian",
                "∇²w",
                Some(10),
                mat(N, N),
                true,
            ),
            Quantity::Criterion => {
                info("criterion", "criterion", "H", Some(5), mat(One, One), true)
            }
            Quantity::CriterionGradient => info(
                "criterion_gradient",
                "criterion_gradient",
                "∇H",
                Some(6),
                mat(N, One),
                true,
            ),
            Quantity::CriterionHessian => info(
                "criterion_hessian",
                "criterion_hessian",
                "∇²H",
                Some(10),
                mat(N, N),
                true,
            ),
            Quantity::NullBasis => info("null_basis", "null_basis", "Z", Some(11), mat(N, R), true),
            Quantity::AdjugateNullBasis => info(
                "adjugate_null_basis",
                "adjugate_null_basis",
                "Z_adj = det(J_m)·Z",
                Some(11),
                mat(N, R),
                false,
            ),
            Quantity::OptimalityConstraint => info(
                "optimality_constraint",
                "optimality_constraint",
                "g = Zᵀ∇H",
                Some(7),
                mat(R, One),
                false,
            ),
            Quantity::ConstraintJacobian => info(
                "constraint_jacobian",
                "optimality_constraint",
                "y = ∂g/∂θ",
                Some(13),
                mat(R, N),
                false,
            ),
            Quantity::AdjugateReducedHessian => info(
                "adjugate_reduced_hessian",
                "adjugate_reduced_hessian",
                "Z_adjᵀ B Z_adj",
                Some(10),
                mat(R, R),
                false,
            ),
        }
    }

    /// Its place in [`Quantity::ALL`].
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// assert!(Quantity::ALL.iter().enumerate().all(|(i, q)| q.index() == i));
    /// ```
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Its name in reports, errors and the [`Evaluation`](../nullspace_runtime/struct.Evaluation.html) field.
    pub const fn name(self) -> &'static str {
        self.info().name
    }

    /// The `PlanarArm` method that returns it.
    pub const fn method(self) -> &'static str {
        self.info().method
    }

    /// The paper's symbol.
    pub const fn symbol(self) -> &'static str {
        self.info().symbol
    }

    /// The paper's equation number, where it has one.
    pub const fn equation(self) -> Option<u8> {
        self.info().equation
    }

    /// Its shape.
    pub const fn shape(self) -> Shape {
        self.info().shape
    }

    /// Whether `evaluate`, the bundle, returns it.
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// let bundle: Vec<_> = Quantity::ALL.iter().filter(|q| q.in_bundle()).map(|q| q.name()).collect();
    /// assert_eq!(bundle.len(), 11);
    /// assert_eq!(bundle.last(), Some(&"null_basis"));
    /// ```
    pub const fn in_bundle(self) -> bool {
        self.info().bundle
    }

    /// The trait's methods, each with the quantities it returns (a tuple when more than one).
    ///
    /// # Example
    /// ```
    /// use nullspace_core::Quantity;
    /// let constraint = Quantity::methods().find(|m| m[0].method() == "optimality_constraint").unwrap();
    /// assert_eq!(constraint, [Quantity::OptimalityConstraint, Quantity::ConstraintJacobian]);
    /// assert_eq!(Quantity::methods().count(), 14);
    /// ```
    pub fn methods() -> impl Iterator<Item = &'static [Quantity]> {
        const ALL: [Quantity; 15] = Quantity::ALL;
        ALL.chunk_by(|a, b| a.method() == b.method())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_methods_contiguous() {
        for (i, a) in Quantity::ALL.iter().enumerate() {
            for b in &Quantity::ALL[i + 1..] {
                assert_ne!(a.name(), b.name());
            }
        }
        // a method's quantities are adjacent, so `methods` groups each once
        let mut seen: [&str; 15] = [""; 15];
        for (k, m) in Quantity::methods().enumerate() {
            assert!(!seen.contains(&m[0].method()), "{} split", m[0].method());
            seen[k] = m[0].method();
        }
    }
}
