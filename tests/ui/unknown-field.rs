use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = l2)]
#[dh(revolute, a = 1.0)]
struct Arm {
    l3: f64,
}

fn main() {}
