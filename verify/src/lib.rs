//! Independent numerics for checking the generated kinematics: proptest strategies, central
//! differences and forward-mode dual numbers. The tests live in `tests/`.

pub mod dual;
pub mod numeric;
pub mod strategies;

pub use dual::Dual;
