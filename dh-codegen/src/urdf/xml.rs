//! Reading the XML: the `<link>` and `<joint>` elements of `<robot>` into plain data with the
//! position of everything a later error or snapping report may point at. Only what kinematics
//! needs is read (a joint's type, parent, child, `<origin>`, `<axis>`, `<limit>` and whether
//! it has a `<mimic>`); geometry, inertia, transmissions, gazebo and any other tags are skipped
//! unread, so they cannot make a file fail.

use super::error::{UrdfError, UrdfErrorKind};

/// A position in the text: line and column (characters), from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Pos {
    pub line: usize,
    pub column: usize,
}

impl Pos {
    pub fn error(self, kind: UrdfErrorKind) -> UrdfError {
        UrdfError {
            line: self.line,
            column: self.column,
            kind,
        }
    }
}

/// A number of the file and where it was written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Num {
    pub value: f64,
    pub pos: Pos,
}

/// The joint types of URDF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

#[derive(Debug, Clone)]
pub(crate) struct LinkDef {
    pub name: String,
    pub pos: Pos,
}

/// A link named by a joint's `<parent>` or `<child>`.
#[derive(Debug, Clone)]
pub(crate) struct LinkRef {
    pub name: String,
    pub pos: Pos,
}

#[derive(Debug, Clone)]
pub(crate) struct LimitDef {
    pub lower: f64,
    pub upper: f64,
    pub pos: Pos,
}

#[derive(Debug, Clone)]
pub(crate) struct JointDef {
    pub name: String,
    pub pos: Pos,
    pub kind: JointType,
    pub parent: LinkRef,
    pub child: LinkRef,
    /// `<origin xyz>`, zero when absent.
    pub xyz: [Num; 3],
    /// `<origin rpy>` (roll, pitch, yaw), zero when absent.
    pub rpy: [Num; 3],
    /// `<axis xyz>`, `1 0 0` when absent (the URDF default).
    pub axis: [Num; 3],
    /// Where the axis was written (the joint when it was not).
    pub axis_pos: Pos,
    pub limit: Option<LimitDef>,
    /// Where the `<mimic>` element is, if the joint has one.
    pub mimic: Option<Pos>,
}

/// The robot as written.
#[derive(Debug, Clone)]
pub(crate) struct RobotDef {
    pub name: String,
    pub pos: Pos,
    pub links: Vec<LinkDef>,
    pub joints: Vec<JointDef>,
}

/// Line starts of the text, to turn byte offsets into positions.
struct Lines<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines { text, starts }
    }

    fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        // Offsets come from the XML parser, at character boundaries; `get` keeps a bad one
        // from panicking.
        let column = self
            .text
            .get(start..offset)
            .map_or(1, |s| s.chars().count() + 1);
        Pos { line, column }
    }
}

/// Reads the robot from the text.
pub(crate) fn read(text: &str) -> Result<RobotDef, UrdfError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let p = e.pos();
        // The parser's message ends with its own position; the error carries it.
        let message = e.to_string().replace(&format!(" at {p}"), "");
        UrdfError {
            line: p.row as usize,
            column: p.col as usize,
            kind: UrdfErrorKind::Xml(message),
        }
    })?;
    let lines = Lines::new(text);
    let reader = Reader { lines: &lines };
    let robot = doc.root_element();
    let robot_pos = lines.pos(robot.range().start);
    if robot.tag_name().name() != "robot" {
        return Err(robot_pos.error(UrdfErrorKind::NotARobot {
            found: robot.tag_name().name().to_owned(),
        }));
    }
    let namespace = robot.tag_name().namespace();
    // The robot's own elements: in its namespace (so `xacro:` elements are not taken for them).
    let own = |n: &roxmltree::Node<'_, '_>, name: &str| {
        n.is_element() && n.tag_name().name() == name && n.tag_name().namespace() == namespace
    };
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in robot.children() {
        if own(&node, "link") {
            links.push(LinkDef {
                name: reader.required(&node, "link", "name")?.to_owned(),
                pos: reader.pos(&node),
            });
        } else if own(&node, "joint") {
            joints.push(reader.joint(&node, &own)?);
        }
    }
    Ok(RobotDef {
        name: robot.attribute("name").unwrap_or_default().to_owned(),
        pos: robot_pos,
        links,
        joints,
    })
}

struct Reader<'l, 'a> {
    lines: &'l Lines<'a>,
}

type Node<'n, 'i> = roxmltree::Node<'n, 'i>;

impl Reader<'_, '_> {
    fn pos(&self, node: &Node<'_, '_>) -> Pos {
        self.lines.pos(node.range().start)
    }

    fn required<'n>(
        &self,
        node: &Node<'n, '_>,
        element: &str,
        attribute: &str,
    ) -> Result<&'n str, UrdfError> {
        node.attribute(attribute).ok_or_else(|| {
            self.pos(node).error(UrdfErrorKind::MissingAttribute {
                element: element.to_owned(),
                attribute: attribute.to_owned(),
            })
        })
    }

    fn joint(
        &self,
        node: &Node<'_, '_>,
        own: &dyn Fn(&Node<'_, '_>, &str) -> bool,
    ) -> Result<JointDef, UrdfError> {
        let pos = self.pos(node);
        let name = self.required(node, "joint", "name")?.to_owned();
        let type_text = self.required(node, "joint", "type")?;
        let kind = match type_text {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            other => {
                return Err(self.attribute_pos(node, "type").error(
                    UrdfErrorKind::UnknownJointType {
                        joint: name,
                        found: other.to_owned(),
                    },
                ));
            }
        };
        // The first of each element counts, as for other URDF readers.
        let first = |tag: &str| node.children().find(|c| own(c, tag));
        let link = |tag: &str| -> Result<LinkRef, UrdfError> {
            let Some(element) = first(tag) else {
                return Err(pos.error(UrdfErrorKind::MissingElement {
                    joint: name.clone(),
                    element: tag.to_owned(),
                }));
            };
            Ok(LinkRef {
                name: self.required(&element, tag, "link")?.to_owned(),
                pos: self.pos(&element),
            })
        };
        let parent = link("parent")?;
        let child = link("child")?;
        let zero = |p: Pos| [Num { value: 0.0, pos: p }; 3];
        let (mut xyz, mut rpy) = (zero(pos), zero(pos));
        if let Some(origin) = first("origin") {
            let origin_pos = self.pos(&origin);
            xyz = self
                .vector(&origin, "origin", "xyz")?
                .unwrap_or(zero(origin_pos));
            rpy = self
                .vector(&origin, "origin", "rpy")?
                .unwrap_or(zero(origin_pos));
        }
        let x_axis = |p: Pos| {
            let mut v = zero(p);
            v[0].value = 1.0;
            v
        };
        let (axis, axis_pos) = match first("axis") {
            Some(element) => {
                let p = self.pos(&element);
                (
                    self.vector(&element, "axis", "xyz")?.unwrap_or(x_axis(p)),
                    p,
                )
            }
            None => (x_axis(pos), pos),
        };
        let limit = match first("limit") {
            Some(element) => {
                // URDF's defaults: a missing bound is 0.
                let bound = |attribute: &str| -> Result<f64, UrdfError> {
                    Ok(self
                        .scalar(&element, "limit", attribute)?
                        .map_or(0.0, |n| n.value))
                };
                Some(LimitDef {
                    lower: bound("lower")?,
                    upper: bound("upper")?,
                    pos: self.pos(&element),
                })
            }
            None => None,
        };
        Ok(JointDef {
            mimic: first("mimic").map(|m| self.pos(&m)),
            name,
            pos,
            kind,
            parent,
            child,
            xyz,
            rpy,
            axis,
            axis_pos,
            limit,
        })
    }

    fn attribute_pos(&self, node: &Node<'_, '_>, name: &str) -> Pos {
        match node
            .attributes()
            .find(|a| a.name() == name && a.namespace().is_none())
        {
            Some(a) => self.lines.pos(a.range_value().start),
            None => self.pos(node),
        }
    }

    /// The numbers of an attribute, each with its own position.
    fn numbers(
        &self,
        node: &Node<'_, '_>,
        element: &str,
        attribute: &str,
    ) -> Result<Option<Vec<Num>>, UrdfError> {
        let Some(attr) = node
            .attributes()
            .find(|a| a.name() == attribute && a.namespace().is_none())
        else {
            return Ok(None);
        };
        let range = attr.range_value();
        let value = attr.value();
        let words: Vec<&str> = value.split_whitespace().collect();
        // Positions of the words in the raw text; the value's start for all when entities
        // made the raw text differ from the value.
        let raw = self.lines.text.get(range.clone()).unwrap_or_default();
        let raw_words = word_offsets(raw);
        let what = format!("{element} {attribute}");
        let mut out = Vec::with_capacity(words.len());
        for (i, word) in words.iter().enumerate() {
            let offset = match raw_words.get(i) {
                Some(&(o, w)) if raw_words.len() == words.len() && w == *word => range.start + o,
                _ => range.start,
            };
            let pos = self.lines.pos(offset);
            let value: f64 = word.parse().map_err(|_| {
                pos.error(UrdfErrorKind::NotANumber {
                    attribute: what.clone(),
                    text: (*word).to_owned(),
                })
            })?;
            if !value.is_finite() {
                return Err(pos.error(UrdfErrorKind::NonFinite {
                    attribute: what,
                    text: (*word).to_owned(),
                }));
            }
            out.push(Num { value, pos });
        }
        Ok(Some(out))
    }

    fn vector(
        &self,
        node: &Node<'_, '_>,
        element: &str,
        attribute: &str,
    ) -> Result<Option<[Num; 3]>, UrdfError> {
        let Some(v) = self.numbers(node, element, attribute)? else {
            return Ok(None);
        };
        match <[Num; 3]>::try_from(v) {
            Ok(v) => Ok(Some(v)),
            Err(v) => Err(self
                .attribute_pos(node, attribute)
                .error(UrdfErrorKind::WrongCount {
                    attribute: format!("{element} {attribute}"),
                    expected: 3,
                    found: v.len(),
                })),
        }
    }

    fn scalar(
        &self,
        node: &Node<'_, '_>,
        element: &str,
        attribute: &str,
    ) -> Result<Option<Num>, UrdfError> {
        let Some(v) = self.numbers(node, element, attribute)? else {
            return Ok(None);
        };
        match v.as_slice() {
            [n] => Ok(Some(*n)),
            _ => Err(self
                .attribute_pos(node, attribute)
                .error(UrdfErrorKind::WrongCount {
                    attribute: format!("{element} {attribute}"),
                    expected: 1,
                    found: v.len(),
                })),
        }
    }
}

/// The whitespace-separated words of `s` with their byte offsets.
fn word_offsets(s: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in s.char_indices() {
        match (c.is_whitespace(), start) {
            (true, Some(b)) => {
                out.push((b, &s[b..i]));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(b) = start {
        out.push((b, &s[b..]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_lines_and_characters() {
        let text = "ab\ncdé\nf";
        let lines = Lines::new(text);
        assert_eq!(lines.pos(0), Pos { line: 1, column: 1 });
        assert_eq!(lines.pos(3), Pos { line: 2, column: 1 });
        // `é` is two bytes, one character.
        assert_eq!(lines.pos(7), Pos { line: 2, column: 4 });
        assert_eq!(lines.pos(8), Pos { line: 3, column: 1 });
        assert_eq!(lines.pos(99), Pos { line: 3, column: 2 });
    }

    #[test]
    fn words_keep_their_offsets() {
        assert_eq!(
            word_offsets("  0 1.5\t-2 "),
            vec![(2, "0"), (4, "1.5"), (8, "-2")]
        );
        assert!(word_offsets("   ").is_empty());
    }
}
