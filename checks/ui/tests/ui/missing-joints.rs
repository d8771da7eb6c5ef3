use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[arm(task = position)]
struct Arm;

fn main() {}
