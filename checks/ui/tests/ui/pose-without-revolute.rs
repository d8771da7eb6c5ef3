use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints(
    prismatic { a: 1.0 },
    prismatic { a: 1.0, theta: 1.0 },
    prismatic { a: 1.0, theta: 2.0 },
    prismatic { a: 1.0, theta: 3.0 },
)]
struct Arm;

fn main() {}
