use nullspace::PlanarArm;

// joint_limits reads limits that no joint has
#[derive(PlanarArm)]
#[arm(criterion = joint_limits)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
