use nullspace::PlanarArm;

// a field in the criterion is a parameter, so it must be f64
#[derive(PlanarArm)]
#[arm(criterion = manipulability - weight * q[1].powi(2))]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm {
    weight: f32,
}

fn main() {}
