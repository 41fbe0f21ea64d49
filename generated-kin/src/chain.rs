//! The generic numeric chain: any arm, at run time, computed as the textbook does it.
//!
//! The arm is the general chain ([`ArmChain`], [`ChainJoint`]): each joint a fixed transform,
//! then a motion about (revolute) or along (prismatic) a unit axis of the joint's frame by
//! `±q + offset`. Forward kinematics is the product of the rigid transforms
//! `world_T_tool = base * F_1 M_1(q_1) * ... * F_N M_N(q_N) * tool` (nalgebra; the frames are
//! reported as homogeneous [`Matrix4`]s), with `M` a rotation about the axis (Rodrigues'
//! formula) or a translation along it. The geometric
//! Jacobian is built column by column from the joint axes: `[z_i x (p_tool - o_i); z_i]` for a
//! revolute joint, `[z_i; 0]` for a prismatic one, with `z_i` the axis in world coordinates
//! (negated for a reversed joint) and `o_i` the origin of the joint's frame, rows
//! `[v_x v_y v_z w_x w_y w_z]`.
//!
//! A D-H table is one source of such a chain ([`ArmTable::chain`]: standard D-H joint `i`
//! turns about `z_{i-1}` through `o_{i-1}`, modified about `z_i` through `o_i`), so
//! [`Chain::new`] and [`DynChain::new`] take tables too.
//!
//! This is the reference that generated code is verified against and the baseline it is
//! benchmarked against, so it is deliberately plain. [`Chain`] (joint count known at compile
//! time, implements [`Kinematics`]) and [`DynChain`] (any chain read at run time) share one
//! implementation of the math.

use nalgebra::{Matrix3, Matrix4, Matrix6xX, Vector3};

use crate::error::ChainError;
use crate::kinematics::Kinematics;
use crate::pose::{Jacobian, Pose};
use crate::table::{
    ArmChain, ArmTable, ChainJoint, Convention, JointKind, JointLimits, Link, dh_joint, dh_tool,
};

/// The homogeneous 4x4 matrix `[R p; 0 0 0 1]` of a pose (metres).
pub fn pose_to_matrix(pose: &Pose<f64>) -> Matrix4<f64> {
    let (r, p) = (&pose.rotation, &pose.translation);
    #[rustfmt::skip]
    let m = Matrix4::new(
        r[0][0], r[0][1], r[0][2], p[0],
        r[1][0], r[1][1], r[1][2], p[1],
        r[2][0], r[2][1], r[2][2], p[2],
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// The pose held in the upper 3x4 block of a homogeneous matrix (the bottom row is ignored).
pub fn matrix_to_pose(m: &Matrix4<f64>) -> Pose<f64> {
    Pose {
        rotation: [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ],
        translation: [m[(0, 3)], m[(1, 3)], m[(2, 3)]],
    }
}

/// The link matrix `T_i = {i-1}_T_{i}` of one D-H row at joint value `q` (radians for a
/// revolute joint, metres for a prismatic one), in the given convention: the textbook's closed
/// form, for comparisons with the general chain.
pub fn link_matrix(convention: Convention, link: &Link, q: f64) -> Matrix4<f64> {
    let (sa, ca) = link.alpha.sin_cos();
    let q = if link.reversed { -q } else { q };
    let (theta, d) = match link.kind {
        JointKind::Revolute => (q + link.theta, link.d),
        JointKind::Prismatic => (link.theta, q + link.d),
    };
    let (st, ct) = theta.sin_cos();
    let a = link.a;
    #[rustfmt::skip]
    let m = match convention {
        // Rz(theta) Tz(d) Tx(a) Rx(alpha)
        Convention::Standard => Matrix4::new(
            ct, -st * ca,  st * sa, a * ct,
            st,  ct * ca, -ct * sa, a * st,
            0.0,      sa,       ca,      d,
            0.0,     0.0,      0.0,    1.0,
        ),
        // Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d)
        Convention::Modified => Matrix4::new(
                 ct,      -st, 0.0,       a,
            st * ca,  ct * ca, -sa, -sa * d,
            st * sa,  ct * sa,  ca,  ca * d,
                0.0,      0.0, 0.0,     1.0,
        ),
    };
    m
}

/// The matrix of joint `joint`'s motion at `q`: the rotation about its unit axis by
/// `±q + offset`, or the translation along it.
pub fn motion_matrix(joint: &ChainJoint, q: f64) -> Matrix4<f64> {
    let u = Vector3::from(joint.axis);
    let amount = joint.motion(q);
    let mut m = Matrix4::identity();
    match joint.kind {
        JointKind::Revolute => m
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&rotation_about(&u, amount)),
        JointKind::Prismatic => m.fixed_view_mut::<3, 1>(0, 3).copy_from(&(u * amount)),
    }
    m
}

/// The rotation about the unit `u` by `angle` (Rodrigues: `c I + s [u]x + (1 - c) u u^T`).
fn rotation_about(u: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::identity() * c + u.cross_matrix() * s + u * u.transpose() * (1.0 - c)
}

/// One joint of [`Frames`]: where the joint's frame is after its motion, and its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFrame {
    /// `world_T` of the joint's frame after its motion, homogeneous, metres.
    pub frame: Matrix4<f64>,
    /// The joint's unit axis in world coordinates, as the chain writes it (a reversed joint
    /// turns about, or slides along, its negation).
    pub axis: Vector3<f64>,
}

/// Every frame of a chain at one configuration, as homogeneous matrices in world (base)
/// coordinates, metres.
///
/// `S` holds the joints' frames: `[JointFrame; N]` from [`Chain::frames`],
/// `Vec<JointFrame>` from [`DynChain::frames`].
#[derive(Debug, Clone, PartialEq)]
pub struct Frames<S> {
    /// `world_T_0`: the chain's base transform.
    pub base: Matrix4<f64>,
    /// `joints[k]`: joint `k + 1`'s frame after its motion (`world_T_{k+1}`), and its axis.
    pub joints: S,
    /// `world_T_tool = world_T_N * tool`: the pose `fk` returns.
    pub tool: Matrix4<f64>,
}

impl<S: AsRef<[JointFrame]>> Frames<S> {
    /// `world_T_k` for `k` in `0..=N`: `0` is the base frame, `k` joint `k`'s frame after its
    /// motion (for a modified D-H table, the D-H frame `k`; for a standard one, the D-H frame
    /// `k - 1` turned by joint `k`); `None` past the last joint.
    pub fn frame(&self, k: usize) -> Option<&Matrix4<f64>> {
        match k {
            0 => Some(&self.base),
            _ => self.joints.as_ref().get(k - 1).map(|j| &j.frame),
        }
    }

    /// The axis of joint `j` (0-based, so the chain's joint `j + 1`), in world coordinates:
    /// `(point on the axis, unit direction)`, metres. A revolute joint turns about this line,
    /// a prismatic joint slides along the direction. The point is the origin of the joint's
    /// frame after its motion (for a D-H table: `o_j` standard, `o_{j+1}` modified), the
    /// direction the axis as the chain writes it (`z` for a table): a reversed joint (`-q`)
    /// turns about (slides along) its negation. `None` past the last joint.
    pub fn joint_axis(&self, j: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let joint = self.joints.as_ref().get(j)?;
        Some((origin_of(&joint.frame), joint.axis))
    }

    /// The tool frame's origin in world coordinates, metres.
    pub fn tool_origin(&self) -> Vector3<f64> {
        origin_of(&self.tool)
    }

    /// The tool pose `world_T_tool` as a [`Pose`].
    pub fn tool_pose(&self) -> Pose<f64> {
        matrix_to_pose(&self.tool)
    }
}

/// Origin (translation column) of a homogeneous matrix.
fn origin_of(m: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)])
}

// ---------------------------------------------------------------------------------------------
// The math, once, over slices. Callers have checked that `q` and `out` are as long as `joints`
// (extra entries are ignored, missing ones leave frames/columns unset: never a panic).
// ---------------------------------------------------------------------------------------------

/// Fills `out[k]` with joint `k`'s frame after its motion and returns `world_T_tool`. The
/// frames are kept as rotation and translation: a fixed transform `(R_f, p_f)` moves the frame
/// to `(R R_f, p + R p_f)`, a turn `R_m` to `(R R_m, p)`, a slide by `d u` to `(R, p + R d u)`,
/// so no product multiplies the constant bottom row of a homogeneous matrix.
fn fill_frames(
    joints: &[ChainJoint],
    fixed: &[Fixed],
    q: &[f64],
    base: &Matrix4<f64>,
    tool: &Matrix4<f64>,
    out: &mut [JointFrame],
) -> Matrix4<f64> {
    let (mut r, mut p) = split(base);
    for (((joint, (rf, pf)), &qi), slot) in joints.iter().zip(fixed).zip(q).zip(out.iter_mut()) {
        p += r * pf;
        r *= rf;
        let u = Vector3::from(joint.axis);
        let amount = joint.motion(qi);
        match joint.kind {
            JointKind::Revolute => r *= rotation_about(&u, amount),
            JointKind::Prismatic => p += r * (u * amount),
        }
        let mut frame = Matrix4::identity();
        frame.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        frame.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
        *slot = JointFrame { frame, axis: r * u };
    }
    let mut end = Matrix4::identity();
    end.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    end.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    end * tool
}

/// A joint's fixed transform as rotation and translation, computed once.
type Fixed = (Matrix3<f64>, Vector3<f64>);

/// The rotation and translation of a homogeneous matrix.
fn split(m: &Matrix4<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    (
        m.fixed_view::<3, 3>(0, 0).into_owned(),
        m.fixed_view::<3, 1>(0, 3).into_owned(),
    )
}

/// The fixed transform of a joint.
fn fixed_of(joint: &ChainJoint) -> Fixed {
    split(&pose_to_matrix(&joint.fixed))
}

/// Calls `column(j, [v; w])` for every joint `j`, from frames filled by [`fill_frames`].
fn jacobian_columns<S: AsRef<[JointFrame]>>(
    frames: &Frames<S>,
    joints: &[ChainJoint],
    mut column: impl FnMut(usize, [f64; 6]),
) {
    let p_tool = frames.tool_origin();
    for (j, (joint, at)) in joints.iter().zip(frames.joints.as_ref()).enumerate() {
        let (o, z) = (origin_of(&at.frame), at.axis * joint.sign());
        let col = match joint.kind {
            JointKind::Revolute => {
                let v = z.cross(&(p_tool - o));
                [v.x, v.y, v.z, z.x, z.y, z.z]
            }
            JointKind::Prismatic => [z.x, z.y, z.z, 0.0, 0.0, 0.0],
        };
        column(j, col);
    }
}

/// The placeholder of an unfilled [`Frames`] entry.
const NO_FRAME: JointFrame = JointFrame {
    frame: Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ),
    axis: Vector3::new(0.0, 0.0, 1.0),
};

// ---------------------------------------------------------------------------------------------
// Chain<N>
// ---------------------------------------------------------------------------------------------

/// The generic chain of an N-joint arm known at compile time, built from an [`ArmChain`] (or
/// an [`ArmTable`]).
///
/// Implements [`Kinematics`]: `fk` is `world_T_tool`, `jacobian` the geometric Jacobian of the
/// tool origin in world coordinates (rows `[v; w]`, metres and radians). Finite joint values
/// give finite results; nothing panics.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain<const N: usize> {
    name: &'static str,
    joints: [ChainJoint; N],
    /// Each joint's fixed transform, computed once.
    fixed: [Fixed; N],
    base: Matrix4<f64>,
    tool: Matrix4<f64>,
}

impl<const N: usize> Chain<N> {
    /// The chain of a D-H table, lowered by [`ArmTable::chain`]. The table is taken as is; a
    /// table with non-finite entries gives non-finite results (use [`DynChain::from_table`]
    /// to have it checked).
    pub fn new(table: &ArmTable<N>) -> Chain<N> {
        Chain::from_chain(&table.chain())
    }

    /// The chain of `chain` (copies the joints, base and tool), taken as is: non-finite entries
    /// give non-finite results (use [`DynChain::from_chain`] to have them checked).
    pub fn from_chain(chain: &ArmChain<N>) -> Chain<N> {
        Chain {
            name: chain.name,
            joints: chain.joints,
            fixed: chain.joints.map(|j| fixed_of(&j)),
            base: pose_to_matrix(&chain.base),
            tool: pose_to_matrix(&chain.tool),
        }
    }

    /// The joints, base to tool.
    pub fn joints(&self) -> &[ChainJoint; N] {
        &self.joints
    }

    /// `world_T_0`: the base transform, homogeneous, metres.
    pub fn base(&self) -> &Matrix4<f64> {
        &self.base
    }

    /// The last joint's frame (after its motion) to the tool frame, homogeneous, metres.
    pub fn tool(&self) -> &Matrix4<f64> {
        &self.tool
    }

    /// All frames at `q` (radians / metres): base, each joint's frame after its motion, tool,
    /// in world coordinates.
    pub fn frames(&self, q: &[f64; N]) -> Frames<[JointFrame; N]> {
        let mut joints = [NO_FRAME; N];
        let tool = fill_frames(
            &self.joints,
            &self.fixed,
            q,
            &self.base,
            &self.tool,
            &mut joints,
        );
        Frames {
            base: self.base,
            joints,
            tool,
        }
    }

    /// The Jacobian of already computed frames (of this chain).
    fn jacobian_of(&self, frames: &Frames<[JointFrame; N]>) -> Jacobian<f64, N> {
        let mut jac = [[0.0; N]; 6];
        jacobian_columns(frames, &self.joints, |j, col| {
            for (row, value) in jac.iter_mut().zip(col) {
                if let Some(entry) = row.get_mut(j) {
                    *entry = value;
                }
            }
        });
        jac
    }
}

impl<const N: usize> From<&ArmTable<N>> for Chain<N> {
    fn from(table: &ArmTable<N>) -> Self {
        Chain::new(table)
    }
}

impl<const N: usize> From<&ArmChain<N>> for Chain<N> {
    fn from(chain: &ArmChain<N>) -> Self {
        Chain::from_chain(chain)
    }
}

impl<const N: usize> Kinematics<N> for Chain<N> {
    fn name(&self) -> &str {
        self.name
    }

    fn limits(&self) -> [Option<JointLimits>; N] {
        self.joints.map(|j| j.limits)
    }

    fn fk(&self, q: &[f64; N]) -> Pose<f64> {
        self.frames(q).tool_pose()
    }

    fn jacobian(&self, q: &[f64; N]) -> Jacobian<f64, N> {
        self.jacobian_of(&self.frames(q))
    }

    fn fk_jacobian(&self, q: &[f64; N]) -> (Pose<f64>, Jacobian<f64, N>) {
        let frames = self.frames(q);
        (frames.tool_pose(), self.jacobian_of(&frames))
    }
}

// ---------------------------------------------------------------------------------------------
// DynChain
// ---------------------------------------------------------------------------------------------

/// The generic chain of an arm known only at run time (the CLI's `--table FILE`).
///
/// Same frames, units and conventions as [`Chain`]; the chain is checked once by
/// [`DynChain::from_joints`] (or [`DynChain::new`] for a table), each joint vector by every
/// method that takes one.
#[derive(Debug, Clone, PartialEq)]
pub struct DynChain {
    name: String,
    joints: Vec<ChainJoint>,
    /// Each joint's fixed transform, computed once.
    fixed: Vec<Fixed>,
    limits: Vec<Option<JointLimits>>,
    base: Matrix4<f64>,
    tool: Matrix4<f64>,
}

/// How far a joint's axis may be from unit length; it is then made unit.
const AXIS_TOLERANCE: f64 = 1e-9;

/// Checks one joint's limits: finite, `lower <= upper`.
fn check_limits(index: usize, limits: &Option<JointLimits>) -> Result<(), ChainError> {
    let Some(limit) = limits else {
        return Ok(());
    };
    let fields = [("lower", limit.lower), ("upper", limit.upper)];
    if let Some(&(field, value)) = fields.iter().find(|(_, v)| !v.is_finite()) {
        return Err(ChainError::NonFiniteLimit {
            index,
            field,
            value,
        });
    }
    if limit.lower > limit.upper {
        return Err(ChainError::InvertedLimits {
            index,
            lower: limit.lower,
            upper: limit.upper,
        });
    }
    Ok(())
}

/// Checks that a base or tool transform is finite.
fn check_transform(which: &'static str, pose: &Pose<f64>) -> Result<(), ChainError> {
    let entries = pose.to_row_major();
    match entries.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((entry, &value)) => Err(ChainError::NonFiniteTransform {
            which,
            entry,
            value,
        }),
        None => Ok(()),
    }
}

impl DynChain {
    /// The chain of a D-H table: `links` (base to tool) in `convention`, with one limit entry
    /// per joint (`None`: no limits), `base = world_T_0` and `tool = N_T_tool`, lowered as
    /// [`ArmTable::chain`] lowers a table.
    ///
    /// Errors: no links; `limits.len() != links.len()`; any non-finite D-H parameter, limit
    /// or transform entry; a limit with `lower > upper`.
    pub fn new(
        name: String,
        convention: Convention,
        links: Vec<Link>,
        limits: Vec<Option<JointLimits>>,
        base: Pose<f64>,
        tool: Pose<f64>,
    ) -> Result<DynChain, ChainError> {
        if links.is_empty() {
            return Err(ChainError::NoLinks);
        }
        if limits.len() != links.len() {
            return Err(ChainError::LimitsLength {
                links: links.len(),
                limits: limits.len(),
            });
        }
        for (index, link) in links.iter().enumerate() {
            let fields = [
                ("alpha", link.alpha),
                ("a", link.a),
                ("d", link.d),
                ("theta", link.theta),
            ];
            if let Some(&(field, value)) = fields.iter().find(|(_, v)| !v.is_finite()) {
                return Err(ChainError::NonFiniteLink {
                    index,
                    field,
                    value,
                });
            }
        }
        for (index, limit) in limits.iter().enumerate() {
            check_limits(index, limit)?;
        }
        check_transform("base", &base)?;
        check_transform("tool", &tool)?;
        let joints = links
            .iter()
            .zip(limits)
            .enumerate()
            .map(|(i, (link, limits))| {
                let previous = i.checked_sub(1).map(|p| &links[p]);
                dh_joint(convention, previous, link, limits)
            })
            .collect();
        let tool = match links.last() {
            Some(last) => dh_tool(convention, last, &tool),
            None => tool,
        };
        DynChain::from_joints(name, joints, base, tool)
    }

    /// The chain of `joints` (base to tool) between `base` (the world frame to the first
    /// joint's fixed transform) and `tool` (the last joint's frame after its motion to the
    /// tool frame). Each axis within `1e-9` of unit length is made unit.
    ///
    /// Errors: no joints; a non-finite entry of a joint's fixed transform, axis or offset, of
    /// a limit or of `base` or `tool`; an axis that is not unit; a limit with `lower > upper`.
    pub fn from_joints(
        name: String,
        mut joints: Vec<ChainJoint>,
        base: Pose<f64>,
        tool: Pose<f64>,
    ) -> Result<DynChain, ChainError> {
        if joints.is_empty() {
            return Err(ChainError::NoJoints);
        }
        for (index, joint) in joints.iter_mut().enumerate() {
            let fixed = joint.fixed.to_row_major();
            let entries = fixed
                .iter()
                .map(|&v| ("fixed", v))
                .chain(joint.axis.iter().map(|&v| ("axis", v)))
                .chain([("offset", joint.offset)]);
            if let Some((field, value)) = entries.into_iter().find(|(_, v)| !v.is_finite()) {
                return Err(ChainError::NonFiniteJointData {
                    index,
                    field,
                    value,
                });
            }
            let norm = Vector3::from(joint.axis).norm();
            if (norm - 1.0).abs() > AXIS_TOLERANCE {
                return Err(ChainError::AxisNotUnit { index, norm });
            }
            joint.axis = joint.axis.map(|a| a / norm);
            check_limits(index, &joint.limits)?;
        }
        check_transform("base", &base)?;
        check_transform("tool", &tool)?;
        Ok(DynChain {
            name,
            fixed: joints.iter().map(fixed_of).collect(),
            limits: joints.iter().map(|j| j.limits).collect(),
            joints,
            base: pose_to_matrix(&base),
            tool: pose_to_matrix(&tool),
        })
    }

    /// The chain of a compile-time table, checked as by [`DynChain::new`].
    pub fn from_table<const N: usize>(table: &ArmTable<N>) -> Result<DynChain, ChainError> {
        DynChain::new(
            table.name.to_string(),
            table.convention,
            table.links.to_vec(),
            table.limits.to_vec(),
            table.base,
            table.tool,
        )
    }

    /// The chain of a compile-time general chain (an arm's `CHAIN`), checked as by
    /// [`DynChain::from_joints`].
    pub fn from_chain<const N: usize>(chain: &ArmChain<N>) -> Result<DynChain, ChainError> {
        DynChain::from_joints(
            chain.name.to_string(),
            chain.joints.to_vec(),
            chain.base,
            chain.tool,
        )
    }

    /// The arm's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of joints `N` (at least 1).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base to tool.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// The joint limits, one per joint; `None` for a joint without limits.
    pub fn limits(&self) -> &[Option<JointLimits>] {
        &self.limits
    }

    /// `world_T_0`: the base transform, homogeneous, metres.
    pub fn base(&self) -> &Matrix4<f64> {
        &self.base
    }

    /// The last joint's frame (after its motion) to the tool frame, homogeneous, metres.
    pub fn tool(&self) -> &Matrix4<f64> {
        &self.tool
    }

    /// Checks that `q` has one finite entry per joint.
    fn check(&self, q: &[f64]) -> Result<(), ChainError> {
        if q.len() != self.joints.len() {
            return Err(ChainError::JointCount {
                expected: self.joints.len(),
                got: q.len(),
            });
        }
        match q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            Some((index, &value)) => Err(ChainError::NonFiniteJoint { index, value }),
            None => Ok(()),
        }
    }

    /// All frames at `q` (radians / metres, one entry per joint): base, each joint's frame
    /// after its motion, tool, in world coordinates.
    ///
    /// Errors: wrong length or a non-finite entry of `q`.
    pub fn frames(&self, q: &[f64]) -> Result<Frames<Vec<JointFrame>>, ChainError> {
        self.check(q)?;
        let mut joints = vec![NO_FRAME; self.joints.len()];
        let tool = fill_frames(
            &self.joints,
            &self.fixed,
            q,
            &self.base,
            &self.tool,
            &mut joints,
        );
        Ok(Frames {
            base: self.base,
            joints,
            tool,
        })
    }

    /// The tool pose `world_T_tool` at `q`.
    ///
    /// Errors: wrong length or a non-finite entry of `q`.
    pub fn fk(&self, q: &[f64]) -> Result<Pose<f64>, ChainError> {
        Ok(self.frames(q)?.tool_pose())
    }

    /// The 6xN geometric Jacobian of the tool origin in world coordinates at `q`: row `r` is
    /// `[v_x v_y v_z w_x w_y w_z][r]`, column `j` is joint `j` (0-based), so
    /// `jac[(r, j)]`; metres per radian (or unitless for prismatic joints) in rows 0..3,
    /// radians per radian (or per metre) in rows 3..6.
    ///
    /// Errors: wrong length or a non-finite entry of `q`.
    pub fn jacobian(&self, q: &[f64]) -> Result<Matrix6xX<f64>, ChainError> {
        Ok(self.jacobian_of(&self.frames(q)?))
    }

    /// Both the pose and the Jacobian at `q`, computing the frames once.
    ///
    /// Errors: wrong length or a non-finite entry of `q`.
    pub fn fk_jacobian(&self, q: &[f64]) -> Result<(Pose<f64>, Matrix6xX<f64>), ChainError> {
        let frames = self.frames(q)?;
        Ok((frames.tool_pose(), self.jacobian_of(&frames)))
    }

    /// The Jacobian of already computed frames (of this chain).
    fn jacobian_of(&self, frames: &Frames<Vec<JointFrame>>) -> Matrix6xX<f64> {
        let mut jac = Matrix6xX::zeros(self.joints.len());
        jacobian_columns(frames, &self.joints, |j, col| {
            if j < jac.ncols() {
                jac.set_column(j, &nalgebra::Vector6::from(col));
            }
        });
        jac
    }
}
