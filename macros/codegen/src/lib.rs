//! Code generation for `#[derive(PlanarArm)]`: attributes → validated spec →
//! symbolic expressions → Rust tokens. A plain library, so it can be tested and
//! benchmarked outside the proc-macro.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod model;
pub mod spec;
pub mod sym;

use proc_macro2::TokenStream;

/// Expands `#[derive(PlanarArm)]` for the given item.
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote!(struct Arm;);
/// let _tokens = nullspace_codegen::derive_planar_arm(&item);
/// ```
pub fn derive_planar_arm(input: &syn::DeriveInput) -> TokenStream {
    syn::Error::new_spanned(&input.ident, "#[derive(PlanarArm)] is not implemented yet")
        .to_compile_error()
}
