use nullspace::PlanarArm;

// lower above upper, and a limit that is not a pair of numbers
#[derive(PlanarArm)]
#[arm(criterion = joint_limits)]
#[joints(revolute { a: 1.0, limits: (2.0, -2.0) }, revolute { a: 1.0, limits: 1.5 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
