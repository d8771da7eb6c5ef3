//! Code generation for `#[derive(PlanarArm)]`: attributes → validated spec →
//! symbolic expressions → Rust tokens. A plain library, so it can be tested and
//! benchmarked outside the proc-macro.
//!
//! | file | job |
//! |---|---|
//! | `attr.rs` | the attribute grammar |
//! | `ast.rs` | the derive input, validated into a [`spec::ArmSpec`] (errors collected by `ctxt.rs`) |
//! | `sym/` | the symbolic engine: hash-consed DAG, simplification, differentiation, interpreter |
//! | `model.rs` | the kinematic quantities as expressions |
//! | `chain.rs` | ∇D and ∇²D from prefix and suffix sums along the chain |
//! | `matrix.rs` | determinants, minors and adjugates of small blocks of ids |
//! | `emit.rs` | expressions → straight-line Rust |
//! | `expand.rs` | the trait impls |
//! | `signature.rs` | types and constructors of the quantity table's shapes |
//! | `fallback.rs` | the impl emitted beside errors |
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod ast;
mod attr;
mod chain;
pub mod criterion;
mod ctxt;
pub mod emit;
mod expand;
mod fallback;
pub mod jet;
mod matrix;
pub mod model;
mod signature;
pub mod spec;
pub mod sym;

pub use expand::Stats;

/// Whether `s` is a Rust identifier (not a keyword), as a struct or field name must be.
/// Only a word of letters, digits and `_` reaches syn: syn builds its token buffer by
/// recursion, and a string nesting 10⁴ parentheses overflowed the stack there.
///
/// # Example
/// ```
/// use nullspace_codegen::is_identifier;
/// assert!(is_identifier("l2") && is_identifier("Länge"));
/// assert!(!is_identifier("fn") && !is_identifier("a b") && !is_identifier(&"(".repeat(100_000)));
/// ```
pub fn is_identifier(s: &str) -> bool {
    s.chars().all(|c| c.is_alphanumeric() || c == '_') && syn::parse_str::<syn::Ident>(s).is_ok()
}
use proc_macro2::TokenStream;

/// Expands `#[derive(PlanarArm)]` for the given item: the impls, or the errors
/// (all of them, spanned) beside a fallback impl.
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote! {
///     #[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
///     struct PaperArm;
/// };
/// let tokens = nullspace_codegen::derive_planar_arm(&item);
/// assert!(tokens.to_string().contains("PlanarArm < 3usize , 2usize , 1usize , f64 >"));
/// ```
pub fn derive_planar_arm(input: &syn::DeriveInput) -> TokenStream {
    expand_with_stats(input).0
}

/// The impls, or the errors (combined into one `syn::Error`) without a fallback:
/// for front ends other than the derive, which report errors their own way.
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote! {
///     #[joints(revolute { a: 1.0 }, revolute { a: 1.0 })]
///     struct TooShort;
/// };
/// let e = nullspace_codegen::try_expand(&item).unwrap_err();
/// assert!(e.to_string().contains("at least 3 joints"));
/// ```
pub fn try_expand(input: &syn::DeriveInput) -> Result<TokenStream, syn::Error> {
    let valid = ast::Input::from_syn(input).map_err(|(e, _)| e)?;
    Ok(expand::expand(&valid).0)
}

/// Why [`expand_spec`] refused a spec.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// It breaks a rule of [`check`](nullspace_core::check) or of the criterion.
    #[error(transparent)]
    Invalid(#[from] spec::DhError),
    /// A parameter name is not a Rust identifier, so it cannot be a field.
    #[error(
        "`{0}` is not an identifier: name a parameter as a Rust field is named (`l2`, `link_3`)"
    )]
    NotAnIdentifier(String),
}

/// The impls for a spec that another front end (a TOML file, say) validated, for a
/// struct named `ident` whose fields, named by `spec.params`, are `f64`: exactly
/// what the derive emits for the same description.
///
/// # Errors
/// [`SpecError::Invalid`] for a spec that breaks a rule of [`check`](nullspace_core::check),
/// [`SpecError::NotAnIdentifier`] for a parameter name that cannot be a field.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a, theta: Value::Const(0.0) };
/// let spec = ArmSpec {
///     task: Task::Position,
///     joints: vec![joint(Value::Const(3.0)), joint(Value::Param(0)), joint(Value::Const(2.0))],
///     params: vec!["l2".into()],
///     criterion: Default::default(),
///     limits: vec![],
/// };
/// let tokens = nullspace_codegen::expand_spec(&syn::parse_quote!(Arm), &spec).unwrap();
/// assert!(tokens.to_string().contains("self . l2"));
/// ```
pub fn expand_spec(ident: &syn::Ident, spec: &spec::ArmSpec) -> Result<TokenStream, SpecError> {
    spec::validate(spec)?;
    let names = spec
        .params
        .iter()
        .map(|p| {
            is_identifier(p)
                .then(|| syn::Ident::new(p, proc_macro2::Span::call_site()))
                .ok_or_else(|| SpecError::NotAnIdentifier(p.clone()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let f64_type: syn::Type = syn::parse_quote!(f64);
    let input = ast::Input {
        ident,
        spec: spec.clone(),
        param_fields: names.iter().map(|n| (n, &f64_type)).collect(),
        scalar: None,
    };
    Ok(expand::expand(&input).0)
}

/// [`derive_planar_arm`] with the size of what was emitted (zero on errors).
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote! {
///     #[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
///     struct PaperArm;
/// };
/// let (_, stats) = nullspace_codegen::expand_with_stats(&item);
/// assert!(stats.bundle_lets > 0 && stats.bundle_ops > stats.bundle_lets);
/// ```
pub fn expand_with_stats(input: &syn::DeriveInput) -> (TokenStream, Stats) {
    match ast::Input::from_syn(input) {
        Ok(valid) => expand::expand(&valid),
        Err((errors, shape)) => {
            let mut tokens = errors.to_compile_error();
            if let Some(shape) = shape {
                tokens.extend(fallback::fallback(input, &shape));
            }
            (tokens, Stats::default())
        }
    }
}
