//! Independent numerics for checking the generated kinematics: proptest strategies, central
//! differences and forward-mode dual numbers, and the property checks of an arm known only at
//! run time ([`checks`], what `dhkin verify` runs) and whether two descriptions are the same arm
//! ([`same_arm`], `dhkin verify --against`). The tests live in `tests/`.

pub mod checks;
pub mod numeric;
pub mod same_arm;
pub mod strategies;
pub mod suite;

pub use generated_kin::dual::Dual;

// The suite's expansion reaches proptest through this crate, so a user's test file needs no
// proptest dependency of its own.
#[doc(hidden)]
pub use proptest as __proptest;

/// The property suite of a generated arm, in one line of a test file: a module of tests (named
/// `suite`, or `module = NAME`) checking [`suite`](mod@crate::suite)'s properties, each on `cases` configurations
/// (default 64, or `PROPTEST_CASES`), minus those named in `skip`.
///
/// ```
/// // tests/properties.rs of your crate (the path is relative to its Cargo.toml):
/// generated_kin::arm!(file = "arms/scara.dh");
///
/// verify::suite!(Scara);
/// verify::suite!(Scara, module = scara_short, cases = 16, skip = [ik_round_trip]);
///
/// // `cargo test` runs the modules' tests; each property is also a function of
/// // `verify::suite`, callable on one configuration (this example is not built as a test, so
/// // it calls one):
/// # fn main() {
/// let q = [0.3, -0.4, 0.05, 1.2];
/// assert!(verify::suite::jacobian_equals_dual_numbers::<Scara, 4>(&q).is_ok());
/// # }
/// ```
///
/// Configurations: anywhere (`|q| <= 4 pi`), within and at the joint limits, and on the
/// derived singular set (each condition driven to zero). A failure names the property and
/// proptest's shrunk configuration. A name in `skip` that is not a property fails the suite's
/// `skip_names_are_properties` test.
#[macro_export]
macro_rules! suite {
    ($arm:ident $(, module = $module:ident)? $(, cases = $cases:expr)? $(, skip = [$($skip:ident),* $(,)?])? $(,)?) => {
        $crate::suite!(@module [$($module)? suite] $arm [$($cases,)? 64] [$($($skip)*)?]);
    };
    (@module [$module:ident $($_default:ident)?] $arm:ident [$cases:expr $(, $_dc:expr)?] [$($skip:ident)*]) => {
        $crate::suite!(@expand $module $arm ($cases) [$($skip)*]);
    };
    (@expand $module:ident $arm:ident ($cases:expr) [$($skip:ident)*]) => {
        #[cfg(test)]
        mod $module {
            use super::$arm;
            use $crate::__proptest::prelude::*;
            use $crate::suite as s;

            const N: usize = $arm::DOF;
            const SKIP: &[&str] = &[$(stringify!($skip)),*];

            fn skipped(property: &str) -> bool {
                SKIP.contains(&property)
            }

            fn cases() -> u32 {
                $crate::strategies::cases($cases)
            }

            fn factors(q: &[f64; N]) -> Vec<$crate::Dual<N>> {
                $arm::singularity(&$crate::Dual::<N>::seed(q)).factors.to_vec()
            }

            #[test]
            fn skip_names_are_properties() {
                for name in SKIP {
                    assert!(s::PROPERTIES.contains(name), "skip: `{name}` is not a property of the suite (one of {:?})", s::PROPERTIES);
                }
            }

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(cases()))]

                #[test]
                fn fk_and_jacobian_equal_the_generic_chain(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("fk_and_jacobian_equal_the_generic_chain") {
                        s::fk_and_jacobian_equal_the_generic_chain(&$arm, &$arm::CHAIN, &q)?;
                    }
                }

                #[test]
                fn lane_and_scalar_forms_agree(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("lane_and_scalar_forms_agree") {
                        s::lane_and_scalar_forms_agree(&$arm, &q)?;
                    }
                }

                #[test]
                fn jacobian_equals_central_differences(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("jacobian_equals_central_differences") {
                        s::jacobian_equals_central_differences::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn jacobian_equals_dual_numbers(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("jacobian_equals_dual_numbers") {
                        s::jacobian_equals_dual_numbers::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn fk_jacobian_equals_fk_and_jacobian(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("fk_jacobian_equals_fk_and_jacobian") {
                        s::fk_jacobian_equals_fk_and_jacobian::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn rotation_is_orthonormal(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("rotation_is_orthonormal") {
                        s::rotation_is_orthonormal::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn f32_agrees_with_f64(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("f32_agrees_with_f64") {
                        s::f32_agrees_with_f64::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn det_jjt_equals_numeric_determinant(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("det_jjt_equals_numeric_determinant") {
                        s::det_jjt_equals_numeric_determinant::<$arm, N>(&q)?;
                    }
                }

                #[test]
                fn each_condition_loses_rank(q0 in $crate::strategies::any_config::<N>(), which in 0usize..64) {
                    if !skipped("each_condition_loses_rank") {
                        s::each_condition_loses_rank(&$arm, factors, q0, which)?;
                    }
                }

                #[test]
                fn full_rank_away_from_conditions(q in s::configurations($arm::CHAIN.limits())) {
                    if !skipped("full_rank_away_from_conditions") {
                        s::full_rank_away_from_conditions(&$arm, &q)?;
                    }
                }

                #[test]
                fn ik_round_trip(q in $crate::strategies::config_in_limits::<N>($arm::CHAIN.limits())) {
                    if !skipped("ik_round_trip") {
                        // Built once a test run, not once a case.
                        static PLAN: std::sync::OnceLock<Option<$crate::suite::Plan<N>>> = std::sync::OnceLock::new();
                        let plan = PLAN.get_or_init(|| s::plan(&$arm::CHAIN));
                        s::ik_round_trip(&$arm, plan.as_ref(), &q)?;
                    }
                }
            }
        }
    };
}
