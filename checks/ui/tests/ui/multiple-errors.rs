use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = pose, speed = 2)]
#[joints(
    revolute { a: 1.0 },
    rotary { a: 1.0 },
    revolute { a: missing },
    prismatic { theta: "x" },
)]
struct Arm;

fn main() {}
