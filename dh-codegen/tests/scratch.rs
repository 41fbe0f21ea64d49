#[test]
fn scratch() {
    let cases = [
        "",
        "arm",
        "arm Foo",
        "arm Foo {",
        "arm Foo { convention: standard, joints: { j1: revolute { alpha: 0, a: 0, d: 0, theta: q } } } x",
        "arm Foo { convention: foo, joints: {} }",
        "arm fn { joints: { j1: rotary { alpha: q, a: 1/0, d: 1e999, theta: q*2, limits: [3, 1] deg, beta: 1 } } }",
        "arm Foo { convention: standard, base: rot_q(1) * trans(1, 2), tool: rot_z(pi/2) * , joints: { j1: revolute { alpha: 0, a: 0, d: q, theta: q + q }, j1: prismatic { alpha: 0, a: 0, d: 0, theta: q, limits: [0, 1] deg } } }",
        "arm Foo { convention: standard, joints: { j1: revolute { alpha: 0, a: 0, d: 0, theta: -q, limits: [0 1] rad }, j2: revolute { a: 0, theta: q, limits: [0, 1] }, 3: revolute {} } }",
        "arm Foo { convention: standard, convention: modified, extra: 1, joints: { j1: revolute { alpha: pi*pi, a: (1, d: 0, theta: q } } }",
        "arm Foo { convention: standard, joints: { j1: revolute { alpha: 0, a: 0, d: 0, theta: q, limits: [q, 1] rad, limits: [0, 1] rad } } }",
    ];
    for c in cases {
        println!("=== {c}");
        match dh_codegen::parse::parse_text(c) {
            Ok(t) => println!("OK {t:?}"),
            Err(e) => println!("{e}"),
        }
    }
}
