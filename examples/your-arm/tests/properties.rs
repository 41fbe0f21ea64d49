//! The property suite on the arm (`cargo test`): FK against the generic chain, the Jacobian
//! against central differences and dual numbers, the predicates against the SVD, the
//! closed-form IK round trip, ...

use your_arm::Irb120;

verify::suite!(Irb120);
