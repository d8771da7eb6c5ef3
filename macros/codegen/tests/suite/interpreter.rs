//! The symbolic model, evaluated by the interpreter, against the num-dual reference
//! over random designs: no Rust is compiled per design.

use nullspace_codegen::model::Model;
use nullspace_codegen::spec::{ArmSpec, JointKind, JointSpec, Task, Value};
use nullspace_codegen::sym::Id;
use nullspace_runtime::{DhArm, Joint, NullBasis, Optimality, PlanarArm, SVector};
use proptest::prelude::*;

/// ‖a − b‖ / max(‖b‖, 1).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    nullspace_testkit::relative_error(a, b, 1.0)
}

/// The spec of a runtime arm, with every length and angle a runtime parameter
/// for odd joints (so both paths are exercised).
fn spec_of<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
) -> (ArmSpec, Vec<f64>) {
    let mut params = Vec::new();
    let mut names = Vec::new();
    let mut joints = Vec::new();
    for (k, j) in arm.joints().iter().enumerate() {
        let mut val = |v: f64, name: String| {
            if k % 2 == 1 {
                params.push(v);
                names.push(name);
                Value::Param(names.len() as u16 - 1)
            } else {
                Value::Const(v)
            }
        };
        let a = val(j.a, format!("a{k}"));
        let theta = val(j.theta, format!("theta{k}"));
        let kind = match j.kind {
            nullspace_runtime::JointKind::Revolute => JointKind::Revolute,
            nullspace_runtime::JointKind::Prismatic => JointKind::Prismatic,
        };
        joints.push(JointSpec { kind, a, theta });
    }
    let task = if M == 2 { Task::Position } else { Task::Pose };
    (
        ArmSpec {
            task,
            joints,
            params: names,
            criterion: Default::default(),
            limits: vec![],
        },
        params,
    )
}

fn check<const N: usize, const M: usize, const R: usize>(
    arm: &DhArm<N, M, R>,
    raws: &[[f64; N]],
) -> Result<(), TestCaseError> {
    let (spec, params) = spec_of(arm);
    let model = Model::build(&spec);
    for raw in raws {
        let q = SVector::<f64, N>::from_fn(|k, _| match arm.joints()[k].kind {
            nullspace_runtime::JointKind::Revolute => raw[k],
            nullspace_runtime::JointKind::Prismatic => 0.4 + raw[k] / 5.0,
        });
        let v = model.graph.eval(q.as_slice(), &params);
        let at = |id: nullspace_codegen::sym::Id| v[id.0 as usize];
        let e = arm.evaluate(&q);
        let ratio = e.manipulability / e.jacobian.norm().powi(M as i32);
        let det_jm = nullspace_runtime::minors::det_jm(&e.jacobian).abs();
        prop_assume!(ratio > 1e-3 && det_jm > 1e-3);
        let flat = |m: &[Vec<nullspace_codegen::sym::Id>]| {
            m.iter().flatten().map(|&id| at(id)).collect::<Vec<f64>>()
        };
        let tr = |s: &[f64]| s.to_vec();
        prop_assert!(
            rel(
                &model.position.iter().map(|&i| at(i)).collect::<Vec<_>>(),
                e.position.as_slice()
            ) < 1e-12
        );
        prop_assert!(
            rel(
                &flat(&model.jacobian),
                &tr(e.jacobian.transpose().as_slice())
            ) < 1e-12
        );
        for i in 0..M {
            prop_assert!(
                rel(
                    &flat(&model.task_hessians[i]),
                    e.task_hessians[i].as_slice()
                ) < 1e-12
            );
        }
        prop_assert!((at(model.det_jjt) - e.det_jjt).abs() <= 1e-10 * e.det_jjt);
        prop_assert!(
            (at(model.manipulability) - e.manipulability).abs() <= 1e-10 * e.manipulability
        );
        prop_assert!(
            rel(
                &model.gradient.iter().map(|&i| at(i)).collect::<Vec<_>>(),
                e.manipulability_gradient.as_slice()
            ) < 1e-10
        );
        prop_assert!(rel(&flat(&model.hessian), e.manipulability_hessian.as_slice()) < 1e-9);
        prop_assert!(
            rel(
                &flat(&model.null_basis),
                &tr(e.null_basis.transpose().as_slice())
            ) < 1e-10
        );
        let o = Optimality::new(&e, NullBasis::Adjugate);
        prop_assert!(rel(&flat(&model.adjugate), &tr(o.z.transpose().as_slice())) < 1e-12);
        prop_assert!(
            rel(
                &model.g.iter().map(|&i| at(i)).collect::<Vec<_>>(),
                o.g.as_slice()
            ) < 1e-10
        );
        prop_assert!(rel(&flat(&model.y), &tr(o.y.transpose().as_slice())) < 1e-9);
        prop_assert!(
            rel(
                &model.lambda.iter().map(|&i| at(i)).collect::<Vec<_>>(),
                o.lambda.as_slice()
            ) < 1e-9
        );
        prop_assert!(
            rel(
                &flat(&model.reduced_hessian),
                &tr(o.reduced_hessian.transpose().as_slice())
            ) < 1e-9
        );
    }
    Ok(())
}

fn joint() -> impl Strategy<Value = Joint> {
    (prop::bool::weighted(0.75), 0.3f64..3.0, -3.1f64..3.1).prop_map(|(rev, a, theta)| {
        if rev {
            Joint::revolute(a).with_theta(theta)
        } else {
            Joint::prismatic(a).with_theta(theta)
        }
    })
}

macro_rules! suite {
    ($($name:ident: $n:literal, $m:literal, $r:literal, $base:ident;)*) => {$(
        proptest! {
            #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, ..ProptestConfig::default() })]
            #[test]
            fn $name(mut joints in prop::array::uniform::<_, $n>(joint()), raws in prop::array::uniform::<_, 8>(prop::array::uniform::<_, $n>(-3.1f64..3.1))) {
                let task = if $m == 2 { nullspace_runtime::Task::Position } else { nullspace_runtime::Task::Pose };
                joints[0] = Joint::$base(joints[0].a).with_theta(joints[0].theta);
                // a pose arm needs a revolute joint (all prismatic is refused, rightly)
                if $m == 3 {
                    joints[$n - 1] = Joint::revolute(joints[$n - 1].a).with_theta(joints[$n - 1].theta);
                }
                let arm = DhArm::<$n, $m, $r>::new(task, joints).unwrap();
                check(&arm, &raws)?;
            }
        }
    )*};
}

// A revolute base takes the base-frame path (θ1 left out); a prismatic one the world frame.
suite! {
    position_3: 3, 2, 1, revolute;
    position_4: 4, 2, 2, revolute;
    position_6: 6, 2, 4, revolute;
    position_9: 9, 2, 7, revolute;
    pose_4: 4, 3, 1, revolute;
    pose_5: 5, 3, 2, revolute;
    pose_7: 7, 3, 4, revolute;
    position_4_prismatic_base: 4, 2, 2, prismatic;
    pose_6_prismatic_base: 6, 3, 3, prismatic;
}

/// The model's graph keeps egg's invariants: every node exists once (hash-consing, so
/// common subexpressions are shared by construction) and children precede parents.
#[test]
fn model_graph_is_hash_consed_and_topological() {
    let spec = ArmSpec {
        task: Task::Position,
        joints: [3.0, 2.5, 2.0]
            .iter()
            .map(|&a| JointSpec {
                kind: JointKind::Revolute,
                a: Value::Const(a),
                theta: Value::Const(0.0),
            })
            .collect(),
        params: vec![],
        criterion: Default::default(),
        limits: vec![],
    };
    let model = Model::build(&spec);
    let g = &model.graph;
    for k in 0..g.len() as u32 {
        let node = g.node(Id(k));
        assert_eq!(
            g.lookup(node),
            Some(Id(k)),
            "node {k} ({node:?}) is stored twice"
        );
        for c in nullspace_codegen::sym::children(node) {
            assert!(c.0 < k, "node {k} ({node:?}) uses a later node {}", c.0);
        }
    }
}
