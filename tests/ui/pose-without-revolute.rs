use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[dh(prismatic, a = 1.0)]
#[dh(prismatic, a = 1.0, theta = 1.0)]
#[dh(prismatic, a = 1.0, theta = 2.0)]
#[dh(prismatic, a = 1.0, theta = 3.0)]
struct Arm;

fn main() {}
