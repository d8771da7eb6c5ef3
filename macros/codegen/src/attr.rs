//! The attribute grammar: `#[arm(task = position | pose)]` and
//! `#[dh(revolute | prismatic, a = <number | field>, theta = <number | field>)]`.

use proc_macro2::Span;
use syn::{Attribute, Expr, ExprLit, ExprUnary, Ident, Lit, UnOp};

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

/// One parsed `#[dh(...)]`.
pub struct DhAttr<'a> {
    /// The attribute, for spans.
    pub original: &'a Attribute,
    /// The joint kind and where it was written.
    pub kind: Option<(JointKind, Span)>,
    /// `a = ...`.
    pub a: Option<ValueAttr>,
    /// `theta = ...`.
    pub theta: Option<ValueAttr>,
    /// Whether parsing it already reported an error (then nothing is "missing").
    pub reported: bool,
}

/// The parsed `#[arm(...)]`.
#[derive(Default)]
pub struct ArmAttr {
    /// `task = ...`, with its span.
    pub task: Option<(Task, Span)>,
}

/// Parses `#[arm(...)]`, recording errors in `cx`.
pub fn parse_arm(cx: &Ctxt, attr: &Attribute, out: &mut ArmAttr) {
    let result = attr.parse_nested_meta(|meta| {
        if meta.path.is_ident("task") {
            let ident: Ident = meta.value()?.parse()?;
            let task = match ident.to_string().as_str() {
                "position" => Task::Position,
                "pose" => Task::Pose,
                other => {
                    cx.error_spanned_by(&ident, format!("unknown task `{other}` in #[arm]: expected `position` (x, y) or `pose` (x, y, φ)"));
                    return Ok(());
                }
            };
            if out.task.is_some() {
                cx.error_spanned_by(&meta.path, "duplicate key `task` in #[arm]: give the task once");
            } else {
                out.task = Some((task, ident.span()));
            }
        } else {
            let key = meta.path.get_ident().map_or_else(|| "?".into(), ToString::to_string);
            cx.error_spanned_by(&meta.path, format!("unknown key `{key}` in #[arm]: the only key is `task = position | pose`"));
            skip_value(&meta)?;
        }
        Ok(())
    });
    if let Err(e) = result {
        cx.push(e);
    }
}

/// Parses one `#[dh(...)]`, recording errors in `cx`.
pub fn parse_dh<'a>(cx: &Ctxt, attr: &'a Attribute) -> DhAttr<'a> {
    let mut out = DhAttr {
        original: attr,
        kind: None,
        a: None,
        theta: None,
        reported: false,
    };
    let before = cx.len();
    let result = attr.parse_nested_meta(|meta| {
        let Some(ident) = meta.path.get_ident().cloned() else {
            cx.error_spanned_by(&meta.path, "expected `revolute`, `prismatic`, `a = ...` or `theta = ...` in #[dh]");
            return skip_value(&meta);
        };
        let name = ident.to_string();
        match name.as_str() {
            "revolute" | "prismatic" => {
                let kind = if name == "revolute" { JointKind::Revolute } else { JointKind::Prismatic };
                match out.kind {
                    Some((k, _)) if k == kind => cx.error_spanned_by(&ident, format!("duplicate joint kind `{name}` in #[dh]")),
                    Some(_) => cx.error_spanned_by(&ident, "conflicting joint kinds in #[dh]: a joint is either `revolute` or `prismatic`"),
                    None => out.kind = Some((kind, ident.span())),
                }
                if meta.input.peek(syn::Token![=]) {
                    cx.error_spanned_by(&ident, format!("`{name}` takes no value: write `#[dh({name}, a = ...)]`"));
                    skip_value(&meta)?;
                }
            }
            "a" | "theta" => {
                let expr: Expr = meta.value()?.parse()?;
                let slot = if name == "a" { &mut out.a } else { &mut out.theta };
                if slot.is_some() {
                    cx.error_spanned_by(&ident, format!("duplicate key `{name}` in #[dh]: give it once"));
                } else if let Some(v) = parse_value(cx, &name, &expr) {
                    *slot = Some(v);
                }
            }
            _ => {
                let hint = match name.as_str() {
                    "length" | "l" | "len" | "link" => " (the link length is `a`)",
                    "angle" | "offset" | "q" => " (the angle offset is `theta`)",
                    "spherical" | "fixed" | "helical" | "cylindrical" => " (planar arms have `revolute` and `prismatic` joints)",
                    _ => "",
                };
                if meta.input.peek(syn::Token![=]) || !meta.input.is_empty() && !meta.input.peek(syn::Token![,]) {
                    cx.error_spanned_by(&ident, format!("unknown key `{name}` in #[dh]: expected `a` or `theta`{hint}"));
                    skip_value(&meta)?;
                } else {
                    cx.error_spanned_by(&ident, format!("unknown joint kind `{name}` in #[dh]: expected `revolute` or `prismatic`{hint}"));
                }
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        cx.push(e);
    }
    out.reported = cx.len() > before;
    out
}

/// Consumes `= value` after an unknown key so parsing can go on to the next one.
fn skip_value(meta: &syn::meta::ParseNestedMeta) -> syn::Result<()> {
    if meta.input.peek(syn::Token![=]) {
        let _: Expr = meta.value()?.parse()?;
    } else if !meta.input.is_empty() && !meta.input.peek(syn::Token![,]) {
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

fn bad_value(cx: &Ctxt, key: &str, expr: &Expr) -> Option<ValueAttr> {
    cx.error_spanned_by(
        expr,
        format!(
            "`{key}` expects a number (`{key} = 2.5`) or the name of an f64 field (`{key} = l3`)"
        ),
    );
    None
}
