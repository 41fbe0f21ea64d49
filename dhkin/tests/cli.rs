//! The `dhkin` binary, run as scripts run it.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

use std::io::Write;

const HOME_DEG: &str = "283.24,162.71,0,43.58,265.23,257.52,288.14";
const JACO2_TABLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../generated-kin/arms/jaco2.dh"
);

fn dhkin(args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_dhkin"))
        .args(args)
        .output()
    {
        Ok(output) => output,
        Err(e) => panic!("cannot run dhkin: {e}"),
    }
}

/// Runs dhkin with `stdin` as its standard input.
fn dhkin_stdin(args: &[&str], stdin: &str) -> Output {
    let mut child = match Command::new(env!("CARGO_BIN_EXE_dhkin"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(child) => child,
        Err(e) => panic!("cannot run dhkin: {e}"),
    };
    if let Some(mut input) = child.stdin.take() {
        assert!(input.write_all(stdin.as_bytes()).is_ok());
    }
    match child.wait_with_output() {
        Ok(output) => output,
        Err(e) => panic!("dhkin failed: {e}"),
    }
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Writes `contents` to a fresh file in the test's temporary directory.
fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dhkin-cli-{}-{name}", std::process::id()));
    assert!(std::fs::write(&path, contents).is_ok());
    path
}

fn path_str(path: &std::path::Path) -> &str {
    path.to_str().unwrap_or_default()
}

fn numbers(text: &str) -> Vec<f64> {
    text.split([',', ' '])
        .filter(|f| !f.is_empty())
        .map(|f| match f.parse() {
            Ok(v) => v,
            Err(_) => panic!("not a number: {f:?} in {text:?}"),
        })
        .collect()
}

/// The numbers after `label` on the line that starts with it.
fn labelled(text: &str, label: &str) -> Vec<f64> {
    match text.lines().find_map(|l| l.strip_prefix(label)) {
        Some(rest) => numbers(rest.trim()),
        None => panic!("no line {label:?} in\n{text}"),
    }
}

fn assert_close(a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol, "{a:?} vs {b:?}");
    }
}

/// Some JACO2 configurations, one a line, radians.
const CONFIGS: &str = "\
4.943471,2.839825,0,0.760614,4.629137,4.494572,5.028992
0,0,0,0,0,0,0
0.1,-0.2,0.3,-0.4,0.5,-0.6,0.7
-3,2.5,1e-3,3.1,-1.2,2,6.2
";

#[test]
fn jaco2_home_pose() {
    let output = dhkin(&["fk", "--arm", "jaco2", "--deg", HOME_DEG]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_close(
        &labelled(&text, "position (m)"),
        &[0.2113, -0.2656, 0.5065],
        5e-5,
    );
    assert_close(
        &labelled(&text, "euler_xyz (rad)"),
        &[1.6477, 1.1081, 0.1282],
        5e-5,
    );
    assert!(text.contains("rotation"), "{text}");
}

#[test]
fn batch_stops_at_the_first_bad_line() {
    let input =
        "0,0,0,0,0,0,0\n0.1,0.2,0.3,0.4,0.5,0.6,0.7\n1,2,3,4,5,6,7\n1,2,3,4,5,6\n0,0,0,0,0,0,0\n";
    let file = temp_file("bad-line.csv", input);
    let output = dhkin(&["fk", "--arm", "jaco2", "--input", path_str(&file)]);
    assert_eq!(output.status.code(), Some(2));
    let out = stdout(&output);
    assert_eq!(out.lines().count(), 3, "{out}");
    for line in out.lines() {
        assert_eq!(numbers(line).len(), 12, "{line}");
    }
    let err = stderr(&output);
    assert!(
        err.contains("error: line 4: expected 7 joint values, got 6"),
        "{err}"
    );
}

#[test]
fn bad_fields_are_named() {
    for (line, expect) in [
        ("0,0,0,x,0,0,0", "line 2: field 4: `x` is not a number"),
        ("0,0,0,0,NaN,0,0", "line 2: field 5: `NaN` is not finite"),
        ("0,0,0,0,0,inf,0", "line 2: field 6: `inf` is not finite"),
        ("0,0,0,0,0,0,", "line 2: field 7 is empty"),
    ] {
        let output = dhkin_stdin(
            &["jacobian", "--arm", "jaco2", "--input", "-"],
            &format!("0,0,0,0,0,0,0\n{line}\n"),
        );
        assert_eq!(output.status.code(), Some(2), "{line}");
        assert_eq!(stdout(&output).lines().count(), 1, "{line}");
        assert!(stderr(&output).contains(expect), "{}", stderr(&output));
    }
}

#[test]
fn crlf_comments_blank_lines_and_no_final_newline() {
    let lf = dhkin_stdin(&["fk", "--arm", "jaco2", "--input", "-"], CONFIGS);
    assert!(lf.status.success(), "{}", stderr(&lf));
    let crlf_input = format!(
        "# JACO2 configurations\r\n\r\n{}",
        CONFIGS.trim_end().replace('\n', "\r\n   \r\n")
    );
    let file = temp_file("crlf.csv", &crlf_input);
    let crlf = dhkin(&["fk", "--arm", "jaco2", "--input", path_str(&file)]);
    assert!(crlf.status.success(), "{}", stderr(&crlf));
    assert_eq!(stdout(&lf).lines().count(), 4);
    assert_eq!(stdout(&lf), stdout(&crlf));
}

#[test]
fn batch_is_full_precision() {
    let csv = dhkin_stdin(&["fk", "--arm", "jaco2", "--input", "-"], CONFIGS);
    let json = dhkin_stdin(&["fk", "--arm", "jaco2", "--input", "-", "--json"], CONFIGS);
    assert!(csv.status.success() && json.status.success());
    let (csv, json) = (stdout(&csv), stdout(&json));
    assert_eq!(csv.lines().count(), 4);
    for (line, object) in csv.lines().zip(json.lines()) {
        // Read the JSON numbers with Rust's (correctly rounded) parser.
        let position = object
            .split_once("\"position\":[")
            .and_then(|(_, rest)| rest.split_once(']'))
            .map(|(inside, _)| numbers(inside))
            .unwrap_or_default();
        // Both are shortest round-trip representations: equal bit for bit.
        assert_eq!(&numbers(line)[9..12], position.as_slice(), "{object}");
    }
}

#[test]
fn json_output() {
    let output = dhkin(&["fk", "--arm", "jaco2", "--deg", HOME_DEG, "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 1);
    let value: serde_json::Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => panic!("{e}: {text}"),
    };
    let array = |key: &str| value[key].as_array().map(Vec::len);
    assert_eq!(array("position"), Some(3));
    assert_eq!(array("euler_xyz"), Some(3));
    assert_eq!(array("rotation"), Some(3));
    assert_eq!(value["rotation"][2].as_array().map(Vec::len), Some(3));
    let x = value["position"][0].as_f64().unwrap_or(f64::NAN);
    assert!((x - 0.2113).abs() < 5e-5, "{x}");

    let output = dhkin_stdin(
        &["jacobian", "--arm", "jaco2", "--input", "-", "--json"],
        CONFIGS,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 4);
    for line in text.lines() {
        let value: serde_json::Value = match serde_json::from_str(line) {
            Ok(v) => v,
            Err(e) => panic!("{e}: {line}"),
        };
        let rows = value["rows"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or_default();
        assert_eq!(rows.len(), 6);
        assert!(rows.iter().all(|r| r.as_array().map(Vec::len) == Some(7)));
    }
}

#[test]
fn jacobian_batch_has_6n_numbers() {
    let output = dhkin_stdin(&["jacobian", "--arm", "jaco2", "--input", "-"], CONFIGS);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 4);
    assert!(text.lines().all(|l| numbers(l).len() == 42), "{text}");
}

#[test]
fn table_file_matches_the_generated_arm() {
    for command in ["fk", "jacobian"] {
        let arm = dhkin_stdin(&[command, "--arm", "jaco2", "--input", "-"], CONFIGS);
        let table = dhkin_stdin(&[command, "--table", JACO2_TABLE, "--input", "-"], CONFIGS);
        assert!(arm.status.success(), "{}", stderr(&arm));
        assert!(table.status.success(), "{}", stderr(&table));
        let (arm, table) = (stdout(&arm), stdout(&table));
        assert_eq!(arm.lines().count(), 4);
        assert_eq!(arm.lines().count(), table.lines().count());
        for (a, t) in arm.lines().zip(table.lines()) {
            assert_close(&numbers(a), &numbers(t), 1e-12);
        }
    }
    // The relative path from the crate directory (the tests' working directory) works too.
    let output = dhkin(&[
        "fk",
        "--table",
        "../generated-kin/arms/jaco2.dh",
        "--deg",
        HOME_DEG,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let position = labelled(&stdout(&output), "position (m)");
    assert_close(&position, &[0.2113, -0.2656, 0.5065], 5e-5);
}

#[test]
fn malformed_table_reports_line_and_column() {
    let file = temp_file(
        "bad.dh",
        "arm Bad {\n    convention: sideways,\n    joints: {},\n}\n",
    );
    let output = dhkin(&["fk", "--table", path_str(&file), "--rad", "0"]);
    assert!(!output.status.success());
    assert!(stdout(&output).is_empty());
    let err = stderr(&output);
    let prefix = format!("error: {}:2:", file.display());
    assert!(err.lines().any(|l| l.starts_with(&prefix)), "{err}");

    let missing = dhkin(&["fk", "--table", "no/such/table.dh", "--rad", "0"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(stderr(&missing).contains("no/such/table.dh"));
}

#[test]
fn wrong_joint_count_and_unknown_arm() {
    let output = dhkin(&["fk", "--arm", "jaco2", "--deg", "1,2,3,4,5,6"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stdout(&output).is_empty());
    assert!(
        stderr(&output).contains("--deg: expected 7 joint values, got 6"),
        "{}",
        stderr(&output)
    );

    let output = dhkin(&["fk", "--arm", "ur10", "--rad", "0"]);
    assert!(!output.status.success());
    let err = stderr(&output);
    for name in ["jaco2", "puma560", "panda", "ur5", "iiwa14"] {
        assert!(err.contains(name), "{err}");
    }
}

#[test]
fn negative_values_on_the_command_line() {
    let output = dhkin(&["fk", "--arm", "puma560", "--rad", "-0.5,0.1,-1,0,0,0"]);
    assert!(output.status.success(), "{}", stderr(&output));
}

#[test]
fn emit_prints_rust_with_counts() {
    let output = dhkin(&["emit", "--arm", "jaco2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let code = stdout(&output);
    assert!(code.starts_with("// Generated by `dhkin emit`"), "{code}");
    assert!(code.contains("pub fn fk_jacobian"));
    if let Err(e) = syn::parse_file(&code) {
        panic!("emitted code does not parse: {e}");
    }

    let output = dhkin(&["emit", "--arm", "jaco2", "--counts"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let counts = stdout(&output);
    assert!(!counts.contains("pub fn"), "{counts}");
    let ops = generated_kin::arms::Jaco2::FK_OPS;
    let fk = numbers(
        counts
            .lines()
            .find_map(|l| l.strip_prefix("fk "))
            .unwrap_or_default(),
    );
    let expect = [
        ops.add,
        ops.mul,
        ops.div,
        ops.neg,
        ops.arithmetic(),
        ops.fma,
        ops.fused(),
        ops.sin_cos,
        ops.sqrt,
    ];
    let expect: Vec<f64> = expect.iter().map(|&v| f64::from(v)).collect();
    assert_eq!(fk, expect, "{counts}");

    // A table file gives the same code.
    let from_file = dhkin(&["emit", "--table", JACO2_TABLE]);
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    let body = |s: &str| {
        s.lines()
            .filter(|l| !l.starts_with("// "))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&stdout(&from_file)), body(&code));
}

/// `HOME_DEG` with joint 4 at 180 degrees: `s4 = 0`, the elbow stretched (the boundary).
const STRETCHED_DEG: &str = "283.24,162.71,0,180,265.23,257.52,288.14";

fn json_value(text: &str) -> serde_json::Value {
    match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => panic!("{e}: {text}"),
    }
}

fn f64_of(value: &serde_json::Value) -> f64 {
    value.as_f64().unwrap_or(f64::NAN)
}

fn class_names(value: &serde_json::Value) -> Vec<String> {
    value["classes"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|c| c.as_str().unwrap_or_default().to_owned())
                .collect()
        })
        .unwrap_or_else(|| panic!("no classes array in {value}"))
}

/// The lines of the section that starts with `heading`, up to the next blank line.
fn section<'a>(text: &'a str, heading: &str) -> Vec<&'a str> {
    text.lines()
        .skip_while(|l| !l.starts_with(heading))
        .skip(1)
        .take_while(|l| !l.is_empty())
        .collect()
}

#[test]
fn derive_jaco2_shows_the_analysis_with_the_library_signs() {
    let output = dhkin(&["derive", "--arm", "jaco2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("Spherical wrist: yes"), "{text}");
    assert!(text.contains("d3 = -0.41"), "{text}");
    assert!(
        text.lines()
            .any(|l| l == "det(J22) = s6 (the wrist factor)"),
        "{text}"
    );
    assert!(
        text.lines()
            .any(|l| l.contains(" s6 ") && l.ends_with("the wrist factor det(J22)")),
        "{text}"
    );

    // The minors as the library (the code the macro generated) has them, signs included.
    let info = generated_kin::arms::Jaco2::SINGULARITY;
    assert_eq!(info.minors.len(), 4);
    for (i, m) in info.minors.iter().enumerate() {
        let cols: Vec<String> = m.columns.iter().map(|c| (c + 1).to_string()).collect();
        let label = format!("M{} (columns {}) = ", i + 1, cols.join(","));
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&label))
            .unwrap_or_else(|| panic!("no {label:?} in\n{text}"));
        if m.text == "0" {
            assert!(line.contains("= 0, identically"), "{line}");
            assert!(line.contains("meet in one point"), "{line}");
        } else {
            assert!(
                line.ends_with(&format!("= {}", m.text)),
                "{line} vs {}",
                m.text
            );
        }
    }
    // M1 (columns 1,2,3) vanishes identically: the shoulder axes meet in one point.
    assert_eq!(info.minors[0].text, "0");

    let conditions = section(&text, "Singular conditions");
    assert!(conditions.contains(&"  boundary  s4 = 0"), "{conditions:?}");
    assert!(
        conditions.iter().any(|l| l.starts_with("  internal  ")),
        "{conditions:?}"
    );
    assert!(
        conditions
            .iter()
            .filter(|l| l.starts_with("  wrist  "))
            .all(|l| l.contains("s6 = 0")),
        "{conditions:?}"
    );
    // The same conditions as the library's, with its classes.
    assert_eq!(conditions.len(), info.conditions.len());
    for c in info.conditions {
        let texts: Vec<String> = c
            .factors
            .iter()
            .map(|&i| format!("{} = 0", info.factors[i].text))
            .collect();
        let expect = format!("  {:<10}{}", c.class.name(), texts.join(", "));
        assert!(
            conditions.contains(&expect.as_str()),
            "{expect:?} in {conditions:?}"
        );
    }
    assert!(!section(&text, "Position singularities").is_empty());
    assert!(text.contains("Which factor zeros which minor"), "{text}");
}

#[test]
fn derive_panda_has_no_spherical_wrist() {
    let output = dhkin(&["derive", "--arm", "panda"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("Spherical wrist: no"), "{text}");
    assert!(text.contains("straight-line code"), "{text}");
    let ops = generated_kin::arms::Panda::SINGULARITY_OPS.arithmetic();
    assert!(
        text.contains(&format!("{ops} arithmetic operations")),
        "{text}"
    );

    let output = dhkin(&["derive", "--arm", "panda", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    assert_eq!(value["spherical_wrist"], false);
    assert_eq!(value["minors"], serde_json::json!([]));
    assert_eq!(value["conditions"], serde_json::json!([]));
    assert!(value["wrist_centre_frame"].is_null());
}

#[test]
fn derive_json_has_the_keys() {
    let output = dhkin(&["derive", "--arm", "jaco2", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 1);
    let value = json_value(&text);
    for key in [
        "arm",
        "spherical_wrist",
        "wrist_centre_frame",
        "frame",
        "factors",
        "minors",
        "det_j22",
        "full_minors",
        "conditions",
        "position_conditions",
        "lengths",
    ] {
        assert!(value.get(key).is_some(), "no {key} in {value}");
    }
    assert_eq!(value["arm"], "Jaco2");
    assert_eq!(value["spherical_wrist"], true);
    assert_eq!(value["wrist_centre_frame"], 5);
    assert_eq!(value["det_j22"], "s6");
    assert_eq!(value["minors"][0]["columns"], serde_json::json!([1, 2, 3]));
    assert_eq!(value["minors"][0]["identically_zero"], true);
    assert_eq!(value["minors"][1]["identically_zero"], false);
    assert_eq!(value["full_minors"].as_array().map(Vec::len), Some(7));
    let info = generated_kin::arms::Jaco2::SINGULARITY;
    let factors = value["factors"].as_array().cloned().unwrap_or_default();
    assert_eq!(factors.len(), info.factors.len());
    for (i, (f, expect)) in factors.iter().zip(info.factors).enumerate() {
        assert_eq!(f["name"], format!("F{}", i + 1));
        assert_eq!(f["text"], expect.text);
        assert_eq!(f["constant"], expect.constant);
    }
    assert_eq!(factors[0]["joints"], serde_json::json!([6]));
    let boundary = serde_json::json!({ "factors": ["s4"], "class": "boundary" });
    let conditions = value["conditions"].as_array().cloned().unwrap_or_default();
    assert!(conditions.contains(&boundary), "{conditions:?}");
    assert!((f64_of(&value["lengths"]["d3"]) + 0.41).abs() < 1e-15);

    // A table file derives the same at run time.
    let from_file = dhkin(&["derive", "--table", JACO2_TABLE, "--json"]);
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    assert_eq!(json_value(&stdout(&from_file)), value);
}

#[test]
fn singularity_at_home_is_far_from_every_class() {
    let output = dhkin(&["singularity", "--arm", "jaco2", "--deg", HOME_DEG, "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    let (det, sigma) = (f64_of(&value["det_jjt"]), f64_of(&value["sigma_min"]));
    // The home pose is well conditioned (outside the paper's singular region, sigma >= 0.1).
    assert!(sigma.is_finite() && sigma >= 0.1, "{value}");
    assert!(det.is_finite() && det > 0.0, "{value}");
    assert_eq!(class_names(&value), Vec::<String>::new());
    let minors = value["minors"].as_array().cloned().unwrap_or_default();
    assert_eq!(minors.len(), 4);
    assert!(minors.iter().all(|m| f64_of(m).is_finite()));
    assert!(f64_of(&value["det_j22"]).is_finite());
    let info = generated_kin::arms::Jaco2::SINGULARITY;
    let factors = value["factors"].as_object().cloned().unwrap_or_default();
    assert_eq!(factors.len(), info.factors.len());
    for f in info.factors {
        assert!(f64_of(&factors[f.text]).is_finite(), "{}", f.text);
    }
    for class in ["boundary", "internal", "wrist"] {
        let d = f64_of(&value["distance"][class]);
        assert!(d.is_finite() && d > 0.02, "{class}: {value}");
    }

    // The text form says the same.
    let output = dhkin(&["singularity", "--arm", "jaco2", "--deg", HOME_DEG]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let sigma_text: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("sigma_min"))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no sigma_min in\n{text}"));
    assert!((sigma_text - sigma).abs() < 1e-6 * sigma, "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("near            none")),
        "{text}"
    );

    // A larger threshold reports the nearest classes, nearest first.
    let output = dhkin(&[
        "singularity",
        "--arm",
        "jaco2",
        "--deg",
        HOME_DEG,
        "--json",
        "--threshold",
        "1.05",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    // Home is about 0.95 rad of joint motion from the boundary and 1.0 from the internal class.
    assert_eq!(
        class_names(&value),
        vec!["boundary".to_owned(), "internal".to_owned()]
    );
    let output = dhkin(&[
        "singularity",
        "--arm",
        "jaco2",
        "--deg",
        HOME_DEG,
        "--threshold",
        "-1",
    ]);
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn singularity_with_the_elbow_stretched_is_boundary() {
    let output = dhkin(&[
        "singularity",
        "--arm",
        "jaco2",
        "--deg",
        STRETCHED_DEG,
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    assert!(
        class_names(&value).contains(&"boundary".to_owned()),
        "{value}"
    );
    let (det, sigma) = (f64_of(&value["det_jjt"]), f64_of(&value["sigma_min"]));
    assert!(sigma < 1e-9, "{value}");
    assert!(det.abs() < 1e-20, "{value}");
    assert!(f64_of(&value["factors"]["s4"]).abs() < 1e-15, "{value}");
    assert!(f64_of(&value["distance"]["boundary"]) < 1e-15, "{value}");

    let output = dhkin(&["singularity", "--arm", "jaco2", "--deg", STRETCHED_DEG]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.lines()
            .any(|l| l.starts_with("near            boundary")),
        "{text}"
    );
}

#[test]
fn singularity_batch_stops_at_the_first_bad_line() {
    let input =
        "0.1,0.2,0.3,0.4,0.5,0.6,0.7\n# comment\n1,2,3,4,5,6,7\n1,2,3,4,5,6\n0,0,0,0,0,0,0\n";
    for json in [false, true] {
        let mut args = vec!["singularity", "--arm", "jaco2", "--input", "-"];
        if json {
            args.push("--json");
        }
        let output = dhkin_stdin(&args, input);
        assert_eq!(output.status.code(), Some(2));
        let out = stdout(&output);
        assert_eq!(out.lines().count(), 2, "{out}");
        let err = stderr(&output);
        assert!(
            err.contains("error: line 4: expected 7 joint values, got 6"),
            "{err}"
        );
        for line in out.lines() {
            if json {
                let value = json_value(line);
                assert!(f64_of(&value["sigma_min"]).is_finite(), "{line}");
                assert_eq!(value["minors"].as_array().map(Vec::len), Some(4));
            } else {
                // det_jjt, sigma_min, det_j22, 4 minors, 11 factors, 3 distances, the classes.
                let fields: Vec<&str> = line.split(',').collect();
                let nf = generated_kin::arms::Jaco2::SINGULARITY.factors.len();
                assert_eq!(fields.len(), 3 + 4 + nf + 3 + 1, "{line}");
                let (numbers_part, classes) = fields.split_at(fields.len() - 1);
                assert!(
                    numbers_part.iter().all(|f| f.parse::<f64>().is_ok()),
                    "{line}"
                );
                assert!(
                    classes[0]
                        .split(';')
                        .filter(|c| !c.is_empty())
                        .all(|c| ["boundary", "internal", "wrist"].contains(&c)),
                    "{line}"
                );
            }
        }
    }
}

#[test]
fn singularity_of_a_table_file_is_the_bundled_arms_report() {
    let arm = dhkin_stdin(&["singularity", "--arm", "jaco2", "--input", "-"], CONFIGS);
    let table = dhkin_stdin(
        &["singularity", "--table", JACO2_TABLE, "--input", "-"],
        CONFIGS,
    );
    assert!(arm.status.success(), "{}", stderr(&arm));
    assert!(table.status.success(), "{}", stderr(&table));
    let (arm, table) = (stdout(&arm), stdout(&table));
    assert_eq!(table.lines().count(), 4);
    for (a, t) in arm.lines().zip(table.lines()) {
        // det_jjt, sigma_min, det_j22, minors, factors, three distances, then the classes.
        let (a, t): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), t.split(',').collect());
        assert_eq!(a.len(), t.len(), "{a:?} vs {t:?}");
        assert_eq!(a.last(), t.last(), "the classes near");
        let number = |f: &str| f.parse::<f64>().unwrap_or(f64::NAN);
        for (x, y) in a[..a.len() - 1].iter().zip(&t[..t.len() - 1]) {
            let (x, y) = (number(x), number(y));
            // The emitted predicates against the interpreted program of the same derivation;
            // the SVDs of the generated and the generic Jacobians.
            assert!(
                x == y || (x - y).abs() <= 1e-9 * x.abs().max(1e-3),
                "{a:?} vs {t:?}"
            );
        }
    }
    let output = dhkin(&[
        "singularity",
        "--table",
        JACO2_TABLE,
        "--deg",
        HOME_DEG,
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    assert_eq!(class_names(&value), Vec::<String>::new());
    assert_eq!(value["minors"].as_array().map(Vec::len), Some(4));
    assert!(f64_of(&value["sigma_min"]) >= 0.1, "{value}");
}

/// A 6R arm with a spherical wrist and offsets (a shoulder offset `d2`, `a1`, `a3`, a `pi/2`
/// offset in `theta2`), not bundled: its table is written by the test.
const OFFSET_6R: &str = "\
arm Offset6R {
    convention: standard,
    joints: {
        j1: revolute { alpha: pi/2,  a: 0.05, d: 0.4,  theta: q },
        j2: revolute { alpha: 0,     a: 0.45, d: 0.1,  theta: q + pi/2 },
        j3: revolute { alpha: pi/2,  a: 0.03, d: 0,    theta: q },
        j4: revolute { alpha: -pi/2, a: 0,    d: 0.42, theta: q },
        j5: revolute { alpha: pi/2,  a: 0,    d: 0,    theta: q },
        j6: revolute { alpha: 0,     a: 0,    d: 0.09, theta: q },
    },
}
";

#[test]
fn singularity_of_a_new_table_names_its_factors_and_classes() {
    let path = temp_file("offset6r.dh", OFFSET_6R);
    let table = path_str(&path);
    // q5 = 0: the wrist axes 4 and 6 align, as for the PUMA 560 at s5 = 0.
    let at_wrist = "10,20,30,40,0,60";
    let value = |arm: &[&str], deg: &str| {
        let mut args = vec!["singularity"];
        args.extend(arm);
        args.extend(["--deg", deg, "--json"]);
        let output = dhkin(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        json_value(&stdout(&output))
    };
    for arm in [["--table", table], ["--arm", "puma560"]] {
        let v = value(&arm, at_wrist);
        assert_eq!(class_names(&v), ["wrist"], "{arm:?}: {v}");
        assert_eq!(v["factors"]["s5"], serde_json::json!(0.0), "{arm:?}: {v}");
        assert_eq!(v["nearest"]["class"], "wrist", "{arm:?}: {v}");
        assert!(f64_of(&v["distance"]["wrist"]).abs() < 1e-12, "{v}");
        assert!(f64_of(&v["sigma_min"]) < 1e-9, "{v}");
        // Away from every condition: no class.
        let v = value(&arm, "10,20,30,40,50,60");
        assert_eq!(class_names(&v), Vec::<String>::new(), "{arm:?}: {v}");
        assert!(f64_of(&v["sigma_min"]) > 1e-3, "{v}");
    }
    // The table's own boundary factor `a3*s3 - c3*d4` (the elbow stretched): q3 with
    // tan(q3) = d4 / a3.
    let q3 = (0.42f64 / 0.03).atan().to_degrees();
    let v = value(&["--table", table], &format!("10,20,{q3},40,50,60"));
    assert_eq!(v["nearest"]["class"], "boundary", "{v}");
    assert!(f64_of(&v["factors"]["a3*s3 - c3*d4"]).abs() < 1e-12, "{v}");
    assert!(f64_of(&v["sigma_min"]) < 1e-9, "{v}");
    // The text report names the wrist factor and the class.
    let output = dhkin(&["singularity", "--table", table, "--deg", at_wrist]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("(= -s5, the wrist factor)"), "{text}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("near") && l.contains("wrist")),
        "{text}"
    );
}

// ---------------------------------------------------------------------------------------------
// verify
// ---------------------------------------------------------------------------------------------

/// `dhkin verify ARGS --json`: the exit status and one JSON object a line, each with exactly
/// the documented keys.
fn verify_json(args: &[&str]) -> (Option<i32>, Vec<serde_json::Value>) {
    let mut all = vec!["verify"];
    all.extend(args);
    all.extend(["--cases", "20", "--json"]);
    let output = dhkin(&all);
    let lines: Vec<serde_json::Value> = stdout(&output).lines().map(json_value).collect();
    for v in &lines {
        let keys: Vec<&str> = v
            .as_object()
            .map(|o| o.keys().map(String::as_str).collect())
            .unwrap_or_default();
        let mut want = vec!["property", "cases", "passed", "worst", "counterexample"];
        want.sort_unstable();
        assert_eq!(keys, want, "{v}");
    }
    (output.status.code(), lines)
}

#[test]
fn verify_passes_on_every_bundled_arm_and_a_new_table() {
    let path = temp_file("verify-offset6r.dh", OFFSET_6R);
    for args in [
        vec!["--arm", "jaco2"],
        vec!["--arm", "puma560"],
        vec!["--arm", "panda"],
        vec!["--arm", "ur5"],
        vec!["--arm", "iiwa14"],
        vec!["--table", path_str(&path)],
    ] {
        let (code, lines) = verify_json(&args);
        assert_eq!(code, Some(0), "{args:?}: {lines:?}");
        let names: Vec<&str> = lines
            .iter()
            .filter_map(|v| v["property"].as_str())
            .collect();
        for v in &lines {
            assert_eq!(v["passed"], true, "{args:?}: {v}");
            assert!(v["cases"].as_u64().is_some_and(|n| n > 0), "{v}");
            assert!(v["counterexample"].is_null(), "{v}");
        }
        for always in [
            "fk_rotation_orthonormal",
            "jacobian_equals_central_differences",
            "jacobian_equals_dual_numbers",
            "det_jjt_equals_numeric_determinant",
            "ik_solutions_reach_the_pose",
        ] {
            assert!(names.contains(&always), "{args:?}: {names:?}");
        }
        // Spherical-wrist arms have conditions to drive to; the generated code is compared
        // for bundled arms only.
        let wrist = !matches!(args[1], "panda" | "ur5");
        assert_eq!(
            names.contains(&"conditions_lose_rank"),
            wrist,
            "{args:?}: {names:?}"
        );
        assert_eq!(
            names.contains(&"generated_equals_generic_chain"),
            args[0] == "--arm",
            "{names:?}"
        );
    }
}

#[test]
fn verify_text_names_each_property_and_a_missing_plan() {
    // Three parallel axes with no spherical wrist and no plan: a planar 3R.
    let planar = temp_file(
        "verify-planar.dh",
        "arm Planar3 {
            convention: standard,
            joints: {
                j1: revolute { alpha: 0, a: 0.4, d: 0, theta: q },
                j2: revolute { alpha: 0, a: 0.3, d: 0, theta: q },
                j3: revolute { alpha: 0, a: 0.2, d: 0, theta: q },
            },
        }",
    );
    let output = dhkin(&["verify", "--table", path_str(&planar), "--cases", "10"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.starts_with("arm Planar3 (3 joints)\n"), "{text}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("PASS jacobian_equals_dual_numbers")),
        "{text}"
    );
    assert!(text.contains("(no IK round trip: "), "{text}");
    let output = dhkin(&["verify", "--arm", "jaco2", "--cases", "0"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
}

const PUMA560_TEXT: &str = include_str!("../../generated-kin/arms/puma560.dh");

/// The bundled PUMA 560 table with `edits` (pattern, replacement) applied, in a file.
fn puma_variant(name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = PUMA560_TEXT.to_owned();
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} not in the PUMA table");
        text = text.replacen(from, to, 1);
    }
    temp_file(name, &text)
}

/// `dhkin verify --arm puma560 --against FILE --cases 30 --json`: exit status and object.
fn against_puma(file: &std::path::Path) -> (Option<i32>, serde_json::Value) {
    let output = dhkin(&[
        "verify",
        "--arm",
        "puma560",
        "--against",
        path_str(file),
        "--cases",
        "30",
        "--json",
    ]);
    (output.status.code(), json_value(&stdout(&output)))
}

fn joint_map(value: &serde_json::Value) -> Vec<(f64, f64)> {
    value["joint_map"]
        .as_array()
        .map(|m| {
            m.iter()
                .map(|j| (f64_of(&j["sign"]), f64_of(&j["offset"])))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn against_recognises_the_puma_in_modified_dh() {
    // Craig's PUMA 560 in modified D-H with Corke's lengths.
    let craig = temp_file(
        "puma-craig.dh",
        "arm Puma560Craig {
            convention: modified,
            joints: {
                j1: revolute { alpha: 0,     a: 0,      d: 0,       theta: q },
                j2: revolute { alpha: -pi/2, a: 0,      d: 0,       theta: q },
                j3: revolute { alpha: 0,     a: 0.4318, d: 0.15005, theta: q },
                j4: revolute { alpha: -pi/2, a: 0.0203, d: 0.4318,  theta: q },
                j5: revolute { alpha: pi/2,  a: 0,      d: 0,       theta: q },
                j6: revolute { alpha: -pi/2, a: 0,      d: 0,       theta: q },
            },
        }",
    );
    let (code, v) = against_puma(&craig);
    assert_eq!(code, Some(0), "{v}");
    assert_eq!(v["same_arm"], true, "{v}");
    assert!(f64_of(&v["max_position_error_m"]) < 1e-9, "{v}");
    assert!(f64_of(&v["max_orientation_error_rad"]) < 1e-9, "{v}");
    let mut keys: Vec<&str> = v
        .as_object()
        .map(|o| o.keys().map(String::as_str).collect())
        .unwrap_or_default();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "base",
            "first_different_joint",
            "joint_map",
            "max_orientation_error_rad",
            "max_position_error_m",
            "reason",
            "same_arm",
            "tool"
        ]
    );
    assert_eq!(v["base"].as_array().map(Vec::len), Some(4), "{v}");
    // Craig's x_1 points the other way: joint 2 is off by half a turn, the base turned about z.
    let map = joint_map(&v);
    assert_eq!(map.len(), 6);
    assert!(
        (map[1].1.abs() - std::f64::consts::PI).abs() < 1e-9,
        "{map:?}"
    );
    assert!(map.iter().all(|&(sign, _)| sign == 1.0), "{map:?}");
}

#[test]
fn against_fits_base_tool_offsets_and_signs() {
    let moved = puma_variant(
        "puma-moved.dh",
        &[
            (
                "arm Puma560 {",
                "arm Moved {\n    base: trans(0.1, -0.2, 0.3) * rot_z(0.7) * rot_x(0.2),\n    \
                 tool: trans(0, 0, 0.05) * rot_y(0.4),",
            ),
            ("d: 0.15005, theta: q,", "d: 0.15005, theta: q + 0.3,"),
        ],
    );
    let (code, v) = against_puma(&moved);
    assert_eq!(code, Some(0), "{v}");
    let map = joint_map(&v);
    assert!((map[2].1 + 0.3).abs() < 1e-9, "{map:?}");
    for (j, &(sign, offset)) in map.iter().enumerate() {
        assert_eq!(sign, 1.0, "{map:?}");
        assert!(j == 2 || offset.abs() < 1e-9, "{map:?}");
    }
    // The printed base and tool are table expressions: written into the PUMA's table, they
    // make it the moved arm up to its joint 3 offset.
    let output = dhkin(&[
        "verify",
        "--arm",
        "puma560",
        "--against",
        path_str(&moved),
        "--cases",
        "30",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let line = |prefix: &str| match text.lines().find(|l| l.starts_with(prefix)) {
        Some(l) => l.to_owned(),
        None => panic!("no {prefix} line in\n{text}"),
    };
    let rebuilt = puma_variant(
        "puma-rebuilt.dh",
        &[(
            "arm Puma560 {",
            &format!(
                "arm Puma560 {{\n    {}\n    {}",
                line("base:"),
                line("tool:")
            ),
        )],
    );
    let output = dhkin(&[
        "verify",
        "--table",
        path_str(&rebuilt),
        "--against",
        path_str(&moved),
        "--cases",
        "30",
        "--json",
    ]);
    let v = json_value(&stdout(&output));
    assert_eq!(output.status.code(), Some(0), "{v}");
    let identity = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for key in ["base", "tool"] {
        for (r, row) in identity.iter().enumerate() {
            for (c, want) in row.iter().enumerate() {
                let got = f64_of(&v[key][r][c]);
                assert!((got - want).abs() < 1e-9, "{key}: {v}");
            }
        }
    }
    // Joint 3's axis turned over (z_2 flipped: alpha2 + pi, alpha3 + pi, d3 negated): the
    // same arm with q3 -> -q3.
    let flipped = puma_variant(
        "puma-flipped.dh",
        &[
            ("j2: revolute { alpha: 0, ", "j2: revolute { alpha: pi,"),
            (
                "j3: revolute { alpha: -pi/2, a: 0.0203, d: 0.15005,",
                "j3: revolute { alpha: pi/2, a: 0.0203, d: -0.15005,",
            ),
        ],
    );
    let (code, v) = against_puma(&flipped);
    assert_eq!(code, Some(0), "{v}");
    let signs: Vec<f64> = joint_map(&v).iter().map(|m| m.0).collect();
    assert_eq!(signs, [1.0, 1.0, -1.0, 1.0, 1.0, 1.0], "{v}");
}

/// Joints written to turn the other way (`-q`) at the parallel axes 2 and 3: the same arm, with
/// those joints' signs flipped (joint 2 alone with an offset; joints 2 and 3 together).
#[test]
fn against_recognises_reversed_joints_at_parallel_axes() {
    let j2 = (
        "a: 0.4318, d: 0,       theta: q,",
        "a: 0.4318, d: 0,       theta: -q + 0.2,",
    );
    let (code, v) = against_puma(&puma_variant("puma-reversed-q2.dh", &[j2]));
    assert_eq!(code, Some(0), "{v}");
    let map = joint_map(&v);
    let signs: Vec<f64> = map.iter().map(|m| m.0).collect();
    assert_eq!(signs, [1.0, -1.0, 1.0, 1.0, 1.0, 1.0], "{v}");
    assert!((map[1].1 - 0.2).abs() < 1e-9, "{map:?}");
    let both = [
        (
            "a: 0.4318, d: 0,       theta: q,",
            "a: 0.4318, d: 0,       theta: -q,",
        ),
        ("d: 0.15005, theta: q,", "d: 0.15005, theta: -q,"),
    ];
    let (code, v) = against_puma(&puma_variant("puma-reversed-q23.dh", &both));
    assert_eq!(code, Some(0), "{v}");
    let signs: Vec<f64> = joint_map(&v).iter().map(|m| m.0).collect();
    assert_eq!(signs, [1.0, -1.0, -1.0, 1.0, 1.0, 1.0], "{v}");
}

#[test]
fn against_rejects_a_wrong_length_and_another_arm() {
    let wrong = puma_variant(
        "puma-wrong.dh",
        &[(
            "a: 0.4318, d: 0,       theta: q",
            "a: 0.45, d: 0,       theta: q",
        )],
    );
    let (code, v) = against_puma(&wrong);
    assert_eq!(code, Some(1), "{v}");
    assert_eq!(v["same_arm"], false, "{v}");
    assert!(f64_of(&v["max_position_error_m"]) > 1e-3, "{v}");
    // a2 places joint 3's axis.
    assert_eq!(v["first_different_joint"]["joint"], 3, "{v}");
    assert_eq!(
        v["first_different_joint"]["source_axis"]["direction"]
            .as_array()
            .map(Vec::len),
        Some(3),
        "{v}"
    );
    let output = dhkin(&[
        "verify",
        "--arm",
        "puma560",
        "--against",
        JACO2_TABLE,
        "--cases",
        "12",
    ]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("same arm        no"), "{text}");
    assert!(text.contains("6 joints against 7"), "{text}");
    let urdf = temp_file("arm.urdf", "<robot name=\"r\"/>");
    let output = dhkin(&["verify", "--arm", "puma560", "--against", path_str(&urdf)]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    // A `.urdf` is read as a URDF (dhkin/tests/urdf.rs compares real ones): its errors are
    // the URDF reader's, at file:line:col.
    let message = stderr(&output);
    assert!(
        message.contains(&format!("{}:1:1: the robot has no <link>", path_str(&urdf))),
        "{message}"
    );
}

// ---------------------------------------------------------------------------------------------
// ik
// ---------------------------------------------------------------------------------------------

/// `values` comma-separated in full precision.
fn joined(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

fn f64s(value: &serde_json::Value) -> Vec<f64> {
    match value.as_array() {
        Some(a) => a.iter().map(f64_of).collect(),
        None => panic!("not an array: {value}"),
    }
}

/// `fk --json` of `q` (radians): position and rotation row-major.
fn fk_json(arm: &str, q: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    fk_json_of(&["--arm", arm], q)
}

/// `fk --json` of the arm named by `source` (`--arm NAME` or `--table FILE`): position,
/// rotation row-major, x-y-z Euler angles.
fn fk_json_of(source: &[&str], q: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = joined(q);
    let output = dhkin(&[&["fk"][..], source, &["--rad", &q, "--json"]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    let rotation: Vec<f64> = match value["rotation"].as_array() {
        Some(rows) => rows.iter().flat_map(f64s).collect(),
        None => panic!("no rotation in {value}"),
    };
    (
        f64s(&value["position"]),
        rotation,
        f64s(&value["euler_xyz"]),
    )
}

/// In-limit JACO2 configurations (radians): home, and one on another branch.
const IK_CONFIGS: [&str; 2] = [
    "4.943471,2.839825,0,0.760614,4.629137,4.494572,5.028992",
    "1.0,3.5,0.5,2.0,-1.0,2.5,0.3",
];

#[test]
fn ik_of_fk_reaches_the_pose_with_both_methods_and_formats() {
    for config in IK_CONFIGS {
        let q = numbers(config);
        let (p, r, euler) = fk_json("jaco2", &q);
        let euler_pose = joined(&[p.clone(), euler].concat());
        let matrix_pose = joined(&[p.clone(), r.clone()].concat());
        for method in ["analytic", "numeric"] {
            for pose in [&euler_pose, &matrix_pose] {
                let args = ["ik", "--arm", "jaco2", "--method", method, "--pose", pose];
                let output = dhkin(&[&args[..], &["--json"]].concat());
                assert!(
                    output.status.success(),
                    "{method} {pose}: {}",
                    stderr(&output)
                );
                let value = json_value(&stdout(&output));
                assert_eq!(value["ok"], serde_json::json!(true), "{value}");
                assert!(value.get("error").is_none(), "{value}");
                assert!(f64_of(&value["position_error_m"]) <= 1e-9, "{value}");
                assert!(f64_of(&value["orientation_error_rad"]) <= 1e-9, "{value}");
                assert!(f64_of(&value["solve_us"]) > 0.0, "{value}");
                assert!(
                    value["iterations"].as_u64().is_some_and(|n| n >= 1),
                    "{value}"
                );
                assert_eq!(value["branch"].is_string(), method == "analytic", "{value}");
                let solved = f64s(&value["q"]);
                assert_eq!(solved.len(), 7);
                let (p2, r2, _) = fk_json("jaco2", &solved);
                assert_close(&p2, &p, 1e-9);
                assert_close(&r2, &r, 1e-9);
                // The text form: status, the same joints in full precision, residuals.
                let text = stdout(&dhkin(&args));
                assert!(text.starts_with("ok q="), "{text}");
                let q_text = text
                    .split_whitespace()
                    .find_map(|f| f.strip_prefix("q="))
                    .map(numbers)
                    .unwrap_or_default();
                // (serde_json's default float parsing may be off by an ulp.)
                assert_close(&q_text, &solved, 1e-14);
                assert!(text.contains(" position_error_m="), "{text}");
                assert!(text.contains(" orientation_error_rad="), "{text}");
            }
        }
    }
}

#[test]
fn ik_of_a_far_pose_is_a_failed_result_with_a_candidate() {
    for method in ["analytic", "numeric"] {
        let args = [
            "ik",
            "--arm",
            "jaco2",
            "--method",
            method,
            "--pose",
            "2,2,2,0,0,0",
        ];
        let output = dhkin(&[&args[..], &["--json"]].concat());
        // Not an input error: the result line is written, and the status says a pose failed.
        assert_eq!(
            output.status.code(),
            Some(3),
            "{method}: {}",
            stderr(&output)
        );
        assert_eq!(stderr(&output), "");
        let value = json_value(&stdout(&output));
        assert_eq!(value["ok"], serde_json::json!(false), "{value}");
        assert!(
            value["error"].as_str().is_some_and(|e| !e.is_empty()),
            "{value}"
        );
        assert_eq!(f64s(&value["q"]).len(), 7, "{value}");
        // The candidate's residual says how far it is: the pose is 3 m away, the arm ~1 m long.
        assert!(f64_of(&value["position_error_m"]) > 1.0, "{value}");
        let text = dhkin(&args);
        assert_eq!(text.status.code(), Some(3));
        let text = stdout(&text);
        assert!(text.starts_with("fail q="), "{text}");
        assert!(text.contains(" error="), "{text}");
    }
}

#[test]
fn ik_nan_in_a_pose_line_is_bad_input_after_the_earlier_output() {
    let (p, _, euler) = fk_json("jaco2", &numbers(IK_CONFIGS[0]));
    let good = joined(&[p, euler].concat());
    let input = format!("{good}\n0.2,NaN,0.5,1.6,1.1,0.1\n{good}\n");
    for method in ["analytic", "numeric"] {
        let output = dhkin_stdin(
            &["ik", "--arm", "jaco2", "--method", method, "--input", "-"],
            &input,
        );
        assert_eq!(output.status.code(), Some(2), "{method}");
        let out = stdout(&output);
        assert_eq!(out.lines().count(), 1, "{out}");
        assert!(out.starts_with("ok "), "{out}");
        let err = stderr(&output);
        assert!(
            err.contains("error: line 2: field 2: `NaN` is not finite"),
            "{err}"
        );
    }
}

#[test]
fn ik_batch_json_is_one_object_a_line_along_a_path() {
    // Three points 1 cm apart along y from the home pose, orientation held (experiment 4.1),
    // with a comment, a blank line and CRLF line endings.
    let (p, _, euler) = fk_json("jaco2", &numbers(IK_CONFIGS[0]));
    let mut input = String::from("# x,y,z,a,b,c\r\n\r\n");
    for k in 1..=3 {
        let mut point = p.clone();
        point[1] += 0.01 * f64::from(k);
        input.push_str(&joined(&[point, euler.clone()].concat()));
        input.push_str("\r\n");
    }
    for method in ["analytic", "numeric"] {
        let output = dhkin_stdin(
            &[
                "ik", "--arm", "jaco2", "--method", method, "--input", "-", "--json",
            ],
            &input,
        );
        assert!(output.status.success(), "{method}: {}", stderr(&output));
        let out = stdout(&output);
        assert_eq!(out.lines().count(), 3, "{out}");
        let mut previous = numbers(IK_CONFIGS[0]);
        for line in out.lines() {
            let value = json_value(line);
            assert_eq!(value["ok"], serde_json::json!(true), "{value}");
            for key in [
                "q",
                "position_error_m",
                "orientation_error_rad",
                "iterations",
                "branch",
                "solver",
                "solve_us",
            ] {
                assert!(value.get(key).is_some(), "{key} missing: {value}");
            }
            // Seeded by the previous solution: a small step, no jump between branches.
            let q = f64s(&value["q"]);
            assert_close(&q, &previous, 0.1);
            previous = q;
        }
    }
}

#[test]
fn ik_refuses_bad_poses_seeds_and_unsupported_arms() {
    let rotation_skewed = "0.3,0.1,0.5,1,0,0,0,1,0,0,0.5,1";
    for (args, expect) in [
        (
            vec![
                "--arm",
                "jaco2",
                "--method",
                "numeric",
                "--pose",
                "1,2,3,4,5,6,7",
            ],
            "--pose: expected a pose of 6 numbers",
        ),
        (
            vec![
                "--arm",
                "jaco2",
                "--method",
                "analytic",
                "--pose",
                rotation_skewed,
            ],
            "--pose: target rotation is not orthonormal",
        ),
        (
            vec![
                "--table",
                SKEW_TABLE,
                "--method",
                "analytic",
                "--pose",
                "0.4,0.1,0.3,0,0,0",
            ],
            "--method analytic does not apply to Skew6R: it has no closed-form plan: 6R: no \
             spherical wrist",
        ),
        (
            vec![
                "--arm",
                "puma560",
                "--method",
                "analytic",
                "--pose",
                "0.4,0.1,0.3,0,0,0",
                "--free",
                "0.5",
            ],
            "--free: puma560 has no free joint",
        ),
        (
            vec![
                "--arm",
                "iiwa14",
                "--method",
                "numeric",
                "--pose",
                "0.4,0.1,0.3,0,0,0",
                "--all",
            ],
            "--all and --free apply to --method analytic",
        ),
        (
            vec![
                "--arm",
                "iiwa14",
                "--method",
                "analytic",
                "--pose",
                "0.4,0.1,0.3,0,0,0",
                "--free",
                "NaN",
            ],
            "--free: `NaN` is not finite",
        ),
        (
            vec![
                "--arm",
                "jaco2",
                "--method",
                "numeric",
                "--pose",
                "0.4,0.1,0.3,0,0,0",
                "--seed-deg",
                "1,2,3",
            ],
            "--seed-deg: expected 7 joint values, got 3",
        ),
    ] {
        let output = dhkin(&[&["ik"][..], &args].concat());
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert_eq!(stdout(&output), "", "{args:?}");
        assert!(stderr(&output).contains(expect), "{}", stderr(&output));
    }
}

#[test]
fn ik_analytic_runs_algorithm1_for_every_7r_arm_without_free() {
    // The search over the plan's free joint: joint 3 of the iiwa14, joint 7 of the Panda.
    for (arm, q) in [
        ("panda", "0.3,-0.4,0.2,-2.0,0.1,1.8,0.5"),
        ("iiwa14", "0.3,0.6,-1.2,0.4,0.7,-0.5,0.2"),
    ] {
        let q = numbers(q);
        let (p, _, euler) = fk_json(arm, &q);
        let pose = joined(&[p.clone(), euler].concat());
        let output = dhkin(&[
            "ik", "--arm", arm, "--method", "analytic", "--pose", &pose, "--json",
        ]);
        assert!(output.status.success(), "{arm}: {}", stderr(&output));
        let value = json_value(&stdout(&output));
        assert_eq!(value["ok"], true, "{arm}: {value}");
        assert!(f64_of(&value["position_error_m"]) <= 1e-9, "{value}");
        assert!(f64_of(&value["orientation_error_rad"]) <= 1e-9, "{value}");
    }
}

#[test]
fn ik_numeric_works_for_the_other_arms() {
    for (arm, q) in [
        ("panda", "0.3,-0.4,0.2,-2.0,0.1,1.8,0.5"),
        ("puma560", "0.3,0.6,-1.2,0.4,0.7,-0.5"),
    ] {
        let q = numbers(q);
        let (p, r, euler) = fk_json(arm, &q);
        let pose = joined(&[p.clone(), euler].concat());
        let output = dhkin(&[
            "ik", "--arm", arm, "--method", "numeric", "--pose", &pose, "--json",
        ]);
        assert!(output.status.success(), "{arm}: {}", stderr(&output));
        let value = json_value(&stdout(&output));
        let solved = f64s(&value["q"]);
        assert_eq!(solved.len(), q.len());
        let (p2, r2, _) = fk_json(arm, &solved);
        assert_close(&p2, &p, 1e-9);
        assert_close(&r2, &r, 1e-9);
    }
}

const SCARA_TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../verify/arms/scara.dh");

#[test]
fn ik_of_a_table_file_runs_on_the_generic_chain() {
    // The JACO2's table, both methods; a 4-joint SCARA (a prismatic joint), numeric.
    let jaco2 = ["--table", JACO2_TABLE];
    let scara = ["--table", SCARA_TABLE];
    for (source, method, config) in [
        (jaco2, "analytic", IK_CONFIGS[1]),
        (jaco2, "numeric", IK_CONFIGS[1]),
        (scara, "numeric", "0.5,-0.7,0.05,0.35"),
    ] {
        let q = numbers(config);
        let (p, r, euler) = fk_json_of(&source, &q);
        let pose = joined(&[p.clone(), euler].concat());
        let args = [
            &["ik"][..],
            &source,
            &["--method", method, "--pose", &pose, "--json"],
        ];
        let output = dhkin(&args.concat());
        assert!(output.status.success(), "{method}: {}", stderr(&output));
        let solved = f64s(&json_value(&stdout(&output))["q"]);
        assert_eq!(solved.len(), q.len());
        let (p2, r2, _) = fk_json_of(&source, &solved);
        assert_close(&p2, &p, 1e-9);
        assert_close(&r2, &r, 1e-9);
    }
    // Analytic IK of a table without a closed-form plan is bad input, said as such.
    let output = dhkin(&[
        "ik",
        "--table",
        SCARA_TABLE,
        "--method",
        "analytic",
        "--pose",
        "0.3,0.4,0.3,3.1,0,0",
    ]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("it has no closed-form plan: no exact model"),
        "{}",
        stderr(&output)
    );
}

const KR_TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/arms/kr_like.dh");
const UR10_TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/arms/ur10_like.dh");
const SKEW_TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/arms/skew6r.dh");
const KR_CALIBRATED_TABLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/arms/kr_like_calibrated.dh"
);

/// Whether `a` and `b` are the same configuration, angles modulo 2 pi.
fn same_angles(a: &[f64], b: &[f64], tol: f64) -> bool {
    let tau = std::f64::consts::TAU;
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| ((x - y).rem_euclid(tau) + tol) % tau <= 2.0 * tol)
}

/// `ik --all --json` of the pose of `q` on `source`, checked: ok, every solution within 1e-9 by
/// `fk` (of the same source), `q` among them; returns the solutions' count.
fn all_branches_round_trip(source: &[&str], q: &[f64], free: Option<f64>) -> usize {
    let (p, r, _) = fk_json_of(source, q);
    let pose = joined(&[p.clone(), r.clone()].concat());
    let free_text = free.map(|v| v.to_string()).unwrap_or_default();
    let mut args = [
        &["ik"][..],
        source,
        &["--method", "analytic", "--pose", &pose],
    ]
    .concat();
    if free.is_some() {
        args.extend(["--free", free_text.as_str()]);
    }
    let all = dhkin(&[&args[..], &["--all", "--json"]].concat());
    assert!(all.status.success(), "{source:?} {q:?}: {}", stderr(&all));
    let text = stdout(&all);
    assert_eq!(text.lines().count(), 1, "{text}");
    let value = json_value(&text);
    let keys: Vec<&str> = value
        .as_object()
        .map(|o| o.keys().map(String::as_str).collect())
        .unwrap_or_default();
    assert_eq!(keys, ["error", "ok", "solutions"], "{value}");
    assert_eq!(value["ok"], true, "{value}");
    assert!(value["error"].is_null(), "{value}");
    let solutions = value["solutions"].as_array().cloned().unwrap_or_default();
    assert!(!solutions.is_empty() && solutions.len() <= 8, "{value}");
    let mut found = false;
    for s in &solutions {
        let mut keys: Vec<&str> = s
            .as_object()
            .map(|o| o.keys().map(String::as_str).collect())
            .unwrap_or_default();
        keys.sort_unstable();
        let expected = [
            "branch",
            "exact",
            "orientation_error_rad",
            "position_error_m",
            "q",
        ];
        assert_eq!(keys, expected, "{s}");
        assert_eq!(s["exact"], true, "{s}");
        assert!(
            s["branch"]
                .as_str()
                .is_some_and(|b| b.starts_with("shoulder"))
        );
        assert!(f64_of(&s["position_error_m"]) <= 1e-9, "{s}");
        assert!(f64_of(&s["orientation_error_rad"]) <= 1e-9, "{s}");
        let solved = f64s(&s["q"]);
        // The residuals are the fk's: recomputed here by `fk` of the same arm.
        let (p2, r2, _) = fk_json_of(source, &solved);
        assert_close(&p2, &p, 1e-9);
        assert_close(&r2, &r, 1e-9);
        found |= same_angles(&solved, q, 1e-6);
    }
    assert!(found, "{q:?} not among {solutions:?}");
    // Without --all: one solution, the nearest of them.
    let one = dhkin(&[&args[..], &["--json"]].concat());
    assert!(one.status.success(), "{}", stderr(&one));
    let value = json_value(&stdout(&one));
    assert_eq!(value["ok"], true, "{value}");
    assert_eq!(value["solver"], "analytic", "{value}");
    assert!(value["branch"].is_string(), "{value}");
    let solved = f64s(&value["q"]);
    assert!(
        solutions
            .iter()
            .any(|s| same_angles(&f64s(&s["q"]), &solved, 1e-9)),
        "{value}"
    );
    solutions.len()
}

#[test]
fn ik_analytic_solves_tables_that_are_not_bundled_interpreted() {
    // A KUKA KR-like spherical wrist with offsets and base/tool transforms; a UR10-like arm.
    for (table, configs) in [
        (
            KR_TABLE,
            ["0.3,-0.8,0.6,0.4,0.7,-0.5", "-1.2,-1.9,1.1,-2.0,-1.3,2.5"],
        ),
        (
            UR10_TABLE,
            ["0.3,-0.8,0.6,0.4,0.7,-0.5", "2.1,-2.4,-1.3,2.9,-2.2,0.7"],
        ),
    ] {
        for config in configs {
            let n = all_branches_round_trip(&["--table", table], &numbers(config), None);
            assert!(n >= 2, "{table} {config}: {n}");
        }
    }
}

#[test]
fn ik_analytic_serves_every_bundled_arm_with_all_and_free() {
    for (arm, config, free) in [
        ("puma560", "0.3,0.6,-1.2,0.4,0.7,-0.5", None),
        ("ur5", "0.3,-0.8,0.6,0.4,0.7,-0.5", None),
        ("iiwa14", "0.3,-0.8,0.7,1.1,0.7,-0.5,0.2", Some(0.7)),
        ("panda", "0.3,-0.4,0.2,-2.0,0.1,1.8,0.5", Some(0.5)),
        ("jaco2", IK_CONFIGS[1], Some(0.5)),
    ] {
        all_branches_round_trip(&["--arm", arm], &numbers(config), free);
    }
    // The JACO2 without --free: Algorithm 1 chooses theta3, --all gives every branch there.
    let (p, r, _) = fk_json("jaco2", &numbers(IK_CONFIGS[0]));
    let pose = joined(&[p, r].concat());
    let args = [
        "ik", "--arm", "jaco2", "--method", "analytic", "--pose", &pose,
    ];
    let one = json_value(&stdout(&dhkin(&[&args[..], &["--json"]].concat())));
    let all = dhkin(&[&args[..], &["--json", "--all"]].concat());
    assert!(all.status.success(), "{}", stderr(&all));
    let all = json_value(&stdout(&all));
    let theta3 = f64s(&one["q"])[2];
    let solutions = all["solutions"].as_array().cloned().unwrap_or_default();
    assert!(!solutions.is_empty(), "{all}");
    for s in &solutions {
        assert!(same_angles(&[f64s(&s["q"])[2]], &[theta3], 1e-12), "{s}");
    }
    // The text form: a status line, then one indented line per solution.
    let text = stdout(&dhkin(&[&args[..], &["--all"]].concat()));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(format!("ok solutions={}", solutions.len()).as_str())
    );
    assert!(
        lines.all(|l| l.starts_with("  q=") && l.contains(" exact=true ")),
        "{text}"
    );
}

#[test]
fn ik_all_of_an_unreachable_pose_is_an_empty_failed_list() {
    let output = dhkin(&[
        "ik",
        "--arm",
        "ur5",
        "--method",
        "analytic",
        "--pose",
        "3,0,0,0,0,0",
        "--all",
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(3), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    assert_eq!(value["ok"], false, "{value}");
    assert_eq!(value["solutions"], serde_json::json!([]), "{value}");
    assert!(
        value["error"]
            .as_str()
            .is_some_and(|e| e.contains("out of reach"))
    );
    // Without --all: the nearest least-squares candidate, as a failed result.
    let output = dhkin(&[
        "ik",
        "--arm",
        "ur5",
        "--method",
        "analytic",
        "--pose",
        "3,0,0,0,0,0",
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(3));
    let value = json_value(&stdout(&output));
    assert_eq!(value["ok"], false, "{value}");
    assert!(f64_of(&value["position_error_m"]) > 1.0, "{value}");
}

#[test]
fn derive_prints_the_ik_plan_or_why_there_is_none() {
    let plan = |source: &[&str]| {
        let output = dhkin(&[&["derive"][..], source, &["--json"]].concat());
        assert!(output.status.success(), "{}", stderr(&output));
        json_value(&stdout(&output))["ik"].clone()
    };
    let jaco2 = plan(&["--arm", "jaco2"]);
    assert_eq!(jaco2["class"], "spherical wrist", "{jaco2}");
    assert_eq!(jaco2["position"], "two intersecting", "{jaco2}");
    assert_eq!(jaco2["free_joint"], 3, "{jaco2}");
    assert_eq!(jaco2["reversed"], false, "{jaco2}");
    let joints: Vec<serde_json::Value> = jaco2["steps"]
        .as_array()
        .map(|s| s.iter().map(|s| s["joints"].clone()).collect())
        .unwrap_or_default();
    assert_eq!(
        joints,
        [
            serde_json::json!([4]),
            serde_json::json!([1, 2]),
            serde_json::json!([5, 6]),
            serde_json::json!([7])
        ]
    );
    let panda = plan(&["--arm", "panda"]);
    assert_eq!(
        (&panda["free_joint"], &panda["reversed"]),
        (&serde_json::json!(7), &serde_json::json!(true))
    );
    let ur5 = plan(&["--arm", "ur5"]);
    assert_eq!(ur5["class"], "three parallel axes", "{ur5}");
    assert!(
        ur5["free_joint"].is_null() && ur5["position"].is_null(),
        "{ur5}"
    );
    let kr = plan(&["--table", KR_TABLE]);
    assert_eq!(kr["position"], "two parallel", "{kr}");
    let skew = plan(&["--table", SKEW_TABLE]);
    assert!(skew["class"].is_null(), "{skew}");
    assert!(
        skew["reason"]
            .as_str()
            .is_some_and(|r| r.contains("no spherical wrist")),
        "{skew}"
    );
    let text = stdout(&dhkin(&["derive", "--table", SKEW_TABLE]));
    assert!(text.contains("Closed-form IK: no decomposition"), "{text}");
    assert!(
        text.contains("Looked for: a 6R arm with a spherical wrist"),
        "{text}"
    );
    let text = stdout(&dhkin(&["derive", "--arm", "iiwa14"]));
    assert!(text.contains("free joint: 3"), "{text}");
    assert!(text.contains("1. SP3 gives joint 4"), "{text}");
}

#[test]
fn bench_ik_input_prints_one_ik_all_line() {
    let (p, r, _) = fk_json("puma560", &numbers("0.3,0.6,-1.2,0.4,0.7,-0.5"));
    let line = joined(&[p, r].concat());
    let file = temp_file("ik-poses.csv", &format!("{line}\n{line}\n"));
    let args = [
        "bench",
        "--arm",
        "puma560",
        "--ik-input",
        path_str(&file),
        "--reps",
        "2",
        "--json",
    ];
    let output = dhkin(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 1, "{text}");
    let value = json_value(&text);
    let keys: Vec<&str> = value
        .as_object()
        .map(|o| o.keys().map(String::as_str).collect())
        .unwrap_or_default();
    let mut expected = [
        "metric",
        "median_ns",
        "min_ns",
        "reps",
        "checksum",
        "solutions_mean",
    ];
    expected.sort_unstable();
    assert_eq!(keys, expected, "{value}");
    assert_eq!(value["metric"], "ik_all");
    assert_eq!(value["reps"], 2);
    assert!(f64_of(&value["median_ns"]) > 0.0, "{value}");
    // The PUMA reaches this pose on 2 branches within its limits (see the ik test above).
    assert_eq!(f64_of(&value["solutions_mean"]), 2.0, "{value}");
    // A 7-joint arm needs --free; with it, it runs.
    let iiwa = [
        "bench",
        "--arm",
        "iiwa14",
        "--ik-input",
        path_str(&file),
        "--reps",
        "1",
        "--json",
    ];
    let output = dhkin(&iiwa);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("--free VALUE is needed: joint 3"),
        "{}",
        stderr(&output)
    );
    let output = dhkin(&[&iiwa[..], &["--free", "0.7"]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    let _ = std::fs::remove_file(&file);
}

#[test]
fn degrees_convert_revolute_joints_only() {
    // --deg and --seed-deg: a prismatic joint's value is metres either way.
    let deg = dhkin(&[
        "fk",
        "--table",
        SCARA_TABLE,
        "--deg",
        "30,-40,0.05,20",
        "--json",
    ]);
    let rad = dhkin(&[
        "fk",
        "--table",
        SCARA_TABLE,
        "--rad",
        &joined(&[
            30f64.to_radians(),
            -40f64.to_radians(),
            0.05,
            20f64.to_radians(),
        ]),
        "--json",
    ]);
    assert!(deg.status.success() && rad.status.success());
    let (a, b) = (json_value(&stdout(&deg)), json_value(&stdout(&rad)));
    assert_close(&f64s(&a["position"]), &f64s(&b["position"]), 1e-15);
    // The text heading says which units the joint values are in.
    let text = dhkin(&["fk", "--table", SCARA_TABLE, "--deg", "30,-40,0.05,20"]);
    assert!(stdout(&text).contains("q (rad, m)"), "{}", stdout(&text));
    // Seeded exactly at the solution (in degrees and metres): no iteration needed.
    let (p, euler) = (f64s(&a["position"]), f64s(&a["euler_xyz"]));
    let pose = joined(&[p, euler].concat());
    let output = dhkin(&[
        "ik",
        "--table",
        SCARA_TABLE,
        "--method",
        "numeric",
        "--pose",
        &pose,
        "--seed-deg",
        "30,-40,0.05,20",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let value = json_value(&stdout(&output));
    assert_eq!(value["iterations"].as_u64(), Some(0), "{value}");
    assert_eq!(f64s(&value["q"])[2], 0.05);
}

#[test]
fn reproduce_writes_figures_and_summaries() {
    let dir = std::env::temp_dir().join(format!("dhkin-reproduce-{}", std::process::id()));
    let output = dhkin(&["reproduce", "--out", dir.to_str().expect("utf-8 temp dir")]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    for method in ["analytic", "numeric"] {
        let m = &json["experiment_4_1"][method];
        for key in [
            "mean_position_error_m",
            "max_position_error_m",
            "mean_orientation_error_rad",
            "max_orientation_error_rad",
            "mean_solve_us",
        ] {
            assert!(m[key].is_number(), "experiment_4_1.{method}.{key}");
        }
        assert!(m["max_position_error_m"].as_f64().unwrap_or(1.0) < 1e-9);
    }
    for strategy in ["none", "dls", "redundancy", "consistent"] {
        let s = &json["experiment_4_2"][strategy];
        for key in [
            "singular_entry_s",
            "singular_class",
            "peak_joint_speed_rad_s",
            "max_position_error_m",
            "max_orientation_error_rad",
            "completed",
            "duration_s",
        ] {
            assert!(s.get(key).is_some(), "experiment_4_2.{strategy}.{key}");
        }
    }
    // The singularity-consistent method stays on the path and keeps the joints slow.
    let c = &json["experiment_4_2"]["consistent"];
    assert!(c["max_position_error_m"].as_f64().unwrap_or(1.0) < 0.002);
    assert!(c["peak_joint_speed_rad_s"].as_f64().unwrap_or(9.0) < 1.5);
    assert_eq!(json["experiment_4_2"]["none"]["singular_class"], "boundary");
    let md = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md");
    assert!(md.contains("| consistent |"));
    let pngs = std::fs::read_dir(&dir).expect("out dir").filter(|e| {
        e.as_ref()
            .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "png"))
    });
    assert!(pngs.count() >= 20);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 100 MB batch streamed through standard input: every line answered, and the process's
/// resident memory stays far below the input's size (the CLI reads line by line). Long: run with
/// `cargo test --release -p dhkin --test cli streams -- --ignored`.
#[test]
#[ignore = "100 MB of input; run in release"]
fn streams_a_100_mb_input() {
    use std::io::{BufRead, BufReader, Write};
    use std::process::Stdio;
    let line =
        "0.4969051371,2.840021593,0.0000000001,0.7606186375,4.629173438,4.494529111,5.028969284\n";
    let lines = 100_000_000 / line.len() + 1;
    let mut child = Command::new(env!("CARGO_BIN_EXE_dhkin"))
        .args(["fk", "--arm", "jaco2", "--input", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("dhkin starts");
    let pid = child.id();
    let mut stdin = child.stdin.take().expect("stdin");
    let writer = std::thread::spawn(move || {
        let mut peak_kb = 0u64;
        for k in 0..lines {
            stdin.write_all(line.as_bytes()).expect("write");
            if k % 100_000 == 0 {
                let status =
                    std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
                let rss = status
                    .lines()
                    .find_map(|l| l.strip_prefix("VmRSS:"))
                    .and_then(|v| v.trim().split(' ').next()?.parse().ok());
                peak_kb = peak_kb.max(rss.unwrap_or(0));
            }
        }
        peak_kb
    });
    let out = BufReader::new(child.stdout.take().expect("stdout"));
    let mut count = 0usize;
    for l in out.lines() {
        let l = l.expect("utf-8 output");
        assert_eq!(l.split(',').count(), 12);
        count += 1;
    }
    let peak_kb = writer.join().expect("writer");
    assert!(child.wait().expect("exit").success());
    assert_eq!(count, lines);
    assert!(
        peak_kb < 64 * 1024,
        "resident memory reached {peak_kb} kB for a 100 MB input"
    );
    eprintln!("{count} lines streamed, peak resident memory {peak_kb} kB");
}

#[test]
fn ik_analytic_solves_a_calibrated_table_by_its_idealisation() {
    // No exact class (the wrist axes miss by 1e-4 m); within 1e-3 of kr_like.dh, whose plan
    // solves it after polishing on the real table.
    let source = ["--table", KR_CALIBRATED_TABLE];
    for q in [
        [0.3, -0.8, 0.6, 0.4, 0.7, -0.5],
        [-1.2, -1.9, 1.1, -2.0, -1.3, 2.5],
        [0.05, -0.4, 0.2, 1.0, 0.9, 0.1],
    ] {
        let n = all_branches_round_trip(&source, &q, None);
        assert!(n >= 2, "{q:?}: {n} branches");
    }
    let derive = dhkin(&["derive", "--table", KR_CALIBRATED_TABLE, "--json"]);
    assert!(derive.status.success(), "{}", stderr(&derive));
    let value = json_value(&stdout(&derive));
    let ik = &value["ik"];
    assert_eq!(ik["class"], "spherical wrist", "{ik}");
    let idealised = ik["idealised"].as_array().cloned().unwrap_or_default();
    assert!(
        idealised
            .iter()
            .any(|v| v["value"] == "alpha of a1" && f64_of(&v["from"]) == -1.5705),
        "{ik}"
    );
    // The nominal table is exact: no idealisation.
    let nominal = dhkin(&["derive", "--table", KR_TABLE, "--json"]);
    assert!(json_value(&stdout(&nominal))["ik"]["idealised"].is_null());
    let text = dhkin(&["derive", "--table", KR_CALIBRATED_TABLE]);
    assert!(stdout(&text).contains("idealised: the exact structure has no plan"));
}
