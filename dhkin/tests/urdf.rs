//! `--urdf` at the command line, on the real descriptions in `dh-codegen/tests/urdf/` (their
//! sources and licences are noted in the files): the UR5's chain against the bundled `ur5`
//! (its manufacturer's D-H table) up to the base rotation Rz(pi) between their frames, the
//! xArm's snapped rolls, the IK, `verify` and the errors.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn dhkin(args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_dhkin"))
        .args(args)
        .output()
    {
        Ok(output) => output,
        Err(e) => panic!("cannot run dhkin: {e}"),
    }
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A real description of the test data, as a path string.
fn urdf(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../dh-codegen/tests/urdf")
        .join(name)
        .display()
        .to_string()
}

/// The bundled `ur5`'s table file (the manufacturer's D-H parameters).
fn ur5_table() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../generated-kin/arms/ur5.dh")
        .display()
        .to_string()
}

/// Writes `contents` to a fresh file in the test's temporary directory.
fn temp_file(name: &str, contents: &str) -> String {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dhkin-urdf-{}-{name}", std::process::id()));
    assert!(std::fs::write(&path, contents).is_ok());
    path.display().to_string()
}

/// Configurations spread over the joint ranges (fixed, so a failure is reproducible).
fn configurations() -> String {
    let mut rng = generated_kin::rng::XorShift::new(generated_kin::rng::DEFAULT_SEED);
    let mut csv = String::new();
    for _ in 0..16 {
        let q: Vec<String> = (0..6)
            .map(|_| (rng.uniform(-3.0, 3.0)).to_string())
            .collect();
        csv.push_str(&q.join(","));
        csv.push('\n');
    }
    csv
}

/// Each output line's numbers.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| {
            l.split(',')
                .map(|f| match f.trim().parse() {
                    Ok(v) => v,
                    Err(_) => panic!("not a number: {f:?} in {l:?}"),
                })
                .collect()
        })
        .collect()
}

fn json(text: &str) -> Value {
    match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => panic!("not JSON ({e}): {text}"),
    }
}

fn ur5_args<'a>(command: &'a str, rest: &[&'a str], file: &'a str) -> Vec<&'a str> {
    let mut args = vec![command, "--urdf", file, "--tip", "tool0"];
    args.extend_from_slice(rest);
    args
}

/// Runs `command` on the same configurations for the UR5's URDF and the bundled `ur5`; each
/// line's numbers, URDF then table.
fn ur5_both(command: &str) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let q = temp_file(&format!("{command}-q.csv"), &configurations());
    let file = urdf("ur5_robot.urdf");
    let from_urdf = dhkin(&ur5_args(command, &["--input", &q], &file));
    let from_table = dhkin(&[command, "--arm", "ur5", "--input", &q]);
    assert!(from_urdf.status.success(), "{}", stderr(&from_urdf));
    assert!(from_table.status.success(), "{}", stderr(&from_table));
    let (a, b) = (rows(&stdout(&from_urdf)), rows(&stdout(&from_table)));
    assert_eq!(a.len(), 16);
    assert_eq!(a.len(), b.len());
    (a, b)
}

fn assert_close(a: &[f64], b: &[f64], tolerance: f64) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tolerance, "entry {i}: {x} vs {y}");
    }
}

/// The URDF's base_link frame is the D-H base turned by pi about z: its x and y flip.
#[test]
fn ur5_fk_equals_the_dh_table_up_to_base_rz_pi() {
    let (from_urdf, from_table) = ur5_both("fk");
    for (u, t) in from_urdf.iter().zip(&from_table) {
        // R row-major, then p: rows 1 and 2 of R, and p_x, p_y, change sign.
        let turned: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, v)| if i < 6 || i == 9 || i == 10 { -v } else { *v })
            .collect();
        assert_close(u, &turned, 1e-12);
        // Not trivially equal: the frames do differ.
        assert!(u.iter().zip(t).any(|(a, b)| (a - b).abs() > 1e-3));
    }
}

#[test]
fn ur5_jacobian_equals_the_dh_table_up_to_base_rz_pi() {
    let (from_urdf, from_table) = ur5_both("jacobian");
    for (u, t) in from_urdf.iter().zip(&from_table) {
        // 6 rows of 6, row-major: v_x, v_y, w_x, w_y change sign.
        let turned: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if matches!(i / 6, 0 | 1 | 3 | 4) {
                    -v
                } else {
                    *v
                }
            })
            .collect();
        assert_close(u, &turned, 1e-12);
    }
}

/// det(J J^T) does not depend on the base frame: the URDF's and the table's agree, and both
/// vanish with the wrist joint 5 at 0.
#[test]
fn ur5_singularity_report_matches_the_table() {
    let file = urdf("ur5_robot.urdf");
    let det = |args: &[&str], q: &str| {
        let mut all = args.to_vec();
        all.extend_from_slice(&["--rad", q, "--json"]);
        let out = dhkin(&all);
        assert!(out.status.success(), "{}", stderr(&out));
        let v = json(&stdout(&out));
        (v["det_jjt"].as_f64(), v["sigma_min"].as_f64())
    };
    let regular = "0.1,-0.7,1.2,0.4,0.8,-0.3";
    let singular = "0.1,-0.7,1.2,0.4,0,-0.3";
    let urdf_args = ["singularity", "--urdf", &file, "--tip", "tool0"];
    let table_args = ["singularity", "--arm", "ur5"];
    let (Some(a), Some(sa)) = det(&urdf_args, regular) else {
        panic!("no det_jjt")
    };
    let (Some(b), _) = det(&table_args, regular) else {
        panic!("no det_jjt")
    };
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-12), "{a} vs {b}");
    assert!(a > 1e-6 && sa > 1e-3, "{a} {sa}");
    let (Some(c), Some(sc)) = det(&urdf_args, singular) else {
        panic!("no det_jjt")
    };
    assert!(c.abs() < 1e-20 && sc < 1e-9, "{c} {sc}");
}

/// Every branch of the closed-form IK on the URDF's chain reaches the pose, and one of them is
/// the configuration the pose came from.
#[test]
fn ur5_analytic_ik_all_reaches_the_pose() {
    let file = urdf("ur5_robot.urdf");
    let q = [0.4, -1.1, 1.3, -0.6, 0.9, 2.1];
    let q_text: Vec<String> = q.iter().map(|v| v.to_string()).collect();
    let fk = dhkin(&ur5_args(
        "fk",
        &["--rad", &q_text.join(","), "--json"],
        &file,
    ));
    assert!(fk.status.success(), "{}", stderr(&fk));
    let pose = json(&stdout(&fk));
    let mut fields: Vec<f64> = (0..3)
        .filter_map(|i| pose["position"][i].as_f64())
        .collect();
    for r in 0..3 {
        fields.extend((0..3).filter_map(|c| pose["rotation"][r][c].as_f64()));
    }
    assert_eq!(fields.len(), 12);
    let pose_text: Vec<String> = fields.iter().map(|v| v.to_string()).collect();
    let ik = dhkin(&ur5_args(
        "ik",
        &[
            "--method",
            "analytic",
            "--all",
            "--json",
            "--pose",
            &pose_text.join(","),
        ],
        &file,
    ));
    assert!(ik.status.success(), "{}", stderr(&ik));
    let result = json(&stdout(&ik));
    let solutions = result["solutions"].as_array().cloned().unwrap_or_default();
    assert_eq!(solutions.len(), 8, "{result}");
    let mut nearest = f64::INFINITY;
    for s in &solutions {
        let position = s["position_error_m"].as_f64().unwrap_or(f64::NAN);
        let orientation = s["orientation_error_rad"].as_f64().unwrap_or(f64::NAN);
        assert!(position <= 1e-9 && orientation <= 1e-9, "{s}");
        let found: Vec<f64> = (0..6).filter_map(|i| s["q"][i].as_f64()).collect();
        // Each solution's own FK, computed again by the CLI, is the pose.
        let found_text: Vec<String> = found.iter().map(|v| v.to_string()).collect();
        let again = dhkin(&ur5_args(
            "fk",
            &["--rad", &found_text.join(","), "--json"],
            &file,
        ));
        let again = json(&stdout(&again));
        for i in 0..3 {
            let (a, b) = (again["position"][i].as_f64(), pose["position"][i].as_f64());
            assert!(
                matches!((a, b), (Some(a), Some(b)) if (a - b).abs() < 1e-9),
                "{s}"
            );
        }
        let found: [f64; 6] = match found.try_into() {
            Ok(f) => f,
            Err(f) => panic!("not 6 joint values: {f:?}"),
        };
        nearest = nearest.min(generated_kin::closed_form::distance(&found, &q));
    }
    assert!(nearest < 1e-9, "{nearest}");
}

/// How the xArm 7's URDF writes pi/2: the approximation is the point.
#[allow(clippy::approx_constant)]
const XARM_HALF_PI: f64 = 1.5708;

/// The xArm 7's URDF writes its +-pi/2 rolls as +-1.5708: `derive` lists each with its change,
/// and `--snap off` keeps the literal values (none listed, and the rolls' sines and cosines
/// become constants of the derivation).
#[test]
fn xarm_derive_lists_the_snapped_rolls() {
    let file = urdf("xarm7.urdf");
    let text = dhkin(&["derive", "--urdf", &file]);
    assert!(text.status.success(), "{}", stderr(&text));
    let text = stdout(&text);
    assert!(
        text.contains("Snapped to their exact values (6; file line:column):"),
        "{text}"
    );
    assert!(
        text.contains(
            "164:18: origin rpy roll of joint `joint2`: -1.5708 -> -pi/2 (change +3.67e-6)"
        ),
        "{text}"
    );
    let snapped = dhkin(&["derive", "--urdf", &file, "--json"]);
    let snapped = json(&stdout(&snapped));
    let list = snapped["snapped"].as_array().cloned().unwrap_or_default();
    assert_eq!(list.len(), 6, "{snapped}");
    let joints: Vec<&str> = list.iter().filter_map(|s| s["joint"].as_str()).collect();
    assert_eq!(
        joints,
        ["joint2", "joint3", "joint4", "joint5", "joint6", "joint7"]
    );
    for s in &list {
        assert_eq!(s["element"], "origin rpy", "{s}");
        assert_eq!(s["component"], "roll", "{s}");
        let (literal, exact, change) = (
            s["literal"].as_f64().unwrap_or(f64::NAN),
            s["snapped"].as_f64().unwrap_or(f64::NAN),
            s["change"].as_f64().unwrap_or(f64::NAN),
        );
        assert_eq!(literal.abs(), XARM_HALF_PI, "{s}");
        assert_eq!(exact.abs(), std::f64::consts::FRAC_PI_2, "{s}");
        assert!((change - (exact - literal)).abs() < 1e-15, "{s}");
        assert!(s["exact"] == "pi/2" || s["exact"] == "-pi/2", "{s}");
        assert!(s["line"].as_u64().is_some() && s["column"] == 18, "{s}");
    }
    let literal = dhkin(&["derive", "--urdf", &file, "--json", "--snap", "off"]);
    assert!(literal.status.success(), "{}", stderr(&literal));
    let literal = json(&stdout(&literal));
    assert_eq!(literal["snapped"], Value::Array(Vec::new()), "{literal}");
    // The literal rolls stay in the derivation as constants: cos(1.5708) = -3.67e-6.
    let c_rx2 = literal["lengths"]["c_rx2"].as_f64().unwrap_or(f64::NAN);
    assert!((c_rx2 - XARM_HALF_PI.cos()).abs() < 1e-18, "{literal}");
    assert!(snapped["lengths"].get("c_rx2").is_none(), "{snapped}");
    let text = stdout(&dhkin(&["derive", "--urdf", &file, "--snap", "off"]));
    assert!(!text.contains("Snapped"), "{text}");
    // A table has nothing snapped.
    let table = json(&stdout(&dhkin(&["derive", "--arm", "ur5", "--json"])));
    assert_eq!(table["snapped"], Value::Array(Vec::new()));
}

#[test]
fn verify_passes_on_the_urdf_chains() {
    for (file, tip) in [
        ("ur5_robot.urdf", "tool0"),
        ("panda.urdf", "panda_link8"),
        ("kinova_j2s6s200.urdf", "j2s6s200_end_effector"),
    ] {
        let file = urdf(file);
        let out = dhkin(&["verify", "--urdf", &file, "--tip", tip, "--cases", "10"]);
        let text = stdout(&out);
        assert!(out.status.success(), "{file}: {text}{}", stderr(&out));
        let properties: Vec<&str> = text.lines().skip(1).collect();
        assert!(properties.len() >= 5, "{text}");
        assert!(
            properties
                .iter()
                .all(|l| l.starts_with("PASS") || l.starts_with("(no IK")),
            "{text}"
        );
    }
}

/// The UR10's URDF beside Universal Robots' published UR10 D-H parameters (the test table
/// `tests/arms/ur10_like.dh`): the same arm, the base turned by pi about z as for the UR5, and
/// its closed-form IK (three parallel axes, as the table's) returns every branch.
#[test]
fn ur10_urdf_against_its_dh_table_is_the_same_arm() {
    let file = urdf("ur10_robot.urdf");
    let table = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/arms/ur10_like.dh")
        .display()
        .to_string();
    let out = dhkin(&ur5_args("verify", &["--against", &table, "--json"], &file));
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    let v = json(&stdout(&out));
    assert_eq!(v["same_arm"], true, "{v}");
    assert!(
        v["max_position_error_m"]
            .as_f64()
            .is_some_and(|e| e < 1e-12),
        "{v}"
    );
    let base: Vec<f64> = (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .filter_map(|(r, c)| v["base"][r][c].as_f64())
        .collect();
    #[rustfmt::skip]
    let rz_pi = [-1.0, 0.0, 0.0, 0.0,  0.0, -1.0, 0.0, 0.0,  0.0, 0.0, 1.0, 0.0,  0.0, 0.0, 0.0, 1.0];
    assert_close(&base, &rz_pi, 1e-9);
    let derive = stdout(&dhkin(&ur5_args("derive", &["--json"], &file)));
    assert_eq!(
        json(&derive)["ik"]["class"],
        json(&stdout(&dhkin(&["derive", "--table", &table, "--json"])))["ik"]["class"]
    );
}

/// Issue 15 on a real URDF beside the manufacturer's D-H parameters: the same arm, the base
/// turned by pi about z, the joints unchanged.
#[test]
fn ur5_urdf_against_its_dh_table_is_the_same_arm() {
    let file = urdf("ur5_robot.urdf");
    let table = ur5_table();
    let out = dhkin(&ur5_args("verify", &["--against", &table, "--json"], &file));
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    let v = json(&stdout(&out));
    assert_eq!(v["same_arm"], true, "{v}");
    let base: Vec<f64> = (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .filter_map(|(r, c)| v["base"][r][c].as_f64())
        .collect();
    #[rustfmt::skip]
    let rz_pi = [-1.0, 0.0, 0.0, 0.0,  0.0, -1.0, 0.0, 0.0,  0.0, 0.0, 1.0, 0.0,  0.0, 0.0, 0.0, 1.0];
    assert_close(&base, &rz_pi, 1e-9);
    let maps = v["joint_map"].as_array().cloned().unwrap_or_default();
    assert_eq!(maps.len(), 6);
    assert!(
        maps.iter()
            .all(|m| m["sign"].as_f64() == Some(1.0) && m["offset"].as_f64() == Some(0.0)),
        "{v}"
    );
    let text = stdout(&dhkin(&ur5_args("verify", &["--against", &table], &file)));
    assert!(text.contains("same arm        yes"), "{text}");
    assert!(text.contains("base: rot_z(3.14159"), "{text}");
    // The other way round, the URDF's chain chosen with --against-base/--against-tip.
    let out = dhkin(&[
        "verify",
        "--table",
        &table,
        "--against",
        &file,
        "--against-base",
        "base_link",
        "--against-tip",
        "tool0",
    ]);
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    // A chain chosen one joint short is another arm: told, exit status 1.
    let out = dhkin(&[
        "verify",
        "--table",
        &table,
        "--against",
        &file,
        "--against-tip",
        "wrist_2_link",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("same arm        no") && text.contains("6 joints against 5"),
        "{text}"
    );
}

/// The error cases, each a clear message and exit status 2.
#[test]
fn urdf_errors_are_clear() {
    let ur5 = urdf("ur5_robot.urdf");
    let fail = |args: &[&str]| {
        let out = dhkin(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stdout(&out));
        stderr(&out)
    };
    let q = ["--rad", "0,0,0,0,0,0"];
    let with = |extra: &[&'static str]| {
        let mut args = vec!["fk", "--urdf", ur5.as_str()];
        args.extend_from_slice(extra);
        args.extend_from_slice(&q);
        args
    };
    let message = fail(&with(&["--base", "tool0", "--tip", "base_link"]));
    assert!(
        message.contains(&format!("{ur5}:"))
            && message.contains("the tip `base_link` is not below the base `tool0`"),
        "{message}"
    );
    let message = fail(&with(&[]));
    assert!(
        message.contains("is not a chain")
            && ["`ee_link`", "`base`", "`tool0`"]
                .iter()
                .all(|leaf| message.contains(leaf)),
        "{message}"
    );
    let message = fail(&with(&["--tip", "no_such_link"]));
    assert!(message.contains("no_such_link"), "{message}");
    let message = fail(&with(&["--tip", "tool0", "--snap", "garbage"]));
    assert!(
        message.contains("--snap") && message.contains("neither a tolerance"),
        "{message}"
    );
    let message = fail(&with(&["--tip", "tool0", "--snap", "0.5"]));
    assert!(message.contains("--snap: snap tolerance 0.5"), "{message}");
    let bad = temp_file(
        "bad.urdf",
        "<robot name=\"x\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"revolute\">\n</robot>\n",
    );
    let message = fail(&["fk", "--urdf", &bad, "--rad", "0"]);
    assert!(
        message.starts_with(&format!("error: {bad}:4:1: malformed XML")),
        "{message}"
    );
    for flag in ["--base", "--tip", "--snap"] {
        let message = fail(&["fk", "--arm", "ur5", flag, "off", "--rad", "0,0,0,0,0,0"]);
        assert!(
            message.contains(&format!(
                "{flag} chooses a URDF's chain: give it with --urdf"
            )),
            "{message}"
        );
    }
    let message = fail(&[
        "verify",
        "--arm",
        "ur5",
        "--against",
        &ur5_table(),
        "--against-tip",
        "tool0",
    ]);
    assert!(message.contains("is a D-H table"), "{message}");
    let message = fail(&["fk", "--table", &ur5_table(), "--urdf", &ur5, "--rad", "0"]);
    assert!(message.contains("cannot be used with"), "{message}");
}

/// `emit --urdf` prints the generated items of the chain, with its operation counts.
#[test]
fn emit_prints_the_urdf_chain() {
    let file = urdf("ur5_robot.urdf");
    let out = dhkin(&ur5_args("emit", &[], &file));
    assert!(out.status.success(), "{}", stderr(&out));
    let code = stdout(&out);
    assert!(
        code.starts_with("// Generated by `dhkin emit` from "),
        "{code}"
    );
    assert!(code.contains("general joint chain"), "{code}");
    assert!(code.contains("fn fk"), "{code}");
}
