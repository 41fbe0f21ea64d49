//! The URDF front end: a robot description read into the general joint model
//! ([`JointChain`]), exact where the file means exact.
//!
//! ```
//! use dh_codegen::urdf::{Snap, Urdf};
//!
//! let urdf = Urdf::parse(r#"
//!     <robot name="two">
//!       <link name="base"/> <link name="upper"/> <link name="tool"/>
//!       <joint name="shoulder" type="revolute">
//!         <parent link="base"/> <child link="upper"/>
//!         <origin xyz="0 0 0.3" rpy="1.5708 0 0"/> <axis xyz="0 0 1"/>
//!         <limit lower="-3" upper="3" effort="1" velocity="1"/>
//!       </joint>
//!       <joint name="elbow" type="continuous">
//!         <parent link="upper"/> <child link="tool"/>
//!         <origin xyz="0.4 0 0"/> <axis xyz="0 0 -1"/>
//!       </joint>
//!     </robot>"#).unwrap();
//! let arm = urdf.chain(None, None, Snap::default()).unwrap();
//! assert_eq!((arm.base.as_str(), arm.tip.as_str()), ("base", "tool"));
//! assert_eq!(arm.chain.dof(), 2);
//! assert!(arm.chain.joints[1].reversed, "axis 0 0 -1");
//! // 1.5708 became pi/2, and the change is listed.
//! assert_eq!(arm.snapped.len(), 1);
//! assert_eq!(arm.snapped[0].to_string(),
//!            "6:36: origin rpy roll of joint `shoulder`: 1.5708 -> pi/2 (change -3.67e-6)");
//! ```
//!
//! # The chain
//!
//! [`Urdf::parse`] reads the `<link>` and `<joint>` elements of `<robot>` and checks that they
//! form a tree (one root, every link at most one parent, no cycle, every named link present).
//! [`Urdf::chain`] takes the path from `base` to `tip` in that tree: `base` defaults to the
//! root; `tip` to the single leaf below `base` when that subtree is a chain (otherwise the
//! error lists its leaves). Fixed joints on the path fold into constant motions (of the next
//! moving joint, or the tool); revolute and continuous joints (continuous: no limits) turn,
//! prismatic joints slide, each with its `<limit lower upper>` as position limits (a missing
//! bound is 0, as URDF says; no `<limit>`, no limits; `lower > upper` is an error). Joints off
//! the path are not looked at beyond their syntax, so a gripper's `<mimic>` fingers or a
//! mobile base's `floating` joint do not stop an arm below them.
//!
//! Ignored: geometry (`<visual>`, `<collision>`), `<inertial>`, `<transmission>`, `<gazebo>`,
//! `<ros2_control>`, `<dynamics>`, `<safety_controller>`, `<calibration>`, materials, and any
//! element in another XML namespace (`xacro:`). A file still holding xacro expressions fails
//! at its first `${...}` number with a hint to expand it.
//!
//! # Lowering
//!
//! A joint is `Trans(xyz) · R(rpy) · motion`, with `R = Rz(yaw) Ry(pitch) Rx(roll)` (URDF's
//! roll, pitch, yaw about the fixed x, y, z axes), the motion about or along `<axis>` in the
//! joint's (child's) frame. `<axis>` defaults to `1 0 0` as in URDF, is normalised (URDF
//! allows any length) and must not be zero. An axis along `±x`, `±y` or `±z` (after snapping)
//! becomes that [`Axis`](crate::joints::Axis), `reversed` when negative. Any other axis `a`
//! becomes a motion about `z` between two constant rotations: `S` taking `z` to `a` before it
//! and `S⁻¹` after it (at the head of the next joint's constant motions, or the tool), so the
//! child frame is the file's. `S` is `Ry(atan2(ax, az))` when `ay = 0`, `Rx(atan2(-ay, az))`
//! when `ax = 0`, else `Rz(atan2(ay, ax)) Ry(atan2(|(ax, ay)|, az))`; its angles are numbers,
//! exact only where they are multiples of pi/2 (an axis component exactly zero). URDF joints
//! have no offset: each joint's `offset` is zero.
//!
//! # Snapping
//!
//! Files write pi/2 as `1.5708`, `1.570796327` or `1.57079632679`. With
//! [`Snap::Tolerance`] (default [`Snap::DEFAULT_TOLERANCE`], `1e-5` rad), an rpy angle within
//! the tolerance of a multiple of pi/12 becomes that multiple exactly
//! ([`Value::pi_fraction`](crate::model::Value::pi_fraction)), and a component of the
//! normalised axis within the tolerance of 0 becomes 0 (then a lone remaining component is
//! ±1), so that the structure folds away and the singularity analysis and IK plan see the
//! intended geometry. Lengths are never snapped. Every change is listed in
//! [`UrdfChain::snapped`]. [`Snap::Off`] keeps the literal values.
//!
//! **Accuracy.** Changing an rpy angle by `δ` turns the frames after it by exactly `|δ|` (a
//! rotation about one axis of an intermediate frame); zeroing axis components of size `δ`
//! turns the axis by about `|δ|`, and the joint's motion (rotation about it, then back) by at
//! most twice that. A rotation by `δ` moves a point at distance `L` from its centre by at most
//! `|δ| L`. So, to first order, the snapped model's tool position differs from the literal
//! file's by at most `Σ |δ_i| L_i` (`L_i`: from the frame of snapped value `i` to the tool
//! point; twice the term for an axis component) and its orientation by `Σ |δ_i|` (likewise).
//! For `1.5708` (3.7e-6 rad from pi/2) on a 1 m arm that is 3.7 µm, far below the
//! repeatability of any arm (20 µm and more); for `1.57079632679` it is 5e-12 m. The
//! integration tests check this bound on real files (`dh-codegen/tests/urdf.rs`). With
//! [`Snap::Off`] the lowered chain computes the file's own numbers, the same as other URDF
//! tools to rounding.
//!
//! # Errors
//!
//! Every [`UrdfError`] carries the line and column of the offending element or number:
//! malformed XML, a non-finite or unparsable number, a missing link, a link with two parents,
//! a cycle, several roots, an unknown joint type; on the chain, a `<mimic>` joint, a floating
//! or planar joint, a zero axis, limits out of order; an unknown base or tip (at `<robot>`), a
//! tip not below the base, several leaves and no tip, no moving joint.

mod error;
mod lower;
mod tree;
mod xml;

pub use error::{UrdfError, UrdfErrorKind};
pub use lower::{Snap, Snapped};

use crate::joints::JointChain;
use tree::Tree;
use xml::RobotDef;

/// A parsed URDF whose links form a tree.
#[derive(Debug, Clone)]
pub struct Urdf {
    robot: RobotDef,
    tree: Tree,
}

/// A chain of a URDF, lowered.
#[derive(Debug, Clone)]
pub struct UrdfChain {
    /// The joints from `base` to `tip` (named after the robot; `base` transform the
    /// identity, the base link's frame being the chain's base frame; the tip link's frame the
    /// tool frame).
    pub chain: JointChain,
    /// Every value that snapping changed, in file order along the chain.
    pub snapped: Vec<Snapped>,
    /// The base link (the root when none was asked for).
    pub base: String,
    /// The tip link (the single leaf when none was asked for).
    pub tip: String,
}

impl Urdf {
    /// Reads a URDF and checks its link tree.
    pub fn parse(text: &str) -> Result<Urdf, UrdfError> {
        let robot = xml::read(text)?;
        let tree = Tree::new(&robot)?;
        Ok(Urdf { robot, tree })
    }

    /// The robot's `name` attribute (empty when it has none).
    pub fn name(&self) -> &str {
        &self.robot.name
    }

    /// The root link.
    pub fn root(&self) -> &str {
        &self.robot.links[self.tree.root].name
    }

    /// The leaf links (without child joints), in document order.
    pub fn leaves(&self) -> Vec<&str> {
        self.tree
            .leaves_below(self.tree.root)
            .into_iter()
            .map(|l| self.robot.links[l].name.as_str())
            .collect()
    }

    /// The chain from `base` (default: the root) to `tip` (default: the single leaf below
    /// `base`), lowered with `snap`.
    pub fn chain(
        &self,
        base: Option<&str>,
        tip: Option<&str>,
        snap: Snap,
    ) -> Result<UrdfChain, UrdfError> {
        let at_robot = |kind| self.robot.pos.error(kind);
        let tolerance = lower::tolerance(snap).map_err(at_robot)?;
        let link = |role: &'static str, name: &str| {
            self.tree.by_name.get(name).copied().ok_or_else(|| {
                at_robot(error::UrdfErrorKind::UnknownLink {
                    role,
                    name: name.to_owned(),
                })
            })
        };
        let base = match base {
            Some(name) => link("base", name)?,
            None => self.tree.root,
        };
        let name = |l: usize| self.robot.links[l].name.clone();
        let at_link = |l: usize, kind| self.robot.links[l].pos.error(kind);
        let tip = match tip {
            Some(name) => link("tip", name)?,
            None => match self.tree.leaves_below(base).as_slice() {
                [leaf] => *leaf,
                leaves => {
                    return Err(at_link(
                        base,
                        UrdfErrorKind::SeveralLeaves {
                            base: name(base),
                            leaves: leaves.iter().map(|&l| name(l)).collect(),
                        },
                    ));
                }
            },
        };
        let path = self.tree.path(base, tip).ok_or_else(|| {
            at_link(
                tip,
                UrdfErrorKind::TipNotBelowBase {
                    tip: name(tip),
                    base: name(base),
                },
            )
        })?;
        let (chain, snapped) = lower::lower(&self.robot, &path, tolerance)?;
        if chain.joints.is_empty() {
            return Err(at_link(
                tip,
                UrdfErrorKind::NoMovingJoint {
                    base: name(base),
                    tip: name(tip),
                },
            ));
        }
        Ok(UrdfChain {
            chain,
            snapped,
            base: name(base),
            tip: name(tip),
        })
    }
}
