use nullspace::PlanarArm;

type Length = u32;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: l2 }, revolute { a: 1.0 })]
struct Arm {
    l2: Length,
}

fn main() {}
