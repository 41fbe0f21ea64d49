generated_kin::arm! {
    arm Bad {
        convention: modified,
        joints: {},
    }
}

fn main() {}
