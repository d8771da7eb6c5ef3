use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
enum Arm {
    A,
}

fn main() {}
