use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: l2 }, revolute { a: 1.0 })]
struct Arm {
    l3: f64,
}

fn main() {}
