use nullspace::{PlanarArm, SVector};

// A typo in an arm generic over its scalar: one error, and the fallback impl (generic
// too) keeps the uses below compiling.
#[derive(PlanarArm)]
#[joints(revolute { a: l1 }, revolute { a: 1.0, offset: 0.1 }, revolute { a: 1.0 })]
struct Arm<T> {
    l1: T,
}

fn main() {
    let arm = Arm { l1: 1.0f32 };
    let _ = arm.jacobian(&SVector::from([0.0f32, 0.5, 0.5]));
}
