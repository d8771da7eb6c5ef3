use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: l2 }, revolute { a: 1.0 })]
struct Arm {
    l2: f32,
}

fn main() {}
