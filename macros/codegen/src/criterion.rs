//! A criterion written in Rust syntax (`#[arm(criterion = ...)]`, or a TOML string),
//! read into the shared [`Criterion`] tree. Every construct outside the grammar is an
//! error spanning its token, with a hint; all of them are reported at once.
//!
//! ```text
//! expr := number | q[<integer>] | <measure> | <field> | self.<field>
//!       | -expr | expr (+ | - | * | /) expr | (expr)
//!       | expr.powi(<integer>) | expr.sqrt() | expr.sin() | expr.cos() | expr.exp() | expr.ln()
//! ```

use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp as SynBinOp, Expr, Ident, Lit, UnOp};

use crate::spec::{BinOp, Criterion, Function, Measure};

/// The deepest nesting of `( )` and `[ ]` a criterion may have: every walk over the
/// expression (the parser, the tree, the symbolic graph, the jets, the interpreters)
/// recurses once per level, and this bound keeps them all far from the stack's end.
pub const MAX_DEPTH: usize = 64;

/// The most tokens a criterion may have (an identifier, number, punctuation mark or
/// bracketed group each counts one): a bound on the expression tree's size and so on the
/// depth of a chain like `- - - q[0]` or `q[0].sqrt().sqrt()…`. Real criteria use tens.
pub const MAX_TOKENS: usize = 1024;

/// Checks [`MAX_DEPTH`] and [`MAX_TOKENS`] over `tokens` without recursion, before
/// anything parses them: the parser itself recurses per nesting level.
///
/// # Errors
/// Which bound was passed, in words.
///
/// # Example
/// ```
/// use nullspace_codegen::criterion::{MAX_DEPTH, check_size};
/// let ok: proc_macro2::TokenStream = "manipulability - 0.1 * q[1].powi(2)".parse().unwrap();
/// assert!(check_size(&ok).is_ok());
/// let deep: proc_macro2::TokenStream = format!("{}q[0]{}", "(".repeat(MAX_DEPTH + 1), ")".repeat(MAX_DEPTH + 1)).parse().unwrap();
/// assert!(check_size(&deep).unwrap_err().contains("nests"));
/// ```
pub fn check_size(tokens: &proc_macro2::TokenStream) -> Result<(), String> {
    let mut stack = vec![tokens.clone().into_iter()];
    let mut count = 0usize;
    while let Some(top) = stack.last_mut() {
        let Some(tree) = top.next() else {
            stack.pop();
            continue;
        };
        count += 1;
        if count > MAX_TOKENS {
            return Err(format!(
                "the criterion has more than {MAX_TOKENS} tokens: the limit bounds every walk over the expression"
            ));
        }
        if let proc_macro2::TokenTree::Group(g) = tree {
            // `[0]` of `q[0]` is a bracket level too
            if stack.len() > MAX_DEPTH {
                return Err(format!(
                    "the criterion nests parentheses or brackets more than {MAX_DEPTH} deep"
                ));
            }
            stack.push(g.stream().into_iter());
        }
    }
    Ok(())
}

/// The measures, for hints.
fn measure_list() -> String {
    Measure::ALL.map(Measure::name).join(", ")
}

/// The methods a criterion can call: `powi` and every [`Function`].
fn method_list() -> String {
    core::iter::once("powi")
        .chain(Function::ALL.map(Function::name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads `expr` as a criterion for an arm of `n` joints. `field` resolves a name that
/// is not a measure to a parameter index (`None`: no such parameter); `fields` lists
/// the names it knows, for the hint.
///
/// # Errors
/// Every construct outside the grammar, each spanned.
///
/// # Example
/// ```
/// use nullspace_codegen::criterion::parse;
/// let e: syn::Expr = syn::parse_quote!(manipulability - 0.1 * q[1].powi(2));
/// let c = parse(&e, 3, &mut |_| None, &[]).unwrap();
/// assert_eq!(c.to_string(), "manipulability - 0.1 * q[1].powi(2)");
/// let bad: syn::Expr = syn::parse_quote!(q[3].tan());
/// let errors = parse(&bad, 3, &mut |_| None, &[]).unwrap_err();
/// assert_eq!(errors.len(), 2); // q[3] and tan, both reported
/// ```
pub fn parse(
    expr: &Expr,
    n: usize,
    field: &mut dyn FnMut(&Ident) -> Option<usize>,
    fields: &[String],
) -> Result<Criterion, Vec<syn::Error>> {
    let mut reader = Reader {
        n,
        field,
        fields,
        errors: Vec::new(),
    };
    let c = reader.expr(expr);
    if reader.errors.is_empty() {
        Ok(c)
    } else {
        Err(reader.errors)
    }
}

struct Reader<'a> {
    n: usize,
    field: &'a mut dyn FnMut(&Ident) -> Option<usize>,
    fields: &'a [String],
    errors: Vec<syn::Error>,
}

impl Reader<'_> {
    /// Records an error; the placeholder keeps reading the rest of the expression.
    fn error(&mut self, span: Span, message: String) -> Criterion {
        self.errors.push(syn::Error::new(span, message));
        Criterion::Const(0.0)
    }

    fn expr(&mut self, e: &Expr) -> Criterion {
        match e {
            Expr::Lit(l) => self.number(&l.lit),
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => -self.expr(&u.expr),
                _ => self.error(u.op.span(), "only `-` is a unary operator in a criterion".into()),
            },
            Expr::Binary(b) => {
                let op = match b.op {
                    SynBinOp::Add(_) => Some(BinOp::Add),
                    SynBinOp::Sub(_) => Some(BinOp::Sub),
                    SynBinOp::Mul(_) => Some(BinOp::Mul),
                    SynBinOp::Div(_) => Some(BinOp::Div),
                    _ => None,
                };
                let (l, r) = (self.expr(&b.left), self.expr(&b.right));
                match op {
                    Some(op) => Criterion::Binary(op, Box::new(l), Box::new(r)),
                    None => {
                        let hint = match b.op {
                            SynBinOp::BitXor(_) => ": for a power write `x.powi(2)`".to_string(),
                            _ => format!(": a criterion uses + - * / and the functions {}", method_list()),
                        };
                        let op = quote::ToTokens::to_token_stream(&b.op).to_string();
                        self.error(b.op.span(), format!("operator `{op}` is not supported in a criterion{hint}"))
                    }
                }
            }
            Expr::Index(i) => self.joint(i),
            Expr::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
                self.name(p.path.get_ident().unwrap())
            }
            Expr::Field(f) if is_self(&f.base) => match &f.member {
                syn::Member::Named(id) => self.name(id),
                syn::Member::Unnamed(_) => self.error(f.member.span(), "name a field of the struct: `self.l1`".into()),
            },
            Expr::MethodCall(m) => self.method(m),
            Expr::Call(c) => {
                let name = match &*c.func {
                    Expr::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
                    _ => None,
                };
                let hint = match name.as_deref() {
                    Some(f @ ("sqrt" | "sin" | "cos" | "exp" | "ln")) => format!(": write it as a method, `x.{f}()`"),
                    Some("powi" | "pow" | "powf") => ": write a power as a method, `x.powi(2)`".into(),
                    _ => String::new(),
                };
                self.error(c.func.span(), format!("function calls are not supported in a criterion{hint}"))
            }
            _ => self.error(e.span(), format!("this is not supported in a criterion: write arithmetic (+ - * /) over numbers, `q[i]`, the measures ({}) and fields, with the methods {}", measure_list(), method_list())),
        }
    }

    fn number(&mut self, lit: &Lit) -> Criterion {
        let v = match lit {
            Lit::Float(f) => f.base10_parse::<f64>().ok(),
            Lit::Int(i) => i.base10_parse::<f64>().ok(),
            _ => None,
        };
        match v {
            Some(v) if v.is_finite() => Criterion::Const(v),
            Some(_) => self.error(lit.span(), "this number overflows f64".into()),
            None => self.error(lit.span(), "expected a number".into()),
        }
    }

    fn joint(&mut self, i: &syn::ExprIndex) -> Criterion {
        let is_q = matches!(&*i.expr, Expr::Path(p) if p.path.is_ident("q"));
        if !is_q {
            return self.error(
                i.expr.span(),
                "only the joint coordinates `q` can be indexed in a criterion: `q[0]`".into(),
            );
        }
        let index = match &*i.index {
            Expr::Lit(syn::ExprLit {
                lit: Lit::Int(k), ..
            }) => k.base10_parse::<usize>().ok(),
            _ => None,
        };
        match index {
            Some(k) if k < self.n => Criterion::Joint(k),
            Some(k) => self.error(
                i.index.span(),
                format!(
                    "q[{k}] is out of range: the arm has {} joints, q[0] to q[{}]",
                    self.n,
                    self.n - 1
                ),
            ),
            None => self.error(
                i.index.span(),
                "index `q` with an integer literal: `q[0]`".into(),
            ),
        }
    }

    fn name(&mut self, id: &Ident) -> Criterion {
        let name = id.to_string();
        if let Some(m) = Measure::from_name(&name) {
            return Criterion::Measure(m);
        }
        if let Some(k) = (self.field)(id) {
            return Criterion::Param(k);
        }
        let hint = match name.as_str() {
            "q" => " (index it: `q[0]`)".to_string(),
            "yoshikawa" | "manip" | "w" => " (Yoshikawa's measure is `manipulability`)".into(),
            "condition" | "cond" | "inverse_condition_number" => {
                " (σ_min/σ_max is `inverse_condition`)".into()
            }
            "sigma_min" | "min_singular" => " (σ_min is `min_singular_value`)".into(),
            _ => String::new(),
        };
        let fields = if self.fields.is_empty() {
            String::new()
        } else {
            format!(", a parameter ({})", self.fields.join(", "))
        };
        self.error(id.span(), format!("unknown name `{name}` in the criterion{hint}: expected a measure ({}), a joint coordinate `q[i]`{fields} or a number", measure_list()))
    }

    fn method(&mut self, m: &syn::ExprMethodCall) -> Criterion {
        let receiver = self.expr(&m.receiver);
        let name = m.method.to_string();
        if name == "powi" {
            let k = match m.args.first() {
                Some(Expr::Lit(syn::ExprLit {
                    lit: Lit::Int(k), ..
                })) if m.args.len() == 1 => k.base10_parse::<i32>().ok(),
                Some(Expr::Unary(syn::ExprUnary {
                    op: UnOp::Neg(_),
                    expr,
                    ..
                })) if m.args.len() == 1 => match &**expr {
                    Expr::Lit(syn::ExprLit {
                        lit: Lit::Int(k), ..
                    }) => k.base10_parse::<i32>().ok().map(|k| -k),
                    _ => None,
                },
                _ => None,
            };
            return match k {
                Some(k) => receiver.powi(k),
                None => self.error(
                    m.args
                        .span()
                        .join(m.method.span())
                        .unwrap_or(m.method.span()),
                    "`powi` takes one integer literal: `x.powi(2)`".into(),
                ),
            };
        }
        let Some(f) = Function::from_name(&name) else {
            let hint = match name.as_str() {
                "abs" => ": |x| is not differentiable at 0; use `x.powi(2)` or `x.powi(2).sqrt()` away from 0".to_string(),
                "powf" | "pow" => ": use `powi` with an integer exponent, or `sqrt`".into(),
                "log" | "log10" | "log2" => ": the natural logarithm is `ln`; scale it for another base".into(),
                "tan" => ": write `x.sin() / x.cos()`".into(),
                _ => String::new(),
            };
            return self.error(
                m.method.span(),
                format!(
                    "method `{name}` is not supported in a criterion{hint}: the methods are {}",
                    method_list()
                ),
            );
        };
        if !m.args.is_empty() {
            return self.error(
                m.args.span(),
                format!("`{name}` takes no arguments: `x.{name}()`"),
            );
        }
        receiver.call(f)
    }
}

fn is_self(e: &Expr) -> bool {
    matches!(e, Expr::Path(p) if p.path.is_ident("self"))
}
