//! What is emitted beside the errors: an impl with unreachable bodies, so the
//! user sees the real error and not a cascade of "trait not implemented".

use proc_macro2::TokenStream;
use quote::quote;
use syn::DeriveInput;

use crate::ast::Shape;

/// The fallback impl for a struct whose dimensions are known.
pub fn fallback(input: &DeriveInput, shape: &Shape) -> TokenStream {
    let ident = &input.ident;
    let (n, m) = (shape.n, shape.task.dim());
    let r = n - m;
    let na = quote!(::nullspace::__private::nalgebra);
    let q = quote!(_q: &#na::SVector<f64, #n>);
    let body = quote!({ ::core::unreachable!("#[derive(PlanarArm)] failed") });
    quote! {
        #[automatically_derived]
        #[allow(unused)]
        impl ::nullspace::PlanarArm<#n, #m, #r> for #ident {
            fn joint_kinds(&self) -> [::nullspace::JointKind; #n] #body
            fn position(&self, #q) -> #na::SVector<f64, #m> #body
            fn jacobian(&self, #q) -> #na::SMatrix<f64, #m, #n> #body
            fn task_hessians(&self, #q) -> [#na::SMatrix<f64, #n, #n>; #m] #body
            fn manipulability(&self, #q) -> f64 #body
            fn manipulability_gradient(&self, #q) -> #na::SVector<f64, #n> #body
            fn manipulability_hessian(&self, #q) -> #na::SMatrix<f64, #n, #n> #body
            fn null_basis(&self, #q) -> #na::SMatrix<f64, #n, #r> #body
            fn det_jjt(&self, #q) -> f64 #body
            fn adjugate_null_basis(&self, #q) -> #na::SMatrix<f64, #n, #r> #body
            fn optimality_constraint(&self, #q) -> (#na::SVector<f64, #r>, #na::SMatrix<f64, #r, #n>) #body
            fn adjugate_curvature(&self, #q) -> #na::SMatrix<f64, #r, #r> #body
        }
    }
}
