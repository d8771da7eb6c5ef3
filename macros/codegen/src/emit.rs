//! Emission: symbolic outputs → straight-line Rust, one `let` per shared subexpression.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::sym::{Graph, Id, Node};

/// Straight-line code that computes `roots` from `q` (joint vector) and `p0, p1, …`
/// (parameters, bound by the caller): the statements, then one expression per root.
///
/// # Example
/// ```
/// use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
/// let joint = |a| JointSpec { kind: JointKind::Revolute, a: Value::Const(a), theta: Value::Const(0.0) };
/// let spec = ArmSpec { task: Task::Position, joints: vec![joint(3.0), joint(2.5), joint(2.0)], params: vec![], criterion: Default::default(), limits: vec![] };
/// let model = nullspace_codegen::model::Model::build(&spec);
/// let b = nullspace_codegen::emit::block(&model.graph, &model.position, None);
/// assert_eq!(b.outputs.len(), 2);
/// assert!(b.lets > 0 && b.ops > 0 && b.params_used.is_empty());
/// ```
pub struct Block {
    /// `let` statements, children before parents.
    pub stmts: TokenStream,
    /// One expression (an identifier or a literal) per root, in order.
    pub outputs: Vec<TokenStream>,
    /// How many `let` bindings the block has.
    pub lets: usize,
    /// Which parameters the block reads.
    pub params_used: Vec<u16>,
    /// Arithmetic operations and calls (one per reachable non-leaf node).
    pub ops: usize,
}

/// How often each reachable node is used by its parents within the block.
fn use_counts(g: &Graph, roots: &[Id]) -> HashMap<Id, usize> {
    let mut count: HashMap<Id, usize> = HashMap::new();
    for &r in roots {
        *count.entry(r).or_default() += 1;
    }
    for id in g.plan(roots) {
        for c in crate::sym::children(g.node(id)) {
            *count.entry(c).or_default() += 1;
        }
    }
    count
}

/// Emits the code for `roots`, computing in `f64` (`scalar` = `None`) or in the
/// type parameter `scalar`: then constants become `Real::from_f64` calls.
///
/// # Example
/// ```
/// use nullspace_codegen::sym::Graph;
/// let mut g = Graph::new();
/// let x = g.var(0);
/// let s = g.sin(x);
/// let two = g.constant(2.0);
/// let e = g.mul(s, two);
/// let b = nullspace_codegen::emit::block(&g, &[e], None);
/// let code = b.stmts.to_string();
/// assert!(code.contains("Real :: sin"));
/// // In a generic arm, constants are converted to its scalar T.
/// let t = proc_macro2::Ident::new("T", proc_macro2::Span::call_site());
/// let generic = nullspace_codegen::emit::block(&g, &[e], Some(&t));
/// assert!(generic.stmts.to_string().contains("from_f64"));
/// ```
pub fn block(g: &Graph, roots: &[Id], scalar: Option<&Ident>) -> Block {
    let e = Emitter { g, scalar };
    e.block(roots)
}

/// What a block has emitted so far.
#[derive(Default)]
struct Out {
    names: HashMap<Id, TokenStream>,
    stmts: TokenStream,
    lets: usize,
    params_used: Vec<u16>,
}

/// The arguments of the reachable sines and cosines that depend on no sine or cosine (the
/// joint angles), in order, each once.
fn batch_angles(g: &Graph, reachable: &[Id]) -> Vec<Id> {
    // ids are topological (children first), so one pass in order marks every node that
    // depends on a sine or cosine
    let mut trig = vec![false; g.len()];
    let mut angles = Vec::new();
    for &id in reachable {
        let node = g.node(id);
        if let Node::Sin(a) | Node::Cos(a) = node
            && !trig[a.0 as usize]
        {
            angles.push(a);
        }
        trig[id.0 as usize] = matches!(node, Node::Sin(_) | Node::Cos(_))
            || crate::sym::children(node)
                .into_iter()
                .any(|c| trig[c.0 as usize]);
    }
    angles.sort();
    angles.dedup();
    angles
}

/// The graph and the scalar it is emitted for.
struct Emitter<'a> {
    g: &'a Graph,
    scalar: Option<&'a Ident>,
}

impl Emitter<'_> {
    fn block(&self, roots: &[Id]) -> Block {
        let g = self.g;
        let count = use_counts(g, roots);
        let mut reachable: Vec<Id> = count.keys().copied().collect();
        reachable.sort();
        let root_set: std::collections::HashSet<Id> = roots.iter().copied().collect();
        let mut out = Out::default();

        // The angles whose sines and cosines come from one `sin_cos_all` call: those that
        // depend on no other sine or cosine (the joint angles). Their cones come first,
        // then the call, then everything else in order.
        let angles = batch_angles(g, &reachable);
        for id in g.plan(&angles) {
            self.statement(id, &count, &root_set, &mut out);
        }
        if angles.len() >= 2 {
            self.batch(&angles, &count, &mut out);
        }
        for &id in &reachable {
            self.statement(id, &count, &root_set, &mut out);
        }
        let outputs = roots.iter().map(|&r| self.expr(r, &out.names)).collect();
        let ops = reachable
            .iter()
            .filter(|&&id| !matches!(g.node(id), Node::Const(_) | Node::Var(_) | Node::Param(_)))
            .count();
        Block {
            stmts: out.stmts,
            outputs,
            lets: out.lets,
            params_used: out.params_used,
            ops,
        }
    }

    /// `let [(s.., c..), …] = Real::sin_cos_all([angle, …]);`, `_` for an unused half.
    fn batch(&self, angles: &[Id], count: &HashMap<Id, usize>, out: &mut Out) {
        let g = self.g;
        let mut args = Vec::new();
        let mut pats = Vec::new();
        for &a in angles {
            args.push(self.expr(a, &out.names));
            let used = |n: Node| g.lookup(n).filter(|id| count.contains_key(id));
            let mut half = |id: Option<Id>, prefix: &str| match id {
                Some(id) => {
                    let name = format_ident!("{}{}", prefix, id.0);
                    out.names.insert(id, quote!(#name));
                    quote!(#name)
                }
                None => quote!(_),
            };
            let (s, c) = (half(used(Node::Sin(a)), "s"), half(used(Node::Cos(a)), "c"));
            pats.push(quote!((#s, #c)));
        }
        out.stmts
            .extend(quote!(let [#(#pats),*] = ::nullspace::Real::sin_cos_all([#(#args),*]);));
        out.lets += 1;
    }

    /// The `let` of node `id`, if it needs one and has none yet.
    fn statement(
        &self,
        id: Id,
        count: &HashMap<Id, usize>,
        root_set: &std::collections::HashSet<Id>,
        out: &mut Out,
    ) {
        let g = self.g;
        if out.names.contains_key(&id) {
            return;
        }
        // A node gets a name if it is shared, an output, or a call worth naming.
        let named = match g.node(id) {
            Node::Const(_) => false,
            Node::Var(_) | Node::Param(_) => true,
            Node::Sin(_) | Node::Cos(_) | Node::Sqrt(_) | Node::Exp(_) | Node::Ln(_) => true,
            _ => count[&id] > 1 || root_set.contains(&id),
        };
        let names = &mut out.names;
        let stmts = &mut out.stmts;
        match g.node(id) {
            Node::Var(k) if k >= crate::sym::VELOCITY => {
                let k = (k - crate::sym::VELOCITY) as usize;
                let name = format_ident!("qd{}", k);
                stmts.extend(quote!(let #name = qd[#k];));
                names.insert(id, quote!(#name));
            }
            Node::Var(k) => {
                let k = k as usize;
                let name = format_ident!("q{}", k);
                stmts.extend(quote!(let #name = q[#k];));
                names.insert(id, quote!(#name));
            }
            Node::Param(k) => {
                out.params_used.push(k);
                let name = format_ident!("p{}", k);
                names.insert(id, quote!(#name));
            }
            Node::Sin(a) | Node::Cos(a) => {
                let arg = self.expr(a, names);
                // sin and cos of one angle come from one sin_cos call.
                let sin = g.lookup(Node::Sin(a)).filter(|s| count.contains_key(s));
                let cos = g.lookup(Node::Cos(a)).filter(|c| count.contains_key(c));
                match (sin, cos) {
                    (Some(s), Some(c)) => {
                        let (sn, cn) = (format_ident!("s{}", s.0), format_ident!("c{}", c.0));
                        stmts.extend(quote!(let (#sn, #cn) = ::nullspace::Real::sin_cos(#arg);));
                        names.insert(s, quote!(#sn));
                        names.insert(c, quote!(#cn));
                    }
                    _ => {
                        let (name, call) = if matches!(g.node(id), Node::Sin(_)) {
                            (format_ident!("s{}", id.0), quote!(sin))
                        } else {
                            (format_ident!("c{}", id.0), quote!(cos))
                        };
                        stmts.extend(quote!(let #name = ::nullspace::Real::#call(#arg);));
                        names.insert(id, quote!(#name));
                    }
                }
                out.lets += 1;
            }
            _ if named => {
                let e = self.expr_top(id, names);
                let name = format_ident!("t{}", id.0);
                stmts.extend(quote!(let #name = #e;));
                names.insert(id, quote!(#name));
                out.lets += 1;
            }
            _ => {}
        }
    }

    /// A node as an operand: its name, a literal, or a parenthesised expression.
    fn expr(&self, id: Id, names: &HashMap<Id, TokenStream>) -> TokenStream {
        let g = self.g;
        if let Some(n) = names.get(&id) {
            return n.clone();
        }
        match g.node(id) {
            Node::Const(bits) => self.constant(f64::from_bits(bits)),
            _ => {
                let e = self.expr_top(id, names);
                quote!((#e))
            }
        }
    }

    /// A node's defining expression (children as operands).
    fn expr_top(&self, id: Id, names: &HashMap<Id, TokenStream>) -> TokenStream {
        let g = self.g;
        let op = |c: Id| self.expr(c, names);
        match g.node(id) {
            Node::Const(bits) => self.constant(f64::from_bits(bits)),
            Node::Var(_) | Node::Param(_) => names[&id].clone(),
            Node::Add(a, b) => match (g.node(a), g.node(b)) {
                (_, Node::Neg(y)) if !names.contains_key(&b) => {
                    let (x, y) = (op(a), op(y));
                    quote!(#x - #y)
                }
                (Node::Neg(x), _) if !names.contains_key(&a) => {
                    let (x, y) = (op(x), op(b));
                    quote!(#y - #x)
                }
                _ => {
                    let (x, y) = (op(a), op(b));
                    quote!(#x + #y)
                }
            },
            Node::Mul(a, b) => {
                let (x, y) = (op(a), op(b));
                quote!(#x * #y)
            }
            Node::Neg(a) => {
                let x = op(a);
                quote!(-#x)
            }
            Node::Div(a, b) => {
                let (x, y) = (op(a), op(b));
                quote!(#x / #y)
            }
            Node::Powi(a, 2) if names.contains_key(&a) => {
                let x = op(a);
                quote!(#x * #x)
            }
            Node::Powi(a, k) => {
                let x = op(a);
                quote!(::nullspace::Real::powi(#x, #k))
            }
            Node::Sin(a) => {
                let x = op(a);
                quote!(::nullspace::Real::sin(#x))
            }
            Node::Cos(a) => {
                let x = op(a);
                quote!(::nullspace::Real::cos(#x))
            }
            Node::Sqrt(a) => {
                let x = op(a);
                quote!(::nullspace::Real::sqrt(#x))
            }
            Node::Exp(a) => {
                let x = op(a);
                quote!(::nullspace::Real::exp(#x))
            }
            Node::Ln(a) => {
                let x = op(a);
                quote!(::nullspace::Real::ln(#x))
            }
        }
    }

    /// A constant in the block's scalar type.
    fn constant(&self, v: f64) -> TokenStream {
        let c = f64_constant(v);
        match self.scalar {
            None => c,
            Some(t) => quote!(<#t as ::nullspace::Real>::from_f64(#c)),
        }
    }
}

/// An f64 literal; negative and non-finite values as expressions.
fn f64_constant(v: f64) -> TokenStream {
    if v.is_nan() {
        quote!(::core::f64::NAN)
    } else if v.is_infinite() {
        if v > 0.0 {
            quote!(::core::f64::INFINITY)
        } else {
            quote!((-::core::f64::INFINITY))
        }
    } else if v < 0.0 {
        let l = Literal::f64_suffixed(-v);
        quote!((-#l))
    } else {
        let l = Literal::f64_suffixed(v);
        quote!(#l)
    }
}
