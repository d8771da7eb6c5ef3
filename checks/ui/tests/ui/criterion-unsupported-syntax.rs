use nullspace::PlanarArm;

// a function call, an operator and an `if` outside the grammar, all reported
#[derive(PlanarArm)]
#[arm(criterion = sqrt(manipulability) + q[0] % 2.0 + if true { 1.0 } else { 0.0 })]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
