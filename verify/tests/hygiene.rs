//! The generated code uses fully qualified paths only: it still compiles when the invoking
//! scope shadows the prelude's names.
#![deny(warnings)]
#![allow(dead_code, non_camel_case_types)]

struct Result;
struct Option;
struct Some;
struct None;
struct f64;
struct Pose;
struct Scalar;
trait Kinematics {}

generated_kin::arm! {
    arm Shadowed {
        convention: standard,
        base: rot_z(pi/4) * trans(0, 0, 0.1),
        joints: {
            a: revolute { alpha: pi/2, a: 0.1, d: 0.2, theta: q, limits: [-90, 90] deg },
            b: prismatic { alpha: 0, a: 0, d: q + 0.05, theta: pi/2 },
        },
    }
}

#[test]
fn shadowed_names_do_not_break_the_generated_code() {
    let p = Shadowed::fk(&[0.1f32, 0.2]);
    assert!(p.translation.iter().all(|x| x.is_finite()));
}
