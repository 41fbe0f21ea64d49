//! The bundled arms, generated at compile time from the tables in this crate's `arms/` folder.
//!
//! [`bundled_arms!`](crate::bundled_arms) holds the one list of them; this module, the CLI's
//! `--arm` values and every match on them are generated from it. Adding a bundled arm is one
//! table file in `generated-kin/arms/` and one line in that list. (An arm of your own needs
//! no list: `generated_kin::arm!(file = "...")` in any crate, the path relative to that crate's
//! `Cargo.toml`.)
//!
//! Besides the items `arm!` emits, each bundled arm has `TABLE_FILE` (the table's path in this
//! crate, such as `arms/jaco2.dh`) and `TABLE_TEXT` (the table's text, carried in the binary
//! of whoever uses it, so a program can show or re-derive the table from any directory).

/// The one list of bundled arms: passes it to the macro `$callback`, which receives
///
/// ```text
/// $( Type, joints, "cli-name", "arms/file.dh"; )*
/// ```
///
/// one line per arm: the generated type (in [`generated_kin::arms`](crate::arms)), its number
/// of joints (a literal token, so a callback can match on it; checked against the type's `DOF`
/// at compile time), its name on the command line (`--arm`) and its table file, relative to
/// `generated-kin/Cargo.toml`. A callback that does not need a field ignores it; a callback
/// is a `macro_rules!` in the caller's scope:
///
/// ```
/// macro_rules! names {
///     ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => { [$($name),*] };
/// }
/// assert_eq!(generated_kin::bundled_arms!(names), ["jaco2", "puma560", "panda", "ur5", "iiwa14"]);
/// ```
#[macro_export]
macro_rules! bundled_arms {
    ($callback:ident) => {
        $callback! {
            Jaco2, 7, "jaco2", "arms/jaco2.dh";
            Puma560, 6, "puma560", "arms/puma560.dh";
            Panda, 7, "panda", "arms/panda.dh";
            Ur5, 6, "ur5", "arms/ur5.dh";
            Iiwa14, 7, "iiwa14", "arms/iiwa14.dh";
        }
    };
}

/// Generates the bundled arms from the list: `arm!` on each table file, then the table's
/// path and text beside the generated items.
macro_rules! generate_arms {
    ($($arm:ident, $dof:tt, $name:literal, $file:tt;)*) => {
        $(
            crate::arm!(file = $file);

            impl $arm {
                /// The table's path in `generated-kin` (the list in [`crate::bundled_arms`]).
                pub const TABLE_FILE: &'static str = $file;
                /// The table's text.
                pub const TABLE_TEXT: &'static str =
                    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/", $file));
            }

            // The list's joint count is the table's.
            const _: () = assert!($arm::DOF == $dof);
        )*
    };
}

crate::bundled_arms!(generate_arms);

/// The JACO2's home configuration of the paper (Wang et al. 2022), degrees: the start of its
/// experiments and `dhkin ik`'s default seed for the JACO2.
pub const JACO2_HOME_DEG: [f64; 7] = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14];

/// [`JACO2_HOME_DEG`] in radians.
pub fn jaco2_home() -> [f64; 7] {
    JACO2_HOME_DEG.map(f64::to_radians)
}
