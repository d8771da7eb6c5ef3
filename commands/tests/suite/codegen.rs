//! `nullspace codegen` writes exactly the committed files in `tests/generated/`,
//! which this test compiles and compares, quantity by quantity, with the derive
//! on the same attributes.

use std::path::Path;

use nullspace::{PlanarArm, SVector};

mod generated {
    include!("../generated/paper_arm.rs");
    include!("../generated/pose_arm.rs");
}

#[derive(PlanarArm)]
#[arm(task = position)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
struct DerivedPaper;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: l1 },
    prismatic { a: 0.6, theta: phi },
    revolute { a: 0.9, theta: -0.25 },
    revolute { a: 1.3 },
    revolute { a: 0.4 },
)]
struct DerivedPose {
    l1: f64,
    phi: f64,
}

/// Every quantity of both arms, flattened, bit for bit: the golden file and the derive
/// run one `expand`, so they differ only if the TOML reader and the attributes built
/// different specs (a parameter order, an offset, a criterion) — which shows at any
/// regular configuration; a few suffice.
fn same<const N: usize, const M: usize, const R: usize>(
    a: &impl PlanarArm<N, M, R>,
    b: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) {
    assert_eq!(a.evaluate(q), b.evaluate(q));
    assert_eq!(a.optimality_constraint(q), b.optimality_constraint(q));
    assert_eq!(a.adjugate_reduced_hessian(q), b.adjugate_reduced_hessian(q));
    assert_eq!(a.adjugate_null_basis(q), b.adjugate_null_basis(q));
    assert_eq!(a.det_jjt(q).to_bits(), b.det_jjt(q).to_bits());
    assert_eq!(a.joint_kinds(), b.joint_kinds());
}

/// The golden file against the num-dual reference interpreting its own description
/// (independent of `expand`), every quantity.
fn agrees<const N: usize, const M: usize, const R: usize>(
    arm: &(impl PlanarArm<N, M, R> + nullspace::ToDhArm<N, M, R>),
    q: &SVector<f64, N>,
) {
    let d = nullspace::compare_with_reference(arm, q).unwrap();
    // (a NaN fails this)
    assert!(d.worst() <= 1e-10, "{d:?} at {q}");
}

const PAPER_CONFIGURATIONS: [[f64; 3]; 3] = [[0.3, 1.2, -0.7], [-2.0, 0.5, 2.2], [1.0, -1.9, 0.4]];
const POSE_CONFIGURATIONS: [[f64; 5]; 3] = [
    [0.3, 0.4, 1.2, -0.7, 0.9],
    [-2.0, 0.1, 0.5, 2.2, -1.1],
    [1.0, 0.8, -1.9, 0.4, 2.5],
];

#[test]
fn generated_paper_arm_is_the_derive_and_the_reference() {
    for q in PAPER_CONFIGURATIONS.map(SVector::from) {
        same(&generated::PaperArm, &DerivedPaper, &q);
        agrees(&generated::PaperArm, &q);
    }
}

#[test]
fn generated_pose_arm_is_the_derive_and_the_reference() {
    for (q, (l1, phi)) in POSE_CONFIGURATIONS.map(SVector::from).into_iter().zip([
        (0.8, 0.3),
        (1.7, -2.0),
        (0.2, 1.1),
    ]) {
        same(
            &generated::PoseArm { l1, phi },
            &DerivedPose { l1, phi },
            &q,
        );
        agrees(&generated::PoseArm { l1, phi }, &q);
    }
}

#[test]
fn codegen_output_is_the_committed_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (toml, golden) in [
        (
            "examples/paper.toml",
            "commands/tests/generated/paper_arm.rs",
        ),
        (
            "commands/tests/data/pose_arm.toml",
            "commands/tests/generated/pose_arm.rs",
        ),
    ] {
        let d = nullspace_commands::load(&root.join(toml)).unwrap();
        // the CLI's provenance, so that the file is the one `nullspace codegen` writes
        let request = nullspace_commands::codegen::Request {
            provenance: format!("`nullspace codegen {toml}`"),
        };
        let code = nullspace_commands::codegen::generate(&d, &request).unwrap();
        let committed = std::fs::read_to_string(root.join(golden)).unwrap();
        assert!(
            code == committed,
            "{golden} is stale: run `cargo run -p nullspace-cli -- codegen {toml} -o {golden}`"
        );
    }
}
