generated_kin::arm! {
    arm Bad {
        convention: standard,
        joints: {
            j1: revolute { alpha: 1e999, a: 1 / (2 - 2), d: 0, theta: q },
        },
    }
}

fn main() {}
