//! The arm as the plans see it: revolute axes and points at `q = 0` and the tool pose at
//! `q = 0` (product-of-exponentials form), built from a D-H table at run time.

use super::linalg::{
    IDENTITY, Mat3, add, cross, mul, mul_t_vec, mul_vec, norm, rotation, scale, sub, transpose,
};
use crate::pose::Pose;
use crate::subproblem::Vec3;
use crate::table::JointLimits;

/// An arm of `N` revolute joints in product-of-exponentials form: joint `i` turns about the
/// unit axis `axes[i]` through `points[i]` (both in the base frame at `q = 0`), and
///
/// `T(q) = E_1(q_1) ... E_N(q_N) T_0`, `E_i(t) = [R(h_i, t), (I - R(h_i, t)) p_i]`,
///
/// with `T_0 = tool` the tool pose at `q = 0`. Plain data: a table read at run time gets it by
/// [`PoeArm::from_table`], without rustc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoeArm<const N: usize> {
    /// Unit joint axes `h_i`, base frame, at `q = 0`.
    pub axes: [Vec3; N],
    /// A point on each axis, base frame, at `q = 0`, metres.
    pub points: [Vec3; N],
    /// The tool pose at `q = 0` (`world_T_tool`).
    pub tool: Pose<f64>,
    /// The joint limits; `None` for a joint without limits.
    pub limits: [Option<JointLimits>; N],
}

/// Why a table or chain has no product-of-exponentials form here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmDataError {
    /// Joint `joint` (0-based) is prismatic: the plans are for revolute arms.
    Prismatic {
        /// The joint.
        joint: usize,
    },
    /// An axis, point or tool entry is not finite, or an axis has length zero.
    NonFinite,
    /// The fixed joint of [`PoeArm::six`] is out of range or its value is not finite (or the
    /// arm has neither six joints nor seven with one fixed).
    BadFixedJoint {
        /// The joint asked for.
        joint: usize,
    },
}

impl core::fmt::Display for ArmDataError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ArmDataError::Prismatic { joint } => write!(
                f,
                "joint {} is prismatic: the closed-form plans are for revolute arms",
                joint + 1
            ),
            ArmDataError::NonFinite => {
                write!(
                    f,
                    "an axis, point or tool entry is not finite (or an axis is zero)"
                )
            }
            ArmDataError::BadFixedJoint { joint } => write!(
                f,
                "joint {} cannot be fixed (out of range, or the value is not finite)",
                joint + 1
            ),
        }
    }
}

/// `(R, t)` of `E(t) = exp` of joint `(h, p)` by `angle`: `R(h, angle)`, `(I - R) p`.
#[inline(always)]
pub(super) fn joint_motion(h: &Vec3, p: &Vec3, angle: f64) -> (Mat3, Vec3) {
    let r = rotation(h, angle);
    (r, sub(p, &mul_vec(&r, p)))
}

impl<const N: usize> PoeArm<N> {
    /// The arm of a table (base and tool transforms and joint offsets included): the axes of
    /// the generic chain's frames at `q = 0`.
    #[cfg(feature = "std")]
    pub fn from_table(table: &crate::table::ArmTable<N>) -> Result<PoeArm<N>, ArmDataError> {
        PoeArm::from_chain(&table.chain())
    }

    /// The arm of a general chain (an arm's `CHAIN`; base and tool transforms and joint
    /// offsets included): the axes of the generic chain's frames at `q = 0`.
    #[cfg(feature = "std")]
    pub fn from_chain(chain: &crate::table::ArmChain<N>) -> Result<PoeArm<N>, ArmDataError> {
        if let Some(joint) = chain
            .joints
            .iter()
            .position(|j| j.kind != crate::table::JointKind::Revolute)
        {
            return Err(ArmDataError::Prismatic { joint });
        }
        let frames = crate::chain::Chain::from_chain(chain).frames(&[0.0; N]);
        let mut axes = [[0.0; 3]; N];
        let mut points = [[0.0; 3]; N];
        for (j, ((h, p), joint)) in axes
            .iter_mut()
            .zip(points.iter_mut())
            .zip(&chain.joints)
            .enumerate()
        {
            let Some((point, direction)) = frames.joint_axis(j) else {
                return Err(ArmDataError::NonFinite);
            };
            // A reversed joint turns about its axis negated by q.
            let sign = joint.sign();
            *h = [sign * direction.x, sign * direction.y, sign * direction.z];
            *p = [point.x, point.y, point.z];
        }
        PoeArm {
            axes,
            points,
            tool: frames.tool_pose(),
            limits: chain.limits(),
        }
        .checked()
    }

    /// The arm with every entry checked finite and each axis made unit.
    pub fn checked(mut self) -> Result<PoeArm<N>, ArmDataError> {
        let finite = |v: &Vec3| v.iter().all(|x| x.is_finite());
        if !self.points.iter().all(finite)
            || !self.tool.to_row_major().iter().all(|x| x.is_finite())
        {
            return Err(ArmDataError::NonFinite);
        }
        for h in &mut self.axes {
            let n = norm(h);
            if !(finite(h) && n > 0.0 && n.is_finite()) {
                return Err(ArmDataError::NonFinite);
            }
            *h = scale(h, 1.0 / n);
        }
        Ok(self)
    }

    /// `T(q) = E_1(q_1) ... E_N(q_N) T_0`, the product of exponentials.
    pub fn fk(&self, q: &[f64; N]) -> Pose<f64> {
        let mut r = self.tool.rotation;
        let mut t = self.tool.translation;
        // From the tool inwards: T <- E_i T.
        for i in (0..N).rev() {
            let (ri, ti) = joint_motion(&self.axes[i], &self.points[i], q[i]);
            r = mul(&ri, &r);
            t = add(&mul_vec(&ri, &t), &ti);
        }
        Pose {
            rotation: r,
            translation: t,
        }
    }
}

impl<const N: usize> PoeArm<N> {
    /// The 6R arm a plan solves: this arm itself when it has six joints and `fixed` is
    /// `None`; for seven joints, the six left when joint `j` of `fixed = Some((j, value))`
    /// stays at `value` (0-based). The joints after it are carried by its motion `E_j(value)`
    /// (`E_j E_k(t) = E'_k(t) E_j` with axis `R_j h_k` through `E_j p_k`), and so is the tool
    /// pose. The limits of the six are kept.
    pub fn six(&self, fixed: Option<(usize, f64)>) -> Result<PoeArm<6>, ArmDataError> {
        let (joint, value) = match fixed {
            None if N == 6 => (N, 0.0),
            Some((joint, value)) if N == 7 && joint < 7 && value.is_finite() => (joint, value),
            _ => {
                return Err(ArmDataError::BadFixedJoint {
                    joint: fixed.map_or(N, |(j, _)| j),
                });
            }
        };
        let (r, t) = if joint < N {
            joint_motion(&self.axes[joint], &self.points[joint], value)
        } else {
            (IDENTITY, [0.0; 3])
        };
        let mut out = PoeArm {
            axes: [[0.0; 3]; 6],
            points: [[0.0; 3]; 6],
            tool: Pose {
                rotation: mul(&r, &self.tool.rotation),
                translation: add(&mul_vec(&r, &self.tool.translation), &t),
            },
            limits: [None; 6],
        };
        for (k, i) in (0..N).filter(|&i| i != joint).enumerate() {
            let (h, p) = (&self.axes[i], &self.points[i]);
            (out.axes[k], out.points[k], out.limits[k]) = if i > joint {
                (mul_vec(&r, h), add(&mul_vec(&r, p), &t), self.limits[i])
            } else {
                (*h, *p, self.limits[i])
            };
        }
        Ok(out)
    }
}

impl<const N: usize> PoeArm<N> {
    /// The first six joints other than `skip` (`skip >= N`: none skipped) and the tool, in
    /// `const`: [`PoeArm::six`] with the skipped joint at 0.
    pub(super) const fn without(&self, skip: usize) -> PoeArm<6> {
        let mut out = PoeArm {
            axes: [[0.0; 3]; 6],
            points: [[0.0; 3]; 6],
            tool: self.tool,
            limits: [None; 6],
        };
        let (mut j, mut k) = (0, 0);
        while j < N && k < 6 {
            if j != skip {
                out.axes[k] = self.axes[j];
                out.points[k] = self.points[j];
                out.limits[k] = self.limits[j];
                k += 1;
            }
            j += 1;
        }
        out
    }
}

impl PoeArm<6> {
    /// The reversed chain, from the tool to the base: `T(q)^{-1} = E'_1(q_6) ... E'_6(q_1)
    /// T_0^{-1}` with `E'_k` the motion of joint `7 - k` seen from the tool frame at `q = 0`
    /// and turning the other way (axis `-R_0^T h`, point `R_0^T (p - t_0)`), so the joint
    /// values stay the same, only their order is reversed (and so are the limits).
    /// `const` (an emitted arm's plan is built at compile time, [`super::Plan::exact`]).
    pub const fn reversed(&self) -> PoeArm<6> {
        let r0 = &self.tool.rotation;
        let t0 = &self.tool.translation;
        let mut out = *self;
        let mut k = 0;
        while k < 6 {
            let i = 5 - k;
            out.axes[k] = scale(&mul_t_vec(r0, &self.axes[i]), -1.0);
            out.points[k] = mul_t_vec(r0, &sub(&self.points[i], t0));
            out.limits[k] = self.limits[i];
            k += 1;
        }
        out.tool = Pose {
            rotation: transpose(r0),
            translation: scale(&mul_t_vec(r0, t0), -1.0),
        };
        out
    }
}

/// The distance of the point `x` from the line through `p` along the unit `h`.
pub(super) fn distance_to_line(x: &Vec3, p: &Vec3, h: &Vec3) -> f64 {
    norm(&cross(&sub(x, p), h))
}
