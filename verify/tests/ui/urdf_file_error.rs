// Errors in a URDF file: reported at the path, as `file:line:column: message`.
// trybuild builds this test in its own project, target/tests/trybuild/verify, which is the
// CARGO_MANIFEST_DIR the path is relative to.
generated_kin::arm!(urdf = "../../../../verify/tests/ui/bad_robot.urdf", name = Bad);

fn main() {}
