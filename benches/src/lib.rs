//! Benchmarks of generated kinematics against the generic chain and the `k` crate, for any arm.
//!
//! - [`compare`]: one call in a criterion bench measures a generated arm's `fk`, `jacobian`,
//!   `fk_jacobian`, predicates and closed-form IK against the generic chain and the `k` crate on
//!   the same inputs, after checking that they agree, and prints the ratio table
//!   ([`any_arm`] has the pieces, which the JACO2's own benches use too); its documentation
//!   shows the bench file.
//! - [`inputs`]: a fixed-seed set of configurations, uniform in `[-pi, pi]`.
//! - [`KChain`]: an arm table rebuilt as a `k` crate chain (the external baseline), with
//!   [`KChain::fk`], [`KChain::jacobian`] and [`KChain::fk_jacobian`] in this crate's types.
//! - [`check_agreement`]: a generated arm, its generic chain and its `k` chain agree on a set of
//!   inputs (run before any timing, and by the unit tests).
//! - [`ik_cases`]: the random reachable poses of the inverse-kinematics benchmarks.
//! - [`read_estimates`] and [`ratio_table`]: the per-element times criterion wrote in this run,
//!   and the ratio table printed after it.

use std::f64::consts::PI;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use generated_kin::arms::Jaco2;
use generated_kin::rng::XorShift;
use generated_kin::{
    ArmChain, ArmTable, Chain, GeneratedArm, Jacobian, JointKind, Kinematics, Pose,
};
use k::nalgebra as kna;

pub mod any_arm;
pub mod ik_cases;

pub use any_arm::compare;
/// The criterion this crate is built with: a bench calling [`compare`] can take its
/// `criterion_group!` and `criterion_main!` from here, so its versions match.
pub use criterion;

/// Number of JACO2 joints.
pub const N: usize = 7;

/// Default number of benchmark inputs.
pub const N_INPUTS: usize = 1000;

/// The seed of [`inputs`].
pub const SEED: u64 = 0x9E37_79B9_7F4A_7C15;

/// Tolerance of the agreement check on the pose (rotation entries and metres).
pub const FK_TOL: f64 = 1e-12;

/// Tolerance of the agreement check on the Jacobian entries.
pub const JAC_TOL: f64 = 1e-10;

/// `n` configurations of `M` joints, each joint uniform in `[-pi, pi]`, from `seed`
/// ([`XorShift`]; `dhkin bench` draws the same).
pub fn random_configs<const M: usize>(n: usize, seed: u64) -> Vec<[f64; M]> {
    let mut rng = XorShift::new(seed);
    (0..n).map(|_| rng.uniform_array(-PI, PI)).collect()
}

/// The benchmark inputs of an `M`-joint arm: `n` configurations uniform in `[-pi, pi]`, seed
/// [`SEED`] (for the JACO2, the inputs of every earlier run).
pub fn inputs<const M: usize>(n: usize) -> Vec<[f64; M]> {
    random_configs(n, SEED)
}

// ---------------------------------------------------------------------------------------------
// The k crate chain
// ---------------------------------------------------------------------------------------------

fn iso(rotation: kna::UnitQuaternion<f64>, t: [f64; 3]) -> kna::Isometry3<f64> {
    kna::Isometry3::from_parts(kna::Translation3::new(t[0], t[1], t[2]), rotation)
}

fn rot(axis: kna::Unit<kna::Vector3<f64>>, angle: f64) -> kna::Isometry3<f64> {
    iso(kna::UnitQuaternion::from_axis_angle(&axis, angle), [0.0; 3])
}

fn trans(t: [f64; 3]) -> kna::Isometry3<f64> {
    iso(kna::UnitQuaternion::identity(), t)
}

pub(crate) fn pose_to_iso(pose: &Pose<f64>) -> kna::Isometry3<f64> {
    let r = &pose.rotation;
    let m = kna::Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    let q = kna::UnitQuaternion::from_rotation_matrix(&kna::Rotation3::from_matrix_unchecked(m));
    iso(q, pose.translation)
}

fn iso_to_pose(m: &kna::Isometry3<f64>) -> Pose<f64> {
    let r = m.rotation.to_rotation_matrix();
    let r = r.matrix();
    let t = &m.translation.vector;
    Pose {
        rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
        translation: [t[0], t[1], t[2]],
    }
}

/// An arm's general chain rebuilt as a `k` crate chain: one node per joint (revolute about,
/// or prismatic along, the joint's axis, with a fixed origin), and a fixed `tool` node at the
/// end.
///
/// Joint `i` of an [`ArmChain`] is `fixed_i · M_i(±q_i + offset_i)`, the motion about (along)
/// the unit axis. A motion's constant part commutes with its variable part, so node `i`'s
/// origin is `fixed_i · M_i(offset_i)` (the base pose before the first) and its axis is the
/// joint's, negated for a reversed joint; the tool node's origin is the chain's tool pose.
#[derive(Debug)]
pub struct KChain {
    /// The chain, base to tool node.
    pub chain: k::SerialChain<f64>,
    /// The fixed tool node at the end (its world transform is cached by `update_transforms`).
    pub tool: k::Node<f64>,
    /// Every node, base to tool (k's parent links are weak references).
    pub nodes: Vec<k::Node<f64>>,
}

impl KChain {
    /// The `k` chain of a D-H table (through its general chain).
    pub fn from_table<const M: usize>(table: &ArmTable<M>) -> KChain {
        KChain::from_chain(&table.chain())
    }

    /// The `k` chain of `arm`.
    pub fn from_chain<const M: usize>(arm: &ArmChain<M>) -> KChain {
        // k links a child to its parent by a weak reference: keep every node alive.
        let mut nodes: Vec<k::Node<f64>> = Vec::with_capacity(M + 1);
        for (i, joint) in arm.joints.iter().enumerate() {
            let sign = joint.sign();
            let [x, y, z] = joint.axis.map(|c| sign * c);
            let axis = kna::Unit::new_normalize(kna::Vector3::new(x, y, z));
            let unsigned = kna::Unit::new_normalize(kna::Vector3::new(
                joint.axis[0],
                joint.axis[1],
                joint.axis[2],
            ));
            let (constant, joint_type) = match joint.kind {
                JointKind::Revolute => (
                    rot(unsigned, joint.offset),
                    k::JointType::Rotational { axis },
                ),
                JointKind::Prismatic => (
                    trans(joint.axis.map(|c| c * joint.offset)),
                    k::JointType::Linear { axis },
                ),
            };
            let mut origin = pose_to_iso(&joint.fixed) * constant;
            if i == 0 {
                origin = pose_to_iso(&arm.base) * origin;
            }
            let node = k::NodeBuilder::new()
                .name(arm.joint_names.get(i).copied().unwrap_or("joint"))
                .origin(origin)
                .joint_type(joint_type)
                .into_node();
            if let Some(p) = nodes.last() {
                node.set_parent(p);
            }
            nodes.push(node);
        }
        let tool = k::NodeBuilder::new()
            .name("tool")
            .origin(pose_to_iso(&arm.tool))
            .joint_type(k::JointType::Fixed)
            .into_node();
        if let Some(p) = nodes.last() {
            tool.set_parent(p);
        }
        let chain = k::SerialChain::from_end(&tool);
        nodes.push(tool.clone());
        KChain { chain, tool, nodes }
    }

    /// The JACO2 of `generated_kin::arms::Jaco2::CHAIN` as a `k` chain.
    pub fn jaco2() -> KChain {
        KChain::from_chain(&Jaco2::CHAIN)
    }

    /// The world-to-tool pose at `q` (sets the joints, updates the cached transforms).
    pub fn fk(&self, q: &[f64]) -> Pose<f64> {
        self.chain.set_joint_positions_unchecked(q);
        let frames = self.chain.update_transforms();
        frames
            .last()
            .map(iso_to_pose)
            .unwrap_or_else(Pose::identity)
    }

    /// `k::jacobian` at `q`: 6 x dof, rows linear then angular, world frame, at the end node's
    /// origin, as `jac[row][joint]`.
    pub fn jacobian<const M: usize>(&self, q: &[f64; M]) -> Jacobian<f64, M> {
        self.chain.set_joint_positions_unchecked(q);
        let j = k::jacobian(&self.chain);
        std::array::from_fn(|r| std::array::from_fn(|c| j[(r, c)]))
    }

    /// Both: `k::jacobian` (which updates the cached transforms), then the tool node's cached
    /// world transform.
    pub fn fk_jacobian<const M: usize>(&self, q: &[f64; M]) -> (Pose<f64>, Jacobian<f64, M>) {
        let jac = self.jacobian(q);
        let pose = self
            .tool
            .world_transform()
            .map(|m| iso_to_pose(&m))
            .unwrap_or_else(Pose::identity);
        (pose, jac)
    }
}

// ---------------------------------------------------------------------------------------------
// Agreement
// ---------------------------------------------------------------------------------------------

/// Largest absolute difference of two equally long lists; infinite if any difference is NaN.
fn max_abs_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter().zip(b).fold(0.0, |acc: f64, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() {
            f64::INFINITY
        } else {
            acc.max(d)
        }
    })
}

/// Largest absolute difference of two poses (rotation entries and translation); never NaN.
pub fn pose_diff(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    max_abs_diff(&a.to_row_major(), &b.to_row_major())
}

/// Largest absolute difference of two Jacobians; never NaN.
pub fn jacobian_diff<const M: usize>(a: &Jacobian<f64, M>, b: &Jacobian<f64, M>) -> f64 {
    max_abs_diff(a.iter().flatten(), b.iter().flatten())
}

/// The largest disagreements found by [`check_agreement`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Agreement {
    /// Inputs checked.
    pub inputs: usize,
    /// Largest pose difference, generic chain vs generated.
    pub fk_chain: f64,
    /// Largest pose difference, `k` chain vs generated.
    pub fk_k: f64,
    /// Largest Jacobian difference, generic chain vs generated.
    pub jac_chain: f64,
    /// Largest Jacobian difference, `k` chain vs generated.
    pub jac_k: f64,
}

impl fmt::Display for Agreement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} inputs: max |fk diff| generic_chain {:.1e}, k_crate {:.1e} (tol {FK_TOL:.0e}); \
             max |jacobian diff| generic_chain {:.1e}, k_crate {:.1e} (tol {JAC_TOL:.0e})",
            self.inputs, self.fk_chain, self.fk_k, self.jac_chain, self.jac_k
        )
    }
}

/// Checks `pairs` of `(what, difference, slot)` against `tol`, and records each difference in
/// `worst[slot]` (`None`: checked, not recorded). `Err` names the arm, the pair, the input and
/// the configuration.
#[allow(
    clippy::too_many_arguments,
    reason = "one call site; the names say it all"
)]
fn record<const M: usize>(
    arm: &str,
    pairs: &[(&str, f64, Option<usize>)],
    against: &str,
    tol: f64,
    input: usize,
    q: &[f64; M],
    mut worst: [&mut f64; 2],
) -> Result<(), String> {
    for &(what, d, slot) in pairs {
        if d > tol {
            return Err(format!(
                "{arm} baseline disagrees: {what} differs from generated {against} by {d:.3e} \
                 (tol {tol:.0e}) at input {input}, q = {q:?}"
            ));
        }
        if let Some(w) = slot.and_then(|k| worst.get_mut(k)) {
            **w = w.max(d);
        }
    }
    Ok(())
}

/// Checks that the generated arm `A` (`fk`, `jacobian`, `fk_jacobian`), the generic chain and
/// the `k` chain agree on every input: poses to [`FK_TOL`], Jacobians to [`JAC_TOL`]. The `k`
/// Jacobian is the world-frame geometric Jacobian of the end node's origin, rows `[v; w]`, the
/// same quantity as the others'. `Err` names the arm, the first input and the pair that disagree.
pub fn check_agreement<A: GeneratedArm<M>, const M: usize>(
    inputs: &[[f64; M]],
    chain: &Chain<M>,
    kc: &KChain,
) -> Result<Agreement, String> {
    let name = A::CHAIN.name;
    let mut a = Agreement {
        inputs: inputs.len(),
        ..Agreement::default()
    };
    for (i, q) in inputs.iter().enumerate() {
        let g_pose = A::fk_in(q);
        let g_jac = A::jacobian_in(q);
        let (gb_pose, gb_jac) = A::fk_jacobian_in(q);
        let (c_pose, c_jac) = chain.fk_jacobian(q);
        let c_fk = chain.fk(q);
        let c_j = chain.jacobian(q);
        let k_fk = kc.fk(q);
        let k_j = kc.jacobian(q);
        let (kb_pose, kb_jac) = kc.fk_jacobian(q);
        let fk_pairs = [
            (
                "generated fk_jacobian vs generated fk",
                pose_diff(&gb_pose, &g_pose),
                None,
            ),
            ("generic_chain fk", pose_diff(&c_fk, &g_pose), Some(0)),
            (
                "generic_chain fk_jacobian",
                pose_diff(&c_pose, &g_pose),
                Some(0),
            ),
            ("k_crate fk", pose_diff(&k_fk, &g_pose), Some(1)),
            ("k_crate fk_jacobian", pose_diff(&kb_pose, &g_pose), Some(1)),
        ];
        let jac_pairs = [
            (
                "generated fk_jacobian vs generated jacobian",
                jacobian_diff(&gb_jac, &g_jac),
                None,
            ),
            (
                "generic_chain jacobian",
                jacobian_diff(&c_j, &g_jac),
                Some(0),
            ),
            (
                "generic_chain fk_jacobian",
                jacobian_diff(&c_jac, &g_jac),
                Some(0),
            ),
            ("k_crate jacobian", jacobian_diff(&k_j, &g_jac), Some(1)),
            (
                "k_crate fk_jacobian",
                jacobian_diff(&kb_jac, &g_jac),
                Some(1),
            ),
        ];
        let (fk_chain, fk_k) = (&mut a.fk_chain, &mut a.fk_k);
        record(name, &fk_pairs, "fk", FK_TOL, i, q, [fk_chain, fk_k])?;
        let (jac_chain, jac_k) = (&mut a.jac_chain, &mut a.jac_k);
        record(
            name,
            &jac_pairs,
            "jacobian",
            JAC_TOL,
            i,
            q,
            [jac_chain, jac_k],
        )?;
    }
    Ok(a)
}

// ---------------------------------------------------------------------------------------------
// Criterion's estimates and the ratio table
// ---------------------------------------------------------------------------------------------

/// Where criterion 0.8 writes its results, found as criterion finds it: `$CRITERION_HOME`, else
/// `$CARGO_TARGET_DIR/criterion`, else `criterion` under `cargo metadata`'s target directory,
/// else `target/criterion` (relative to the working directory, as criterion does).
pub fn criterion_home() -> PathBuf {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return PathBuf::from(home);
    }
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(dir).join("criterion");
    }
    let from_metadata = std::env::var_os("CARGO").and_then(|cargo| {
        let out = std::process::Command::new(cargo)
            .args(["metadata", "--format-version", "1", "--no-deps"])
            .output()
            .ok()?;
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
        v.get("target_directory")?.as_str().map(PathBuf::from)
    });
    match from_metadata {
        Some(dir) => dir.join("criterion"),
        None => PathBuf::from("target/criterion"),
    }
}

/// One benchmark's results from `<home>/<group>/<function>/new/`, in ns per iteration of the
/// benchmark routine (one loop over all inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The median of the sample times per iteration (`estimates.json`).
    pub median_ns: f64,
    /// The slope of the linear regression (criterion's headline figure), if present.
    pub slope_ns: Option<f64>,
    /// The mean.
    pub mean_ns: f64,
    /// The fastest sample's time per iteration (`sample.json`: min of `times / iters`), if the
    /// file is there: on a shared machine the least disturbed figure.
    pub min_ns: Option<f64>,
}

/// The statistic of [`Estimate`] a ratio table is computed from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// [`Estimate::median_ns`].
    Median,
    /// [`Estimate::min_ns`].
    Min,
}

impl Statistic {
    fn of(self, e: &Estimate) -> Option<f64> {
        match self {
            Statistic::Median => Some(e.median_ns),
            Statistic::Min => e.min_ns,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Statistic::Median => "median sample",
            Statistic::Min => "fastest sample",
        }
    }
}

fn read_fresh_json(path: &Path, since: SystemTime) -> Option<serde_json::Value> {
    let modified = std::fs::metadata(path).ok()?.modified().ok()?;
    if modified < since {
        return None;
    }
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Reads `<home>/<group>/<function>/new/estimates.json` (and `sample.json` beside it) if it was
/// written at or after `since`, so that a stale file of an earlier run is never used; `None`
/// otherwise.
pub fn read_estimates(
    home: &Path,
    group: &str,
    function: &str,
    since: SystemTime,
) -> Option<Estimate> {
    let dir = home.join(group).join(function).join("new");
    let v = read_fresh_json(&dir.join("estimates.json"), since)?;
    let point = |key: &str| v.get(key)?.get("point_estimate")?.as_f64();
    let min_ns = read_fresh_json(&dir.join("sample.json"), since).and_then(|s| {
        let iters = s.get("iters")?.as_array()?;
        let times = s.get("times")?.as_array()?;
        iters
            .iter()
            .zip(times)
            .filter_map(|(n, t)| Some(t.as_f64()? / n.as_f64()?))
            .filter(|x| x.is_finite() && *x > 0.0)
            .reduce(f64::min)
    });
    Some(Estimate {
        median_ns: point("median")?,
        slope_ns: point("slope"),
        mean_ns: point("mean")?,
        min_ns,
    })
}

/// The ratio table of `groups` x `functions` (the first function is the reference): per-element
/// times in ns and `function/reference` ratios, for the median and for the fastest sample, from
/// the results written since `since`. Each benchmark iteration covers `elements` inputs.
pub fn ratio_table(
    home: &Path,
    groups: &[&str],
    functions: &[&str],
    elements: usize,
    since: SystemTime,
) -> String {
    let rows: Vec<(&str, &str)> = groups.iter().map(|g| (*g, *g)).collect();
    labelled_ratio_table(home, &rows, functions, elements, since)
}

/// [`ratio_table`] with each row's label apart from its criterion group: `rows` are
/// `(label, group)` (so that [`compare`]'s rows read `fk`, not `MyArm_fk`).
pub fn labelled_ratio_table(
    home: &Path,
    rows: &[(&str, &str)],
    functions: &[&str],
    elements: usize,
    since: SystemTime,
) -> String {
    use std::fmt::Write;
    let estimates: Vec<Vec<Option<Estimate>>> = rows
        .iter()
        .map(|(_, g)| {
            functions
                .iter()
                .map(|f| read_estimates(home, g, f, since))
                .collect()
        })
        .collect();
    let reference = functions.first().copied().unwrap_or("");
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nns per configuration and ratios, this run, {elements} inputs per iteration \
         (from {}):",
        home.display()
    );
    for stat in [Statistic::Median, Statistic::Min] {
        let _ = write!(s, "{:<16}", stat.label());
        for f in functions {
            let _ = write!(s, " {f:>14}");
        }
        for f in functions.iter().skip(1) {
            let _ = write!(s, " {:>26}", format!("ratio {f}/{reference}"));
        }
        let _ = writeln!(s);
        for ((g, _), row) in rows.iter().zip(&estimates) {
            let times: Vec<Option<f64>> = row
                .iter()
                .map(|e| e.as_ref().and_then(|e| stat.of(e)))
                .map(|t| t.map(|t| t / elements.max(1) as f64))
                .collect();
            let _ = write!(s, "  {g:<14}");
            for t in &times {
                let _ = match t {
                    Some(t) => write!(s, " {t:>14.1}"),
                    None => write!(s, " {:>14}", "-"),
                };
            }
            let base = times.first().copied().flatten();
            for t in times.iter().skip(1) {
                let _ = match (t, base) {
                    (Some(t), Some(b)) if b > 0.0 => write!(s, " {:>25.2}x", t / b),
                    _ => write!(s, " {:>26}", "-"),
                };
            }
            let _ = writeln!(s);
        }
    }
    let _ = write!(
        s,
        "('-': not measured in this run, e.g. filtered out, or --test / --list mode)"
    );
    s
}

/// Criterion settings for two shared, noisy cores: one second of warm-up, 2.5 s of
/// measurement, `samples` samples, so every bench file stays well under a minute or two.
pub fn criterion_config(samples: usize) -> criterion::Criterion {
    criterion::Criterion::default()
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_millis(2500))
        .sample_size(samples)
}

/// Whether criterion is measuring in this process (`cargo bench`), not only listing or testing
/// the benchmarks (`--list`, `--test`, `cargo test --benches`): only then are there estimates
/// for a ratio table.
pub fn benchmarking() -> bool {
    let args: Vec<String> = std::env::args().collect();
    args.iter().any(|a| a == "--bench") && !args.iter().any(|a| a == "--list" || a == "--test")
}

/// The `main` of a bench file: runs its criterion `groups`, prints criterion's summary, then the
/// ratios of this run's measurements (the first function of `functions` is the reference), unless
/// criterion was only listing or testing the benchmarks. `elements` is the number of inputs per
/// iteration.
pub fn run_and_report(
    groups: impl FnOnce(),
    group_names: &[&str],
    functions: &[&str],
    elements: usize,
) {
    // Estimates older than this are from another run and are not used for the ratios.
    let start = SystemTime::now() - std::time::Duration::from_secs(1);
    groups();
    let criterion = criterion::Criterion::default().configure_from_args();
    criterion.final_summary();
    if benchmarking() {
        println!(
            "{}",
            ratio_table(&criterion_home(), group_names, functions, elements, start)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_fixed_and_in_range() {
        let a = inputs::<N>(N_INPUTS);
        let b = inputs::<N>(N_INPUTS);
        assert_eq!(a, b);
        assert_eq!(a.len(), N_INPUTS);
        assert!(a.iter().flatten().all(|x| (-PI..=PI).contains(x)));
        let mean = a.iter().flatten().sum::<f64>() / (N * N_INPUTS) as f64;
        assert!(mean.abs() < 0.1, "mean {mean}");
    }

    /// The baseline is honest: the `k` chain, the generic chain and the generated code agree.
    #[test]
    fn k_chain_generic_chain_and_generated_agree() {
        let chain = Chain::new(&Jaco2::TABLE);
        let kc = KChain::jaco2();
        assert_eq!(kc.chain.dof(), N);
        let inputs = inputs::<N>(100);
        match check_agreement::<Jaco2, N>(&inputs, &chain, &kc) {
            Ok(a) => println!("{a}"),
            Err(e) => panic!("{e}"),
        }
    }

    /// The `k` chain on its own reproduces the paper's home pose (DESIGN.md).
    #[test]
    fn k_chain_home_pose() {
        let q_deg = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14];
        let q: [f64; N] = std::array::from_fn(|i| f64::to_radians(q_deg[i]));
        let pose = KChain::jaco2().fk(&q);
        let p = pose.translation;
        let e = pose.euler_xyz();
        let (p_ref, e_ref) = ([0.2113, -0.2656, 0.5065], [1.6477, 1.1081, 0.1282]);
        for i in 0..3 {
            assert!((p[i] - p_ref[i]).abs() < 1e-4, "position {p:?}");
            assert!((e[i] - e_ref[i]).abs() < 1e-4, "euler {e:?}");
        }
    }

    /// The `k` Jacobian is the derivative of the `k` pose (so it is the tool origin's, in world
    /// coordinates), checked by central differences.
    #[test]
    #[allow(clippy::needless_range_loop)]
    fn k_jacobian_is_world_frame_of_tool_origin() {
        let kc = KChain::jaco2();
        let h = 1e-6;
        for q in inputs::<N>(10) {
            let j = kc.jacobian(&q);
            for c in 0..N {
                let (mut qp, mut qm) = (q, q);
                qp[c] += h;
                qm[c] -= h;
                let (pp, pm) = (kc.fk(&qp), kc.fk(&qm));
                for r in 0..3 {
                    let v = (pp.translation[r] - pm.translation[r]) / (2.0 * h);
                    assert!(
                        (v - j[r][c]).abs() < 1e-7,
                        "v[{r}] joint {c}: {v} vs {}",
                        j[r][c]
                    );
                }
                // w = vee(dR R^T)
                let r0 = kc.fk(&q).rotation;
                let dr: [[f64; 3]; 3] = std::array::from_fn(|a| {
                    std::array::from_fn(|b| (pp.rotation[a][b] - pm.rotation[a][b]) / (2.0 * h))
                });
                let w = |a: usize, b: usize| (0..3).map(|k| dr[a][k] * r0[b][k]).sum::<f64>();
                let omega = [w(2, 1), w(0, 2), w(1, 0)];
                for r in 0..3 {
                    assert!(
                        (omega[r] - j[3 + r][c]).abs() < 1e-7,
                        "w[{r}] joint {c}: {} vs {}",
                        omega[r],
                        j[3 + r][c]
                    );
                }
            }
        }
    }

    #[test]
    fn stale_estimates_are_ignored() {
        let dir = std::env::temp_dir().join(format!("dhkin-benches-{}", std::process::id()));
        let leaf = dir.join("fk").join("generated").join("new");
        std::fs::create_dir_all(&leaf).unwrap_or_else(|e| panic!("{e}"));
        let json = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0},"point_estimate":2000.0,"standard_error":0.1},
            "median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0},"point_estimate":1000.0,"standard_error":0.1},
            "median_abs_dev":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0},"point_estimate":1.0,"standard_error":0.1},
            "slope":null,
            "std_dev":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0},"point_estimate":1.0,"standard_error":0.1}}"#;
        let before = SystemTime::now() - std::time::Duration::from_secs(5);
        std::fs::write(leaf.join("estimates.json"), json).unwrap_or_else(|e| panic!("{e}"));
        let sample =
            r#"{"sampling_mode":"Linear","iters":[1.0,2.0,3.0],"times":[900.0,800.0,1500.0]}"#;
        std::fs::write(leaf.join("sample.json"), sample).unwrap_or_else(|e| panic!("{e}"));
        let e = read_estimates(&dir, "fk", "generated", before);
        assert_eq!(
            e,
            Some(Estimate {
                median_ns: 1000.0,
                slope_ns: None,
                mean_ns: 2000.0,
                min_ns: Some(400.0),
            })
        );
        let later = SystemTime::now() + std::time::Duration::from_secs(60);
        assert_eq!(read_estimates(&dir, "fk", "generated", later), None);
        let table = ratio_table(&dir, &["fk"], &["generated", "k_crate"], 10, before);
        assert!(table.contains("100.0"), "{table}");
        assert!(table.contains("40.0"), "{table}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
