use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = orientation)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
