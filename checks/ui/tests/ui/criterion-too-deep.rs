use nullspace::PlanarArm;

// one past the bound on a criterion's size (parens): an error on the expression, not a crash
#[derive(PlanarArm)]
#[arm(criterion = ((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((q[0])))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm;

fn main() {}
