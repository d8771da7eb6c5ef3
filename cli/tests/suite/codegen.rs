//! `nullspace codegen` writes exactly the committed files in `tests/generated/`,
//! which this test compiles and compares, quantity by quantity, with the derive
//! on the same attributes.

use std::path::Path;

use nullspace::{PlanarArm, SVector};
use proptest::prelude::*;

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

/// Every quantity of both arms, flattened, bit for bit.
fn same<const N: usize, const M: usize, const R: usize>(
    a: &impl PlanarArm<N, M, R>,
    b: &impl PlanarArm<N, M, R>,
    q: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let (ea, eb) = (a.evaluate(q), b.evaluate(q));
    prop_assert_eq!(&ea, &eb);
    prop_assert_eq!(a.optimality_constraint(q), b.optimality_constraint(q));
    prop_assert_eq!(a.adjugate_reduced_hessian(q), b.adjugate_reduced_hessian(q));
    prop_assert_eq!(a.adjugate_null_basis(q), b.adjugate_null_basis(q));
    prop_assert_eq!(a.det_jjt(q).to_bits(), b.det_jjt(q).to_bits());
    prop_assert_eq!(a.joint_kinds(), b.joint_kinds());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_paper_arm_is_the_derive(q in prop::array::uniform3(-4.0..4.0f64)) {
        same(&generated::PaperArm, &DerivedPaper, &q.into())?;
    }

    #[test]
    fn generated_pose_arm_is_the_derive(q in prop::array::uniform5(-4.0..4.0f64), l1 in 0.1..2.0f64, phi in -3.0..3.0f64) {
        same(&generated::PoseArm { l1, phi }, &DerivedPose { l1, phi }, &q.into())?;
    }
}

#[test]
fn codegen_output_is_the_committed_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (toml, golden) in [
        ("examples/paper.toml", "cli/tests/generated/paper_arm.rs"),
        (
            "cli/tests/data/pose_arm.toml",
            "cli/tests/generated/pose_arm.rs",
        ),
    ] {
        let d = nullspace_cli::load(&root.join(toml)).unwrap();
        let code = nullspace_cli::codegen::generate(&d, toml).unwrap();
        let committed = std::fs::read_to_string(root.join(golden)).unwrap();
        assert!(
            code == committed,
            "{golden} is stale: run `cargo run -p nullspace-cli -- codegen {toml} -o {golden}`"
        );
    }
}
