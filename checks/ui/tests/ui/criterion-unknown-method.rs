use nullspace::PlanarArm;

// |x| is not differentiable at 0
#[derive(PlanarArm)]
#[arm(criterion = manipulability - q[1].abs())]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
