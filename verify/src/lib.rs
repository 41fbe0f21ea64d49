//! Independent numerics for checking the generated kinematics: proptest strategies,
//! central differences and forward-mode dual numbers.
