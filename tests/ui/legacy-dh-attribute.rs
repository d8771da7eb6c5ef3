use nullspace::{PlanarArm, SVector};

// The one-attribute-per-joint syntax of 0.1's first releases.
#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0)]
struct Arm;

fn main() {
    // one error per #[dh], and no cascade: the fallback impl keeps this compiling
    let _ = Arm.jacobian(&SVector::from([0.0, 0.5, 0.5]));
}
