//! `#[derive(PlanarArm)]`; all the work is in `nullspace-codegen`.
#![forbid(unsafe_code)]

use proc_macro::TokenStream;

// The example is a doctest of the `nullspace` facade (its `DeriveDoctests`): run here, it
// would need the facade as a dev-dependency, which cargo builds a second time for the
// proc macro's host, with every dependency (a fifth of a fresh `cargo test`).
#[doc = include_str!("planar_arm.md")]
// `dh` stays registered so that the old syntax gets a migration message, not "unknown attribute".
#[proc_macro_derive(PlanarArm, attributes(arm, joints))]
pub fn derive_planar_arm(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as syn::DeriveInput);
    nullspace_codegen::derive_planar_arm(&input).into()
}
