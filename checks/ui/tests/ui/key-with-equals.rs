use nullspace::PlanarArm;

// Inside a joint, keys take a colon: `a: 1.0`, not `a = 1.0`.
#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a = 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
