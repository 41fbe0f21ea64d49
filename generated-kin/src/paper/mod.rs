//! The paper's experiments (Wang, Zhou, Zhong and Chen, *Sensors* 2022, 22, 1239) on the JACO2,
//! behind the non-default feature `paper`: what `dhkin reproduce`, the benches and the tests
//! run, kept out of the solver modules so that a user of the library does not compile them.
//!
//! - [`exp41`]: experiment 4.1, inverse kinematics along a line, analytic (Algorithm 1) and
//!   numerical (Algorithm 2), with the per-point errors and solve times.
//! - [`exp42`]: experiment 4.2, singularity avoidance along a vertical line with every strategy
//!   of [`crate::avoid`], logs and summary rows.
//!
//! The JACO2's home configuration, where both start, is [`crate::arms::JACO2_HOME_DEG`].

pub mod exp41;
pub mod exp42;

pub use exp41::{Experiment41, Experiment41Config, Method41, experiment_4_1};
pub use exp42::{
    Experiment42, Experiment42Config, ExperimentError, KINOVA_SPEED_LIMITS, StrategyRun, Summary,
    experiment_path, run_experiment_4_2, singular_class,
};
