generated_kin::arm! {
    arm Bad {
        convention: standard,
        joints: {
            j1: revolute { alpha: 0, a: 0.5, d: q, theta: 0 },
            j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q * 2 },
        },
    }
}

fn main() {}
