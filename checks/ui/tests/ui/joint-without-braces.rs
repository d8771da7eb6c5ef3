use nullspace::PlanarArm;

// The values of a joint go in braces, as in a struct literal.
#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute(a = 1.0), revolute { a: 1.0 })]
struct Arm;

fn main() {}
