generated_kin::arm! {
    arm Bad {
        convention: standard,
        joints: {
            j1: revolute { alpha: pi/2, a: 0, d: 0, theta: q, limits: [311, 49] deg },
        },
    }
}

fn main() {}
