use nullspace::{PlanarArm, SVector};

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0, offset: 0.1 }, revolute { a: 1.0 })]
struct Arm;

fn main() {
    // Only the error above is reported: the fallback impl keeps this compiling.
    let j = Arm.jacobian(&SVector::from([0.0, 0.5, 0.5]));
    let _ = j;
}
