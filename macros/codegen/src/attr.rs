//! The attribute grammar:
//!
//! ```text
//! #[arm(task = position | pose, criterion = <expression>)]
//! #[joints(revolute { a: <value>, theta: <value>, limits: (lo, hi) }, prismatic { a: <value> }, ...)]
//! ```
//!
//! with `<value>` a number or a field name, and the criterion's grammar in
//! [`criterion`](crate::criterion). All joints sit in one attribute with
//! struct-like entries: clippy's `duplicated_attributes` flags repeated helper
//! attributes (rust-clippy#13238), so one attribute per joint would make every user
//! crate that denies warnings write an `allow`.

use proc_macro2::Span;
use syn::parse::ParseStream;
use syn::spanned::Spanned;
use syn::{Attribute, Expr, ExprLit, ExprUnary, Ident, Lit, Token, UnOp, token};

use crate::ctxt::Ctxt;
use crate::spec::{JointKind, Task};

/// A value as written: a literal (folded) or a field name.
#[derive(Clone, Debug)]
pub enum ValueAttr {
    /// A finite number.
    Number(f64),
    /// A field of the struct.
    Field(Ident),
}

/// One joint of `#[joints(...)]`, as far as it could be read.
pub struct JointAttr {
    /// The whole entry, for errors about the joint.
    pub span: Span,
    /// The joint kind.
    pub kind: Option<JointKind>,
    /// `a: ...`, with the span of its value.
    pub a: Option<(ValueAttr, Span)>,
    /// `theta: ...`, with the span of its value.
    pub theta: Option<(ValueAttr, Span)>,
    /// `limits: (lo, hi)`, with the span of the tuple.
    pub limits: Option<((f64, f64), Span)>,
    /// Whether reading it already reported an error (then nothing is "missing").
    pub reported: bool,
}

/// The parsed `#[arm(...)]`.
#[derive(Default)]
pub struct ArmAttr {
    /// `task = ...`, with its span.
    pub task: Option<(Task, Span)>,
    /// `criterion = ...`, as written.
    pub criterion: Option<Expr>,
}

/// Parses `#[arm(...)]`, recording errors in `cx`.
pub fn parse_arm(cx: &Ctxt, attr: &Attribute, out: &mut ArmAttr) {
    let result = attr.parse_nested_meta(|meta| {
        if meta.path.is_ident("task") {
            let ident: Ident = meta.value()?.parse()?;
            let other = ident.to_string();
            let task = match other.parse::<Task>() {
                Ok(task) => task,
                Err(e) => {
                    cx.error_spanned_by(&ident, format!("unknown task `{other}` in #[arm]: {e}"));
                    return Ok(());
                }
            };
            if out.task.is_some() {
                cx.error_spanned_by(&meta.path, "duplicate key `task` in #[arm]: give the task once");
            } else {
                out.task = Some((task, ident.span()));
            }
        } else if meta.path.is_ident("criterion") {
            // the tokens up to the next key, bounded before the parser recurses into them
            let value = meta.value()?;
            let mut tokens = proc_macro2::TokenStream::new();
            while !value.is_empty() && !value.peek(syn::Token![,]) {
                tokens.extend([value.parse::<proc_macro2::TokenTree>()?]);
            }
            crate::criterion::check_size(&tokens)
                .map_err(|m| syn::Error::new_spanned(&tokens, m))?;
            let expr: Expr = syn::parse2(tokens)?;
            if out.criterion.is_some() {
                cx.error_spanned_by(&meta.path, "duplicate key `criterion` in #[arm]: give the criterion once");
            } else {
                out.criterion = Some(expr);
            }
        } else {
            let key = meta.path.get_ident().map_or_else(|| "?".into(), ToString::to_string);
            cx.error_spanned_by(&meta.path, format!("unknown key `{key}` in #[arm]: the keys are `task = position | pose` and `criterion = <expression>`"));
            skip_value(&meta)?;
        }
        Ok(())
    });
    if let Err(e) = result {
        cx.push(e);
    }
}

/// One entry as written: `kind { key: value, ... }`.
struct RawJoint {
    kind: Ident,
    fields: Vec<(Ident, Expr)>,
}

/// Parses `#[joints(...)]`, recording errors in `cx`; `None` after a syntax error.
pub fn parse_joints(cx: &Ctxt, attr: &Attribute) -> Option<Vec<JointAttr>> {
    let raw = match attr.parse_args_with(|input: ParseStream| {
        let mut out = Vec::new();
        while !input.is_empty() {
            out.push(raw_joint(input)?);
            if input.is_empty() {
                break;
            }
            input.parse::<Token![,]>()?;
        }
        Ok(out)
    }) {
        Ok(raw) => raw,
        Err(e) => {
            cx.push(e);
            return None;
        }
    };
    Some(raw.into_iter().map(|r| joint(cx, r)).collect())
}

fn raw_joint(input: ParseStream) -> syn::Result<RawJoint> {
    let kind: Ident = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected a joint: `revolute { a: 1.0 }` or `prismatic { a: 1.0, theta: 0.3 }`",
        )
    })?;
    if input.peek(token::Paren) || input.peek(Token![,]) || input.is_empty() {
        return Err(syn::Error::new(
            kind.span(),
            format!("write the joint's values in braces: `{kind} {{ a: 1.0 }}`"),
        ));
    }
    let content;
    syn::braced!(content in input);
    let mut fields = Vec::new();
    while !content.is_empty() {
        let key: Ident = content.parse()?;
        if content.peek(Token![=]) {
            return Err(syn::Error::new(
                content.span(),
                format!("write `{key}: ...` with a colon, as in a struct literal"),
            ));
        }
        content.parse::<Token![:]>()?;
        fields.push((key, content.parse::<Expr>()?));
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(RawJoint { kind, fields })
}

/// The kind and values of one entry, every problem reported.
fn joint(cx: &Ctxt, raw: RawJoint) -> JointAttr {
    let before = cx.len();
    let name = raw.kind.to_string();
    let kind = match name.parse::<JointKind>() {
        Ok(kind) => Some(kind),
        Err(e) => {
            cx.error_spanned_by(
                &raw.kind,
                format!("unknown joint kind `{name}` in #[joints]: {e}"),
            );
            None
        }
    };
    let mut out = JointAttr {
        span: raw.kind.span(),
        kind,
        a: None,
        theta: None,
        limits: None,
        reported: false,
    };
    for (key, expr) in &raw.fields {
        let key_name = key.to_string();
        if key_name == "limits" {
            if out.limits.is_some() {
                cx.error_spanned_by(key, "duplicate key `limits` in this joint: give it once");
            } else if let Some(l) = parse_limits(cx, expr) {
                out.limits = Some((l, expr.span()));
            }
            continue;
        }
        let slot = match key_name.as_str() {
            "a" => &mut out.a,
            "theta" => &mut out.theta,
            _ => {
                let hint = match key_name.as_str() {
                    "length" | "l" | "len" | "link" => " (the link length is `a`)",
                    "angle" | "offset" | "q" | "phi" => " (the angle offset is `theta`)",
                    _ => "",
                };
                cx.error_spanned_by(
                    key,
                    format!("unknown key `{key_name}` in #[joints]: expected `a`, `theta` or `limits`{hint}"),
                );
                continue;
            }
        };
        if slot.is_some() {
            cx.error_spanned_by(
                key,
                format!("duplicate key `{key_name}` in this joint: give it once"),
            );
        } else if let Some(v) = parse_value(cx, &key_name, expr) {
            *slot = Some((v, expr.span()));
        }
    }
    out.reported = cx.len() > before;
    out
}

/// Consumes `= value` after an unknown key so parsing can go on to the next one.
fn skip_value(meta: &syn::meta::ParseNestedMeta) -> syn::Result<()> {
    if meta.input.peek(Token![=]) {
        let _: Expr = meta.value()?.parse()?;
    } else if !meta.input.is_empty() && !meta.input.peek(Token![,]) {
        // e.g. `key(...)`: take the group.
        let _: proc_macro2::TokenTree = meta.input.parse()?;
    }
    Ok(())
}

/// A number literal (optionally negated) or a field name.
fn parse_value(cx: &Ctxt, key: &str, expr: &Expr) -> Option<ValueAttr> {
    let (negative, lit) = match expr {
        Expr::Lit(ExprLit { lit, .. }) => (false, lit),
        Expr::Unary(ExprUnary {
            op: UnOp::Neg(_),
            expr: inner,
            ..
        }) => match &**inner {
            Expr::Lit(ExprLit { lit, .. }) => (true, lit),
            _ => return bad_value(cx, key, expr),
        },
        Expr::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
            return Some(ValueAttr::Field(p.path.get_ident().unwrap().clone()));
        }
        _ => return bad_value(cx, key, expr),
    };
    let parsed = match lit {
        Lit::Float(f) => f.base10_parse::<f64>(),
        Lit::Int(i) => i.base10_parse::<f64>(),
        _ => return bad_value(cx, key, expr),
    };
    match parsed {
        Ok(v) if v.is_finite() => Some(ValueAttr::Number(if negative { -v } else { v })),
        Ok(_) => {
            cx.error_spanned_by(
                expr,
                format!("`{key}` must be finite: this literal overflows f64"),
            );
            None
        }
        Err(e) => {
            cx.error_spanned_by(expr, format!("`{key}` is not a valid number: {e}"));
            None
        }
    }
}

/// `(lo, hi)`, two number literals.
fn parse_limits(cx: &Ctxt, expr: &Expr) -> Option<(f64, f64)> {
    let bad = || {
        cx.error_spanned_by(
            expr,
            "`limits` expects two numbers, lower then upper: `limits: (-1.5, 2.0)`",
        );
        None
    };
    let Expr::Tuple(t) = expr else {
        return bad();
    };
    if t.elems.len() != 2 {
        return bad();
    }
    let mut v = [0.0; 2];
    for (slot, e) in v.iter_mut().zip(&t.elems) {
        match parse_value(cx, "limits", e)? {
            ValueAttr::Number(x) => *slot = x,
            ValueAttr::Field(_) => return bad(),
        }
    }
    Some((v[0], v[1]))
}

fn bad_value(cx: &Ctxt, key: &str, expr: &Expr) -> Option<ValueAttr> {
    cx.error_spanned_by(
        expr,
        format!(
            "`{key}` expects a number (`{key}: 2.5`) or the name of a field of the scalar type (`{key}: l3`)"
        ),
    );
    None
}
