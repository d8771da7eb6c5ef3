//! What a certificate evaluates over boxes: the kinematics and the function whose
//! critical points it proves, in any scalar (intervals, jets of intervals).

use nalgebra::{SMatrix, SVector};

use crate::Real;

/// f, J and the certified function with its gradient (and, on request, its Hessian and
/// the task Hessians) at one configuration, in the scalar `T`.
///
/// The certified function is D = det(J Jᵀ) when the criterion is the manipulability
/// H = √D: where D > 0 both have the same critical points on a self-motion manifold with
/// the same Morse indices (D = H² and, at a critical point, D″ = 2H H″), and D needs no
/// square root, whose enclosure widens without bound as D → 0. For any other criterion
/// it is the criterion itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Enclosure<const N: usize, const M: usize, T> {
    /// f(θ).
    pub position: SVector<T, M>,
    /// J.
    pub jacobian: SMatrix<T, M, N>,
    /// The certified function's value.
    pub value: T,
    /// Its gradient.
    pub gradient: SVector<T, N>,
    /// Its Hessian and the task Hessians ∇²F_i, if asked for.
    pub second: Option<(SMatrix<T, N, N>, [SMatrix<T, N, N>; M])>,
}

/// An arm whose quantities evaluate in any [`Real`] scalar, so that a certificate can
/// enclose them over boxes of configurations ([`Interval`](crate::Interval)) together
/// with their derivatives ([`Jet`](crate::Jet) of intervals).
///
/// The interpreter (`nullspace_interp::Interpreted`) implements it: every TOML and
/// Python arm.
///
/// # Example
/// ```
/// use nullspace_runtime::{Enclose, Enclosure, Interval, Real, SVector};
/// // An arm that knows its closed forms in any scalar (here by hand: two links, D = sin²θ₂).
/// struct Two;
/// impl Enclose<2, 1, 1> for Two {
///     fn manipulability_is_certified_as_det(&self) -> bool { true }
///     fn enclose<T: Real>(&self, q: &SVector<T, 2>, _second: bool) -> Enclosure<2, 1, T> {
///         let (s, c) = q[1].sin_cos();
///         Enclosure {
///             position: SVector::from([c]),
///             jacobian: nullspace_runtime::SMatrix::<T, 1, 2>::new(T::from_f64(0.0), -s),
///             value: s * s,
///             gradient: SVector::from([T::from_f64(0.0), T::from_f64(2.0) * s * c]),
///             second: None,
///         }
///     }
/// }
/// let e = Two.enclose(&SVector::from([Interval::point(0.0), Interval::new(0.1, 0.2)]), false);
/// assert!(e.value.contains(0.15f64.sin().powi(2)));
/// ```
pub trait Enclose<const N: usize, const M: usize, const R: usize> {
    /// Whether the certified function is D (the criterion is the manipulability).
    fn manipulability_is_certified_as_det(&self) -> bool;

    /// The quantities at q, in T; the Hessians only if `second`.
    fn enclose<T: Real>(&self, q: &SVector<T, N>, second: bool) -> Enclosure<N, M, T>;

    /// f(q) alone, in T: what screens a box against the target before anything else.
    fn enclose_position<T: Real>(&self, q: &SVector<T, N>) -> SVector<T, M> {
        self.enclose(q, false).position
    }
}
