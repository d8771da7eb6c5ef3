use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0, a: 2.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
