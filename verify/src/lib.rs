//! Independent numerics for checking the generated kinematics: proptest strategies, central
//! differences and forward-mode dual numbers. The tests live in `tests/`.

pub mod numeric;
pub mod strategies;

pub use generated_kin::dual::Dual;
