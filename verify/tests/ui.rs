//! Compile-fail tests of `arm!`: every mistake in a table is a compile error at its token.
//! Regenerate the expected output with `TRYBUILD=overwrite cargo test -p verify --test ui`.

#[test]
fn ui() {
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
