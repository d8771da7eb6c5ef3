use nullspace::PlanarArm;

#[derive(PlanarArm)]
#[joints(revolute { a: 1.0 })]
union Arm {
    a: f64,
}

fn main() {}
