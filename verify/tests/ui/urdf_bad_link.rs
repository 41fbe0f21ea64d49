// A tip that the URDF does not have, and a snap tolerance out of range (at its value).
generated_kin::arm!(
    urdf = "../../../../dh-codegen/tests/urdf/ur5_robot.urdf",
    tip = "hand",
    name = NoHand
);

generated_kin::arm!(
    urdf = "../../../../dh-codegen/tests/urdf/ur5_robot.urdf",
    tip = "tool0",
    snap = 0.5,
    name = Loose
);

fn main() {}
