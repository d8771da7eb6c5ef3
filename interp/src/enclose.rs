//! The interpreted arm in any scalar: the tapes a certificate runs over boxes.

use nullspace_codegen::spec::JointKind;
use nullspace_codegen::sym::{Graph, Id};
use nullspace_runtime::{Enclose, Enclosure, Real, SMatrix, SVector};

use crate::Interpreted;
use crate::tape::Tape;

/// A compact tape and the slot of each output, in the order [`Enclosure`] reads them.
#[derive(Clone, Debug)]
struct Outputs {
    tape: Tape,
    /// f (m), J (m × n, row-major), the value, its gradient (n) and, for the full tape,
    /// its Hessian (n × n) and the task Hessians (m × n × n).
    slots: Vec<u32>,
    len: usize,
}

/// What [`Enclose`] runs: f, J and the certified function's gradient, and the same
/// with the Hessians.
#[derive(Clone, Debug)]
pub(crate) struct Tapes {
    position: Outputs,
    first: Outputs,
    second: Outputs,
}

impl<const N: usize, const M: usize, const R: usize> Interpreted<N, M, R> {
    fn outputs(graph: &Graph, roots: Vec<Id>) -> Outputs {
        let plan = graph.plan(&roots);
        let (tape, slot) = Tape::compact(graph, &plan);
        Outputs {
            tape,
            slots: roots.iter().map(|id| slot[id.0 as usize]).collect(),
            len: plan.len(),
        }
    }

    /// The certified function's value, gradient and Hessian in `graph`. For the
    /// manipulability: D by Cauchy–Binet, differentiated symbolically. The chain sums
    /// the floating-point code uses (adj(G) ∂G, `chain.rs`) cancel terms of size |J|⁴,
    /// and an interval pays for every cancelled term: over the same box their ∇D is 3 to 4
    /// times wider than the sum of squared minors' (the paper's arm, boxes 0.016 to 0.25
    /// wide). With a revolute base D does not depend on θ1, and its row is exactly 0.
    fn certified(&self, graph: &mut Graph) -> (Id, Vec<Id>, Vec<Vec<Id>>) {
        let model = &self.model;
        if !self.default_criterion {
            let c = &model.criterion;
            return (c.value, c.gradient.clone(), c.hessian.clone());
        }
        let d = model.det_jjt;
        let zero = graph.constant(0.0);
        let free = |k: usize| k > 0 || self.kinds[0] != JointKind::Revolute;
        let gradient: Vec<Id> = (0..N)
            .map(|k| {
                if free(k) {
                    graph.diff(d, k as u16)
                } else {
                    zero
                }
            })
            .collect();
        let hessian = (0..N)
            .map(|k| {
                (0..N)
                    .map(|l| {
                        if free(k) && free(l) {
                            graph.diff(gradient[k], l as u16)
                        } else {
                            zero
                        }
                    })
                    .collect()
            })
            .collect();
        (d, gradient, hessian)
    }

    fn roots(&self, graph: &mut Graph, second: bool) -> Vec<Id> {
        let model = &self.model;
        let (value, gradient, hessian) = self.certified(graph);
        let mut roots: Vec<Id> = model.position.clone();
        roots.extend(model.jacobian.iter().flatten());
        roots.push(value);
        roots.extend(&gradient);
        if second {
            roots.extend(hessian.iter().flatten());
            roots.extend(model.task_hessians.iter().flatten().flatten());
        }
        roots
    }

    /// The values of `out`'s outputs at q, in T.
    fn run<T: Real>(&self, out: &Outputs, q: &SVector<T, N>) -> Vec<T> {
        let mut v = vec![T::from_f64(f64::NAN); out.len];
        out.tape.run(q.as_slice(), &self.params, &mut v);
        out.slots.iter().map(|&s| v[s as usize]).collect()
    }

    fn tapes(&self) -> &Tapes {
        self.enclosing.get_or_init(|| {
            // the certified function's derivatives are new nodes: a copy of the graph
            // keeps the model the derive emits as it is
            let mut graph = self.model.graph.clone();
            let (first, second) = (self.roots(&mut graph, false), self.roots(&mut graph, true));
            Tapes {
                position: Self::outputs(&graph, self.model.position.clone()),
                first: Self::outputs(&graph, first),
                second: Self::outputs(&graph, second),
            }
        })
    }
}

impl<const N: usize, const M: usize, const R: usize> Enclose<N, M, R> for Interpreted<N, M, R> {
    fn manipulability_is_certified_as_det(&self) -> bool {
        self.default_criterion
    }

    /// # Example
    /// ```
    /// use nullspace_codegen::spec::ArmSpec;
    /// use nullspace_interp::Interpreted;
    /// use nullspace_runtime::{Enclose, Interval, Joint, PlanarArm, SVector, Task};
    /// let spec = ArmSpec::of_joints(Task::Position, &[Joint::revolute(1.0); 3]);
    /// let arm = Interpreted::<3, 2, 1>::new(&spec, vec![]).unwrap();
    /// let b = SVector::from([Interval::point(0.0), Interval::new(0.5, 0.6), Interval::new(-1.0, -0.9)]);
    /// let e = arm.enclose(&b, false);
    /// let q = SVector::from([0.0, 0.55, -0.95]);
    /// assert!(e.value.contains(arm.det_jjt(&q)));
    /// assert!(e.position[0].contains(arm.position(&q)[0]));
    /// ```
    fn enclose<T: Real>(&self, q: &SVector<T, N>, second: bool) -> Enclosure<N, M, T> {
        let tapes = self.tapes();
        let out = if second { &tapes.second } else { &tapes.first };
        let vals = self.run(out, q);
        // row-major blocks, one after another, in the order `outputs` pushed them
        let vals = &vals;
        let block = |at: usize, cols: usize| move |i: usize, j: usize| vals[at + i * cols + j];
        let (jac, val) = (M, M + M * N);
        let position = SVector::from_fn(|i, _| vals[i]);
        let jacobian = SMatrix::from_fn(block(jac, N));
        let value = vals[val];
        let gradient = SVector::from_fn(|i, _| vals[val + 1 + i]);
        let second = second.then(|| {
            let hess = val + 1 + N;
            let tasks = hess + N * N;
            (
                SMatrix::from_fn(block(hess, N)),
                core::array::from_fn(|k| SMatrix::from_fn(block(tasks + k * N * N, N))),
            )
        });
        Enclosure {
            position,
            jacobian,
            value,
            gradient,
            second,
        }
    }

    fn enclose_position<T: Real>(&self, q: &SVector<T, N>) -> SVector<T, M> {
        let v = self.run(&self.tapes().position, q);
        SVector::from_fn(|i, _| v[i])
    }
}
