//! The trait impls for a validated input: `PlanarArm` with straight-line bodies and `ToDhArm`.

use proc_macro2::TokenStream;
use quote::{quote, quote_spanned};
use syn::spanned::Spanned;

use nullspace_core::Quantity;
use quote::format_ident;

use crate::ast::Input;
use crate::emit::{self, Block};
use crate::model::Model;
use crate::signature::{self, Sig};
use crate::spec::{JointKind, Task, Value};
use crate::sym::Id;

/// Counts of what was emitted, for reports and tests.
///
/// # Example
/// ```
/// let item: syn::DeriveInput = syn::parse_quote! {
///     #[joints(revolute { a: 1.0 }, revolute { a: 1.0 })]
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

/// The expansion and its statistics: one method per entry of the quantity table, then
/// the bundle (`evaluate`), each a straight-line block over the model's graph.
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
    let sig = Sig {
        sc: sc.clone(),
        n,
        m,
    };
    let vec_n = quote!(#na::SVector<#sc, #n>);

    // Parameters are read from fields; the type ascription sits at the field's
    // type, so a field of the wrong type is reported there.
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
    // One straight-line method over the arguments `args` (the joint vector q, and for
    // J̇ the velocities qd).
    let method = |name: &str,
                  args: TokenStream,
                  ret: TokenStream,
                  roots: &[Id],
                  build: &dyn Fn(&[TokenStream]) -> TokenStream| {
        let b = emit::block(&model.graph, roots, input.scalar);
        let params = bind_params(&b);
        let stmts = &b.stmts;
        let value = build(&b.outputs);
        let name = format_ident!("{name}");
        (
            quote! {
                #[inline]
                fn #name(&self, #args) -> #ret {
                    #params
                    #stmts
                    #value
                }
            },
            (b.lets, b.ops),
        )
    };
    let q_arg = quote!(q: &#vec_n);
    let roots = |qs: &mut dyn Iterator<Item = Quantity>| -> Vec<Id> {
        qs.flat_map(|q| model.roots(q)).collect()
    };

    let methods: Vec<TokenStream> = Quantity::methods()
        .map(|qs| {
            let ret = sig.method_ty(qs);
            let roots = roots(&mut qs.iter().copied());
            let value = |o: &[TokenStream]| sig.method_value(qs, o);
            method(qs[0].method(), q_arg.clone(), ret, &roots, &value).0
        })
        .collect();
    // The bundle: every quantity of `Evaluation` from one block, all subexpressions shared.
    let (evaluate, (bundle_lets, bundle_ops)) = method(
        "evaluate",
        q_arg.clone(),
        quote!(::nullspace::Evaluation<#n, #m, #r, #sc>),
        &roots(&mut signature::bundle()),
        &|o| sig.evaluation(o),
    );

    // A map cell's quantities from one block.
    let (map_cell, _) = method(
        "map_cell",
        q_arg.clone(),
        quote!(::nullspace::MapCell<#n, #m, #r, #sc>),
        &roots(&mut signature::MAP_CELL.into_iter()),
        &|o| sig.map_cell(o),
    );

    // J̇ and J̇θ̇: blocks over q and the velocity variables qd.
    let qd_args = quote!(q: &#vec_n, qd: &#vec_n);
    let jacobian_dot: Vec<Id> = model.jacobian_dot.iter().flatten().copied().collect();
    let (jacobian_dot, _) = method(
        "jacobian_dot",
        qd_args.clone(),
        sig.ty(Quantity::Jacobian),
        &jacobian_dot,
        &|o| sig.value(Quantity::Jacobian, o),
    );
    let (bias_acceleration, _) = method(
        "bias_acceleration",
        qd_args,
        sig.ty(Quantity::Position),
        &model.bias_acceleration,
        &|o| sig.value(Quantity::Position, o),
    );

    // For f64 arms, four cells in the lanes of one block.
    let map_cells4 = match input.scalar {
        Some(_) => quote!(),
        None => map_cells4(input, &model, &roots(&mut signature::MAP_CELL.into_iter())),
    };

    let to_dh = to_dh_arm(input);
    let joint_limits = if input.spec.limits.is_empty() {
        quote!()
    } else {
        let limits = limits_tokens(&input.spec);
        quote! {
            #[inline]
            fn joint_limits(&self) -> [::core::option::Option<(f64, f64)>; #n] {
                #limits
            }
        }
    };
    let kinds = input.spec.joints.iter().map(|j| joint_kind(j.kind));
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
            #joint_limits
            #(#methods)*
            #jacobian_dot
            #bias_acceleration
            #map_cell
            #map_cells4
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

/// `map_cells4` of an `f64` arm: the map cell's block emitted in `F64x4` lanes
/// (constants and fields splatted), one configuration per lane.
fn map_cells4(input: &Input, model: &Model, roots: &[Id]) -> TokenStream {
    let na = quote!(::nullspace::__private::nalgebra);
    let (n, m, r) = (model.n, model.m, model.r);
    let lanes = syn::Ident::new("__Lanes", proc_macro2::Span::call_site());
    let b = emit::block(&model.graph, roots, Some(&lanes));
    let params = b.params_used.iter().map(|&k| {
        let (field, ty) = input.param_fields[k as usize];
        let name = format_ident!("p{}", k);
        quote_spanned!(ty.span()=> let #name = <#lanes as ::nullspace::Real>::from_f64({ let v: f64 = self.#field; v });)
    });
    let sig = Sig {
        sc: quote!(#lanes),
        n,
        m,
    };
    let (stmts, value) = (&b.stmts, sig.map_cell(&b.outputs));
    quote! {
        #[inline]
        fn map_cells4(&self, qs: &[#na::SVector<f64, #n>; 4]) -> [::nullspace::MapCell<#n, #m, #r>; 4] {
            type #lanes = ::nullspace::lanes::F64x4;
            let q: #na::SVector<#lanes, #n> = #na::SVector::from_fn(|k, _| {
                ::nullspace::lanes::pack([qs[0][k], qs[1][k], qs[2][k], qs[3][k]])
            });
            #(#params)*
            #stmts
            ::nullspace::lanes::unpack_cell(&#value)
        }
    }
}

/// The path of a joint kind in generated code.
fn joint_kind(kind: JointKind) -> TokenStream {
    match kind {
        JointKind::Revolute => quote!(::nullspace::JointKind::Revolute),
        JointKind::Prismatic => quote!(::nullspace::JointKind::Prismatic),
    }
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
        let kind = joint_kind(j.kind);
        let (a, theta) = (value(j.a), value(j.theta));
        quote!(::nullspace::Joint { kind: #kind, a: #a, theta: #theta })
    });
    let task = match spec.task {
        Task::Position => quote!(::nullspace::Task::Position),
        Task::Pose => quote!(::nullspace::Task::Pose),
    };
    let mut body = quote!(::nullspace::DhArm::new(#task, [#(#joints),*]));
    if !spec.limits.is_empty() {
        let limits = limits_tokens(spec);
        body = quote!(#body?.with_limits(#limits));
    }
    if !spec.criterion.is_default() {
        let steps = spec.criterion.postfix().into_iter().map(step_tokens);
        let params = (0..spec.params.len()).map(|k| value(Value::Param(k as u16)));
        body =
            quote!(::nullspace::__private::with_criterion(#body?, &[#(#steps),*], &[#(#params),*]));
    }
    quote! {
        #[automatically_derived]
        #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
        impl ::nullspace::ToDhArm<#n, #m, #r> for #ident #f64_instance {
            fn to_dh_arm(&self) -> ::core::result::Result<::nullspace::DhArm<#n, #m, #r>, ::nullspace::DhError> {
                #body
            }
        }
    }
}

/// `[None, Some((lo, hi)), ...]`, one entry per joint.
fn limits_tokens(spec: &crate::spec::ArmSpec) -> TokenStream {
    let entries = (0..spec.n()).map(|k| match spec.limit(k) {
        Some((lo, hi)) => quote!(::core::option::Option::Some((#lo, #hi))),
        None => quote!(::core::option::Option::None),
    });
    quote!([#(#entries),*])
}

/// One postfix step of a criterion as a `nullspace::Op` literal.
fn step_tokens(op: nullspace_core::Op) -> TokenStream {
    use nullspace_core::Op;
    match op {
        Op::Const(v) => quote!(::nullspace::Op::Const(#v)),
        Op::Joint(i) => quote!(::nullspace::Op::Joint(#i)),
        Op::Param(k) => quote!(::nullspace::Op::Param(#k)),
        Op::Measure(m) => {
            let v = format_ident!("{}", format!("{m:?}"));
            quote!(::nullspace::Op::Measure(::nullspace::Measure::#v))
        }
        Op::Neg => quote!(::nullspace::Op::Neg),
        Op::Binary(b) => {
            let v = format_ident!("{}", format!("{b:?}"));
            quote!(::nullspace::Op::Binary(::nullspace::BinOp::#v))
        }
        Op::Powi(k) => quote!(::nullspace::Op::Powi(#k)),
        Op::Call(f) => {
            let v = format_ident!("{}", format!("{f:?}"));
            quote!(::nullspace::Op::Call(::nullspace::Function::#v))
        }
    }
}
