//! `#[derive(PlanarArm)]`; all the work is in `nullspace-codegen`.
#![forbid(unsafe_code)]

use proc_macro::TokenStream;

/// Generates closed-form kinematics for a planar arm described by `#[arm]` and `#[joints]` attributes.
///
/// - `#[arm(task = position)]` (default) or `#[arm(task = pose)]`: m = 2 or 3.
/// - `#[joints(revolute { a: <value>, theta: <value> }, prismatic { a: <value> }, ...)]`:
///   every joint, base to tip, in one attribute (so clippy's `duplicated_attributes` has
///   nothing to flag); `theta` defaults to 0. A value is a number (folded into the code)
///   or a field name (read at run time).
/// - No type parameter: the solvers compute in `f64` and fields are `f64`. One type
///   parameter `T`: they compute in any `T: Real` (f32, num-dual duals) and fields are `T`.
///
/// Every misuse is a compile error spanned at the offending token.
///
/// # Example
/// ```
/// use nullspace::{PlanarArm, SVector};
///
/// #[derive(PlanarArm)]
/// #[arm(task = position)]
/// #[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: l3 })]
/// struct PaperArm {
///     l3: f64,
/// }
///
/// let arm = PaperArm { l3: 2.0 };
/// let x = arm.position(&SVector::zeros());
/// assert_eq!((x[0], x[1]), (7.5, 0.0)); // stretched along x
/// ```
// `dh` stays registered so that the old syntax gets a migration message, not "unknown attribute".
#[proc_macro_derive(PlanarArm, attributes(arm, joints))]
pub fn derive_planar_arm(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as syn::DeriveInput);
    nullspace_codegen::derive_planar_arm(&input).into()
}
