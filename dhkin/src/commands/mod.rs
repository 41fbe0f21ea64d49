//! The commands, one module each, with their clap arguments and help texts beside them. Each
//! `run` takes its arguments and the output; the shared pieces (where arms and joint values
//! come from, batch input, output formats, errors, figures) are the crate's other modules,
//! which never import a command.

pub mod bench;
pub mod derive;
pub mod emit;
pub mod eval;
pub mod ik;
pub mod reproduce;
pub mod singularity;
pub mod verify;
