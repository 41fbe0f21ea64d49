//! Your arm: one table file, one line of Rust. `Irb120` gets `fk`, `jacobian`, `fk_jacobian`,
//! the singularity predicates and, as its geometry allows, the closed-form `ik`.

generated_kin::arm!(file = "arms/irb120.dh");
