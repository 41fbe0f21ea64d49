//! The lane form against the scalar form, by both programs' interpreters, on tables that
//! exercise every path: joints not a multiple of 4 (overlapping groups) and fewer than 4
//! (padded lanes), prismatic joints, reversed joints, offsets that are and are not quarter
//! turns, general twists, base and tool translations, both conventions.

use super::*;
use crate::derive::derive_chain;
use crate::lower::lower as lower_scalar;
use crate::parse::parse_text;
use dh_core::rng::XorShift;

const JACO2: &str =
    "arm Jaco2 { convention: standard, base: rot_y(pi), tool: rot_z(pi/2), joints: {
    j1: revolute { alpha: pi/2, a: 0, d: -0.2755, theta: q },
    j2: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
    j3: revolute { alpha: pi/2, a: 0, d: -0.41, theta: q },
    j4: revolute { alpha: pi/2, a: 0, d: -0.0098, theta: q },
    j5: revolute { alpha: pi/2, a: 0, d: -0.3111, theta: q },
    j6: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
    j7: revolute { alpha: pi, a: 0, d: -0.2638, theta: q },
} }";

const MIXED: &str = "arm Mixed { convention: CONV,
    base: trans(0.1, -0.2, 0.3) * rot_x(0.7), tool: rot_y(-0.4) * trans(0, 0.05, 0.12), joints: {
    j1: revolute { alpha: 0.3, a: 0.1, d: 0.2, theta: q + 0.25 },
    j2: prismatic { alpha: -pi/2, a: 0.05, d: q + 0.1, theta: 0.4 },
    j3: revolute { alpha: 1.1, a: -0.2, d: 0, theta: -q + 0.6 },
    j4: revolute { alpha: pi/2, a: 0, d: 0.15, theta: -q + pi/2 },
    j5: revolute { alpha: -pi/2, a: 0.3, d: 0, theta: q },
    j6: prismatic { alpha: 0, a: 0, d: 0.2 - q, theta: pi },
} }";

const PLANAR: &str = "arm Planar { convention: standard, joints: {
    j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
    j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q + 0.3 },
} }";

const SLIDE: &str = "arm Slide { convention: modified, joints: {
    j1: prismatic { alpha: 0, a: 0, d: q, theta: 0 },
} }";

/// Nine joints: three groups, the last overlapping the second by three lanes.
const LONG: &str = "arm Long { convention: standard, tool: trans(0, 0, 0.1), joints: {
    j1: revolute { alpha: pi/2, a: 0, d: 0.3, theta: q },
    j2: revolute { alpha: -pi/2, a: 0.2, d: 0, theta: q - pi/2 },
    j3: revolute { alpha: pi/2, a: 0, d: 0.25, theta: q },
    j4: prismatic { alpha: 0, a: 0.1, d: q, theta: 0 },
    j5: revolute { alpha: 0.4, a: 0, d: 0.2, theta: q },
    j6: revolute { alpha: pi/2, a: 0.05, d: 0, theta: -q },
    j7: revolute { alpha: -pi/2, a: 0, d: 0.1, theta: q + 1.0 },
    j8: revolute { alpha: pi/2, a: 0, d: 0, theta: q },
    j9: revolute { alpha: 0, a: 0, d: 0.08, theta: q },
} }";

fn tables() -> Vec<JointChain> {
    let mixed_std = MIXED.replace("CONV", "standard");
    let mixed_mod = MIXED.replace("CONV", "modified");
    [JACO2, &mixed_std, &mixed_mod, PLANAR, SLIDE, LONG]
        .iter()
        .map(|src| match parse_text(src) {
            Ok(t) => JointChain::from_dh(&t),
            Err(e) => panic!("test table does not parse: {e:?}"),
        })
        .collect()
}

/// Both forms' numbers of fk and of the Jacobian (rotation row-major, translation, then the
/// Jacobian row-major), and the largest difference between them, relative to the larger of 1
/// and the number. (Not zero: the scalar graph folds constants component by component, e.g.
/// `0.2 (sin(alpha) s1)` into `(0.2 sin(alpha)) s1`, where a register mixes such a component with
/// others and keeps the product as it came; a rounding apart.)
fn worst_difference(chain: &JointChain, cases: usize) -> f64 {
    let scalar = derive_chain(chain);
    let (sf, sj) = (
        lower_scalar(&scalar.graph, &scalar.fk_outputs()),
        lower_scalar(&scalar.graph, &scalar.jacobian_outputs()),
    );
    let lanes = ArmLanes::new(chain);
    let mut rng = XorShift::new(7);
    let mut worst = 0.0f64;
    for _ in 0..cases {
        let q: Vec<f64> = (0..chain.dof()).map(|_| rng.uniform(-4.0, 4.0)).collect();
        let want: Vec<f64> = sf.eval(&q).into_iter().chain(sj.eval(&q)).collect();
        let fk = LaneProgram::pose_numbers(&lanes.fk.eval(&q));
        let jac = LaneProgram::jacobian_numbers(chain.dof(), &lanes.jacobian.eval(&q));
        let both = lanes.fk_jacobian.eval(&q);
        let mut got = fk.clone();
        got.extend(&jac);
        let mut got_both = LaneProgram::pose_numbers(&both[..4]);
        got_both.extend(LaneProgram::jacobian_numbers(chain.dof(), &both[4..]));
        assert_eq!(want.len(), got.len());
        for ((w, g), b) in want.iter().zip(&got).zip(&got_both) {
            assert!(w.is_finite() && g.is_finite());
            let scale = w.abs().max(1.0);
            worst = worst.max((w - g).abs() / scale).max((w - b).abs() / scale);
        }
    }
    worst
}

#[test]
fn lane_and_scalar_forms_agree() {
    // The JACO2 (a bundled arm) to the 1e-15 that `verify` asks of every bundled arm; the
    // synthetic tables, with metres of prismatic travel and general twists, to a few roundings.
    for (i, chain) in tables().iter().enumerate() {
        let worst = worst_difference(chain, 200);
        let tolerance = if i == 0 { 1e-15 } else { 4e-15 };
        assert!(
            worst <= tolerance,
            "{}: worst difference {worst:e}",
            chain.name
        );
    }
}

#[test]
fn groups_and_sin_cos_registers() {
    let chains = tables();
    // JACO2: two overlapping groups (joints 1-4, 4-7), both through the sin/cos kernel; the
    // Jacobian does not depend on joint 7, but joint 7 shares group 2 with joints 4-6.
    let jaco2 = ArmLanes::new(&chains[0]);
    assert_eq!(jaco2.fk_jacobian.counts.sin_cos, 2);
    assert_eq!(jaco2.fk.counts.sin_cos, 2);
    // Planar: one padded group; the single prismatic arm needs no sine at all.
    assert_eq!(ArmLanes::new(&chains[3]).fk_jacobian.counts.sin_cos, 1);
    assert_eq!(ArmLanes::new(&chains[4]).fk_jacobian.counts.sin_cos, 0);
    // Mixed: reversed joints and offsets go into the angle register, one fused step.
    let mixed = ArmLanes::new(&chains[1]);
    let angles = &mixed.fk.angles;
    assert!(angles[0][2].reversed && (angles[0][2].offset - 0.6).abs() < 1e-15);
    assert!(
        !angles[0][3].reversed && angles[0][3].offset == 0.0,
        "quarter turns fold"
    );
}

#[test]
fn jaco2_costs_fewer_register_operations_than_scalar_ones() {
    let chain = &tables()[0];
    let scalar = derive_chain(chain);
    let outs: Vec<_> = scalar
        .fk_outputs()
        .into_iter()
        .chain(scalar.jacobian_outputs())
        .collect();
    let s = lower_scalar(&scalar.graph, &outs).counts;
    let l = ArmLanes::new(chain).fk_jacobian.counts;
    eprintln!("jaco2 fk_jacobian: scalar {s:?}, lanes {l:?}");
    // A joint's rotation: 4 register operations (2 of them fused) against 12 scalar ones.
    assert!(l.arithmetic() * 2 < s.fused());
    // One transpose each for the axes and the levers of each group, one for the pose.
    assert!(l.shuffle >= 2 * 7);
}
