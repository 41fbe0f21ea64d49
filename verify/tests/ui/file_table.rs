// Errors in a table file: reported at the path, as `file:line:column: message`.
// trybuild builds this test in its own project, target/tests/trybuild/verify, which is the
// CARGO_MANIFEST_DIR the path is relative to.
generated_kin::arm!(file = "../../../../verify/tests/ui/bad_table.dh");

fn main() {}
