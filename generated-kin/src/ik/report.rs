//! What a solver returns: the joint values with their residuals and how they were found.

use core::fmt;

/// One of the two sides of a branch choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sign {
    /// The `+` root.
    Plus,
    /// The `-` root.
    Minus,
}

impl Sign {
    /// `+1.0` or `-1.0`.
    #[inline]
    pub fn value(self) -> f64 {
        match self {
            Sign::Plus => 1.0,
            Sign::Minus => -1.0,
        }
    }

    /// `Plus` for `x >= 0`, `Minus` otherwise.
    #[inline]
    pub fn of(x: f64) -> Sign {
        if x >= 0.0 { Sign::Plus } else { Sign::Minus }
    }

    fn symbol(self) -> char {
        match self {
            Sign::Plus => '+',
            Sign::Minus => '-',
        }
    }
}

/// One of the up to 8 closed-form solutions of the analytic IK at a fixed theta3.
///
/// With `theta_i = q_i + offset_i` (see `docs/ik.md` for the geometry):
/// - `elbow`: the sign of `sin(theta_4)` (`theta_4 = +-acos(..)`);
/// - `shoulder`: the sign of `cos(theta_2 - psi)`, where `psi` is the angle of the
///   shoulder-to-wrist vector in frame 2's x-z plane (`theta_2 = psi + beta` with
///   `beta = asin(..)` for `Plus`, `pi - asin(..)` for `Minus`);
/// - `wrist`: the sign of `sin(theta_6)` (flipping it turns theta5 and theta7 by pi).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Branch {
    /// Shoulder root (joints 1, 2).
    pub shoulder: Sign,
    /// Elbow root (joint 4).
    pub elbow: Sign,
    /// Wrist root (joints 5, 6, 7).
    pub wrist: Sign,
}

impl Branch {
    /// All 8 branches, in [`Branch::index`] order.
    pub const ALL: [Branch; 8] = {
        let mut all = [Branch {
            shoulder: Sign::Plus,
            elbow: Sign::Plus,
            wrist: Sign::Plus,
        }; 8];
        let mut i = 0;
        while i < 8 {
            all[i] = Branch::from_bits(i);
            i += 1;
        }
        all
    };

    const fn from_bits(i: usize) -> Branch {
        const fn s(i: usize, bit: usize) -> Sign {
            if i & bit == 0 {
                Sign::Plus
            } else {
                Sign::Minus
            }
        }
        Branch {
            elbow: s(i, 4),
            shoulder: s(i, 2),
            wrist: s(i, 1),
        }
    }

    /// `0..8`: bit 2 elbow, bit 1 shoulder, bit 0 wrist (`1` = `Minus`).
    #[inline]
    pub fn index(self) -> usize {
        let b = |s: Sign, bit: usize| if s == Sign::Minus { bit } else { 0 };
        b(self.elbow, 4) | b(self.shoulder, 2) | b(self.wrist, 1)
    }

    /// The branch of an index `0..8` ([`Branch::index`]); `None` otherwise.
    pub fn from_index(i: usize) -> Option<Branch> {
        (i < 8).then(|| Branch::from_bits(i))
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "shoulder{} elbow{} wrist{}",
            self.shoulder.symbol(),
            self.elbow.symbol(),
            self.wrist.symbol()
        )
    }
}

/// A joint configuration with its residuals against the (validated) target.
///
/// The residuals are recomputed by the arm's forward kinematics from `q`:
/// `position_error_m = |p_target - p(q)|`, `orientation_error_rad` the angle of
/// `R_target R(q)^T`. In an `Ok` they are within the solver's tolerance; in an error's
/// `closest` they say how far the best candidate is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// Joint values (radians / metres); see the module documentation for representatives.
    pub q: [f64; N],
    /// Residual position error, metres.
    pub position_error_m: f64,
    /// Residual orientation error, radians, in `[0, pi]`.
    pub orientation_error_rad: f64,
    /// Work done: iterations of a numerical solver (over all restarts), theta3 samples
    /// evaluated by [`AnalyticIk::search`](super::AnalyticIk::search), `1` for one closed-form
    /// solve.
    pub iterations: usize,
    /// Random restarts used (Levenberg-Marquardt), otherwise 0.
    pub restarts: usize,
    /// Iterations in which `J J^T` was singular (numerically) and a damped step was taken
    /// instead of the pseudo-inverse step (Algorithm 2), otherwise 0.
    pub singular_steps: usize,
    /// The analytic branch, when the analytic solver produced the configuration.
    pub branch: Option<Branch>,
}

impl<const N: usize> IkSolution<N> {
    /// Whether both residuals are within `tolerance`.
    #[inline]
    pub fn within(&self, tolerance: &super::Tolerance) -> bool {
        self.position_error_m <= tolerance.position_m
            && self.orientation_error_rad <= tolerance.orientation_rad
    }
}

impl<const N: usize> fmt::Display for IkSolution<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "q = [")?;
        for (i, q) in self.q.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{q:.6}")?;
        }
        write!(
            f,
            "], position error {:.3e} m, orientation error {:.3e} rad",
            self.position_error_m, self.orientation_error_rad
        )?;
        if let Some(b) = self.branch {
            write!(f, ", {b}")?;
        }
        Ok(())
    }
}
