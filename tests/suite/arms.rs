//! Arms that are not the paper's, shared by the tests that need them: a 5-joint pose arm
//! R-P-R-R-R with a field parameter (r = 2) and a 4R position arm (r = 2).

use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    revolute { a: 1.0 },
    prismatic { a: 0.6, theta: 0.4 },
    revolute { a: 0.9 },
    revolute { a: l4 },
    revolute { a: 0.4 },
)]
pub struct PoseArm {
    pub l4: f64,
}

#[derive(PlanarArm)]
#[joints(revolute { a: 1.2 }, revolute { a: 1.0 }, revolute { a: 0.8 }, revolute { a: 0.6 })]
pub struct FourR;
