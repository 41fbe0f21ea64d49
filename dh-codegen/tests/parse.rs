//! The table grammar: every error (message and position), and robustness.

use dh_codegen::model::{Convention, DhTable, Elementary, JointKind, Value};
use dh_codegen::parse::{TextError, TextErrors, parse_text};
use std::f64::consts::PI;

fn pi(p: i64, q: i64) -> Value {
    Value::pi_fraction(p, q)
}

/// A one-joint table around `joint`.
fn one(joint: &str) -> String {
    format!("arm A {{\n    convention: standard,\n    joints: {{\n        {joint},\n    }},\n}}\n")
}

fn ok(src: &str) -> DhTable {
    parse_text(src).unwrap_or_else(|e| panic!("{src}\n{e}"))
}

#[test]
fn q_may_enter_negated() {
    // A reversed joint: the Robotics Toolbox writes the Kinova Jaco with theta1 = -q1.
    for (text, offset, reversed) in [
        ("theta: -q", pi(0, 1), true),
        ("theta: pi - q", pi(1, 1), true),
        ("theta: -q + pi/2", pi(1, 2), true),
        ("theta: -(q - pi/2)", pi(1, 2), true),
        ("theta: q - pi/2", pi(-1, 2), false),
    ] {
        let t = ok(&one(&format!(
            "j1: revolute {{ alpha: 0, a: 0, d: 0, {text} }}"
        )));
        let j = &t.joints[0];
        assert_eq!((j.theta, j.reversed), (offset, reversed), "{text}");
    }
    let t = ok(&one(
        "j1: prismatic { alpha: 0, a: 0, d: 0.1 - q, theta: 0 }",
    ));
    assert_eq!((t.joints[0].d.value, t.joints[0].reversed), (0.1, true));
}

#[test]
fn values_are_exact() {
    let t = ok(&one(
        "j1: revolute { alpha: 90*pi/180, a: -(1 + 2) / 4, d: 0.1 + 0.2, theta: q - pi/2 }",
    ));
    let j = &t.joints[0];
    assert_eq!(j.alpha.pi_multiple, Some((1, 2)));
    assert_eq!(j.a, Value::number(-0.75));
    assert_eq!(j.d.value, 0.3, "0.1 + 0.2 is computed exactly");
    assert_eq!(j.theta, pi(-1, 2));

    let t = ok(&one(
        "j1: revolute { alpha: pi * pi, a: 2 * pi / pi, d: 1 + pi, theta: pi/2 + q }",
    ));
    let j = &t.joints[0];
    assert_eq!(j.alpha, Value::number(PI * PI));
    assert_eq!(
        j.a.pi_multiple, None,
        "division by an expression with pi is not exact"
    );
    assert_eq!(j.a.value, 2.0);
    assert_eq!(j.d.pi_multiple, None);
    assert_eq!(j.d.value, 1.0 + PI);
    assert_eq!(j.theta, pi(1, 2));

    // Overflowing exact arithmetic falls back to f64.
    let t = ok(&one(
        "j1: revolute { alpha: 1e30 * 1e30 * pi, a: 0.000000000000000000000000000001, d: 0, theta: q }",
    ));
    assert_eq!(t.joints[0].alpha.pi_multiple, None);
    assert!((t.joints[0].alpha.value / (1e60 * PI) - 1.0).abs() < 1e-12);
    assert_eq!(t.joints[0].a.value, 1e-30);

    let t = ok(&one(
        "j1: prismatic { alpha: 0, a: 0, d: 0.1 + q, theta: -pi, limits: [0, 500] mm }",
    ));
    let j = &t.joints[0];
    assert_eq!(j.kind, JointKind::Prismatic);
    assert_eq!(j.d.value, 0.1);
    assert_eq!(j.theta, pi(-1, 1));
    assert_eq!(j.limits.map(|l| (l.lower, l.upper)), Some((0.0, 0.5)));

    let t = ok(&one(
        "j1: prismatic { theta: 0, d: q, limits: [-0.5, 1] m, a: 0, alpha: 0 }",
    ));
    assert_eq!(
        t.joints[0].limits.map(|l| (l.lower, l.upper)),
        Some((-0.5, 1.0))
    );
    let t = ok(&one(
        "j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [-pi, pi/2] rad }",
    ));
    assert_eq!(
        t.joints[0].limits.map(|l| (l.lower, l.upper)),
        Some((-PI, PI / 2.0))
    );
}

#[test]
fn items_in_any_order_and_transforms() {
    let t = ok("arm B {
        joints: { j1: revolute { theta: q, d: 0, a: 1, alpha: 0 } },
        tool: trans_x(1) * trans_y(2) * trans_z(3),
        base: rot_x(-pi/4) * trans(0, 0, 0.1) * rot_z(pi),
        convention: modified
    }");
    assert_eq!(t.convention, Convention::Modified);
    let n = Value::number;
    let z = Value::ZERO;
    assert_eq!(
        t.base.factors,
        [
            Elementary::RotX(pi(-1, 4)),
            Elementary::Trans([z, z, n(0.1)]),
            Elementary::RotZ(pi(1, 1))
        ]
    );
    assert_eq!(
        t.tool.factors,
        [
            Elementary::Trans([n(1.0), z, z]),
            Elementary::Trans([z, n(2.0), z]),
            Elementary::Trans([z, z, n(3.0)])
        ]
    );
}

/// Line and column (1-based, in characters) of the first `token` after the end of the first
/// `after`.
fn at(src: &str, after: &str, token: &str) -> (usize, usize) {
    let start = src
        .find(after)
        .unwrap_or_else(|| panic!("`{after}` not in source"))
        + after.len();
    let i = src[start..]
        .find(token)
        .unwrap_or_else(|| panic!("`{token}` not after `{after}`"))
        + start;
    let before = &src[..i];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn errors(src: &str) -> Vec<TextError> {
    match parse_text(src) {
        Ok(t) => panic!("expected errors, parsed {t:?}\n{src}"),
        Err(TextErrors(e)) => e,
    }
}

/// The text has exactly the given errors: (text before the token, the token, message).
fn check(src: &str, expected: &[(&str, &str, &str)]) {
    let got = errors(src);
    let want: Vec<TextError> = expected
        .iter()
        .map(|(after, token, message)| {
            let (line, column) = at(src, after, token);
            TextError {
                line,
                column,
                message: (*message).to_owned(),
            }
        })
        .collect();
    let mut want_sorted = want.clone();
    want_sorted.sort_by_key(|e| (e.line, e.column));
    assert_eq!(
        got,
        want_sorted,
        "\n{src}\ngot:\n{}",
        TextErrors(got.clone())
    );
}

const REV: &str = "revolute { alpha: 0, a: 0, d: 0, theta: q }";

#[test]
fn missing_field() {
    let src = one("j1: revolute { alpha: 0, a: 0, theta: q }");
    check(&src, &[("", "j1", "joint `j1` is missing `d`")]);
    let src = one("j1: prismatic { d: q }");
    check(
        &src,
        &[
            ("", "j1", "joint `j1` is missing `alpha`"),
            ("", "j1", "joint `j1` is missing `a`"),
            ("", "j1", "joint `j1` is missing `theta`"),
        ],
    );
}

#[test]
fn unknown_and_duplicate_field() {
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, offset: 1, a: 2 }");
    check(
        &src,
        &[
            (
                "",
                "offset",
                "unknown field `offset` in joint `j1`: expected `alpha`, `a`, `d`, `theta` or \
                 `limits`",
            ),
            ("offset", "a:", "duplicate field `a` in joint `j1`"),
        ],
    );
    let src = one(
        "j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1] rad, limits: [0, 2] rad }",
    );
    check(
        &src,
        &[("rad", "limits", "duplicate field `limits` in joint `j1`")],
    );
}

#[test]
fn unknown_joint_kind() {
    let src = one("j1: rotary { alpha: 0, a: 0, d: 0, theta: q }");
    check(
        &src,
        &[(
            "",
            "rotary",
            "unknown joint kind `rotary`: expected `revolute` or `prismatic`",
        )],
    );
}

#[test]
fn convention() {
    let src = format!("arm A {{ convention: foo, joints: {{ j1: {REV} }} }}");
    check(
        &src,
        &[(
            "",
            "foo",
            "unknown convention `foo`: expected `standard` or `modified`",
        )],
    );
    let src = format!("arm A {{\n  joints: {{ j1: {REV} }}\n}}");
    check(
        &src,
        &[(
            "",
            "A",
            "arm `A` is missing `convention: standard` or `convention: modified` (the \
             convention is never guessed)",
        )],
    );
    let src = format!("arm A {{ convention: 3, joints: {{ j1: {REV} }} }}");
    check(
        &src,
        &[(
            "",
            "3",
            "expected a convention (`standard` or `modified`), found `3`",
        )],
    );
}

#[test]
fn limits() {
    let src = one("j2: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [311, 49] deg }");
    check(
        &src,
        &[(
            "",
            "[311",
            "limits are reversed: the lower limit 311 is greater than the upper limit 49",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1] }");
    check(
        &src,
        &[(
            "",
            "[0, 1]",
            "limits need a unit after `[lower, upper]`: `deg` or `rad`",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1] inch }");
    check(
        &src,
        &[("", "inch", "unknown unit `inch`: expected `deg` or `rad`")],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1] mm }");
    check(
        &src,
        &[(
            "",
            "mm",
            "unit `mm` is a length, but joint `j1` is revolute: use `deg` or `rad`",
        )],
    );
    let src = one("j1: prismatic { alpha: 0, a: 0, d: q, theta: 0, limits: [0, 1] deg }");
    check(
        &src,
        &[(
            "",
            "deg",
            "unit `deg` is an angle, but joint `j1` is prismatic: use `m` or `mm`",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1, 2] rad }");
    check(
        &src,
        &[(
            "",
            "[0, 1, 2]",
            "limits take two values, `[lower, upper]`, found 3",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [q, 1] rad }");
    check(&src, &[("[", "q", "`q` is not allowed in limits")]);
}

#[test]
fn zero_and_missing_joints() {
    check(
        "arm A { convention: standard, joints: {} }",
        &[("", "joints", "an arm needs at least one joint")],
    );
    check(
        "arm A { convention: standard }",
        &[("", "A", "arm `A` is missing `joints`")],
    );
}

#[test]
fn non_finite() {
    let src = one("j1: revolute { alpha: 1e999, a: 1/0, d: 1e308 * 10, theta: q }");
    check(
        &src,
        &[
            ("", "1e999", "number `1e999` is not finite"),
            ("", "1/0", "division by zero"),
            ("", "1e308", "the value is not a finite number"),
        ],
    );
    let src = one("j1: revolute { alpha: 0, a: 1 / (2 - 2), d: 0, theta: q }");
    check(&src, &[("", "1 /", "division by zero")]);
}

#[test]
fn duplicate_joint_name() {
    let src =
        format!("arm A {{ convention: standard, joints: {{ j1: {REV}, j2: {REV}, j1: {REV} }} }}");
    check(&src, &[("j2", "j1", "duplicate joint name `j1`")]);
}

#[test]
fn joint_variable() {
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: pi/2 }");
    check(
        &src,
        &[(
            "",
            "pi/2",
            "joint `j1` is revolute, so `theta` must contain the joint variable `q` (e.g. \
             `theta: q` or `theta: q + offset`)",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: q, theta: q }");
    check(
        &src,
        &[(
            "",
            "q",
            "`q` in the wrong column: joint `j1` is revolute, so its variable goes in `theta`, \
             not `d`",
        )],
    );
    let src = one("j1: prismatic { alpha: 0, a: 0, d: q, theta: q + 1 }");
    check(
        &src,
        &[(
            "theta",
            "q",
            "`q` in the wrong column: joint `j1` is prismatic, so its variable goes in `d`, \
             not `theta`",
        )],
    );
    let src = one("j1: revolute { alpha: q, a: 0, d: 0, theta: q }");
    check(
        &src,
        &[(
            "",
            "q",
            "`q` is not allowed in `alpha`: the joint variable goes in `theta` (revolute) or `d` \
             (prismatic)",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q + 1 + q }");
    check(
        &src,
        &[(
            "1 + ",
            "q",
            "`q` appears more than once: the joint variable enters once, as `q + offset`",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q*2 }");
    check(
        &src,
        &[(
            "",
            "q*2",
            "`q` cannot be multiplied or divided (`q*2` is not allowed): the joint variable \
             enters as `q + offset`",
        )],
    );
    let src = format!("arm A {{ convention: standard, base: rot_x(q), joints: {{ j1: {REV} }} }}");
    check(&src, &[("rot_x", "q", "`q` is not allowed in a transform")]);
}

#[test]
fn items() {
    let src = format!(
        "arm A {{ convention: standard, convention: modified, color: red, joints: {{ j1: {REV} }} }}"
    );
    check(
        &src,
        &[
            (
                "standard",
                "convention",
                "duplicate `convention`: it is already given above",
            ),
            (
                "",
                "color",
                "unknown item `color`: expected `convention`, `base`, `tool` or `joints`",
            ),
        ],
    );
    let src = format!("arm A {{ convention: standard, joints: {{ j1: {REV} }} }} extra");
    check(
        &src,
        &[("", "extra", "unexpected `extra` after the arm's table")],
    );
    let src = format!("arm A {{ convention standard, joints: {{ j1: {REV} }} }}");
    check(
        &src,
        &[(
            "",
            "standard",
            "expected `:` after `convention`, found `standard`",
        )],
    );
    let src = format!("arm A {{ convention: standard joints: {{ j1: {REV} }} }}");
    check(
        &src,
        &[("", "joints", "expected `,` between items, found `joints`")],
    );
}

#[test]
fn transforms() {
    let src = format!(
        "arm A {{ convention: standard, base: rot_w(1) * trans(1, 2), tool: rot_z(1, 2), \
         joints: {{ j1: {REV} }} }}"
    );
    check(
        &src,
        &[
            (
                "",
                "rot_w",
                "unknown transform `rot_w`: expected `rot_x`, `rot_y`, `rot_z`, `trans`, \
                 `trans_x`, `trans_y` or `trans_z`",
            ),
            (
                "",
                "trans(",
                "`trans` takes 3 values (x, y, z in metres), found 2",
            ),
            (
                "",
                "rot_z",
                "`rot_z` takes 1 value (an angle in radians), found 2",
            ),
        ],
    );
    let src = format!("arm A {{ convention: standard, base: rot_x, joints: {{ j1: {REV} }} }}");
    check(
        &src,
        &[("rot_x", ",", "expected `(` after `rot_x`, found `,`")],
    );
}

#[test]
fn names() {
    check(
        &format!("arm 42 {{ convention: standard, joints: {{ j1: {REV} }} }}"),
        &[(
            "",
            "42",
            "expected the arm's name (an identifier), found `42`",
        )],
    );
    check(
        &format!("arm struct {{ convention: standard, joints: {{ j1: {REV} }} }}"),
        &[(
            "",
            "struct",
            "`struct` is a Rust keyword and cannot name an arm",
        )],
    );
    check(
        &format!("arm A {{ convention: standard, joints: {{ fn: {REV} }} }}"),
        &[("", "fn", "`fn` is a Rust keyword and cannot name a joint")],
    );
    check(
        &format!("arm A {{ convention: standard, joints: {{ \"j1\": {REV} }} }}"),
        &[(
            "",
            "\"j1\"",
            "expected a joint name (an identifier), found `\"j1\"`",
        )],
    );
    check(
        &format!("robot A {{ convention: standard, joints: {{ j1: {REV} }} }}"),
        &[("", "robot", "expected `arm Name { ... }`, found `robot`")],
    );
}

#[test]
fn syntax() {
    let src = one("j1: revolute { alpha: 0, a: 0, d: 0, theta: q + x }");
    check(
        &src,
        &[(
            "",
            "x",
            "unknown name `x` in a value: expected a number, `pi` or `q`",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: 1f32, d: 0, theta: q }");
    check(
        &src,
        &[(
            "",
            "1f32",
            "number `1f32` has a type suffix `f32`: write plain numbers",
        )],
    );
    let src = one("j1: revolute { alpha: 0, a: , d: 0 }");
    check(
        &src,
        &[
            (
                "0, a:",
                ",",
                "expected a value (a number, `pi` or `q`), found `,`",
            ),
            ("", "j1", "joint `j1` is missing `theta`"),
        ],
    );
}

#[test]
fn several_errors_are_all_reported() {
    let src = "arm A {
    convention: standard,
    joints: {
        j1: revolute { alpha: pi/2, a: 0, theta: q },
        j2: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [10, 0] deg },
        j1: revolute { alpha: 0, a: 0, d: q, theta: q },
    },
}
";
    check(
        src,
        &[
            ("", "j1", "joint `j1` is missing `d`"),
            (
                "",
                "[10",
                "limits are reversed: the lower limit 10 is greater than the upper limit 0",
            ),
            ("j2", "j1", "duplicate joint name `j1`"),
            (
                "j1: revolute { alpha: 0, a: 0, d: ",
                "q",
                "`q` in the wrong column: joint `j1` is revolute, so its variable goes in \
                 `theta`, not `d`",
            ),
        ],
    );
}

#[test]
fn lex_errors_and_display() {
    let e = errors("arm A {\n  convention: standard,\n");
    assert_eq!(e.len(), 1);
    assert_eq!((e[0].line, e[0].column), (1, 7));
    assert!(e[0].message.starts_with("cannot read the table's tokens"));
    let e = TextErrors(vec![
        TextError {
            line: 1,
            column: 2,
            message: "a".into(),
        },
        TextError {
            line: 3,
            column: 4,
            message: "b".into(),
        },
    ]);
    assert_eq!(e.to_string(), "1:2: a\n3:4: b");
    let e = errors("");
    assert_eq!(
        e,
        [TextError {
            line: 1,
            column: 1,
            message: "empty table: expected `arm Name { ... }`".into()
        }]
    );
}

/// A tiny deterministic generator (no dependencies).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

#[test]
fn no_panics() {
    let mut rng = Lcg(0x5eed);
    // Random bytes.
    for _ in 0..300 {
        let len = rng.below(200);
        let bytes: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        let _ = parse_text(&String::from_utf8_lossy(&bytes));
    }
    // Random token soup from the grammar's vocabulary.
    let vocab = [
        "arm",
        "A",
        "{",
        "}",
        "(",
        ")",
        "[",
        "]",
        ",",
        ":",
        "*",
        "/",
        "+",
        "-",
        "convention",
        "standard",
        "modified",
        "base",
        "tool",
        "joints",
        "j1",
        "j2",
        "revolute",
        "prismatic",
        "alpha",
        "a",
        "d",
        "theta",
        "limits",
        "q",
        "pi",
        "0",
        "1",
        "0.5",
        "1e999",
        "1e-999",
        "170141183460469231731687303715884105727",
        "deg",
        "rad",
        "m",
        "mm",
        "rot_x",
        "trans",
        "trans_z",
        "fn",
        "r#x",
        "1u8",
        "\"s\"",
        "'c'",
        "_",
    ];
    for _ in 0..1000 {
        let n = rng.below(60);
        let words: Vec<&str> = (0..n).map(|_| vocab[rng.below(vocab.len())]).collect();
        let _ = parse_text(&words.join(" "));
    }
    // Mutations of a real table: deletions, duplications and insertions of characters.
    let base: Vec<char> = include_str!("tables/sample.dh").chars().collect();
    for _ in 0..500 {
        let mut s = base.clone();
        for _ in 0..1 + rng.below(4) {
            let i = rng.below(s.len());
            match rng.below(3) {
                0 if i < s.len() => {
                    s.remove(i);
                }
                1 => s.insert(
                    i,
                    "{}[]():,*+-/q0.e9"[..]
                        .chars()
                        .nth(rng.below(17))
                        .unwrap_or('x'),
                ),
                _ => {
                    if let Some(&c) = s.get(rng.below(s.len())) {
                        s.insert(i, c);
                    }
                }
            }
        }
        let text: String = s.into_iter().collect();
        if let Err(e) = parse_text(&text) {
            assert!(!e.0.is_empty());
            for e in &e.0 {
                assert!(e.line >= 1 && e.column >= 1 && !e.message.is_empty());
            }
        }
    }
    // Deep nesting and long chains.
    let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
    let _ = parse_text(&one(&format!(
        "j1: revolute {{ alpha: {deep}, a: 0, d: 0, theta: q }}"
    )));
    let neg = "-".repeat(5000);
    let _ = parse_text(&one(&format!(
        "j1: revolute {{ alpha: {neg}1, a: 0, d: 0, theta: q }}"
    )));
    let long = vec!["1"; 20000].join(" + ");
    let t = ok(&one(&format!(
        "j1: revolute {{ alpha: 0, a: {long}, d: 0, theta: q }}"
    )));
    assert_eq!(t.joints[0].a.value, 20000.0);
}

#[test]
fn macro_input() {
    use dh_codegen::parse::{parse_macro_input, parse_tokens};
    use quote::quote;

    let inline = parse_macro_input(quote! {
        arm Two {
            convention: standard,
            joints: {
                j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
                j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q, limits: [-90, 90] deg },
            },
        }
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(inline.file, None);
    assert_eq!(inline.table.dof(), 2);
    assert_eq!(inline.table.joints[1].a, Value::number(0.5));

    // Every mistake is its own error.
    let err = parse_tokens(quote! {
        arm Bad {
            convention: sideways,
            joints: { j1: revolute { alpha: 0, a: 0, theta: q }, j1: slider { } },
        }
    })
    .err()
    .map(|e| e.into_iter().map(|e| e.to_string()).collect::<Vec<_>>());
    assert_eq!(
        err,
        Some(vec![
            "unknown convention `sideways`: expected `standard` or `modified`".to_owned(),
            "joint `j1` is missing `d`".to_owned(),
            "unknown joint kind `slider`: expected `revolute` or `prismatic`".to_owned(),
            "joint `j1` is missing `alpha`".to_owned(),
            "joint `j1` is missing `a`".to_owned(),
            "joint `j1` is missing `d`".to_owned(),
            "joint `j1` is missing `theta`".to_owned(),
            "duplicate joint name `j1`".to_owned(),
        ])
    );

    // `file = "..."`, relative to CARGO_MANIFEST_DIR (set by cargo for tests too).
    let file = parse_macro_input(quote!(file = "tests/tables/sample.dh"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.table.name, "Sample");
    let path = file.file.unwrap_or_default();
    assert!(
        path.is_absolute() && path.ends_with("tests/tables/sample.dh"),
        "{}",
        path.display()
    );

    let err = parse_macro_input(quote!(file = "tests/tables/bad.dh"))
        .err()
        .map(|e| e.into_iter().map(|e| e.to_string()).collect::<Vec<_>>())
        .unwrap_or_default();
    assert_eq!(err.len(), 2, "{err:?}");
    assert!(err[0].ends_with("tests/tables/bad.dh:5:67: limits are reversed: the lower limit 200 is greater than the upper limit 100"), "{err:?}");
    assert!(
        err[1].ends_with("bad.dh:6:9: joint `j2` is missing `d`"),
        "{err:?}"
    );

    let err = parse_macro_input(quote!(file = "no_such.dh"))
        .err()
        .map(|e| e.to_string());
    assert!(err.is_some_and(|e| e.starts_with("cannot read `") && e.contains("no_such.dh")));
    let err = parse_macro_input(quote!(file = 3))
        .err()
        .map(|e| e.to_string());
    assert_eq!(err.as_deref(), Some("expected a string: `file = \"path\"`"));
    let err = parse_macro_input(quote!()).err().map(|e| e.to_string());
    assert_eq!(
        err.as_deref(),
        Some("empty table: expected `arm Name { ... }`")
    );
}
