//! What is emitted beside the errors: an impl with unreachable bodies, so the
//! user sees the real error and not a cascade of "trait not implemented".

use nullspace_core::Quantity;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::DeriveInput;

use crate::ast::Shape;
use crate::signature::Sig;

/// The fallback impl for a struct whose dimensions are known (generic or not).
pub fn fallback(input: &DeriveInput, shape: &Shape) -> TokenStream {
    let ident = &input.ident;
    let (n, m) = (shape.n, shape.task.dim());
    let r = n - m;
    let sc = match shape.scalar {
        Some(t) => quote!(#t),
        None => quote!(f64),
    };
    let (impl_generics, ty_generics) = match shape.scalar {
        Some(t) => (quote!(<#t: ::nullspace::Real>), quote!(<#t>)),
        None => (quote!(), quote!()),
    };
    let sig = Sig {
        sc: sc.clone(),
        n,
        m,
    };
    let na = quote!(::nullspace::__private::nalgebra);
    let body = quote!({ ::core::unreachable!("#[derive(PlanarArm)] failed") });
    let methods = Quantity::methods().map(|qs| {
        let name = format_ident!("{}", qs[0].method());
        let ret = sig.method_ty(qs);
        quote!(fn #name(&self, _q: &#na::SVector<#sc, #n>) -> #ret #body)
    });
    quote! {
        #[automatically_derived]
        #[allow(unused)]
        impl #impl_generics ::nullspace::PlanarArm<#n, #m, #r, #sc> for #ident #ty_generics {
            fn joint_kinds(&self) -> [::nullspace::JointKind; #n] #body
            #(#methods)*
        }
    }
}
