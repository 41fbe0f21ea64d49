//! Table files and the run-time chain: read and parse a `.dh` file, and turn the compiler's
//! general joint chain ([`JointChain`], what a table, or any other source, lowers to) into the
//! runtime's generic chain ([`DynChain`], [`ArmChain`]), from its numbers as the compiler
//! computes them once for the macro's `CHAIN` and here ([`JointChain::numeric`]).

use std::path::Path;

use dh_codegen::DhTable;
use dh_codegen::joints::{JointChain, NumericJoint, NumericPose};
use dh_codegen::model::{self, Transform};
use generated_kin::{ArmChain, ChainError, ChainJoint, DynChain, JointLimits, Link, Pose};
use verify::checks::DhRows;

use crate::error::Error;

/// Parses the text of a table; errors are `origin:line:col: message`, one a line.
pub fn parse(origin: &str, text: &str) -> Result<DhTable, Error> {
    dh_codegen::parse::parse_text(text).map_err(|errors| {
        let lines: Vec<String> = errors.0.iter().map(|e| format!("{origin}:{e}")).collect();
        if lines.is_empty() {
            Error::input(format!("{origin}: cannot parse the table"))
        } else {
            Error::input(lines.join("\n"))
        }
    })
}

/// Reads the table file at `path`; returns its text.
pub fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::io(format!("cannot read `{}`", path.display()), e))
}

/// Reads and parses the table file at `path`.
pub fn load(path: &Path) -> Result<DhTable, Error> {
    parse(&path.display().to_string(), &read(path)?)
}

/// The generic chain of a general joint chain: the same joints, limits, base and tool.
pub fn to_chain(chain: &JointChain) -> Result<DynChain, ChainError> {
    let numeric = chain.numeric();
    DynChain::from_joints(
        numeric.name,
        numeric.joints.iter().map(joint).collect(),
        pose(&numeric.base),
        pose(&numeric.tool),
    )
}

/// The runtime's general chain of a chain with `N` joints, checked as the generic chain checks
/// it (an input error naming `origin` for another joint count or a refused entry).
///
/// [`ArmChain`] holds `&'static str` names, as the macro emits them; for a chain read at run
/// time the names are leaked: one chain per run of a command, a few bytes.
pub fn to_arm_chain<const N: usize>(
    chain: &JointChain,
    origin: &str,
) -> Result<ArmChain<N>, Error> {
    to_chain(chain).map_err(|e| Error::input(format!("{origin}: {e}")))?;
    let numeric = chain.numeric();
    let joints: &[NumericJoint; N] = numeric.joints.as_slice().try_into().map_err(|_| {
        Error::input(format!(
            "{origin}: expected {N} joints, got {}",
            numeric.joints.len()
        ))
    })?;
    let leak = |s: &str| -> &'static str { Box::leak(s.to_owned().into_boxed_str()) };
    Ok(ArmChain {
        name: leak(&numeric.name),
        joint_names: joints.each_ref().map(|j| leak(&j.name)),
        base: pose(&numeric.base),
        joints: joints.each_ref().map(joint),
        tool: pose(&numeric.tool),
    })
}

/// The table's rows as the runtime writes them, with its base and tool: what `verify` holds
/// the table's chain to.
pub fn dh_rows(table: &DhTable) -> DhRows {
    DhRows {
        convention: table.convention,
        links: table.joints.iter().map(link).collect(),
        base: transform(&table.base),
        tool: transform(&table.tool),
    }
}

/// One joint in the runtime's type.
fn joint(j: &NumericJoint) -> ChainJoint {
    ChainJoint {
        kind: j.kind,
        fixed: pose(&j.fixed),
        axis: j.axis,
        reversed: j.reversed,
        offset: j.offset,
        limits: j.limits.map(|(lower, upper)| JointLimits { lower, upper }),
    }
}

/// One D-H row; the column of the joint variable holds its offset.
fn link(joint: &model::Joint) -> Link {
    Link {
        kind: joint.kind,
        alpha: joint.alpha.value,
        a: joint.a.value,
        d: joint.d.value,
        theta: joint.theta.value,
        reversed: joint.reversed,
    }
}

fn pose(&(rotation, translation): &NumericPose) -> Pose<f64> {
    Pose {
        rotation,
        translation,
    }
}

/// A fixed transform as a pose (exact where its angles are multiples of pi/2).
fn transform(transform: &Transform) -> Pose<f64> {
    pose(&transform.matrix())
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated_kin::arms::Jaco2;

    #[test]
    fn jaco2_table_converts_to_the_bundled_chain() {
        let text = include_str!("../../generated-kin/arms/jaco2.dh");
        let chain = parse("jaco2.dh", text).map(|t| JointChain::from_dh(&t));
        let arm = chain
            .as_ref()
            .map_err(ToString::to_string)
            .and_then(|c| to_arm_chain::<7>(c, "jaco2.dh").map_err(|e| e.to_string()));
        // The macro's `CHAIN` and the run-time chain come from the same numbers.
        assert_eq!(arm, Ok(Jaco2::CHAIN));
        let dynamic = chain
            .as_ref()
            .map_err(ToString::to_string)
            .and_then(|c| to_chain(c).map_err(|e| e.to_string()));
        assert_eq!(
            dynamic,
            DynChain::from_chain(&Jaco2::CHAIN).map_err(|e| e.to_string())
        );
        let six = chain.and_then(|c| to_arm_chain::<6>(&c, "jaco2.dh"));
        assert!(matches!(six, Err(Error::Input(m)) if m.contains("expected 6 joints, got 7")));
    }

    #[test]
    fn the_rows_are_the_bundled_table() {
        let text = include_str!("../../generated-kin/arms/jaco2.dh");
        let rows = parse("jaco2.dh", text).map(|t| dh_rows(&t));
        let b = Jaco2::TABLE;
        match rows {
            Ok(r) => assert_eq!(
                (r.convention, r.links.as_slice(), r.base, r.tool),
                (b.convention, b.links.as_slice(), b.base, b.tool)
            ),
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn parse_errors_carry_the_origin_and_position() {
        let message = parse("bad.dh", "arm X {\n    convention: sideways,\n}\n")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(
            message
                .lines()
                .any(|l| l.starts_with("bad.dh:2:17: unknown convention")),
            "{message}"
        );
    }
}
