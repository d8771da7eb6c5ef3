use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm {
    #[joints(revolute { a: 1.0 })]
    l3: f64,
}

fn main() {}
