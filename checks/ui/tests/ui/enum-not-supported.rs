use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 })]
enum Arm {
    A,
}

fn main() {}
