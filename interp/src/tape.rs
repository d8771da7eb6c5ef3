//! A plan of the symbolic model as a tape: its nodes grouped by depth and operation, so
//! that evaluation dispatches once per group instead of once per node. A node-by-node
//! interpreter spends most of its time on the mispredicted jump of its `match`
//! (`perf annotate`: the jump table's indirect branch); within a depth the nodes are
//! independent, so they can run in any order, and runs of one operation loop without
//! branching on it (the paper arm's bundle, 232 nodes: 1.4 µs node by node, 0.93 µs
//! grouped, one run of `evaluate` in a loop; the compiled derive: 0.12 µs).

use nullspace_codegen::sym::{Graph, Id, Node, children};
use nullspace_runtime::Real;

/// One operation of the tape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Op {
    Const,
    Var,
    Param,
    Add,
    Mul,
    Neg,
    Div,
    Powi,
    Sin,
    Cos,
    Sqrt,
    Exp,
    Ln,
}

/// One node: where its value goes and what it reads (children, a variable's or
/// parameter's index, `Powi`'s exponent in `b`, a constant in `c`).
#[derive(Clone, Copy, Debug)]
struct Instr {
    dst: u32,
    a: u32,
    b: u32,
    c: f64,
}

/// The nodes of a plan, grouped.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    /// Each group's operation and its instructions' range.
    groups: Vec<(Op, usize, usize)>,
    instrs: Vec<Instr>,
}

fn decode(node: Node) -> (Op, u32, u32, f64) {
    match node {
        Node::Const(bits) => (Op::Const, 0, 0, f64::from_bits(bits)),
        Node::Var(k) => (Op::Var, u32::from(k), 0, 0.0),
        Node::Param(k) => (Op::Param, u32::from(k), 0, 0.0),
        Node::Add(a, b) => (Op::Add, a.0, b.0, 0.0),
        Node::Mul(a, b) => (Op::Mul, a.0, b.0, 0.0),
        Node::Neg(a) => (Op::Neg, a.0, 0, 0.0),
        Node::Div(a, b) => (Op::Div, a.0, b.0, 0.0),
        // the exponent's bits; read back as i32
        Node::Powi(a, k) => (Op::Powi, a.0, k as u32, 0.0),
        Node::Sin(a) => (Op::Sin, a.0, 0, 0.0),
        Node::Cos(a) => (Op::Cos, a.0, 0, 0.0),
        Node::Sqrt(a) => (Op::Sqrt, a.0, 0, 0.0),
        Node::Exp(a) => (Op::Exp, a.0, 0, 0.0),
        Node::Ln(a) => (Op::Ln, a.0, 0, 0.0),
    }
}

impl Tape {
    /// The tape of `plan` (the nodes of `graph` in an order where children come first).
    pub fn new(graph: &Graph, plan: &[Id]) -> Self {
        let mut depth = vec![0u32; graph.len()];
        let mut keyed: Vec<(u32, Op, Instr)> = plan
            .iter()
            .map(|&id| {
                let node = graph.node(id);
                let d = children(node)
                    .iter()
                    .map(|c| depth[c.0 as usize] + 1)
                    .max()
                    .unwrap_or(0);
                depth[id.0 as usize] = d;
                let (op, a, b, c) = decode(node);
                (d, op, Instr { dst: id.0, a, b, c })
            })
            .collect();
        keyed.sort_by_key(|&(d, op, i)| (d, op, i.dst));
        let mut tape = Tape::default();
        for (_, op, instr) in keyed {
            match tape.groups.last_mut() {
                Some((last, _, end)) if *last == op && *end == tape.instrs.len() => *end += 1,
                _ => tape
                    .groups
                    .push((op, tape.instrs.len(), tape.instrs.len() + 1)),
            }
            tape.instrs.push(instr);
        }
        tape
    }

    /// The tape of `plan` over compact slots: node `plan[i]` goes to slot `i`, so a run
    /// needs a buffer of the plan's length, not the graph's (what evaluation in a wide
    /// scalar, a jet of intervals, wants). Returns the slot of every node (`u32::MAX`
    /// off the plan).
    pub fn compact(graph: &Graph, plan: &[Id]) -> (Self, Vec<u32>) {
        let mut slot = vec![u32::MAX; graph.len()];
        for (i, id) in plan.iter().enumerate() {
            slot[id.0 as usize] = i as u32;
        }
        let mut tape = Tape::new(graph, plan);
        for &(op, start, end) in &tape.groups {
            for i in &mut tape.instrs[start..end] {
                i.dst = slot[i.dst as usize];
                match op {
                    Op::Add | Op::Mul | Op::Div => {
                        i.a = slot[i.a as usize];
                        i.b = slot[i.b as usize];
                    }
                    Op::Neg | Op::Powi | Op::Sin | Op::Cos | Op::Sqrt | Op::Exp | Op::Ln => {
                        i.a = slot[i.a as usize];
                    }
                    Op::Const | Op::Var | Op::Param => {}
                }
            }
        }
        (tape, slot)
    }

    /// Evaluates the tape into `v` (indexed by node id, or by slot for a
    /// [`compact`](Self::compact) tape), in any scalar. A variable past `vars` (the
    /// velocities θ̇, unless given) is NaN, so that what depends on it cannot pass for
    /// a value.
    pub fn run<T: Real>(&self, vars: &[T], params: &[f64], v: &mut [T]) {
        self.run_with(vars, |k| T::from_f64(params[k]), v);
    }

    /// [`run`](Self::run) with each parameter's value in the scalar too (`param(k)`), so
    /// that a dual number seeded in a parameter carries the derivative with respect to
    /// the design.
    pub fn run_with<T: Real>(&self, vars: &[T], param: impl Fn(usize) -> T, v: &mut [T]) {
        for &(op, start, end) in &self.groups {
            let instrs = &self.instrs[start..end];
            macro_rules! each {
                (|$i:ident| $e:expr) => {
                    for $i in instrs {
                        v[$i.dst as usize] = $e;
                    }
                };
            }
            let at = |v: &[T], k: u32| v[k as usize];
            match op {
                Op::Const => each!(|i| T::from_f64(i.c)),
                Op::Var => each!(|i| vars
                    .get(i.a as usize)
                    .copied()
                    .unwrap_or(T::from_f64(f64::NAN))),
                Op::Param => each!(|i| param(i.a as usize)),
                Op::Add => each!(|i| at(v, i.a) + at(v, i.b)),
                Op::Mul => each!(|i| at(v, i.a) * at(v, i.b)),
                Op::Neg => each!(|i| -at(v, i.a)),
                Op::Div => each!(|i| at(v, i.a) / at(v, i.b)),
                Op::Powi => each!(|i| at(v, i.a).powi(i.b as i32)),
                // the generated code's sine and cosine (musl's), so both compute alike
                Op::Sin => each!(|i| at(v, i.a).sin()),
                Op::Cos => each!(|i| at(v, i.a).cos()),
                Op::Sqrt => each!(|i| at(v, i.a).sqrt()),
                Op::Exp => each!(|i| at(v, i.a).exp()),
                Op::Ln => each!(|i| at(v, i.a).ln()),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Tape;
    use nullspace_codegen::model::Model;
    use nullspace_codegen::spec::ArmSpec;
    use nullspace_runtime::{Joint, Quantity, Task};

    /// Every node of every quantity's plan: the tape's value is the node-by-node
    /// interpreter's, bit for bit (NaN where that one is NaN), velocities given or not.
    #[test]
    fn the_tape_computes_what_the_graph_does() {
        let joints = [
            Joint::revolute(1.2),
            Joint::prismatic(0.4).with_theta(0.3),
            Joint::revolute(0.9),
            Joint::revolute(0.5).with_theta(-0.2),
        ];
        for task in [Task::Position, Task::Pose] {
            let model = Model::build(&ArmSpec::of_joints(task, &joints));
            for vars in [
                vec![0.3, 0.7, -1.1, 2.0],
                vec![0.3, 0.7, -1.1, 2.0, 0.5, -0.5, 1.0, 0.1],
            ] {
                for q in Quantity::ALL {
                    let plan = model.graph.plan(&model.roots(q));
                    let mut want = vec![f64::NAN; model.graph.len()];
                    model.graph.eval_plan(&plan, &vars, &[], &mut want);
                    let mut got = vec![f64::NAN; model.graph.len()];
                    Tape::new(&model.graph, &plan).run(&vars, &[], &mut got);
                    for id in &plan {
                        let (a, b) = (want[id.0 as usize], got[id.0 as usize]);
                        assert!(
                            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                            "{q:?} node {id:?}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }
}
