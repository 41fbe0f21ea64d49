//! `dhkin bench`: the interface of the peer harness (`../shared/peers`, `tools/dhkin_peer.sh`).
//!
//! `dhkin bench [--input FILE] [--reps N] [--json] [--quick] [--arm NAME]` reads configurations
//! (one a line, comma-separated radians, the format of every `--input`; without `--input`, 10,000
//! fixed-seed configurations uniform in `[-pi, pi]`), and for each measured function runs one loop
//! over all of them: once to warm up, then `N` timed repetitions ([`Instant`] around each loop,
//! outputs kept alive with [`black_box`]). Per repetition the time is divided by the number of
//! configurations; the median and the minimum over the repetitions are reported, in ns per
//! configuration.
//!
//! With `--json`, one object a line, in the harness's format:
//!
//! ```text
//! {"metric":"fkjac","median_ns":24.113,"min_ns":23.870,"reps":21,"checksum":1.2345678901234567e3}
//! ```
//!
//! The checksum is a sum of two output entries per configuration over every loop, the warm-up
//! included (the peers' convention: `fk` `p_x + R_22`, `jac` `J_00 + J_5,N-1`, `fkjac` `p_x +
//! J_00`, the det_jjt and predicate metrics `det(J J^T)` (+ `det(J22)`)), so a loop cannot be
//! optimised away and runs, functions and peers can be compared: `fkjac`, `generic_fkjac`,
//! `batch_fkjac`, `batch_fkjac_soa` and `par_batch_fkjac` (and the nalgebra peer's `fkjac`) agree
//! to rounding.
//! Without `--json`, a table with the ratio of each function to the generic chain's.
//!
//! Metrics (the generated arm's code unless named `generic_`):
//! - `fk`, `jac`, `fkjac`: single calls of `fk`, `jacobian`, `fk_jacobian`;
//! - `generic_fk`, `generic_jac`, `generic_fkjac`: the same on the generic numeric chain
//!   ([`Chain`]) of the arm's table;
//! - `batch_fk`, `batch_jac`, `batch_fkjac`: one call of the SIMD batch function of
//!   [`generated_kin::batch`] over all configurations into preallocated outputs (one core);
//! - `batch_fkjac_soa`: the SIMD batch into structure-of-arrays blocks
//!   ([`batch::fk_jacobian_batch_soa`]: the results are not transposed back);
//! - `par_batch_fkjac`: `batch_fkjac` across cores with rayon (under the harness's `taskset -c 1`,
//!   rayon has one thread: then it measures the one-core batch plus rayon's overhead);
//! - `predicates`: the full `singularity(q)` single call (every factor, minor, `det(J22)` and
//!   `det(J J^T)`); `det_jjt`: only `det(J J^T)` (the rest optimised away); `batch_det_jjt`: its
//!   SIMD batch.
//!
//! `--quick` (a smoke test): at most 3 repetitions and the first 200 configurations.
//!
//! `--ik-input FILE` measures the closed-form IK instead, and only it: the arm's plan (as
//! `ik --method analytic` solves it), every branch of each pose of FILE (one a line, the `ik`
//! format: `x,y,z` then `R` row-major, or `x,y,z,a,b,c`), a 7-joint arm's free joint at
//! `--free VALUE`, no seed. One line, metric `ik_all`, ns per pose, with `solutions_mean` (the
//! branches returned per pose) after the checksum (the sum of `q_1 + q_N` over every solution
//! of every loop):
//!
//! ```text
//! {"metric":"ik_all","median_ns":812.500,"min_ns":790.100,"reps":21,"checksum":1.2e3,"solutions_mean":4.120}
//! ```

use std::f64::consts::PI;
use std::hint::black_box;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use generated_kin::closed_form::IkSolutions;
use generated_kin::rng::XorShift;
use generated_kin::{ArmTable, Chain, GeneratedArm, Jacobian, Kinematics, Pose, batch};

use crate::arms::ArmName;
use crate::batch as input;
use crate::commands::ik::parse_pose;
use crate::error::Error;
use crate::plan::{self, ArmPlan};
use crate::source::Description;
use crate::table;

/// Configurations generated without `--input`.
pub const DEFAULT_CONFIGS: usize = 10_000;
/// The seed of the generated configurations (xorshift64*).
pub const SEED: u64 = 0x9E37_79B9_7F4A_7C15;
/// `--quick`: at most this many configurations ...
pub const QUICK_CONFIGS: usize = 200;
/// ... and repetitions.
pub const QUICK_REPS: usize = 3;

/// Arguments of `bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Configurations, one a line, comma-separated radians (`-`: standard input); blank lines
    /// and lines starting with `#` are skipped. Default: 10,000 fixed-seed configurations
    /// uniform in [-pi, pi].
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// Timed repetitions of each loop, after one warm-up loop.
    #[arg(long, value_name = "N", default_value_t = 21)]
    pub reps: usize,
    /// One JSON object a line: {"metric", "median_ns", "min_ns", "reps", "checksum"}.
    #[arg(long)]
    pub json: bool,
    /// A smoke test: at most 3 repetitions and 200 configurations.
    #[arg(long)]
    pub quick: bool,
    /// The bundled arm whose generated code is measured.
    #[arg(long, value_name = "NAME", value_enum, default_value = "jaco2")]
    pub arm: ArmName,
    /// Poses, one a line in the `ik` format (x,y,z, then R row-major): time the closed-form
    /// IK's all-branch solve over them instead (one line, metric `ik_all`, ns per pose).
    #[arg(long, value_name = "FILE", conflicts_with = "input")]
    pub ik_input: Option<PathBuf>,
    /// With --ik-input: the value of a 7-joint arm's free joint, radians.
    #[arg(
        long,
        value_name = "VALUE",
        allow_hyphen_values = true,
        requires = "ik_input"
    )]
    pub free: Option<f64>,
}

/// One measured function.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// The metric's name (`fk`, `batch_fkjac`, ...).
    pub metric: &'static str,
    /// Median over the repetitions, ns per configuration.
    pub median_ns: f64,
    /// Fastest repetition, ns per configuration.
    pub min_ns: f64,
    /// Timed repetitions.
    pub reps: usize,
    /// Sum of two outputs per configuration over every loop (see the module doc).
    pub checksum: f64,
    /// `ik_all`: the solutions returned per pose (`None` for the other metrics).
    pub solutions_mean: Option<f64>,
}

impl Measurement {
    /// The harness's JSON line (no newline). Non-finite numbers (impossible for finite inputs)
    /// are written as `null`, so the line stays valid JSON.
    pub fn json(&self) -> String {
        let num = |x: f64, fixed: bool| match (x.is_finite(), fixed) {
            (false, _) => "null".to_owned(),
            (true, true) => format!("{x:.3}"),
            (true, false) => format!("{x:e}"),
        };
        let solutions = match self.solutions_mean {
            Some(mean) => format!(",\"solutions_mean\":{}", num(mean, true)),
            None => String::new(),
        };
        format!(
            "{{\"metric\":\"{}\",\"median_ns\":{},\"min_ns\":{},\"reps\":{},\"checksum\":{}{solutions}}}",
            self.metric,
            num(self.median_ns, true),
            num(self.min_ns, true),
            self.reps,
            num(self.checksum, false)
        )
    }
}

/// Runs `bench` and writes its lines to `out`.
///
/// # Errors
/// An input error for a bad `--input` line (named by its number), a configuration with the
/// wrong number of joints, an empty input or `--reps 0`; I/O errors reading the input or
/// writing `out`.
pub fn run(args: &BenchArgs, out: &mut dyn Write) -> Result<(), Error> {
    let reps = if args.quick {
        args.reps.min(QUICK_REPS)
    } else {
        args.reps
    };
    if reps == 0 {
        return Err(Error::input("--reps must be at least 1"));
    }
    let limit = if args.quick {
        QUICK_CONFIGS
    } else {
        usize::MAX
    };
    let write = |out: &mut dyn Write, text: &str| writeln!(out, "{text}").map_err(Error::stdout);
    if let Some(path) = &args.ik_input {
        if let Some(value) = args.free.filter(|v| !v.is_finite()) {
            return Err(Error::input(format!("--free: `{value}` is not finite")));
        }
        let (m, poses) = measure_ik_bundled(args, path, limit, reps)?;
        return if args.json {
            write(out, &m.json())
        } else {
            write(
                out,
                &format!(
                    "{}: the closed-form IK, every branch, over {poses} poses, median and fastest \
                     of {} repetitions after a warm-up: {:.1} ns and {:.1} ns per pose, {:.3} \
                     solutions per pose (checksum {:.15e})",
                    args.arm.table_path(),
                    m.reps,
                    m.median_ns,
                    m.min_ns,
                    m.solutions_mean.unwrap_or(f64::NAN),
                    m.checksum
                ),
            )
        };
    }
    let (results, configs, arm_name) = measure_bundled(args, limit, reps)?;
    if args.json {
        for m in &results {
            write(out, &m.json())?;
        }
    } else {
        write(out, &table(&results, arm_name, configs))?;
    }
    Ok(())
}

/// Every metric of the bundled arm of `args` ([`generated_kin::bundled_arms!`]), the number of
/// configurations and the arm's name.
macro_rules! bench_bundled {
    ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
        fn measure_bundled(
            args: &BenchArgs,
            limit: usize,
            reps: usize,
        ) -> Result<(Vec<Measurement>, usize, &'static str), Error> {
            use generated_kin::arms::*;
            Ok(match args.arm {
                $(ArmName::$arm => {
                    const N: usize = $arm::DOF;
                    let (m, n) = measure_arm::<$arm, N>(&$arm::TABLE, &load(args, limit)?, reps, |q| {
                        let v = black_box($arm::singularity(q));
                        v.det_jjt + v.det_j22
                    });
                    (m, n, $arm::TABLE.name)
                })*
            })
        }
    };
}

generated_kin::bundled_arms!(bench_bundled);

/// `--ik-input`: the `ik_all` measurement of the bundled arm of `args` and the number of poses.
macro_rules! bench_ik_bundled {
    ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
        fn measure_ik_bundled(
            args: &BenchArgs,
            path: &std::path::Path,
            limit: usize,
            reps: usize,
        ) -> Result<(Measurement, usize), Error> {
            let dh = table::parse(args.arm.table_path(), args.arm.table_text())?;
            let description = Description::of_table(args.arm.table_path().to_owned(), dh);
            match args.arm {
                $(ArmName::$arm => {
                    let plan = plan::of(&description, &generated_kin::arms::$arm::CHAIN).map_err(|why| {
                        Error::input(format!("{}: no closed-form IK plan: {why}", $name))
                    })?;
                    measure_ik($name, &plan, path, args.free, limit, reps)
                })*
            }
        }
    };
}

generated_kin::bundled_arms!(bench_ik_bundled);

/// Times `plan`'s all-branch solve over the poses of `path` (at most `limit`), the free joint
/// at `free`; every pose is solved once while reading, so a bad one is an input error naming
/// its line.
fn measure_ik<const N: usize>(
    name: &str,
    plan: &ArmPlan<N>,
    path: &std::path::Path,
    free: Option<f64>,
    limit: usize,
    reps: usize,
) -> Result<(Measurement, usize), Error> {
    match (plan.free_joint(), free) {
        (Some(j), None) => {
            return Err(Error::input(format!(
                "--free VALUE is needed: joint {} is the free joint of {name}'s plan",
                j + 1
            )));
        }
        (None, Some(_)) => {
            return Err(Error::input(format!(
                "--free: {name} has no free joint (its plan solves all {N} joints)"
            )));
        }
        _ => {}
    }
    let mut poses = Vec::new();
    input::for_each_line(input::open(path)?, |v| {
        if poses.len() < limit {
            let pose = parse_pose(v)?;
            plan.solve(&pose, free, None)
                .map_err(|e| Error::input(e.to_string()))?;
            poses.push(pose);
        }
        Ok(())
    })?;
    if poses.is_empty() {
        return Err(Error::input("no poses to measure"));
    }
    let n = poses.len();
    // Outputs written in place, as the batch metrics do; the checks above make every solve Ok.
    let mut outputs = vec![IkSolutions::<N>::new(); n];
    let sum = |o: &Vec<IkSolutions<N>>, ()| -> f64 {
        o.iter()
            .flat_map(IkSolutions::iter)
            .map(|s| s.q[0] + s.q[N - 1])
            .sum()
    };
    let mut m = time_batch(
        "ik_all",
        n,
        reps,
        &mut outputs,
        |o| {
            for (slot, pose) in o.iter_mut().zip(black_box(&poses)) {
                *slot = plan
                    .solve(black_box(pose), black_box(free), None)
                    .unwrap_or_default();
            }
            black_box(&*o);
        },
        sum,
    );
    let total: usize = outputs.iter().map(IkSolutions::len).sum();
    m.solutions_mean = Some(total as f64 / n as f64);
    Ok((m, n))
}

/// The configurations: `--input`, or [`DEFAULT_CONFIGS`] generated ones; at most `limit`.
fn load<const N: usize>(args: &BenchArgs, limit: usize) -> Result<Vec<[f64; N]>, Error> {
    let qs = match &args.input {
        None => random_configs::<N>(DEFAULT_CONFIGS.min(limit), SEED),
        Some(path) => {
            let mut qs = Vec::new();
            input::for_each_line(input::open(path)?, |v| {
                if qs.len() < limit {
                    let q: [f64; N] = v.try_into().map_err(|_| {
                        Error::input(format!("expected {N} joint values, got {}", v.len()))
                    })?;
                    qs.push(q);
                }
                Ok(())
            })?;
            qs
        }
    };
    if qs.is_empty() {
        return Err(Error::input("no configurations to measure"));
    }
    Ok(qs)
}

/// `n` configurations uniform in `[-pi, pi]` from `seed` ([`XorShift`]: the criterion
/// benches' inputs are drawn the same way).
pub fn random_configs<const N: usize>(n: usize, seed: u64) -> Vec<[f64; N]> {
    let mut rng = XorShift::new(seed);
    (0..n).map(|_| rng.uniform_array(-PI, PI)).collect()
}

/// Times `pass` (one loop over all `n` configurations, returning its part of the checksum):
/// once to warm up, then `reps` times.
fn time_loop(
    metric: &'static str,
    n: usize,
    reps: usize,
    mut pass: impl FnMut() -> f64,
) -> Measurement {
    time_batch(metric, n, reps, &mut (), |()| pass(), |(), sum| sum)
}

/// Times `run(state)` (one loop or batch call over all `n` configurations) once to warm up, then
/// `reps` times; `checksum(state, run's value)` is computed after the clock stops (for the batch
/// calls, a pass over the outputs in `state`, which is not part of the measured work).
fn time_batch<S, R>(
    metric: &'static str,
    n: usize,
    reps: usize,
    state: &mut S,
    mut run: impl FnMut(&mut S) -> R,
    mut checksum: impl FnMut(&S, R) -> f64,
) -> Measurement {
    let first = run(state);
    let mut sum = checksum(state, first);
    let mut per = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        let r = run(state);
        let dt = t0.elapsed();
        per.push(dt.as_nanos() as f64 / n as f64);
        sum += checksum(state, r);
    }
    per.sort_by(f64::total_cmp);
    let mid = per.len() / 2;
    let median_ns = if per.len() % 2 == 1 {
        per[mid]
    } else {
        0.5 * (per[mid - 1] + per[mid])
    };
    Measurement {
        metric,
        median_ns,
        min_ns: per.first().copied().unwrap_or(f64::NAN),
        reps,
        checksum: sum,
        solutions_mean: None,
    }
}

/// One loop of single calls: `f` at every configuration (inputs and outputs through
/// [`black_box`]), summing `sum` of each output.
#[inline(always)]
fn each<T, const N: usize>(
    qs: &[[f64; N]],
    f: impl Fn(&[f64; N]) -> T,
    sum: impl Fn(&T) -> f64,
) -> f64 {
    let mut cs = 0.0;
    for q in black_box(qs) {
        let r = black_box(f(black_box(q)));
        cs += sum(&r);
    }
    cs
}

/// A batch call's checksum part: `sum` over its outputs, NaN (written `null`) if it failed.
fn batch_sum<T>(ok: bool, out: &[T], sum: impl Fn(&T) -> f64) -> f64 {
    if ok {
        out.iter().map(sum).sum()
    } else {
        f64::NAN
    }
}

/// Every metric for arm `A`, in the order of the module doc; and the number of configurations.
fn measure_arm<A: GeneratedArm<N> + Default, const N: usize>(
    table: &ArmTable<N>,
    qs: &[[f64; N]],
    reps: usize,
    predicates: impl Fn(&[f64; N]) -> f64,
) -> (Vec<Measurement>, usize) {
    let arm = A::default();
    let chain = Chain::new(table);
    let n = qs.len();
    let fk_sum = |p: &Pose<f64>| p.translation[0] + p.rotation[2][2];
    let jac_sum = |j: &Jacobian<f64, N>| j[0][0] + j[5][N - 1];
    let fkjac_sum = |(p, j): &(Pose<f64>, Jacobian<f64, N>)| p.translation[0] + j[0][0];
    let mut m = Vec::new();

    // Single calls: the generated code, then the generic chain.
    m.push(time_loop("fk", n, reps, || each(qs, |q| arm.fk(q), fk_sum)));
    m.push(time_loop("jac", n, reps, || {
        each(qs, |q| arm.jacobian(q), jac_sum)
    }));
    m.push(time_loop("fkjac", n, reps, || {
        each(qs, |q| arm.fk_jacobian(q), fkjac_sum)
    }));
    m.push(time_loop("generic_fk", n, reps, || {
        each(qs, |q| chain.fk(q), fk_sum)
    }));
    m.push(time_loop("generic_jac", n, reps, || {
        each(qs, |q| chain.jacobian(q), jac_sum)
    }));
    m.push(time_loop("generic_fkjac", n, reps, || {
        each(qs, |q| chain.fk_jacobian(q), fkjac_sum)
    }));

    // Batches into preallocated outputs, written in place (nothing allocated per repetition).
    // The lengths are equal by construction, so the calls cannot fail; a failure would show as
    // a `null` checksum.
    let mut poses = vec![Pose::identity(); n];
    let mut jacs: Vec<Jacobian<f64, N>> = vec![[[0.0; N]; 6]; n];
    let mut dets = vec![0.0; n];
    m.push(time_batch(
        "batch_fk",
        n,
        reps,
        &mut poses,
        |p| batch::fk_batch::<A, N>(black_box(qs), black_box(p)).is_ok(),
        |p, ok| batch_sum(ok, p, fk_sum),
    ));
    m.push(time_batch(
        "batch_jac",
        n,
        reps,
        &mut jacs,
        |j| batch::jacobian_batch::<A, N>(black_box(qs), black_box(j)).is_ok(),
        |j, ok| batch_sum(ok, j, jac_sum),
    ));
    let both_sum = |(p, j): &(Vec<Pose<f64>>, Vec<Jacobian<f64, N>>), ok: bool| {
        if ok {
            p.iter()
                .zip(j)
                .map(|(p, j)| p.translation[0] + j[0][0])
                .sum()
        } else {
            f64::NAN
        }
    };
    let mut both = (poses, jacs);
    m.push(time_batch(
        "batch_fkjac",
        n,
        reps,
        &mut both,
        |(p, j)| {
            batch::fk_jacobian_batch::<A, N>(black_box(qs), black_box(p), black_box(j)).is_ok()
        },
        both_sum,
    ));
    m.push(time_batch(
        "par_batch_fkjac",
        n,
        reps,
        &mut both,
        |(p, j)| {
            batch::par_fk_jacobian_batch::<A, N>(black_box(qs), black_box(p), black_box(j)).is_ok()
        },
        both_sum,
    ));

    // Structure of arrays: no transposition back (configuration i is lane i % SOA_LANES of
    // block i / SOA_LANES; the padding lanes of the last block are left out of the checksum).
    let mut blocks = vec![batch::FkJacobianLanes::<N>::default(); n.div_ceil(batch::SOA_LANES)];
    m.push(time_batch(
        "batch_fkjac_soa",
        n,
        reps,
        &mut blocks,
        |b| batch::fk_jacobian_batch_soa::<A, N>(black_box(qs), black_box(b)).is_ok(),
        |b, ok| {
            let lanes = b.iter().flat_map(|b| {
                (0..batch::SOA_LANES).filter_map(move |k| Some((b.pose(k)?, b.jacobian(k)?)))
            });
            if ok {
                lanes.take(n).map(|r| fkjac_sum(&r)).sum()
            } else {
                f64::NAN
            }
        },
    ));

    // Singularity predicates.
    m.push(time_loop("predicates", n, reps, || {
        each(qs, &predicates, |v| *v)
    }));
    m.push(time_loop("det_jjt", n, reps, || {
        each(qs, |q| A::det_jjt_in::<f64>(q), |v| *v)
    }));
    m.push(time_batch(
        "batch_det_jjt",
        n,
        reps,
        &mut dets,
        |d| batch::det_jjt_batch::<A, N>(black_box(qs), black_box(d)).is_ok(),
        |d, ok| batch_sum(ok, d, |v| *v),
    ));
    (m, n)
}

/// The kind of a metric: `fkjac`, `fk`, `jac` or `det_jjt` (the predicates count as `jac`,
/// whose cost they are compared with).
fn kind(metric: &str) -> &'static str {
    if metric.contains("fkjac") {
        "fkjac"
    } else if metric.ends_with("fk") {
        "fk"
    } else if metric.contains("det_jjt") {
        "det_jjt"
    } else {
        "jac"
    }
}

/// The readable table: ns per configuration, the ratio to the generic chain's function of the
/// same kind (`det_jjt` and `predicates` against `generic_jac`), and for the batches the ratio to
/// the generated single call.
fn table(m: &[Measurement], arm: &str, configs: usize) -> String {
    use std::fmt::Write as _;
    let get = |name: &str| m.iter().find(|x| x.metric == name).map(|x| x.median_ns);
    let ratio = |x: &Measurement, to: &str| match get(to) {
        Some(b) if b > 0.0 && x.metric != to => format!("{:.3}", x.median_ns / b),
        _ => "-".to_owned(),
    };
    let reps = m.first().map_or(0, |x| x.reps);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{arm}: {configs} configurations, median and fastest of {reps} repetitions after a \
         warm-up, ns per configuration"
    );
    let _ = writeln!(
        s,
        "{:<16} {:>9} {:>9} {:>15} {:>8} {:>9} {:>23}",
        "metric", "median", "min", "/generic_same", "", "/single", "checksum"
    );
    for x in m {
        let k = kind(x.metric);
        let generic = if k == "det_jjt" {
            "generic_jac".to_owned()
        } else {
            format!("generic_{k}")
        };
        let single = if x.metric.contains("batch") {
            ratio(x, k)
        } else {
            "-".to_owned()
        };
        let _ = writeln!(
            s,
            "{:<16} {:>9.2} {:>9.2} {:>15} {:>8} {:>9} {:>23.15e}",
            x.metric,
            x.median_ns,
            x.min_ns,
            ratio(x, &generic),
            format!("({})", generic.trim_start_matches("generic_")),
            single,
            x.checksum
        );
    }
    let _ = write!(
        s,
        "/generic_same: median / the generic chain's (fk, jac or fkjac); /single: a batch's \
         median / the generated single call's"
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: BenchArgs,
    }

    fn parse(argv: &[&str]) -> Result<BenchArgs, clap::Error> {
        Cli::try_parse_from(std::iter::once("bench").chain(argv.iter().copied())).map(|c| c.args)
    }

    const REQUIRED: [&str; 13] = [
        "fk",
        "jac",
        "fkjac",
        "generic_fk",
        "generic_jac",
        "generic_fkjac",
        "batch_fkjac",
        "par_batch_fkjac",
        "predicates",
        "det_jjt",
        "batch_det_jjt",
        "batch_fk",
        "batch_fkjac_soa",
    ];

    #[test]
    fn parses_the_harness_command_line() {
        let a = parse(&["--input", "data/q.csv", "--reps", "7", "--json"])
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(a.input, Some(PathBuf::from("data/q.csv")));
        assert_eq!(
            (a.reps, a.json, a.quick, a.arm),
            (7, true, false, ArmName::Jaco2)
        );
        let d = parse(&[]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((d.input, d.reps, d.json, d.quick), (None, 21, false, false));
        let q = parse(&["--quick", "--arm", "panda"]).unwrap_or_else(|e| panic!("{e}"));
        assert!(q.quick);
        assert_eq!(q.arm, ArmName::Panda);
        assert!(parse(&["--reps", "x"]).is_err());
        assert!(parse(&["--arm", "nope"]).is_err());
    }

    fn quick_json(input: Option<PathBuf>, arm: ArmName) -> Vec<serde_json::Value> {
        let args = BenchArgs {
            input,
            reps: 21,
            json: true,
            quick: true,
            arm,
            ik_input: None,
            free: None,
        };
        let mut out = Vec::new();
        run(&args, &mut out).unwrap_or_else(|e| panic!("{e}"));
        let text = String::from_utf8(out).unwrap_or_else(|e| panic!("{e}"));
        text.lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}")))
            .collect()
    }

    #[test]
    fn quick_json_has_every_metric_in_the_harness_format() {
        let dir = std::env::temp_dir().join(format!("dhkin-bench-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let file = dir.join("q.csv");
        let lines: Vec<String> = random_configs::<7>(5, 3)
            .iter()
            .map(|q| q.map(|x| format!("{x:.17e}")).join(","))
            .collect();
        std::fs::write(&file, format!("# header\n{}\n", lines.join("\n")))
            .unwrap_or_else(|e| panic!("{e}"));
        let records = quick_json(Some(file), ArmName::Jaco2);
        let _ = std::fs::remove_dir_all(&dir);
        let names: Vec<&str> = records
            .iter()
            .filter_map(|r| r.get("metric")?.as_str())
            .collect();
        for name in REQUIRED {
            assert!(names.contains(&name), "{name} missing from {names:?}");
        }
        let mut fkjac = Vec::new();
        for r in &records {
            let obj = r.as_object().unwrap_or_else(|| panic!("{r}"));
            let keys: Vec<&str> = obj.keys().map(String::as_str).collect();
            assert_eq!(keys.len(), 5, "{r}");
            for key in ["median_ns", "min_ns", "checksum"] {
                let v = r.get(key).and_then(serde_json::Value::as_f64);
                assert!(v.is_some_and(f64::is_finite), "{key} of {r}");
            }
            assert_eq!(r.get("reps").and_then(serde_json::Value::as_u64), Some(3));
            let name = r
                .get("metric")
                .and_then(serde_json::Value::as_str)
                .unwrap_or("");
            if name.contains("fkjac") {
                fkjac.push(
                    r.get("checksum")
                        .and_then(serde_json::Value::as_f64)
                        .unwrap_or(0.0),
                );
            }
        }
        // Single, generic, batch, rayon and SoA fk_jacobian: the same outputs, so the same
        // checksum.
        assert_eq!(fkjac.len(), 5);
        for c in &fkjac {
            assert!(
                (c - fkjac[0]).abs() <= 1e-9 * (1.0 + fkjac[0].abs()),
                "{fkjac:?}"
            );
        }
    }

    /// Every bundled arm has every metric, in the same order, with finite figures, and the
    /// five fk_jacobian metrics agree (the same outputs, so the same checksum).
    #[test]
    fn every_bundled_arm_has_every_metric() {
        let metrics = |records: &[serde_json::Value]| -> Vec<String> {
            records
                .iter()
                .filter_map(|r| Some(r.get("metric")?.as_str()?.to_owned()))
                .collect()
        };
        let jaco2 = metrics(&quick_json(None, ArmName::Jaco2));
        for name in REQUIRED {
            assert!(jaco2.iter().any(|m| m == name), "{name} missing");
        }
        for &arm in <ArmName as clap::ValueEnum>::value_variants() {
            let records = quick_json(None, arm);
            assert_eq!(metrics(&records), jaco2, "{arm:?}");
            let value = |r: &serde_json::Value, key: &str| {
                r.get(key)
                    .and_then(serde_json::Value::as_f64)
                    .filter(|v| v.is_finite())
                    .unwrap_or_else(|| panic!("{arm:?}: {key} of {r}"))
            };
            let fkjac: Vec<f64> = records
                .iter()
                .filter(|r| r["metric"].as_str().is_some_and(|m| m.contains("fkjac")))
                .map(|r| value(r, "checksum"))
                .collect();
            assert_eq!(fkjac.len(), 5, "{arm:?}");
            for r in &records {
                assert!(value(r, "median_ns") > 0.0, "{arm:?}: {r}");
            }
            for c in &fkjac {
                assert!(
                    (c - fkjac[0]).abs() <= 1e-9 * (1.0 + fkjac[0].abs()),
                    "{arm:?}: {fkjac:?}"
                );
            }
        }
    }

    /// `--ik-input` times every bundled arm's closed-form IK (each has a plan), a 7-joint arm's
    /// with `--free`.
    #[test]
    fn every_bundled_arm_times_its_closed_form_ik() {
        macro_rules! ik_inputs {
            ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
                [$({
                    use generated_kin::arms::$arm;
                    // Near the middle of the limits: reachable, within them, not singular.
                    let q: Vec<f64> = $arm::TABLE
                        .limits
                        .iter()
                        .map(|l| l.map_or(0.3, |l| 0.5 * (l.lower + l.upper) + 0.3))
                        .collect();
                    let free = $arm::IK_SHAPE.and_then(|s| s.free_joint).map(|j| q[j]);
                    (ArmName::$arm, q, free, $arm::IK_SHAPE.is_some())
                }),*]
            };
        }
        let dir = std::env::temp_dir().join(format!("dhkin-bench-ik-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        for (arm, q, free, has_plan) in generated_kin::bundled_arms!(ik_inputs) {
            assert!(has_plan, "{arm:?}");
            let pose = arm
                .model()
                .fk(&q)
                .unwrap_or_else(|e| panic!("{arm:?}: {e}"));
            let r = pose.rotation;
            let line: Vec<String> = pose
                .translation
                .iter()
                .chain(r.iter().flatten())
                .map(|x| format!("{x:.17e}"))
                .collect();
            let file = dir.join(format!("{arm:?}.csv"));
            std::fs::write(&file, line.join(",") + "\n").unwrap_or_else(|e| panic!("{e}"));
            let args = BenchArgs {
                input: None,
                reps: 2,
                json: true,
                quick: false,
                arm,
                ik_input: Some(file),
                free,
            };
            let mut out = Vec::new();
            run(&args, &mut out).unwrap_or_else(|e| panic!("{arm:?}: {e}"));
            let text = String::from_utf8(out).unwrap_or_default();
            let v: serde_json::Value =
                serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(v["metric"], "ik_all", "{arm:?}: {v}");
            // q itself is among the solutions.
            let solutions = v["solutions_mean"].as_f64().unwrap_or(0.0);
            assert!(solutions >= 1.0, "{arm:?}: {v}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn quick_runs_the_table() {
        let args = BenchArgs {
            input: None,
            reps: 1,
            json: false,
            quick: true,
            arm: ArmName::Jaco2,
            ik_input: None,
            free: None,
        };
        let mut out = Vec::new();
        run(&args, &mut out).unwrap_or_else(|e| panic!("{e}"));
        let text = String::from_utf8(out).unwrap_or_default();
        assert!(text.contains("/generic_same"), "{text}");
        assert!(
            text.lines().any(|l| l.starts_with("batch_fkjac ")),
            "{text}"
        );
        assert!(text.starts_with("Jaco2: 200 configurations"), "{text}");
    }

    #[test]
    fn bad_inputs_are_input_errors() {
        let dir = std::env::temp_dir().join(format!("dhkin-bench-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let cases = [
            (
                "short.csv",
                "0,0,0,0,0,0,0\n1,2,3\n",
                "line 2: expected 7 joint values, got 3",
            ),
            ("empty.csv", "# nothing\n", "no configurations to measure"),
            ("nan.csv", "0,0,0,NaN,0,0,0\n", "line 1: field 4"),
        ];
        for (name, text, expect) in cases {
            let file = dir.join(name);
            std::fs::write(&file, text).unwrap_or_else(|e| panic!("{e}"));
            let args = BenchArgs {
                input: Some(file),
                reps: 1,
                json: true,
                quick: true,
                arm: ArmName::Jaco2,
                ik_input: None,
                free: None,
            };
            let e = run(&args, &mut Vec::new())
                .err()
                .unwrap_or_else(|| panic!("{name}"));
            assert_eq!(e.exit_code(), 2, "{name}");
            assert!(e.to_string().starts_with(expect), "{name}: {e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
        let zero = BenchArgs {
            input: None,
            reps: 0,
            json: true,
            quick: false,
            arm: ArmName::Jaco2,
            ik_input: None,
            free: None,
        };
        assert!(run(&zero, &mut Vec::new()).is_err());
    }

    #[test]
    fn json_lines_stay_valid() {
        let m = Measurement {
            metric: "fk",
            median_ns: 12.34567,
            min_ns: f64::NAN,
            reps: 3,
            checksum: -1234.5,
            solutions_mean: None,
        };
        assert_eq!(
            m.json(),
            r#"{"metric":"fk","median_ns":12.346,"min_ns":null,"reps":3,"checksum":-1.2345e3}"#
        );
        assert_eq!(random_configs::<7>(3, SEED), random_configs::<7>(3, SEED));
        let ik = Measurement {
            metric: "ik_all",
            solutions_mean: Some(4.0),
            ..m
        };
        assert!(
            ik.json()
                .ends_with(r#","checksum":-1.2345e3,"solutions_mean":4.000}"#)
        );
    }

    #[test]
    fn ik_input_parses_with_free_and_refuses_it_without() {
        let a = parse(&["--arm", "iiwa14", "--ik-input", "p.csv", "--free", "-0.7"])
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (a.ik_input, a.free),
            (Some(PathBuf::from("p.csv")), Some(-0.7))
        );
        assert!(parse(&["--free", "0.7"]).is_err());
        assert!(parse(&["--ik-input", "p.csv", "--input", "q.csv"]).is_err());
    }
}
