//! Arms that are not the paper's, shared by the tests that need them: a 5-joint pose arm
//! R-P-R-R-R with a field parameter (r = 2), the same arm generic over its scalar with
//! two more parameters (one an angle), and a 4R position arm (r = 2).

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

/// The R-P-R-R-R pose arm in any scalar, with a length, the prismatic joint's angle and
/// another length as parameters (r = 2).
#[derive(PlanarArm, Clone, Copy, Debug)]
#[arm(task = pose)]
#[joints(
    revolute { a: l1 },
    prismatic { a: 0.6, theta: phi },
    revolute { a: 0.9 },
    revolute { a: l4 },
    revolute { a: 0.4 },
)]
pub struct GenericPoseArm<T> {
    pub l1: T,
    pub phi: T,
    pub l4: T,
}
