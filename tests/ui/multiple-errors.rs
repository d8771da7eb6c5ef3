use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = pose, speed = 2)]
#[dh(revolute, a = 1.0)]
#[dh(rotary, a = 1.0)]
#[dh(revolute, a = missing)]
#[dh(prismatic, theta = "x")]
struct Arm;

fn main() {}
