use nullspace::PlanarArm;

// One type parameter is the scalar; a second one (or a lifetime) has no meaning.
#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]
struct Arm<'a, T> {
    tag: &'a T,
}

fn main() {}
