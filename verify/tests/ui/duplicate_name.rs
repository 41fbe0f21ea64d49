generated_kin::arm! {
    arm Bad {
        convention: standard,
        joints: {
            j1: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
            j1: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
        },
    }
}

fn main() {}
