//! `arm!(urdf = ...)` as a library call: the options, their errors at their tokens, the file's
//! errors as `path:line:col:`, and the generated docs of a URDF arm.

use dh_codegen::parse::{MacroSource, parse_macro_source};
use dh_codegen::urdf::Snap;
use quote::quote;

fn errors(input: proc_macro2::TokenStream) -> Vec<String> {
    match parse_macro_source(input) {
        Ok(_) => Vec::new(),
        Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
    }
}

#[test]
fn a_urdf_invocation_reads_its_chain_under_the_given_name() {
    let source = parse_macro_source(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        base = "base_link",
        tip = "tool0",
        name = Ur5Urdf,
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let MacroSource::Urdf(input) = source else {
        panic!("read as a table");
    };
    assert_eq!(input.chain.chain.name, "Ur5Urdf");
    assert_eq!(input.chain.chain.dof(), 6);
    assert_eq!(
        (input.chain.base.as_str(), input.chain.tip.as_str()),
        ("base_link", "tool0")
    );
    assert_eq!(input.written, "tests/urdf/ur5_robot.urdf");
    assert!(input.file.is_absolute() && input.file.ends_with("tests/urdf/ur5_robot.urdf"));

    // The defaults: the root (`world` in this file); snapping on.
    let Ok(MacroSource::Urdf(default)) = parse_macro_source(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        tip = "tool0",
        name = Ur5
    )) else {
        panic!("defaults refused");
    };
    assert_eq!(default.chain.base, "world");
    let snapped = default.chain.snapped.len();
    assert!(snapped > 0, "the UR5 file writes pi/2 as 1.570796325");
    // `snap = off` keeps the literal values; a tiny tolerance snaps fewer.
    let Ok(MacroSource::Urdf(off)) = parse_macro_source(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        snap = off,
        name = Ur5,
        tip = "tool0"
    )) else {
        panic!("snap = off refused");
    };
    assert!(off.chain.snapped.is_empty());
    let literal = dh_codegen::urdf::Urdf::parse(
        &std::fs::read_to_string("tests/urdf/ur5_robot.urdf").unwrap_or_default(),
    )
    .and_then(|u| u.chain(None, Some("tool0"), Snap::Off))
    .map(|c| c.chain.numeric());
    assert_eq!(
        Ok(off.chain.chain.numeric()),
        literal.map(|mut c| {
            c.name = "Ur5".into();
            c
        })
    );
}

#[test]
fn every_bad_option_is_an_error_at_its_token() {
    let ur5 = "tests/urdf/ur5_robot.urdf";
    assert_eq!(
        errors(quote!(urdf = #ur5, name = A, colour = "red")),
        ["unknown option `colour`: expected `urdf`, `base`, `tip`, `name` or `snap`"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, name = A, tip = "tool0", tip = "wrist_3_link")),
        ["`tip` is given twice"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, name = A, snap = "tight")),
        ["snap: `\"tight\"` is not a tolerance: write radians (`snap = 1e-9`) or `off`"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, name = A, snap = 1.0)),
        ["snap tolerance 1 must be a number from 0 to pi/24 (use off for none)"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, base = "base_link")),
        ["missing `name = TypeName`: a URDF arm needs the name of its generated type"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, name = "Ur5")),
        ["expected the arm's type name (`name = Ur5Urdf`), found `\"Ur5\"`"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5, name = struct)),
        ["`struct` is a Rust keyword and cannot name an arm"]
    );
    assert_eq!(
        errors(quote!(urdf = 5, name = A)),
        ["expected a string: `urdf = \"path/robot.urdf\"`"]
    );
    assert_eq!(
        errors(quote!(urdf = #ur5 name = A)),
        ["expected `,` between options, found `name`"]
    );
}

#[test]
fn a_file_error_names_the_file_line_and_column() {
    let err = errors(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        tip = "hand",
        name = A
    ));
    assert_eq!(err.len(), 1, "{err:?}");
    assert!(
        err[0]
            .ends_with("tests/urdf/ur5_robot.urdf:15:1: the tip `hand` is not a link of the robot"),
        "{err:?}"
    );
    let err = errors(quote!(urdf = "tests/urdf/no_such.urdf", name = A));
    assert!(err[0].starts_with("cannot read `"), "{err:?}");
}

#[test]
fn the_docs_of_a_urdf_arm_name_its_source_and_snapped_values() {
    let items = dh_codegen::expand(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        base = "base_link",
        tip = "tool0",
        name = Ur5Urdf
    ))
    .to_string();
    assert!(!items.contains("compile_error"), "{items}");
    assert!(items.contains("pub struct Ur5Urdf"));
    assert!(
        items.contains(
            "From the URDF `tests/urdf/ur5_robot.urdf`: the chain from link `base_link` to link `tool0`."
        ),
        "{items}"
    );
    assert!(items.contains(" -> pi/2 (change "), "{items}");
    assert!(
        items.contains("include_str"),
        "rebuilds on a change of the file"
    );
    let off = dh_codegen::expand(quote!(
        urdf = "tests/urdf/ur5_robot.urdf",
        base = "base_link",
        tip = "tool0",
        name = Ur5Urdf,
        snap = off
    ))
    .to_string();
    assert!(off.contains("No value was snapped."), "{off}");
}
