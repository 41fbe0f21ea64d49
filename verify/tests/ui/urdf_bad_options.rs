// Mistakes in the options of `arm!(urdf = ...)`: each at its token.
generated_kin::arm!(
    urdf = "../../../../dh-codegen/tests/urdf/ur5_robot.urdf",
    base = "base_link",
    colour = "red",
    tip = "tool0",
    tip = "wrist_3_link",
    snap = loose,
    name = UrBad
);

generated_kin::arm!(
    urdf = "../../../../dh-codegen/tests/urdf/ur5_robot.urdf",
    tip = "tool0"
);

fn main() {}
