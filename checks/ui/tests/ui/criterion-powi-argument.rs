use nullspace::PlanarArm;

// powi takes an integer literal
#[derive(PlanarArm)]
#[arm(criterion = manipulability.powi(2.5))]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
