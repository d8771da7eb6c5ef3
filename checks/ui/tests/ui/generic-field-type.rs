use nullspace::PlanarArm;

// In an arm generic over its scalar, link lengths and angles are of that type.
#[derive(PlanarArm)]
#[joints(revolute { a: l1 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm<T> {
    l1: f64,
    scale: T,
}

fn main() {}
