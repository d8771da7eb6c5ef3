use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0, a = 2.0)]
#[dh(revolute, a = 1.0)]
struct Arm;

fn main() {}
