//! dh-codegen: the dhkin kinematics compiler as a library.
//!
//! Pipeline: [`parse`] (one grammar, from macro tokens or from text) → [`model`] (the validated
//! table) → [`derive`](mod@derive) (kinematics as expressions in the [`sym`] engine) → [`lower`]
//! (a scheduled straight-line program with operation counts) → [`emit`] (Rust tokens).
//! Nothing here needs a compiler in the loop: the CLI derives and emits for any table at run time.
//!
//! The macro's whole job, [`expand`], as a library call: tokens of a table in, the arm's items
//! out (a malformed table gives `compile_error!` items instead, never a panic):
//!
//! ```
//! let table: proc_macro2::TokenStream = "
//!     arm Planar2 {
//!         convention: standard,
//!         joints: {
//!             j1: revolute { alpha: 0, a: 1.0, d: 0, theta: q },
//!             j2: revolute { alpha: 0, a: 0.5, d: 0, theta: q },
//!         },
//!     }"
//! .parse()
//! .unwrap();
//! let items = dh_codegen::expand(table).to_string();
//! assert!(items.contains("Planar2") && items.contains("fn fk_jacobian"));
//! assert!(!items.contains("compile_error"));
//!
//! let broken: proc_macro2::TokenStream = "arm Broken { convention: sideways }".parse().unwrap();
//! assert!(dh_codegen::expand(broken).to_string().contains("compile_error"));
//! ```

pub mod derive;
pub mod emit;
pub mod lower;
pub mod model;
pub mod parse;
pub mod poly;
pub mod report;
pub mod sym;

use proc_macro2::TokenStream;
use quote::quote;

pub use derive::{Derived, derive};
pub use emit::ArmPrograms;
pub use lower::{OpCounts, Program};
pub use model::DhTable;

/// The macro's whole job: tokens of `arm!(...)` in, the arm's items (or `compile_error!`s) out.
pub fn expand(input: TokenStream) -> TokenStream {
    match parse::parse_macro_input(input) {
        Ok(input) => {
            let items = compile(&input.table);
            // Make Cargo rebuild the invoking crate when the table file changes.
            let track = input.file.map(|path| {
                let path = path.to_string_lossy().into_owned();
                quote! { const _: &str = ::core::include_str!(#path); }
            });
            quote! { #items #track }
        }
        Err(err) => err.to_compile_error(),
    }
}

/// Derives, lowers and emits the items of one arm.
pub fn compile(table: &DhTable) -> TokenStream {
    let (_, analysis, programs) = derive_all(table);
    emit::arm_items(table, &programs, analysis.as_ref())
}

/// The derivations of `table` and their lowered programs: what `compile` emits, for tools
/// that report on it (the CLI's `derive` and `emit`). The singularity analysis is `None`
/// when its exact arithmetic overflowed; `det(J J^T)` is then derived numerically.
pub fn derive_all(table: &DhTable) -> (Derived, Option<derive::singular::Analysis>, ArmPrograms) {
    let mut derived = derive(table);
    let analysis = derive::singular::analyse(table).ok();
    let predicates = derive::predicates::build(&mut derived, analysis.as_ref());
    let programs = ArmPrograms::new(&derived, &predicates);
    (derived, analysis, programs)
}
