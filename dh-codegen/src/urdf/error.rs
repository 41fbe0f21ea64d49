//! What can be wrong with a URDF or with the chain asked of it, each at the line and column of
//! the offending element (or attribute value).

use core::fmt;

/// A URDF error at a position of the text (line and column from 1, columns in characters).
/// `Display` is `line:col: message`; a caller that knows the file prefixes its name.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfError {
    /// Line, from 1.
    pub line: usize,
    /// Column (in characters), from 1.
    pub column: usize,
    /// What is wrong.
    pub kind: UrdfErrorKind,
}

/// What is wrong, with the offending names and values.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfErrorKind {
    /// The text is not well-formed XML (the XML parser's message).
    Xml(String),
    /// The root element is not `<robot>`.
    NotARobot {
        /// The root element's name.
        found: String,
    },
    /// The robot has no `<link>`.
    NoLinks,
    /// A required attribute is missing.
    MissingAttribute {
        /// The element (`joint`, `parent`, ...).
        element: String,
        /// The attribute (`name`, `type`, `link`).
        attribute: String,
    },
    /// A required child element is missing.
    MissingElement {
        /// The joint.
        joint: String,
        /// The missing element (`parent` or `child`).
        element: String,
    },
    /// A number that does not parse.
    NotANumber {
        /// Which value (`origin xyz`, `limit lower`).
        attribute: String,
        /// The text.
        text: String,
    },
    /// A number that parses but is infinite or NaN.
    NonFinite {
        /// Which value.
        attribute: String,
        /// The text.
        text: String,
    },
    /// A vector with the wrong number of components.
    WrongCount {
        /// Which value.
        attribute: String,
        /// Components expected.
        expected: usize,
        /// Components found.
        found: usize,
    },
    /// A joint type that URDF does not define.
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type written.
        found: String,
    },
    /// Two links of one name.
    DuplicateLink(String),
    /// Two joints of one name.
    DuplicateJoint(String),
    /// A joint names a link that the robot does not have.
    MissingLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// A link is the child of two joints.
    TwoParents {
        /// The link.
        link: String,
        /// The first joint that has it as child.
        first: String,
        /// The second.
        second: String,
    },
    /// The joints form a cycle through this link.
    Cycle {
        /// A link on the cycle.
        link: String,
        /// The joint into that link.
        joint: String,
    },
    /// More than one link has no parent.
    SeveralRoots(Vec<String>),
    /// A base or tip name that is not a link of the robot.
    UnknownLink {
        /// `"base"` or `"tip"`.
        role: &'static str,
        /// The name asked for.
        name: String,
    },
    /// The tip is not in the subtree of the base.
    TipNotBelowBase {
        /// The tip.
        tip: String,
        /// The base.
        base: String,
    },
    /// No tip was given and the tree below the base has several leaves.
    SeveralLeaves {
        /// The base.
        base: String,
        /// The leaves below it, in document order.
        leaves: Vec<String>,
    },
    /// The path from base to tip has no moving joint.
    NoMovingJoint {
        /// The base.
        base: String,
        /// The tip.
        tip: String,
    },
    /// A `<mimic>` joint on the chain (its motion is not its own variable).
    Mimic {
        /// The joint.
        joint: String,
    },
    /// A floating or planar joint on the chain (more than one variable).
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// `floating` or `planar`.
        kind: &'static str,
    },
    /// A moving joint on the chain whose `<axis>` is zero.
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// `<limit lower upper>` with `lower > upper` on the chain.
    LimitsOrder {
        /// The joint.
        joint: String,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A snap tolerance that is negative, not finite or above pi/24 (half the snapping grid,
    /// beyond which every angle snaps). Reported at the `<robot>` element.
    InvalidSnap {
        /// The tolerance given.
        tolerance: f64,
    },
}

impl fmt::Display for UrdfErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfErrorKind as K;
        match self {
            K::Xml(m) => write!(f, "malformed XML: {m}"),
            K::NotARobot { found } => write!(f, "the root element is <{found}>, not <robot>"),
            K::NoLinks => f.write_str("the robot has no <link>"),
            K::MissingAttribute { element, attribute } => {
                write!(f, "<{element}> has no `{attribute}` attribute")
            }
            K::MissingElement { joint, element } => {
                write!(f, "joint `{joint}` has no <{element} link=...>")
            }
            K::NotANumber { attribute, text } => {
                write!(f, "{attribute}: `{text}` is not a number")?;
                if text.contains("${") || text.contains("$(") {
                    f.write_str(" (a xacro expression: expand the file with xacro first)")?;
                }
                Ok(())
            }
            K::NonFinite { attribute, text } => {
                write!(f, "{attribute}: `{text}` is not a finite number")
            }
            K::WrongCount {
                attribute,
                expected,
                found,
            } => write!(
                f,
                "{attribute} needs {expected} numbers separated by spaces, found {found}"
            ),
            K::UnknownJointType { joint, found } => write!(
                f,
                "joint `{joint}` has type `{found}`; URDF joints are revolute, continuous, \
                 prismatic, fixed, floating or planar"
            ),
            K::DuplicateLink(name) => write!(f, "a second link named `{name}`"),
            K::DuplicateJoint(name) => write!(f, "a second joint named `{name}`"),
            K::MissingLink { joint, link } => {
                write!(
                    f,
                    "joint `{joint}` names link `{link}`, which the robot does not have"
                )
            }
            K::TwoParents {
                link,
                first,
                second,
            } => write!(
                f,
                "link `{link}` is the child of two joints, `{first}` and `{second}` (a URDF is a \
                 tree)"
            ),
            K::Cycle { link, joint } => write!(
                f,
                "the joints form a cycle through link `{link}` (closed by joint `{joint}`); a \
                 URDF is a tree"
            ),
            K::SeveralRoots(roots) => write!(
                f,
                "several links have no parent joint ({}); a URDF has one root",
                list(roots)
            ),
            K::UnknownLink { role, name } => {
                write!(f, "the {role} `{name}` is not a link of the robot")
            }
            K::TipNotBelowBase { tip, base } => write!(
                f,
                "the tip `{tip}` is not below the base `{base}` in the link tree"
            ),
            K::SeveralLeaves { base, leaves } => write!(
                f,
                "the tree below `{base}` is not a chain: it ends in {}; choose one as the tip",
                list(leaves)
            ),
            K::NoMovingJoint { base, tip } => write!(
                f,
                "no revolute, continuous or prismatic joint between `{base}` and `{tip}`"
            ),
            K::Mimic { joint } => write!(
                f,
                "joint `{joint}` on the chain mimics another joint; a chain joint must have its \
                 own variable"
            ),
            K::UnsupportedJoint { joint, kind } => write!(
                f,
                "joint `{joint}` on the chain is {kind}; only revolute, continuous, prismatic and \
                 fixed joints make a serial chain"
            ),
            K::ZeroAxis { joint } => write!(f, "joint `{joint}` has a zero axis"),
            K::LimitsOrder {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint `{joint}` has limit lower = {lower} above upper = {upper}"
            ),
            K::InvalidSnap { tolerance } => write!(
                f,
                "snap tolerance {tolerance} must be a number from 0 to pi/24 (use off for none)"
            ),
        }
    }
}

fn list(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.kind)
    }
}

impl std::error::Error for UrdfError {}
