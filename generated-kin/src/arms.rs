//! The bundled arms, generated at compile time from the tables in the workspace's `arms/`.
//!
//! Adding an arm is one table file and one line here (or in any crate: paths are relative to
//! the invoking crate's `Cargo.toml`).

crate::arm!(file = "../arms/jaco2.dh");
crate::arm!(file = "../arms/puma560.dh");
crate::arm!(file = "../arms/panda.dh");
