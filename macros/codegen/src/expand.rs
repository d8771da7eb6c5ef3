//! The trait impls for a validated input: `PlanarArm` with straight-line bodies and `ToDhArm`.

use proc_macro2::TokenStream;
use quote::{quote, quote_spanned};
use syn::spanned::Spanned;

use crate::ast::Input;
use crate::emit::{self, Block};
use crate::model::Model;
use crate::spec::{JointKind, Task, Value};
use crate::sym::Id;

/// Counts of what was emitted, for reports and tests.
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote! {
///     #[dh(revolute, a = 1.0)]
///     #[dh(revolute, a = 1.0)]
///     struct TooShort;
/// };
/// // Errors: nothing emitted, zero counts.
/// assert_eq!(nullspace_codegen::expand_with_stats(&item).1, nullspace_codegen::Stats::default());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// `let` bindings in `evaluate`, the bundle.
    pub bundle_lets: usize,
    /// Arithmetic operations and calls in the bundle.
    pub bundle_ops: usize,
    /// Nodes in the model's graph.
    pub nodes: usize,
}

/// The expansion and its statistics.
pub fn expand(input: &Input) -> (TokenStream, Stats) {
    let model = Model::build(&input.spec);
    let ident = input.ident;
    let (n, m, r) = (model.n, model.m, model.r);
    let na = quote!(::nullspace::__private::nalgebra);
    // The scalar: f64, or the struct's type parameter.
    let sc = match input.scalar {
        Some(t) => quote!(#t),
        None => quote!(f64),
    };
    let vec_n = quote!(#na::SVector<#sc, #n>);
    let vector = |len: usize| vector(&sc, len);
    let matrix = |rows: usize, cols: usize| matrix(&sc, rows, cols);

    // Parameters are read from fields; the type ascription sits at the field's
    // type, so a non-f64 field is reported there.
    let bind_params = |b: &Block| -> TokenStream {
        b.params_used
            .iter()
            .map(|&k| {
                let (field, ty) = input.param_fields[k as usize];
                let name = quote::format_ident!("p{}", k);
                let sc = match input.scalar {
                    Some(t) => {
                        let t = syn::Ident::new(&t.to_string(), ty.span());
                        quote!(#t)
                    }
                    None => quote_spanned!(ty.span()=> f64),
                };
                quote_spanned!(ty.span()=> let #name: #sc = self.#field;)
            })
            .collect()
    };
    let method = |name: TokenStream,
                  ret: TokenStream,
                  roots: &[Id],
                  build: &dyn Fn(&[TokenStream]) -> TokenStream| {
        let b = emit::block(&model.graph, roots, input.scalar);
        let params = bind_params(&b);
        let stmts = &b.stmts;
        let value = build(&b.outputs);
        (
            quote! {
                #[inline]
                fn #name(&self, q: &#vec_n) -> #ret {
                    #params
                    #stmts
                    #value
                }
            },
            (b.lets, b.ops),
        )
    };
    let flat = |mat: &[Vec<Id>]| mat.iter().flatten().copied().collect::<Vec<Id>>();

    let hess_roots: Vec<Id> = model.task_hessians.iter().flat_map(|h| flat(h)).collect();
    let hessians = |o: &[TokenStream]| {
        let mats = o.chunks(n * n).map(|c| matrix(n, n)(c));
        quote!([#(#mats),*])
    };

    let (position, _) = method(
        quote!(position),
        quote!(#na::SVector<#sc, #m>),
        &model.position,
        &vector(m),
    );
    let (jacobian, _) = method(
        quote!(jacobian),
        quote!(#na::SMatrix<#sc, #m, #n>),
        &flat(&model.jacobian),
        &matrix(m, n),
    );
    let (task_hessians, _) = method(
        quote!(task_hessians),
        quote!([#na::SMatrix<#sc, #n, #n>; #m]),
        &hess_roots,
        &hessians,
    );
    let (det_jjt, _) = method(quote!(det_jjt), quote!(#sc), &[model.det_jjt], &|o| {
        o[0].clone()
    });
    let (manipulability, _) = method(
        quote!(manipulability),
        quote!(#sc),
        &[model.manipulability],
        &|o| o[0].clone(),
    );
    let (gradient, _) = method(
        quote!(manipulability_gradient),
        quote!(#vec_n),
        &model.gradient,
        &vector(n),
    );
    let (hessian, _) = method(
        quote!(manipulability_hessian),
        quote!(#na::SMatrix<#sc, #n, #n>),
        &flat(&model.hessian),
        &matrix(n, n),
    );
    let (null_basis, _) = method(
        quote!(null_basis),
        quote!(#na::SMatrix<#sc, #n, #r>),
        &flat(&model.null_basis),
        &matrix(n, r),
    );
    let (adjugate, _) = method(
        quote!(adjugate_null_basis),
        quote!(#na::SMatrix<#sc, #n, #r>),
        &flat(&model.adjugate),
        &matrix(n, r),
    );
    let (curvature, _) = method(
        quote!(adjugate_curvature),
        quote!(#na::SMatrix<#sc, #r, #r>),
        &flat(&model.curvature),
        &matrix(r, r),
    );
    let constraint_roots: Vec<Id> = model.g.iter().copied().chain(flat(&model.y)).collect();
    let (constraint, _) = method(
        quote!(optimality_constraint),
        quote!((#na::SVector<#sc, #r>, #na::SMatrix<#sc, #r, #n>)),
        &constraint_roots,
        &|o| {
            let g = vector(r)(&o[..r]);
            let y = matrix(r, n)(&o[r..]);
            quote!((#g, #y))
        },
    );

    // The bundle: every quantity from one block, all subexpressions shared.
    let sizes = [m, m * n, m * n * n, 1, 1, n, n * n, n * r];
    let bundle_roots: Vec<Id> = model
        .position
        .iter()
        .copied()
        .chain(flat(&model.jacobian))
        .chain(hess_roots.iter().copied())
        .chain([model.det_jjt, model.manipulability])
        .chain(model.gradient.iter().copied())
        .chain(flat(&model.hessian))
        .chain(flat(&model.null_basis))
        .collect();
    let (evaluate, (bundle_lets, bundle_ops)) = method(
        quote!(evaluate),
        quote!(::nullspace::Evaluation<#n, #m, #r, #sc>),
        &bundle_roots,
        &|o| {
            let mut parts = Vec::new();
            let mut at = 0;
            for s in sizes {
                parts.push(&o[at..at + s]);
                at += s;
            }
            let position = vector(m)(parts[0]);
            let jac = matrix(m, n)(parts[1]);
            let hs = hessians(parts[2]);
            let (d, h) = (&parts[3][0], &parts[4][0]);
            let grad = vector(n)(parts[5]);
            let hess = matrix(n, n)(parts[6]);
            let z = matrix(n, r)(parts[7]);
            quote!(::nullspace::Evaluation {
                position: #position,
                jacobian: #jac,
                task_hessians: #hs,
                det_jjt: #d,
                manipulability: #h,
                manipulability_gradient: #grad,
                manipulability_hessian: #hess,
                null_basis: #z,
            })
        },
    );

    let to_dh = to_dh_arm(input);
    let kinds = input.spec.joints.iter().map(|j| match j.kind {
        JointKind::Revolute => quote!(::nullspace::JointKind::Revolute),
        JointKind::Prismatic => quote!(::nullspace::JointKind::Prismatic),
    });
    let (impl_generics, ty_generics) = match input.scalar {
        Some(t) => (quote!(<#t: ::nullspace::Real>), quote!(<#t>)),
        None => (quote!(), quote!()),
    };
    let tokens = quote! {
        #[automatically_derived]
        #[allow(clippy::all, clippy::pedantic, clippy::nursery, unused_parens)]
        impl #impl_generics ::nullspace::PlanarArm<#n, #m, #r, #sc> for #ident #ty_generics {
            #[inline]
            fn joint_kinds(&self) -> [::nullspace::JointKind; #n] {
                [#(#kinds),*]
            }
            #position
            #jacobian
            #task_hessians
            #det_jjt
            #manipulability
            #gradient
            #hessian
            #null_basis
            #adjugate
            #constraint
            #curvature
            #evaluate
        }
        #to_dh
    };
    (
        tokens,
        Stats {
            bundle_lets,
            bundle_ops,
            nodes: model.graph.len(),
        },
    )
}

/// `SVector::<sc, len>` from the outputs.
fn vector(sc: &TokenStream, len: usize) -> impl Fn(&[TokenStream]) -> TokenStream {
    move |o| quote!(::nullspace::__private::nalgebra::SVector::<#sc, #len>::from_column_slice(&[#(#o),*]))
}

/// `SMatrix::<sc, rows, cols>` from the outputs, row-major.
fn matrix(sc: &TokenStream, rows: usize, cols: usize) -> impl Fn(&[TokenStream]) -> TokenStream {
    move |o| quote!(::nullspace::__private::nalgebra::SMatrix::<#sc, #rows, #cols>::from_row_slice(&[#(#o),*]))
}

/// `ToDhArm`: the same description as a runtime `DhArm`, fields read at call time
/// (for a generic arm, on its `f64` instance).
fn to_dh_arm(input: &Input) -> TokenStream {
    let ident = input.ident;
    let f64_instance = input.scalar.map(|_| quote!(<f64>));
    let spec = &input.spec;
    let (n, m, r) = (spec.n(), spec.m(), spec.r());
    let value = |v: Value| match v {
        Value::Const(c) => quote!(#c),
        Value::Param(k) => {
            let (field, ty) = input.param_fields[k as usize];
            quote_spanned!(ty.span()=> { let v: f64 = self.#field; v })
        }
    };
    let joints = spec.joints.iter().map(|j| {
        let kind = match j.kind {
            JointKind::Revolute => quote!(::nullspace::JointKind::Revolute),
            JointKind::Prismatic => quote!(::nullspace::JointKind::Prismatic),
        };
        let (a, theta) = (value(j.a), value(j.theta));
        quote!(::nullspace::Joint { kind: #kind, a: #a, theta: #theta })
    });
    let task = match spec.task {
        Task::Position => quote!(::nullspace::Task::Position),
        Task::Pose => quote!(::nullspace::Task::Pose),
    };
    quote! {
        #[automatically_derived]
        #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
        impl ::nullspace::ToDhArm<#n, #m, #r> for #ident #f64_instance {
            fn to_dh_arm(&self) -> ::core::result::Result<::nullspace::DhArm<#n, #m, #r>, ::nullspace::DhError> {
                ::nullspace::DhArm::new(#task, [#(#joints),*])
            }
        }
    }
}
