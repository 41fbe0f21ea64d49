//! Errors of the generic chain: a table or a joint vector that the chain refuses, with the
//! evidence (which entry, what value, what length was expected).

use core::fmt;

/// Why a [`DynChain`](crate::chain::DynChain) refused a table, a chain or a joint vector.
///
/// Every variant carries the evidence: the index of the offending entry and its value, or the
/// expected and the actual length.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ChainError {
    /// The table has no links.
    NoLinks,
    /// The table has `links` rows but `limits` limit entries (one per joint is required).
    LimitsLength {
        /// Number of D-H rows.
        links: usize,
        /// Number of limit entries given.
        limits: usize,
    },
    /// A D-H parameter is NaN or infinite.
    NonFiniteLink {
        /// Row (joint) index, 0-based, base to tool.
        index: usize,
        /// The column: `"alpha"`, `"a"`, `"d"` or `"theta"`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A joint limit is NaN or infinite (a joint without limits is `None`, not infinite).
    NonFiniteLimit {
        /// Joint index, 0-based.
        index: usize,
        /// `"lower"` or `"upper"`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A joint's limits have `lower > upper`.
    InvertedLimits {
        /// Joint index, 0-based.
        index: usize,
        /// The lower limit given.
        lower: f64,
        /// The upper limit given.
        upper: f64,
    },
    /// An entry of the base or the tool transform is NaN or infinite.
    NonFiniteTransform {
        /// `"base"` or `"tool"`.
        which: &'static str,
        /// Entry index in [`Pose::to_row_major`](crate::pose::Pose::to_row_major) order:
        /// 0..9 the rotation row-major, 9..12 the translation.
        entry: usize,
        /// The offending value.
        value: f64,
    },
    /// The joint vector has the wrong number of entries.
    JointCount {
        /// The chain's number of joints.
        expected: usize,
        /// The length of the joint vector given.
        got: usize,
    },
    /// A joint value is NaN or infinite.
    NonFiniteJoint {
        /// Joint index, 0-based.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The general chain has no joints.
    NoJoints,
    /// An entry of a general joint (its fixed transform, axis or offset) is NaN or infinite.
    NonFiniteJointData {
        /// Joint index, 0-based.
        index: usize,
        /// `"fixed"`, `"axis"` or `"offset"`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A general joint's axis is not a unit vector (zero, or scaled).
    AxisNotUnit {
        /// Joint index, 0-based.
        index: usize,
        /// The axis's length.
        norm: f64,
    },
}

impl fmt::Display for ChainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ChainError::NoLinks => write!(f, "the D-H table has no links"),
            ChainError::LimitsLength { links, limits } => write!(
                f,
                "the D-H table has {links} links but {limits} joint limit entries \
                 (one per joint expected)"
            ),
            ChainError::NonFiniteLink {
                index,
                field,
                value,
            } => write!(f, "link {index}: {field} = {value} is not finite"),
            ChainError::NonFiniteLimit {
                index,
                field,
                value,
            } => write!(f, "joint {index}: {field} limit = {value} is not finite"),
            ChainError::InvertedLimits {
                index,
                lower,
                upper,
            } => write!(
                f,
                "joint {index}: lower limit {lower} is greater than upper limit {upper}"
            ),
            ChainError::NonFiniteTransform {
                which,
                entry,
                value,
            } => write!(
                f,
                "{which} transform: entry {entry} (R row-major, then p) = {value} is not finite"
            ),
            ChainError::JointCount { expected, got } => {
                write!(f, "expected {expected} joint values, got {got}")
            }
            ChainError::NonFiniteJoint { index, value } => {
                write!(f, "joint value {index} = {value} is not finite")
            }
            ChainError::NoJoints => write!(f, "the chain has no joints"),
            ChainError::NonFiniteJointData {
                index,
                field,
                value,
            } => write!(
                f,
                "joint {index}: an entry of its {field} = {value} is not finite"
            ),
            ChainError::AxisNotUnit { index, norm } => {
                write!(f, "joint {index}: the axis has length {norm}, not 1")
            }
        }
    }
}

impl core::error::Error for ChainError {}
