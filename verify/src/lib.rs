//! Independent numerics for checking the generated kinematics: proptest strategies, central
//! differences and forward-mode dual numbers, and the property checks of an arm known only at
//! run time ([`checks`], what `dhkin verify` runs) and whether two descriptions are the same arm
//! ([`same_arm`], `dhkin verify --against`). The tests live in `tests/`.

pub mod checks;
pub mod numeric;
pub mod same_arm;
pub mod strategies;

pub use generated_kin::dual::Dual;
