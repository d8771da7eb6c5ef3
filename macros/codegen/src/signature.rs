//! Rust types and constructors of the quantity table's shapes: what both the impl
//! and the fallback impl write for each `PlanarArm` method.

use nullspace_core::{Dim, Quantity, Shape};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The arm's dimensions and scalar, for turning shapes into types.
pub struct Sig {
    /// The scalar: `f64` or the struct's type parameter.
    pub sc: TokenStream,
    /// Joints.
    pub n: usize,
    /// Task coordinates.
    pub m: usize,
}

fn na() -> TokenStream {
    quote!(::nullspace::__private::nalgebra)
}

impl Sig {
    fn dim(&self, d: Dim) -> usize {
        d.of(self.n, self.m)
    }

    /// The type of one quantity.
    pub fn ty(&self, q: Quantity) -> TokenStream {
        let (na, sc) = (na(), &self.sc);
        let Shape { count, rows, cols } = q.shape();
        let (r, c) = (self.dim(rows), self.dim(cols));
        match (count, rows, cols) {
            (Dim::One, Dim::One, Dim::One) => quote!(#sc),
            (Dim::One, _, Dim::One) => quote!(#na::SVector<#sc, #r>),
            (Dim::One, _, _) => quote!(#na::SMatrix<#sc, #r, #c>),
            (k, _, _) => {
                let k = self.dim(k);
                quote!([#na::SMatrix<#sc, #r, #c>; #k])
            }
        }
    }

    /// The return type of a method: one quantity, or a tuple of several.
    pub fn method_ty(&self, qs: &[Quantity]) -> TokenStream {
        match qs {
            [q] => self.ty(*q),
            _ => {
                let tys = qs.iter().map(|q| self.ty(*q));
                quote!((#(#tys),*))
            }
        }
    }

    /// The value of one quantity from its entries, row-major.
    pub fn value(&self, q: Quantity, o: &[TokenStream]) -> TokenStream {
        let (na, sc) = (na(), &self.sc);
        let Shape { count, rows, cols } = q.shape();
        let (r, c) = (self.dim(rows), self.dim(cols));
        // column-major nested arrays moved into the storage: a slice constructor copied
        // them, and with AVX targets LLVM built each matrix on the stack and called memcpy
        let matrix = |m: &[TokenStream]| {
            let columns = (0..c).map(|j| {
                let column = (0..r).map(|i| &m[i * c + j]);
                quote!([#(#column),*])
            });
            quote!(#na::SMatrix::<#sc, #r, #c>::from_array_storage(#na::ArrayStorage([#(#columns),*])))
        };
        match (count, rows, cols) {
            (Dim::One, Dim::One, Dim::One) => o[0].clone(),
            (Dim::One, _, _) => matrix(o),
            _ => {
                let mats = o.chunks(r * c).map(matrix);
                quote!([#(#mats),*])
            }
        }
    }

    /// Each quantity's value from its run of `o`, the entries of `qs` one after another.
    fn values<'a>(
        &'a self,
        qs: impl Iterator<Item = Quantity> + 'a,
        o: &'a [TokenStream],
    ) -> impl Iterator<Item = (Quantity, TokenStream)> + 'a {
        qs.scan(0, move |at, q| {
            let len = q.shape().len(self.n, self.m);
            *at += len;
            Some((q, self.value(q, &o[*at - len..*at])))
        })
    }

    /// The value a method returns, from the entries of its quantities in order.
    pub fn method_value(&self, qs: &[Quantity], o: &[TokenStream]) -> TokenStream {
        let parts: Vec<TokenStream> = self.values(qs.iter().copied(), o).map(|(_, v)| v).collect();
        match &parts[..] {
            [one] => one.clone(),
            _ => quote!((#(#parts),*)),
        }
    }

    /// `MapCell { field: value, ... }` from the entries of [`MAP_CELL`] in order.
    pub fn map_cell(&self, o: &[TokenStream]) -> TokenStream {
        self.fields(quote!(::nullspace::MapCell), MAP_CELL.into_iter(), o)
    }

    /// `Evaluation { field: value, ... }` from the entries of the bundle's quantities in order.
    pub fn evaluation(&self, o: &[TokenStream]) -> TokenStream {
        self.fields(quote!(::nullspace::Evaluation), bundle(), o)
    }

    /// `path { name: value, ... }`, one field per quantity, named as in the table.
    fn fields(
        &self,
        path: TokenStream,
        qs: impl Iterator<Item = Quantity>,
        o: &[TokenStream],
    ) -> TokenStream {
        let fields = self.values(qs, o).map(|(q, value)| {
            let name = format_ident!("{}", q.name());
            quote!(#name: #value)
        });
        quote!(#path { #(#fields),* })
    }
}

/// The quantities `map_cell` returns, in order.
pub const MAP_CELL: [Quantity; 5] = [
    Quantity::Position,
    Quantity::Jacobian,
    Quantity::DetJjt,
    Quantity::OptimalityConstraint,
    Quantity::AdjugateReducedHessian,
];

/// The quantities `evaluate` returns, in order.
pub fn bundle() -> impl Iterator<Item = Quantity> {
    Quantity::ALL.into_iter().filter(|q| q.in_bundle())
}
