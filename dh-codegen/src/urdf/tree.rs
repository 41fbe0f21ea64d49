//! The link tree: every joint a parent-to-child edge, every link at most one parent, one root,
//! no cycle; and the chain between two links of it.

use super::error::{UrdfError, UrdfErrorKind};
use super::xml::RobotDef;
use std::collections::HashMap;

/// The tree of a robot, by indices into its links and joints.
#[derive(Debug, Clone)]
pub(crate) struct Tree {
    /// Per link: the joint that has it as child.
    pub parent_joint: Vec<Option<usize>>,
    /// Per link: the joints that have it as parent, in document order.
    pub child_joints: Vec<Vec<usize>>,
    /// Per joint: its parent link.
    pub parent_link: Vec<usize>,
    /// Per joint: its child link.
    pub child_link: Vec<usize>,
    /// The root link.
    pub root: usize,
    /// Link names to indices.
    pub by_name: HashMap<String, usize>,
}

impl Tree {
    /// Checks the tree rules, in the order a reader would fix them: names, then links that
    /// joints name, then parents, then cycles, then roots.
    pub fn new(robot: &RobotDef) -> Result<Tree, UrdfError> {
        if robot.links.is_empty() {
            return Err(robot.pos.error(UrdfErrorKind::NoLinks));
        }
        let mut by_name = HashMap::with_capacity(robot.links.len());
        for (i, link) in robot.links.iter().enumerate() {
            if by_name.insert(link.name.clone(), i).is_some() {
                return Err(link
                    .pos
                    .error(UrdfErrorKind::DuplicateLink(link.name.clone())));
            }
        }
        let mut joint_names = HashMap::with_capacity(robot.joints.len());
        let n = robot.links.len();
        let mut parent_joint: Vec<Option<usize>> = vec![None; n];
        let mut child_joints = vec![Vec::new(); n];
        let mut parent_link = Vec::with_capacity(robot.joints.len());
        let mut child_link = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(joint
                    .pos
                    .error(UrdfErrorKind::DuplicateJoint(joint.name.clone())));
            }
            let find = |r: &super::xml::LinkRef| {
                by_name.get(&r.name).copied().ok_or_else(|| {
                    r.pos.error(UrdfErrorKind::MissingLink {
                        joint: joint.name.clone(),
                        link: r.name.clone(),
                    })
                })
            };
            let (p, c) = (find(&joint.parent)?, find(&joint.child)?);
            if let Some(first) = parent_joint[c] {
                return Err(joint.child.pos.error(UrdfErrorKind::TwoParents {
                    link: joint.child.name.clone(),
                    first: robot.joints[first].name.clone(),
                    second: joint.name.clone(),
                }));
            }
            parent_joint[c] = Some(j);
            child_joints[p].push(j);
            parent_link.push(p);
            child_link.push(c);
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
        // Links reached from the roots; with one parent each, the others hang on a cycle.
        let mut reached = vec![false; n];
        let mut stack = roots.clone();
        while let Some(l) = stack.pop() {
            reached[l] = true;
            stack.extend(child_joints[l].iter().map(|&j| child_link[j]));
        }
        if let Some(start) = (0..n).find(|&l| !reached[l]) {
            // Walk up from an unreached link until a link repeats: that link is on the cycle.
            let mut seen = vec![false; n];
            let mut l = start;
            while !seen[l] {
                seen[l] = true;
                // Unreached links all have parents (roots are reached).
                let Some(j) = parent_joint[l] else { break };
                l = parent_link[j];
            }
            let joint = parent_joint[l].unwrap_or(0);
            let def = &robot.joints[joint];
            return Err(def.pos.error(UrdfErrorKind::Cycle {
                link: robot.links[l].name.clone(),
                joint: def.name.clone(),
            }));
        }
        match roots.as_slice() {
            [root] => Ok(Tree {
                parent_joint,
                child_joints,
                parent_link,
                child_link,
                root: *root,
                by_name,
            }),
            // No roots means every link is unreached, handled above; several remain.
            _ => Err(robot.links[roots[1]].pos.error(UrdfErrorKind::SeveralRoots(
                roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            ))),
        }
    }

    /// The leaves (links without child joints) of the subtree at `base`, in document order.
    pub fn leaves_below(&self, base: usize) -> Vec<usize> {
        let mut leaves = Vec::new();
        let mut stack = vec![base];
        while let Some(l) = stack.pop() {
            if self.child_joints[l].is_empty() {
                leaves.push(l);
            }
            stack.extend(self.child_joints[l].iter().map(|&j| self.child_link[j]));
        }
        leaves.sort_unstable();
        leaves
    }

    /// The joints from `base` down to `tip`, or `None` when `tip` is not below `base`.
    pub fn path(&self, base: usize, tip: usize) -> Option<Vec<usize>> {
        let mut joints = Vec::new();
        let mut l = tip;
        while l != base {
            let j = self.parent_joint[l]?;
            joints.push(j);
            l = self.parent_link[j];
        }
        joints.reverse();
        Some(joints)
    }
}
