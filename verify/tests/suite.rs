//! `verify::suite!` on an arm that is not bundled (the SCARA of `arms/scara.dh`, as a user's
//! crate would write it) and on a bundled one with options; and a property fails, naming
//! itself, on an arm whose table does not match its code.
#![allow(clippy::expect_used, reason = "tests fail loudly")]

use generated_kin::arms::Puma560;
use generated_kin::{ArmTable, Link};

generated_kin::arm!(file = "arms/scara.dh");

verify::suite!(Scara);
verify::suite!(
    Puma560,
    module = puma560_short,
    cases = 8,
    skip = [f32_agrees_with_f64]
);

#[test]
fn a_property_fails_and_names_itself() {
    // The PUMA's code against a table with one wrong length.
    let mut links: [Link; 6] = Puma560::TABLE.links;
    links[1].a += 1e-3;
    let table = ArmTable {
        links,
        ..Puma560::TABLE
    };
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let err = verify::suite::fk_and_jacobian_equal_the_generic_chain(&Puma560, &table.chain(), &q)
        .expect_err("the table does not match the code");
    let message = err.to_string();
    assert!(
        message.contains("fk_and_jacobian_equal_the_generic_chain: fk differs by")
            && message.contains("at q = [0.1, 0.2"),
        "{message}"
    );
    assert!(
        verify::suite::fk_and_jacobian_equal_the_generic_chain(&Puma560, &Puma560::CHAIN, &q)
            .is_ok()
    );
}

#[test]
fn the_bundled_arms_with_a_plan_are_found() {
    use generated_kin::arms::{Iiwa14, Jaco2, Panda, Ur5};
    assert!(verify::suite::plan(&Puma560::CHAIN).is_some());
    assert!(verify::suite::plan(&Ur5::CHAIN).is_some());
    assert!(verify::suite::plan(&Jaco2::CHAIN).is_some());
    assert!(verify::suite::plan(&Iiwa14::CHAIN).is_some());
    assert!(verify::suite::plan(&Panda::CHAIN).is_some());
    assert!(verify::suite::plan(&Scara::CHAIN).is_none());
}
