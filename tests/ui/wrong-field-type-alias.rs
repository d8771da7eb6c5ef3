use nullspace::PlanarArm;

type Length = u32;

#[derive(PlanarArm)]
#[dh(revolute, a = 1.0)]
#[dh(revolute, a = l2)]
#[dh(revolute, a = 1.0)]
struct Arm {
    l2: Length,
}

fn main() {}
