//! Code generation for `#[derive(PlanarArm)]`: attributes → validated spec →
//! symbolic expressions → Rust tokens. A plain library, so it can be tested and
//! benchmarked outside the proc-macro.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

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
