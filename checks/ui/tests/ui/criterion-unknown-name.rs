use nullspace::PlanarArm;

// a misspelt measure: the hint lists the measures and the fields
#[derive(PlanarArm)]
#[arm(criterion = manipulabilty - 0.1 * w)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm {
    w: f64,
}

fn main() {}
