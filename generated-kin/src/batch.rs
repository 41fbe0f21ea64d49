//! Kinematics of many configurations at once: SIMD lanes on one core, and rayon across cores.
//!
//! Slice in, slice out, no allocation: the caller owns the output slices, which must be exactly
//! as long as the input (else [`BatchError`], and nothing is written). Generic over any
//! generated arm ([`GeneratedArm`]); the arm is a type parameter:
//!
//! ```
//! use generated_kin::arms::Jaco2;
//! use generated_kin::{batch, Jacobian, Pose};
//!
//! let qs = vec![[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]; 100];
//! let mut poses = vec![Pose::identity(); qs.len()];
//! let mut jacobians: Vec<Jacobian<f64, 7>> = vec![[[0.0; 7]; 6]; qs.len()];
//! batch::fk_jacobian_batch::<Jaco2, 7>(&qs, &mut poses, &mut jacobians)?;
//! // The same bits as the single call of the same function.
//! assert_eq!(poses[99], Jaco2::fk_jacobian(&qs[99]).0);
//! # Ok::<(), generated_kin::BatchError>(())
//! ```
//!
//! - [`fk_batch`], [`jacobian_batch`], [`fk_jacobian_batch`]: one output struct per
//!   configuration. [`LANES`] configurations at a time (8 with AVX-512, else 4) are transposed
//!   into structure-of-arrays lane vectors (`[V; N]`: lane `k` of joint `j` is `qs[i + k][j]`),
//!   the arm's straight-line code runs once on them through the [`Scalar`] impl of
//!   [`crate::simd`], and the lanes of the results are written back into the output structs
//!   ([`Lanes::scatter`]: in-register 8x8 transposes with AVX-512, lane by lane otherwise). The
//!   last `len % LANES` configurations take the single `f64` call.
//! - [`fk_jacobian_batch_soa`]: the results left in structure-of-arrays blocks
//!   ([`FkJacobianLanes`], 8 lanes), for consumers that can read lanes: no transposition back.
//! - [`det_jjt_batch`]: `det(J J^T)`, the cheapest of the derived singularity predicates (the
//!   full per-arm `singularity` struct has arm-specific sizes, outside [`GeneratedArm`]).
//! - `par_*` (feature `parallel`, on by default): the same across cores, in chunks of
//!   [`PAR_CHUNK`] configurations as rayon tasks; below two chunks they are the one-core
//!   functions.
//!
//! Every lane computes exactly what the `f64` code computes (the same sin/cos kernel, `mul_add`
//! fused under the same `cfg`), and the chunks are multiples of the lanes, so all these results
//! are bitwise the single-call results (tests/batch.rs: checked to `1e-14`, 0 entries differ).
//!
//! # Measured (JACO2 `fk_jacobian`, 10,000 configurations, 2-core Zen 4, ns per configuration)
//!
//! `cargo test --release -p generated-kin --test batch -- --ignored --nocapture` (medians of
//! 31 repetitions, four runs agreeing to 0.2 ns; load average 2-3.5 from other work on the
//! shared machine, which shows as whole runs about 1.3x slower, not as spread within a run):
//!
//! | build | single call | `fk_jacobian_batch` | 4 lanes | 8 lanes | `_soa` (8 lanes) | `det_jjt` single / batch |
//! |---|---|---|---|---|---|---|
//! | `-C target-cpu=native` (AVX-512, FMA) | 35.5 | 24.0 (0.68x, 8 lanes) | 24.8 | 24.0 | 16.9 (0.48x) | 20.8 / 7.7 (0.37x) |
//! | portable x86-64 (SSE2) | 63 | 58 (0.92x, 4 lanes) | 58 | 57 | 48 (0.77x) | 34.5 / 22.6 (0.66x) |
//!
//! (Before this version, same machine and test: native 35.6 / 30.4 (4 lanes) / 34.6 (8) / 18.8
//! / 21.0 and 8.3; portable 63 / 63 / 64 / 49 / 36 and 23.)
//!
//! With the fused sin/cos reduction of FMA targets ([`crate::trig`]), native, three runs
//! alternating with the build before it (medians of 31): single 34.1 (35.5 before), batch 8
//! lanes 23.0 (24.0), 4 lanes 22.6 (24.6), `_soa` 16.0 (16.9), `det_jjt` batch 6.8 (7.7).
//!
//! Why not 1/3 of the single call: the batch is bound by the floating-point multiplier. Zen 4
//! runs one 8-lane multiply or FMA per cycle (measured: 0.275 ns each with twelve independent
//! chains, at 3.6 GHz), and a block of 8 configurations needs about 270 of them: 7 sin/cos
//! kernels of 23-24 each (the reduction's 5, the two degree-5 polynomials in `r^2`, the
//! correction terms; see [`crate::trig`]; 20 with the fused reduction) and 102 in the algebra
//! (47 `mul_add`, 55 products). That is 9.3 ns per configuration at full occupancy (8.4 with
//! the fused reduction), against a target of 11.8; measured, the
//! trig kernel alone runs at 9.8 ns per 8-lane vector (about 36 cycles for 23 multiplies; 27
//! cycles even with the range check, the quadrant logic and the `lo` correction removed), the
//! algebra alone at 7.0 ns per configuration, and `_soa` at 16.9 ns is the sum of the two. The
//! adds, logic and shuffles run beside the multiplies (a mixed FMA + add + XOR loop sustains
//! all three per cycle), so only fewer multiplies or better occupancy would help. What helped:
//! writing the 7 kernels as interleaved chains (`trig::sin_cos_f64x8_array`; the compiler kept
//! one kernel in a loop before), and for the output structs, 8x8 transposes in AVX-512
//! registers instead of 54 scalar stores per configuration (8 lanes went from 34.6 to 24.0).
//! Tried and not better: the trig out of line or in pairs of kernels, the sin/cos of each joint
//! computed just before its first use, two passes (all trig of 16 blocks, then all algebra);
//! all within 5 % of each other. Spills do not decide it: the interleaved version has the most
//! (130 stack stores per block) and is the fastest. With the results out of cache the write-back
//! costs more (100,000 configurations: `fk_jacobian_batch` 31.7 ns per configuration, was 45).
//!
//! Across cores: rayon pays only with an idle core and a large batch. On this machine the two
//! cores are shared with other work (load average 3-5 during these measurements): there the
//! `par_*` functions ran at 1.0-1.2x the one-core time for 2,048 to 100,000 configurations; in
//! the one run with a core free, 100,000 configurations took 0.4x and 10,000 0.6x. Below
//! `2 * PAR_CHUNK` (2,048) configurations they do not split at all (a chunk is 30-60 us of
//! work, far above rayon's per-task cost, so the chunk size is not what limits them).
//! The harness pins each peer to one core (`taskset -c 1`), where rayon has one thread.

use core::fmt;

use crate::kinematics::GeneratedArm;
use crate::pose::{Jacobian, Pose};
use crate::scalar::Scalar;
use crate::simd::Lanes;

/// The lane vector of the batch functions that write one output struct per configuration
/// ([`fk_batch`], [`jacobian_batch`], [`fk_jacobian_batch`]): [`wide::f64x4`], or
/// [`wide::f64x8`] with AVX-512, where the results go back through in-register 8x8 transposes
/// ([`Lanes::scatter`]). Measured on Zen 4 (module doc): with AVX-512, 8 lanes 24.0 against 4
/// lanes 24.8 ns per configuration (8 lanes were 34.6 with scalar stores); in the portable build
/// 4 and 8 lanes are within noise, and 4 keep the code smaller.
/// [`fk_jacobian_batch_lanes`] takes either.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
pub type BatchLanes = wide::f64x4;

/// See the other definition (for targets without AVX-512).
#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
pub type BatchLanes = wide::f64x8;

/// Lanes of [`BatchLanes`]: configurations per SIMD call.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
pub const LANES: usize = 4;

/// Lanes of [`BatchLanes`]: configurations per SIMD call.
#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
pub const LANES: usize = 8;

/// The lane vector where nothing but a scalar is transposed back ([`fk_jacobian_batch_soa`]'s
/// [`FkJacobianLanes`], [`det_jjt_batch`]): the widest, [`wide::f64x8`], is the fastest there
/// (one AVX-512 register; four SSE2 ones in the portable build).
pub type SoaLanes = wide::f64x8;

/// Lanes of [`SoaLanes`].
pub const SOA_LANES: usize = 8;

/// Configurations per rayon task in the `par_*` functions (a multiple of [`LANES`]).
#[cfg(feature = "parallel")]
pub const PAR_CHUNK: usize = 1024;

/// Why a batch call refused its arguments. Nothing is written when this is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum BatchError {
    /// An output slice is not exactly as long as the input.
    LengthMismatch {
        /// Which output (`"out"`, `"poses"`, `"jacobians"`, `"blocks"`).
        output: &'static str,
        /// The length it must have: the number of configurations (for `"blocks"`, of blocks
        /// of [`SOA_LANES`] configurations).
        expected: usize,
        /// Its length.
        len: usize,
    },
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BatchError::LengthMismatch {
                output,
                expected,
                len,
            } => write!(
                f,
                "batch output `{output}` has {len} entries, expected {expected}"
            ),
        }
    }
}

impl std::error::Error for BatchError {}

fn check(output: &'static str, expected: usize, len: usize) -> Result<(), BatchError> {
    if expected == len {
        Ok(())
    } else {
        Err(BatchError::LengthMismatch {
            output,
            expected,
            len,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Transposition between arrays of structs and lane vectors
// ---------------------------------------------------------------------------------------------

/// `L` configurations as `N` lane vectors: lane `k` of vector `j` is `qs[k][j]`.
#[inline(always)]
fn gather<V: Lanes<L>, const N: usize, const L: usize>(qs: &[[f64; N]; L]) -> [V; N] {
    core::array::from_fn(|j| V::from_lanes(core::array::from_fn(|k| qs[k][j])))
}

// Through `Lanes::scatter`, on the flattened arrays of each output (rotation 9, translation 3,
// Jacobian 6 N): element by element for `f64x4` (each lane vector stored once, its lanes
// written to the `L` outputs; measured against building each output struct from the lanes, and
// against 4x4 transposes in registers, this was the fastest of the three), 8x8 transposes in
// registers for `f64x8` with AVX-512.
#[inline(always)]
fn scatter_pose<V: Lanes<L>, const L: usize>(p: &Pose<V>, out: &mut [Pose<f64>; L]) {
    V::scatter(
        p.rotation.as_flattened(),
        out.each_mut().map(|o| o.rotation.as_flattened_mut()),
    );
    V::scatter(
        &p.translation,
        out.each_mut().map(|o| &mut o.translation[..]),
    );
}

#[inline(always)]
fn scatter_jacobian<V: Lanes<L>, const N: usize, const L: usize>(
    j: &Jacobian<V, N>,
    out: &mut [Jacobian<f64, N>; L],
) {
    V::scatter(
        j.as_flattened(),
        out.each_mut().map(|o| o.as_flattened_mut()),
    );
}

// ---------------------------------------------------------------------------------------------
// One core, any lane width (lengths checked by the callers)
// ---------------------------------------------------------------------------------------------

// The SIMD calls, one block of `L` configurations each. Each is the only call site of the
// arm's `*_in::<V>` in this module, and is never inlined itself: so the compiler inlines the
// arm's straight-line code into it (a function with one caller), and every program gets the same
// code. (Measured: when two functions of this module called `fk_jacobian_in::<V>`, it was not
// inlined, its results went through a copy, and the batch was up to 1.5x slower.) The results
// are left in the caller's lane vectors, where they are scattered from (or stay, for
// `fk_jacobian_batch_soa`).

#[inline(never)]
fn fk_block<A, V, const N: usize, const L: usize>(q: &[[f64; N]; L], pose: &mut Pose<V>)
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    *pose = A::fk_in::<V>(&gather(q));
}

#[inline(never)]
fn jacobian_block<A, V, const N: usize, const L: usize>(q: &[[f64; N]; L], jac: &mut Jacobian<V, N>)
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    *jac = A::jacobian_in::<V>(&gather(q));
}

#[inline(never)]
fn fk_jacobian_block<A, V, const N: usize, const L: usize>(
    q: &[[f64; N]; L],
    pose: &mut Pose<V>,
    jac: &mut Jacobian<V, N>,
) where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    (*pose, *jac) = A::fk_jacobian_in::<V>(&gather(q));
}

#[inline(never)]
fn det_jjt_block<A, V, const N: usize, const L: usize>(q: &[[f64; N]; L]) -> [f64; L]
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    A::det_jjt_in::<V>(&gather(q)).to_lanes()
}

fn zero_pose<V: Scalar>() -> Pose<V> {
    let z = V::from_f64(0.0);
    Pose {
        rotation: [[z; 3]; 3],
        translation: [z; 3],
    }
}

fn fk_lanes<A, V, const N: usize, const L: usize>(qs: &[[f64; N]], out: &mut [Pose<f64>])
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    let (qb, qt) = qs.as_chunks::<L>();
    let (ob, ot) = out.as_chunks_mut::<L>();
    let mut pose = zero_pose::<V>();
    for (q, o) in qb.iter().zip(ob) {
        fk_block::<A, V, N, L>(q, &mut pose);
        scatter_pose(&pose, o);
    }
    for (q, o) in qt.iter().zip(ot) {
        *o = A::fk_in::<f64>(q);
    }
}

fn jacobian_lanes<A, V, const N: usize, const L: usize>(
    qs: &[[f64; N]],
    out: &mut [Jacobian<f64, N>],
) where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    let (qb, qt) = qs.as_chunks::<L>();
    let (ob, ot) = out.as_chunks_mut::<L>();
    let mut jac = [[V::from_f64(0.0); N]; 6];
    for (q, o) in qb.iter().zip(ob) {
        jacobian_block::<A, V, N, L>(q, &mut jac);
        scatter_jacobian(&jac, o);
    }
    for (q, o) in qt.iter().zip(ot) {
        *o = A::jacobian_in::<f64>(q);
    }
}

fn fk_jacobian_lanes<A, V, const N: usize, const L: usize>(
    qs: &[[f64; N]],
    poses: &mut [Pose<f64>],
    jacobians: &mut [Jacobian<f64, N>],
) where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    let (qb, qt) = qs.as_chunks::<L>();
    let (pb, pt) = poses.as_chunks_mut::<L>();
    let (jb, jt) = jacobians.as_chunks_mut::<L>();
    let mut pose = zero_pose::<V>();
    let mut jac = [[V::from_f64(0.0); N]; 6];
    for ((q, p), j) in qb.iter().zip(pb).zip(jb) {
        fk_jacobian_block::<A, V, N, L>(q, &mut pose, &mut jac);
        scatter_pose(&pose, p);
        scatter_jacobian(&jac, j);
    }
    for ((q, p), j) in qt.iter().zip(pt).zip(jt) {
        (*p, *j) = A::fk_jacobian_in::<f64>(q);
    }
}

fn det_jjt_lanes<A, V, const N: usize, const L: usize>(qs: &[[f64; N]], out: &mut [f64])
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    let (qb, qt) = qs.as_chunks::<L>();
    let (ob, ot) = out.as_chunks_mut::<L>();
    for (q, o) in qb.iter().zip(ob) {
        *o = det_jjt_block::<A, V, N, L>(q);
    }
    for (q, o) in qt.iter().zip(ot) {
        *o = A::det_jjt_in::<f64>(q);
    }
}

// ---------------------------------------------------------------------------------------------
// The public one-core API
// ---------------------------------------------------------------------------------------------

/// `out[i] = A::fk(&qs[i])` for every `i`, [`LANES`] configurations per SIMD call.
///
/// # Errors
/// [`BatchError::LengthMismatch`] if `out.len() != qs.len()` (nothing is written).
pub fn fk_batch<A: GeneratedArm<N>, const N: usize>(
    qs: &[[f64; N]],
    out: &mut [Pose<f64>],
) -> Result<(), BatchError> {
    check("out", qs.len(), out.len())?;
    fk_lanes::<A, BatchLanes, N, LANES>(qs, out);
    Ok(())
}

/// `out[i] = A::jacobian(&qs[i])` for every `i`, [`LANES`] configurations per SIMD call.
///
/// # Errors
/// [`BatchError::LengthMismatch`] if `out.len() != qs.len()` (nothing is written).
pub fn jacobian_batch<A: GeneratedArm<N>, const N: usize>(
    qs: &[[f64; N]],
    out: &mut [Jacobian<f64, N>],
) -> Result<(), BatchError> {
    check("out", qs.len(), out.len())?;
    jacobian_lanes::<A, BatchLanes, N, LANES>(qs, out);
    Ok(())
}

/// `(poses[i], jacobians[i]) = A::fk_jacobian(&qs[i])` for every `i`, [`LANES`] configurations
/// per SIMD call.
///
/// # Errors
/// [`BatchError::LengthMismatch`] if `poses` or `jacobians` is not as long as `qs` (nothing is
/// written).
pub fn fk_jacobian_batch<A: GeneratedArm<N>, const N: usize>(
    qs: &[[f64; N]],
    poses: &mut [Pose<f64>],
    jacobians: &mut [Jacobian<f64, N>],
) -> Result<(), BatchError> {
    check("poses", qs.len(), poses.len())?;
    check("jacobians", qs.len(), jacobians.len())?;
    fk_jacobian_lanes::<A, BatchLanes, N, LANES>(qs, poses, jacobians);
    Ok(())
}

/// `out[i] = det(J J^T)` at `qs[i]` (`det(J^T J)` for fewer than six joints), the cheapest of the
/// derived singularity predicates, [`SOA_LANES`] configurations per SIMD call.
///
/// # Errors
/// [`BatchError::LengthMismatch`] if `out.len() != qs.len()` (nothing is written).
pub fn det_jjt_batch<A: GeneratedArm<N>, const N: usize>(
    qs: &[[f64; N]],
    out: &mut [f64],
) -> Result<(), BatchError> {
    check("out", qs.len(), out.len())?;
    det_jjt_lanes::<A, SoaLanes, N, SOA_LANES>(qs, out);
    Ok(())
}

/// The `fk_jacobian` results of [`SOA_LANES`] consecutive configurations as the SIMD code computes
/// them, structure of arrays: lane `k` of every entry belongs to configuration `k` of the block.
///
/// [`fk_jacobian_batch_soa`] fills a slice of these without transposing the results back into
/// one struct per configuration, which on this project's machine costs about as much as the
/// kinematics itself (see the module doc): for consumers that can read lanes (a reduction, a
/// test over all configurations, SIMD code of their own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkJacobianLanes<const N: usize> {
    /// The poses, lane `k` configuration `k`.
    pub pose: Pose<SoaLanes>,
    /// The Jacobians, lane `k` configuration `k`.
    pub jacobian: Jacobian<SoaLanes, N>,
}

impl<const N: usize> Default for FkJacobianLanes<N> {
    fn default() -> Self {
        let z = SoaLanes::ZERO;
        FkJacobianLanes {
            pose: Pose {
                rotation: [[z; 3]; 3],
                translation: [z; 3],
            },
            jacobian: [[z; N]; 6],
        }
    }
}

impl<const N: usize> FkJacobianLanes<N> {
    /// The pose of configuration `k` of the block; `None` for `k >= SOA_LANES`.
    pub fn pose(&self, k: usize) -> Option<Pose<f64>> {
        let lane = |v: &SoaLanes| v.to_lanes().get(k).copied();
        let p = &self.pose;
        let mut out = Pose {
            rotation: [[0.0; 3]; 3],
            translation: [0.0; 3],
        };
        for a in 0..3 {
            for b in 0..3 {
                out.rotation[a][b] = lane(&p.rotation[a][b])?;
            }
            out.translation[a] = lane(&p.translation[a])?;
        }
        Some(out)
    }

    /// The Jacobian of configuration `k` of the block; `None` for `k >= SOA_LANES`.
    pub fn jacobian(&self, k: usize) -> Option<Jacobian<f64, N>> {
        let mut out = [[0.0; N]; 6];
        for (o, j) in out.iter_mut().zip(&self.jacobian) {
            for (x, v) in o.iter_mut().zip(j) {
                *x = v.to_lanes().get(k).copied()?;
            }
        }
        Some(out)
    }
}

/// `fk_jacobian` of every configuration into blocks of [`SOA_LANES`] in structure-of-arrays form:
/// configuration `i` is lane `i % SOA_LANES` of `blocks[i / SOA_LANES]`. The lanes of the last block
/// past the end of `qs` hold the results at `q = 0`.
///
/// # Errors
/// [`BatchError::LengthMismatch`] (output `"blocks"`) unless `blocks.len()` is
/// `qs.len().div_ceil(SOA_LANES)` (nothing is written).
pub fn fk_jacobian_batch_soa<A: GeneratedArm<N>, const N: usize>(
    qs: &[[f64; N]],
    blocks: &mut [FkJacobianLanes<N>],
) -> Result<(), BatchError> {
    check("blocks", qs.len().div_ceil(SOA_LANES), blocks.len())?;
    let (qb, qt) = qs.as_chunks::<SOA_LANES>();
    let (bb, bt) = blocks.split_at_mut(qb.len());
    for (q, b) in qb.iter().zip(bb) {
        fk_jacobian_block::<A, SoaLanes, N, SOA_LANES>(q, &mut b.pose, &mut b.jacobian);
    }
    if let Some(b) = bt.first_mut() {
        let mut q = [[0.0; N]; SOA_LANES];
        q[..qt.len()].copy_from_slice(qt);
        fk_jacobian_block::<A, SoaLanes, N, SOA_LANES>(&q, &mut b.pose, &mut b.jacobian);
    }
    Ok(())
}

/// [`fk_jacobian_batch`] with the lane vector chosen by the caller: `V` = [`wide::f64x4`]
/// (`L = 4`) or [`wide::f64x8`] (`L = 8`), for targets where the other width is faster.
///
/// # Errors
/// As [`fk_jacobian_batch`].
pub fn fk_jacobian_batch_lanes<A, V, const N: usize, const L: usize>(
    qs: &[[f64; N]],
    poses: &mut [Pose<f64>],
    jacobians: &mut [Jacobian<f64, N>],
) -> Result<(), BatchError>
where
    A: GeneratedArm<N>,
    V: Lanes<L>,
{
    check("poses", qs.len(), poses.len())?;
    check("jacobians", qs.len(), jacobians.len())?;
    fk_jacobian_lanes::<A, V, N, L>(qs, poses, jacobians);
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Across cores
// ---------------------------------------------------------------------------------------------

#[cfg(feature = "parallel")]
mod par {
    use rayon::prelude::*;

    use super::*;

    /// Runs `f` on matching chunks of `qs` and `out` as rayon tasks (on the whole of both
    /// below two chunks, where splitting does not pay).
    fn in_chunks<Q: Sync, O: Send>(qs: &[Q], out: &mut [O], f: impl Fn(&[Q], &mut [O]) + Sync) {
        if qs.len() < 2 * PAR_CHUNK {
            f(qs, out);
        } else {
            qs.par_chunks(PAR_CHUNK)
                .zip(out.par_chunks_mut(PAR_CHUNK))
                .for_each(|(q, o)| f(q, o));
        }
    }

    /// [`fk_batch`] on all cores: chunks of [`PAR_CHUNK`] configurations as rayon tasks.
    ///
    /// # Errors
    /// As [`fk_batch`].
    pub fn par_fk_batch<A: GeneratedArm<N>, const N: usize>(
        qs: &[[f64; N]],
        out: &mut [Pose<f64>],
    ) -> Result<(), BatchError> {
        check("out", qs.len(), out.len())?;
        in_chunks(qs, out, |q, o| fk_lanes::<A, BatchLanes, N, LANES>(q, o));
        Ok(())
    }

    /// [`jacobian_batch`] on all cores: chunks of [`PAR_CHUNK`] configurations as rayon tasks.
    ///
    /// # Errors
    /// As [`jacobian_batch`].
    pub fn par_jacobian_batch<A: GeneratedArm<N>, const N: usize>(
        qs: &[[f64; N]],
        out: &mut [Jacobian<f64, N>],
    ) -> Result<(), BatchError> {
        check("out", qs.len(), out.len())?;
        in_chunks(qs, out, |q, o| {
            jacobian_lanes::<A, BatchLanes, N, LANES>(q, o)
        });
        Ok(())
    }

    /// [`fk_jacobian_batch`] on all cores: chunks of [`PAR_CHUNK`] configurations as rayon
    /// tasks.
    ///
    /// # Errors
    /// As [`fk_jacobian_batch`].
    pub fn par_fk_jacobian_batch<A: GeneratedArm<N>, const N: usize>(
        qs: &[[f64; N]],
        poses: &mut [Pose<f64>],
        jacobians: &mut [Jacobian<f64, N>],
    ) -> Result<(), BatchError> {
        check("poses", qs.len(), poses.len())?;
        check("jacobians", qs.len(), jacobians.len())?;
        if qs.len() < 2 * PAR_CHUNK {
            fk_jacobian_lanes::<A, BatchLanes, N, LANES>(qs, poses, jacobians);
        } else {
            qs.par_chunks(PAR_CHUNK)
                .zip(poses.par_chunks_mut(PAR_CHUNK))
                .zip(jacobians.par_chunks_mut(PAR_CHUNK))
                .for_each(|((q, p), j)| fk_jacobian_lanes::<A, BatchLanes, N, LANES>(q, p, j));
        }
        Ok(())
    }

    /// [`det_jjt_batch`] on all cores: chunks of [`PAR_CHUNK`] configurations as rayon tasks.
    ///
    /// # Errors
    /// As [`det_jjt_batch`].
    pub fn par_det_jjt_batch<A: GeneratedArm<N>, const N: usize>(
        qs: &[[f64; N]],
        out: &mut [f64],
    ) -> Result<(), BatchError> {
        check("out", qs.len(), out.len())?;
        in_chunks(qs, out, |q, o| {
            det_jjt_lanes::<A, SoaLanes, N, SOA_LANES>(q, o)
        });
        Ok(())
    }
}

#[cfg(feature = "parallel")]
pub use par::{par_det_jjt_batch, par_fk_batch, par_fk_jacobian_batch, par_jacobian_batch};
