//! `#[derive(PlanarArm)]`; all the work is in `nullspace-codegen`.
#![forbid(unsafe_code)]

use proc_macro::TokenStream;

/// Generates closed-form kinematics for a planar arm described by `#[arm]` and `#[dh]` attributes.
#[proc_macro_derive(PlanarArm, attributes(arm, dh))]
pub fn derive_planar_arm(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as syn::DeriveInput);
    nullspace_codegen::derive_planar_arm(&input).into()
}
