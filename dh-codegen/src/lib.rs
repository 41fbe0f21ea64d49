//! dh-codegen: the dhkin kinematics compiler as a library.
//!
//! Pipeline: [`parse`] (one grammar, from macro tokens or from text) → [`model`] (the validated
//! table) → [`derive`] (kinematics as expressions in the [`sym`] engine) → [`lower`]
//! (a scheduled straight-line program with operation counts) → [`emit`] (Rust tokens).
//! Nothing here needs a compiler in the loop: the CLI derives and emits for any table at run time.

pub mod model;
pub mod parse;

use proc_macro2::TokenStream;

pub use model::DhTable;

/// The macro's whole job: tokens of `arm!(...)` in, the arm's items (or `compile_error!`s) out.
pub fn expand(input: TokenStream) -> TokenStream {
    match parse::parse_macro_input(input) {
        Ok(table) => emit_arm(&table),
        Err(err) => err.to_compile_error(),
    }
}

/// The items the macro generates for a table.
pub fn emit_arm(_table: &DhTable) -> TokenStream {
    TokenStream::new()
}
