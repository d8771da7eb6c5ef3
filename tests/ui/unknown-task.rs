use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = orientation)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = 1.0)]
struct Arm;

fn main() {}
