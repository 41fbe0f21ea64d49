// Every mistake is reported, each at its own token.
generated_kin::arm! {
    arm Bad {
        convention: standard,
        tool: trans(0, 0.1),
        joints: {
            j1: revolute { alpha: pi/2, a: 0, theta: q },
            j2: rotary { alpha: 0, a: 0.5, d: 0, theta: q },
            j3: prismatic { alpha: 0, a: 0, d: q, theta: 0, limits: [0, 1] deg, offset: 2 },
        },
    }
}

fn main() {}
