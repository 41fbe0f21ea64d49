//! Snapshots of the emitted code: for every bundled arm, the formatted Rust that `arm!` expands
//! to (what `dhkin emit --arm NAME` prints below its count header) is committed in
//! `tests/snapshots/<stem>.rs`, so a change to the emitter shows in review as a diff of the
//! generated code; the UR5 from its URDF (`tests/snapshots/urdf/ur5.rs`); and the code
//! emitted for a general chain that no table writes
//! (`tests/general_chain/emitted.rs`, which `tests/general_chain.rs` compiles and tests). A
//! deliberate change updates them in the same commit:
//!
//!     UPDATE_SNAPSHOTS=1 cargo test -p verify --test snapshots

use std::fs;
use std::path::{Path, PathBuf};

#[path = "general_chain/arm.rs"]
#[allow(dead_code, reason = "the runtime chain is for tests/general_chain.rs")]
mod general;

/// The folder of the bundled arms' tables, relative to the workspace root.
const BUNDLED_ARMS: &str = "generated-kin/arms";

const UPDATE: &str = "UPDATE_SNAPSHOTS=1 cargo test -p verify --test snapshots";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn snapshot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// The `.rs` or `.dh` files of `dir`, by stem, sorted.
fn stems(dir: &Path, extension: &str) -> Vec<String> {
    let entries =
        fs::read_dir(dir).unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()));
    let mut stems: Vec<String> = entries
        .filter_map(|entry| {
            let path = entry.ok()?.path();
            (path.extension()? == extension)
                .then(|| path.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    stems.sort();
    stems
}

/// The snapshot of the table file `table`: a header, then the formatted emitted items.
fn snapshot(table: &Path, stem: &str) -> Result<String, String> {
    let text =
        fs::read_to_string(table).map_err(|e| format!("cannot read {}: {e}", table.display()))?;
    let parsed = dh_codegen::parse::parse_text(&text)
        .map_err(|e| format!("{} does not parse: {e:?}", table.display()))?;
    let source = dh_codegen::compile(&parsed)
        .source()
        .map_err(|e| format!("{}: the emitted code does not parse: {e}", table.display()))?;
    Ok(format!(
        "// @generated from the bundled table `{stem}.dh` by verify/tests/snapshots.rs: the items\n\
         // that `arm!` expands to, as `dhkin emit --arm {stem}` prints them. Do not edit; after a\n\
         // deliberate change of the emitter, update all snapshots in the same commit with\n\
         //     {UPDATE}\n\n{source}"
    ))
}

/// Where `actual` first differs from `expected`: the 1-based line and both lines.
fn first_difference(expected: &str, actual: &str) -> Option<(usize, String, String)> {
    let (mut e, mut a) = (expected.lines(), actual.lines());
    for line in 1.. {
        match (e.next(), a.next()) {
            (None, None) => {
                let end = "(end of file; the final newlines differ)".to_owned();
                return (expected != actual).then(|| (line, end.clone(), end));
            }
            (x, y) if x != y => {
                let show =
                    |l: Option<&str>| l.map_or("(end of file)".to_owned(), |l| format!("`{l}`"));
                return Some((line, show(x), show(y)));
            }
            _ => {}
        }
    }
    None
}

/// Whether an update was asked for.
fn updating() -> bool {
    std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v != "0")
}

/// Compares `actual` with the committed file `path` (`shown` in messages), or writes it when
/// updating; a failure is pushed to `failures`.
fn check(path: &Path, shown: &str, actual: &str, failures: &mut Vec<String>) {
    if updating() {
        if let Err(e) = path
            .parent()
            .map_or(Ok(()), fs::create_dir_all)
            .and_then(|()| fs::write(path, actual))
        {
            failures.push(format!("cannot write {shown}: {e}"));
        }
        return;
    }
    let Ok(expected) = fs::read_to_string(path) else {
        failures.push(format!("{shown} does not exist: create it with `{UPDATE}`"));
        return;
    };
    if let Some((line, was, now)) = first_difference(&expected, actual) {
        failures.push(format!(
            "{shown} differs from the emitted code at line {line}:\n  snapshot: {was}\n  emitted:  {now}\n\
             if the change is deliberate, update the snapshots in the same commit: `{UPDATE}`"
        ));
    }
}

#[test]
fn the_general_chain_emits_the_committed_code() {
    let source = dh_codegen::compile_chain(&general::chain())
        .source()
        .unwrap_or_else(|e| panic!("the emitted code does not parse: {e}"));
    let actual = format!(
        "// @generated from the general chain of verify/tests/general_chain/arm.rs by\n\
         // verify/tests/snapshots.rs: the items the compiler emits for it (`compile_chain`), which\n\
         // verify/tests/general_chain.rs compiles and tests. Do not edit; after a deliberate\n\
         // change of the emitter, update it with the snapshots:\n//     {UPDATE}\n\n{source}"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/general_chain/emitted.rs");
    let mut failures = Vec::new();
    check(
        &path,
        "verify/tests/general_chain/emitted.rs",
        &actual,
        &mut failures,
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_ur5_urdf_emits_the_committed_code() {
    const FILE: &str = "dh-codegen/tests/urdf/ur5_robot.urdf";
    let text = fs::read_to_string(workspace_root().join(FILE))
        .unwrap_or_else(|e| panic!("cannot read {FILE}: {e}"));
    let chain = dh_codegen::urdf::Urdf::parse(&text)
        .and_then(|u| u.chain(Some("base_link"), Some("tool0"), Default::default()))
        .unwrap_or_else(|e| panic!("{FILE}:{e}"));
    let mut compiled = dh_codegen::compile_urdf(&chain);
    // As `arm!(urdf = ...)` names the file: as written (here, from the workspace root).
    if let Some(source) = &mut compiled.urdf {
        source.file = Some(FILE.to_owned());
    }
    let source = compiled
        .source()
        .unwrap_or_else(|e| panic!("the emitted code does not parse: {e}"));
    let actual = format!(
        "// @generated from `{FILE}` (base_link -> tool0) by verify/tests/snapshots.rs: the\n\
         // items the compiler emits for it (`compile_urdf`). Do not edit; after a deliberate\n\
         // change of the emitter, update it with the snapshots:\n//     {UPDATE}\n\n{source}"
    );
    let mut failures = Vec::new();
    check(
        &snapshot_dir().join("urdf/ur5.rs"),
        "verify/tests/snapshots/urdf/ur5.rs",
        &actual,
        &mut failures,
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn emitted_code_matches_the_committed_snapshots() {
    let arms = workspace_root().join(BUNDLED_ARMS);
    let dir = snapshot_dir();
    let tables = stems(&arms, "dh");
    assert!(
        !tables.is_empty(),
        "no bundled tables in {}",
        arms.display()
    );
    let mut failures = Vec::new();
    for stem in &tables {
        let path = dir.join(format!("{stem}.rs"));
        let shown = format!("verify/tests/snapshots/{stem}.rs");
        let actual = match snapshot(&arms.join(format!("{stem}.dh")), stem) {
            Ok(s) => s,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        check(&path, &shown, &actual, &mut failures);
    }
    for stem in stems(&dir, "rs") {
        if !tables.contains(&stem) {
            failures.push(format!(
                "verify/tests/snapshots/{stem}.rs has no bundled table `{stem}.dh` any more: delete it"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_first_difference_is_named_by_line() {
    assert_eq!(first_difference("a\nb\n", "a\nb\n"), None);
    assert_eq!(
        first_difference("a\nb\nc\n", "a\nx\nc\n"),
        Some((2, "`b`".to_owned(), "`x`".to_owned()))
    );
    assert_eq!(
        first_difference("a\n", "a\nb\n"),
        Some((2, "(end of file)".to_owned(), "`b`".to_owned()))
    );
    // Only the final newline differs.
    assert!(matches!(first_difference("a\n", "a"), Some((2, _, _))));
}
