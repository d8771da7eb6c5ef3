use nullspace::PlanarArm;

// three joints: q[0] to q[2]
#[derive(PlanarArm)]
#[arm(criterion = manipulability - q[3].powi(2))]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
