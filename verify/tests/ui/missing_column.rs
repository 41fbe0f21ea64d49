// `d` is missing: the error points at the joint's name.
generated_kin::arm! {
    arm Bad {
        convention: standard,
        joints: {
            j1: revolute { alpha: 0, a: 0.5, theta: q },
        },
    }
}

fn main() {}
