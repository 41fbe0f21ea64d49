//! The generic numeric D-H chain: any table, at run time, computed as the textbook does it.
//!
//! Forward kinematics is the product of 4x4 homogeneous link matrices (nalgebra
//! [`Matrix4`]), `world_T_tool = base * T_1 * ... * T_N * tool`, and the geometric Jacobian is
//! built column by column from the joint axes: `[z_i x (p_tool - o_i); z_i]` for a revolute
//! joint, `[z_i; 0]` for a prismatic one, everything in world (base) coordinates, rows
//! `[v_x v_y v_z w_x w_y w_z]`.
//!
//! Conventions (see [`Convention`]):
//! - Standard: `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; joint `i` turns about (or
//!   slides along) `z_{i-1}` through `o_{i-1}`; frame 0 is the world frame moved by the table's
//!   base transform.
//! - Modified (Craig): `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`, row `i` of the
//!   table storing `alpha_{i-1}` and `a_{i-1}` in its `alpha` and `a` fields; joint `i` turns
//!   about (or slides along) `z_i` through `o_i`.
//! - `theta_i = q_i + link.theta` (revolute), `d_i = q_i + link.d` (prismatic); `-q_i` for a
//!   reversed link.
//!
//! This is the reference that generated code is verified against and the baseline it is
//! benchmarked against, so it is deliberately plain. [`Chain`] (joint count known at compile
//! time, implements [`Kinematics`]) and [`DynChain`] (any table read at run time) share one
//! implementation of the math.

use nalgebra::{Matrix4, Matrix6xX, Vector3};

use crate::error::ChainError;
use crate::kinematics::Kinematics;
use crate::pose::{Jacobian, Pose};
use crate::table::{ArmTable, Convention, JointKind, JointLimits, Link};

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
/// revolute joint, metres for a prismatic one), in the given convention.
pub fn link_matrix(convention: Convention, link: &Link, q: f64) -> Matrix4<f64> {
    link_matrix_with_twist(convention, link, link.alpha.sin_cos(), q)
}

/// [`link_matrix`] with the twist's `(sin, cos)` computed beforehand: chains compute them once
/// when they are built, so a call costs one `sin_cos`, of the joint angle.
fn link_matrix_with_twist(
    convention: Convention,
    link: &Link,
    (sa, ca): (f64, f64),
    q: f64,
) -> Matrix4<f64> {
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

/// Every frame of a chain at one configuration, as homogeneous matrices in world (base)
/// coordinates, metres.
///
/// `S` holds the link frames: `[Matrix4<f64>; N]` from [`Chain::frames`],
/// `Vec<Matrix4<f64>>` from [`DynChain::frames`].
#[derive(Debug, Clone, PartialEq)]
pub struct Frames<S> {
    /// The convention of the chain, which decides the joint axes ([`Frames::joint_axis`]).
    pub convention: Convention,
    /// `world_T_0`: the table's base transform (frame 0 of the D-H chain).
    pub base: Matrix4<f64>,
    /// `links[k] = world_T_{k+1} = base * T_1 * ... * T_{k+1}`, `k` in `0..N`.
    pub links: S,
    /// `world_T_tool = world_T_N * tool`: the pose `fk` returns.
    pub tool: Matrix4<f64>,
}

impl<S: AsRef<[Matrix4<f64>]>> Frames<S> {
    /// `world_T_k` for `k` in `0..=N` (`0` is the base frame); `None` past the last link.
    pub fn frame(&self, k: usize) -> Option<&Matrix4<f64>> {
        match k {
            0 => Some(&self.base),
            _ => self.links.as_ref().get(k - 1),
        }
    }

    /// The axis of joint `j` (0-based, so the table's joint `j + 1`), in world coordinates:
    /// `(point on the axis, unit direction)`, metres. A revolute joint turns about this line,
    /// a prismatic joint slides along the direction. Standard D-H: `(o_j, z_j)` of frame `j`;
    /// modified D-H: `(o_{j+1}, z_{j+1})` of frame `j + 1`. `None` past the last joint. The
    /// direction is the frame's `z`: a reversed joint (`-q`) turns about (slides along) `-z`.
    pub fn joint_axis(&self, j: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        if j >= self.links.as_ref().len() {
            return None;
        }
        let k = match self.convention {
            Convention::Standard => j,
            Convention::Modified => j + 1,
        };
        self.frame(k).map(axis_of)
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

/// `(origin, z axis)` of a homogeneous matrix.
fn axis_of(m: &Matrix4<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (origin_of(m), Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]))
}

// ---------------------------------------------------------------------------------------------
// The math, once, over slices. Callers have checked that `q` and `out` are as long as `links`
// (extra entries are ignored, missing ones leave frames/columns unset: never a panic).
// ---------------------------------------------------------------------------------------------

/// Fills `out[k] = world_T_{k+1}` and returns `world_T_tool`.
fn fill_frames(
    convention: Convention,
    links: &[Link],
    twists: &[(f64, f64)],
    q: &[f64],
    base: &Matrix4<f64>,
    tool: &Matrix4<f64>,
    out: &mut [Matrix4<f64>],
) -> Matrix4<f64> {
    let mut t = *base;
    for (((link, &twist), &qi), slot) in links.iter().zip(twists).zip(q).zip(out.iter_mut()) {
        t *= link_matrix_with_twist(convention, link, twist, qi);
        *slot = t;
    }
    t * tool
}

/// Calls `column(j, [v; w])` for every joint `j`, from frames filled by [`fill_frames`].
fn jacobian_columns<S: AsRef<[Matrix4<f64>]>>(
    frames: &Frames<S>,
    links: &[Link],
    mut column: impl FnMut(usize, [f64; 6]),
) {
    let p_tool = frames.tool_origin();
    // The frame whose z axis is joint j's: frame j (standard) or frame j + 1 (modified).
    let skip = match frames.convention {
        Convention::Standard => 0,
        Convention::Modified => 1,
    };
    let axis_frames = core::iter::once(&frames.base)
        .chain(frames.links.as_ref().iter())
        .skip(skip);
    for (j, (link, m)) in links.iter().zip(axis_frames).enumerate() {
        let (o, z) = axis_of(m);
        let z = if link.reversed { -z } else { z };
        let col = match link.kind {
            JointKind::Revolute => {
                let v = z.cross(&(p_tool - o));
                [v.x, v.y, v.z, z.x, z.y, z.z]
            }
            JointKind::Prismatic => [z.x, z.y, z.z, 0.0, 0.0, 0.0],
        };
        column(j, col);
    }
}

// ---------------------------------------------------------------------------------------------
// Chain<N>
// ---------------------------------------------------------------------------------------------

/// The generic chain of an N-joint arm known at compile time, built from an [`ArmTable`].
///
/// Implements [`Kinematics`]: `fk` is `world_T_tool`, `jacobian` the geometric Jacobian of the
/// tool origin in world coordinates (rows `[v; w]`, metres and radians). Finite joint values
/// give finite results; nothing panics.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain<const N: usize> {
    name: &'static str,
    convention: Convention,
    links: [Link; N],
    /// `(sin, cos)` of each link's twist, computed once.
    twists: [(f64, f64); N],
    limits: [Option<JointLimits>; N],
    base: Matrix4<f64>,
    tool: Matrix4<f64>,
}

impl<const N: usize> Chain<N> {
    /// The chain of `table` (copies the rows, limits, base and tool transforms). The table is
    /// taken as is; a table with non-finite entries gives non-finite results (use
    /// [`DynChain::from_table`] to have it checked).
    pub fn new(table: &ArmTable<N>) -> Chain<N> {
        Chain {
            name: table.name,
            convention: table.convention,
            links: table.links,
            twists: table.links.map(|l| l.alpha.sin_cos()),
            limits: table.limits,
            base: pose_to_matrix(&table.base),
            tool: pose_to_matrix(&table.tool),
        }
    }

    /// The D-H convention of the rows.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// The D-H rows, base to tool.
    pub fn links(&self) -> &[Link; N] {
        &self.links
    }

    /// `world_T_0`: the base transform, homogeneous, metres.
    pub fn base(&self) -> &Matrix4<f64> {
        &self.base
    }

    /// `N_T_tool`: the tool transform, homogeneous, metres.
    pub fn tool(&self) -> &Matrix4<f64> {
        &self.tool
    }

    /// All frames at `q` (radians / metres): base, `world_T_1 .. world_T_N`, tool, in world
    /// coordinates.
    pub fn frames(&self, q: &[f64; N]) -> Frames<[Matrix4<f64>; N]> {
        let mut links = [Matrix4::identity(); N];
        let tool = fill_frames(
            self.convention,
            &self.links,
            &self.twists,
            q,
            &self.base,
            &self.tool,
            &mut links,
        );
        Frames {
            convention: self.convention,
            base: self.base,
            links,
            tool,
        }
    }

    /// The Jacobian of already computed frames (of this chain).
    fn jacobian_of(&self, frames: &Frames<[Matrix4<f64>; N]>) -> Jacobian<f64, N> {
        let mut jac = [[0.0; N]; 6];
        jacobian_columns(frames, &self.links, |j, col| {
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

impl<const N: usize> Kinematics<N> for Chain<N> {
    fn name(&self) -> &str {
        self.name
    }

    fn limits(&self) -> [Option<JointLimits>; N] {
        self.limits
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

/// The generic chain of a table known only at run time (the CLI's `--table FILE`).
///
/// Same frames, units and conventions as [`Chain`]; the table is checked once by
/// [`DynChain::new`], each joint vector by every method that takes one.
#[derive(Debug, Clone, PartialEq)]
pub struct DynChain {
    name: String,
    convention: Convention,
    links: Vec<Link>,
    /// `(sin, cos)` of each link's twist, computed once.
    twists: Vec<(f64, f64)>,
    limits: Vec<Option<JointLimits>>,
    base: Matrix4<f64>,
    tool: Matrix4<f64>,
}

impl DynChain {
    /// A chain of `links` (base to tool) in `convention`, with one limit entry per joint
    /// (`None`: no limits), `base = world_T_0` and `tool = N_T_tool`.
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
            let Some(limit) = limit else { continue };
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
        }
        for (which, pose) in [("base", &base), ("tool", &tool)] {
            let entries = pose.to_row_major();
            if let Some((entry, &value)) = entries.iter().enumerate().find(|(_, v)| !v.is_finite())
            {
                return Err(ChainError::NonFiniteTransform {
                    which,
                    entry,
                    value,
                });
            }
        }
        Ok(DynChain {
            name,
            convention,
            twists: links.iter().map(|l| l.alpha.sin_cos()).collect(),
            links,
            limits,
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

    /// The arm's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of joints `N` (at least 1).
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The D-H convention of the rows.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// The D-H rows, base to tool.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The joint limits, one per joint; `None` for a joint without limits.
    pub fn limits(&self) -> &[Option<JointLimits>] {
        &self.limits
    }

    /// `world_T_0`: the base transform, homogeneous, metres.
    pub fn base(&self) -> &Matrix4<f64> {
        &self.base
    }

    /// `N_T_tool`: the tool transform, homogeneous, metres.
    pub fn tool(&self) -> &Matrix4<f64> {
        &self.tool
    }

    /// Checks that `q` has one finite entry per joint.
    fn check(&self, q: &[f64]) -> Result<(), ChainError> {
        if q.len() != self.links.len() {
            return Err(ChainError::JointCount {
                expected: self.links.len(),
                got: q.len(),
            });
        }
        match q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            Some((index, &value)) => Err(ChainError::NonFiniteJoint { index, value }),
            None => Ok(()),
        }
    }

    /// All frames at `q` (radians / metres, one entry per joint): base,
    /// `world_T_1 .. world_T_N`, tool, in world coordinates.
    ///
    /// Errors: wrong length or a non-finite entry of `q`.
    pub fn frames(&self, q: &[f64]) -> Result<Frames<Vec<Matrix4<f64>>>, ChainError> {
        self.check(q)?;
        let mut links = vec![Matrix4::identity(); self.links.len()];
        let tool = fill_frames(
            self.convention,
            &self.links,
            &self.twists,
            q,
            &self.base,
            &self.tool,
            &mut links,
        );
        Ok(Frames {
            convention: self.convention,
            base: self.base,
            links,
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
    fn jacobian_of(&self, frames: &Frames<Vec<Matrix4<f64>>>) -> Matrix6xX<f64> {
        let mut jac = Matrix6xX::zeros(self.links.len());
        jacobian_columns(frames, &self.links, |j, col| {
            if j < jac.ncols() {
                jac.set_column(j, &nalgebra::Vector6::from(col));
            }
        });
        jac
    }
}
