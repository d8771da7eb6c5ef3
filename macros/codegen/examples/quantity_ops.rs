//! Where the bundle's operations go: cumulative operation counts as the quantities of
//! `evaluate` are added one by one, for 12-joint position and pose arms.
//!
//! Run: `cargo run --release -p nullspace-codegen --example quantity_ops`

use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
use nullspace_core::Quantity;
fn main() {
    for task in [Task::Position, Task::Pose] {
        let n = 12;
        let joint = |a| JointSpec {
            kind: JointKind::Revolute,
            a: Value::Const(a),
            theta: Value::Const(0.0),
        };
        let spec = ArmSpec {
            task,
            joints: (0..n).map(|k| joint(1.0 - 0.05 * k as f64)).collect(),
            params: vec![],
            criterion: Default::default(),
            limits: vec![],
        };
        let model = nullspace_codegen::model::Model::build(&spec);
        let mut acc = Vec::new();
        for q in Quantity::ALL.into_iter().filter(|q| q.in_bundle()) {
            acc.extend(model.roots(q));
            let b = nullspace_codegen::emit::block(&model.graph, &acc, None);
            println!("{task:?} +{:<28} cumulative ops {}", q.name(), b.ops);
        }
    }
}
