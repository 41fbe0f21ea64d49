//! Table files: read and parse a `.dh` file, and turn the compiler's validated model
//! ([`dh_codegen::DhTable`]) into the runtime's generic chain ([`DynChain`]).

use std::path::Path;

use dh_codegen::DhTable;
use dh_codegen::model::{self, Transform};
use generated_kin::{ArmTable, ChainError, DynChain, JointLimits, Link, Pose};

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

/// Reads and parses the table file at `path` and builds its generic chain.
pub fn load_chain(path: &Path) -> Result<DynChain, Error> {
    to_chain(&load(path)?).map_err(|e| Error::input(format!("{}: {e}", path.display())))
}

/// The generic chain of a parsed table: the same rows, limits, base and tool transforms.
pub fn to_chain(table: &DhTable) -> Result<DynChain, ChainError> {
    DynChain::new(
        table.name.clone(),
        table.convention,
        table.joints.iter().map(link).collect(),
        table.joints.iter().map(limits).collect(),
        pose(&table.base),
        pose(&table.tool),
    )
}

/// The runtime table of a parsed table with `N` joints, checked as the generic chain checks it
/// (an input error naming `origin` for another joint count or a refused entry).
///
/// [`ArmTable`] holds `&'static str` names, as the macro emits them; for a table read at run
/// time the names are leaked: one table per run of a command, a few bytes.
pub fn to_arm_table<const N: usize>(table: &DhTable, origin: &str) -> Result<ArmTable<N>, Error> {
    to_chain(table).map_err(|e| Error::input(format!("{origin}: {e}")))?;
    let joints: &[model::Joint; N] = table.joints.as_slice().try_into().map_err(|_| {
        Error::input(format!(
            "{origin}: expected {N} joints, got {}",
            table.joints.len()
        ))
    })?;
    let leak = |s: &str| -> &'static str { Box::leak(s.to_owned().into_boxed_str()) };
    Ok(ArmTable {
        name: leak(&table.name),
        convention: table.convention,
        joint_names: joints.each_ref().map(|j| leak(&j.name)),
        links: joints.each_ref().map(link),
        limits: joints.each_ref().map(limits),
        base: pose(&table.base),
        tool: pose(&table.tool),
    })
}

fn limits(joint: &model::Joint) -> Option<JointLimits> {
    joint.limits.map(|l| JointLimits {
        lower: l.lower,
        upper: l.upper,
    })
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

/// A fixed transform as a pose (exact where its angles are multiples of pi/2).
fn pose(transform: &Transform) -> Pose<f64> {
    let (rotation, translation) = transform.matrix();
    Pose {
        rotation,
        translation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated_kin::arms::Jaco2;

    #[test]
    fn jaco2_table_converts_to_the_bundled_arm_table() {
        let text = include_str!("../../generated-kin/arms/jaco2.dh");
        let table = parse("jaco2.dh", text).and_then(|t| to_arm_table::<7>(&t, "jaco2.dh"));
        match table {
            Ok(t) => {
                let b = Jaco2::TABLE;
                assert_eq!(
                    (t.name, t.convention, t.joint_names, t.links, t.limits),
                    (b.name, b.convention, b.joint_names, b.links, b.limits)
                );
                assert_eq!((t.base, t.tool), (b.base, b.tool));
            }
            Err(e) => panic!("{e}"),
        }
        let six = parse("jaco2.dh", text).and_then(|t| to_arm_table::<6>(&t, "jaco2.dh"));
        assert!(matches!(six, Err(Error::Input(m)) if m.contains("expected 6 joints, got 7")));
    }

    #[test]
    fn jaco2_table_converts_to_the_bundled_table() {
        let text = include_str!("../../generated-kin/arms/jaco2.dh");
        let chain = parse("jaco2.dh", text)
            .and_then(|t| to_chain(&t).map_err(|e| Error::input(e.to_string())));
        let expected = DynChain::from_table(&Jaco2::TABLE);
        match (chain, expected) {
            (Ok(chain), Ok(expected)) => assert_eq!(chain, expected),
            other => panic!("{other:?}"),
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
