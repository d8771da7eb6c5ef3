use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[dh(revolute, a = 1e400)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0)]
struct Arm;

fn main() {}
