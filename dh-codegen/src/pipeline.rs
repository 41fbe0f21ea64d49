//! The compiler's front door: one table through every stage ([`compile`]), and the macro's
//! token-to-token wrapper around it ([`expand`]).

use proc_macro2::TokenStream;
use quote::quote;

use crate::derive::singular::{self, Analysis};
use crate::derive::{derive, predicates};
use crate::joints::JointChain;
use crate::lanes::ArmLanes;
use crate::lower::{ArmCounts, ArmPrograms};
use crate::model::DhTable;
use crate::{emit, parse};

/// One table, compiled: what `arm!` emits for it, before it is turned into tokens.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// The table compiled.
    pub table: DhTable,
    /// The singularity analysis; `None` when its exact arithmetic overflowed (`det(J J^T)` is
    /// then derived numerically, without factored predicates).
    pub analysis: Option<Analysis>,
    /// The lowered `fk`, `jacobian`, `fk_jacobian` and `singularity`.
    pub programs: ArmPrograms,
    /// The lane form of `fk`, `jacobian` and `fk_jacobian` (the `f64` code of AVX2 targets).
    pub lanes: ArmLanes,
}

/// Derives, analyses and lowers `table`. Total: every validated table compiles.
pub fn compile(table: &DhTable) -> Compiled {
    let mut derived = derive(table);
    let analysis = singular::analyse(table).ok();
    let predicates = predicates::build(&mut derived, analysis.as_ref());
    let programs = ArmPrograms::new(&derived, &predicates);
    Compiled {
        table: table.clone(),
        analysis,
        programs,
        lanes: ArmLanes::new(&JointChain::from_dh(table)),
    }
}

impl Compiled {
    /// The operation counts of the four emitted functions.
    pub fn counts(&self) -> ArmCounts {
        self.programs.counts()
    }

    /// The items `arm!` generates: the arm type, its inherent functions and constants, and
    /// its trait implementations.
    pub fn tokens(&self) -> TokenStream {
        let structure = crate::geometry::Structure::of_table(&self.table);
        emit::arm_items(
            &self.table,
            &self.programs,
            &self.lanes,
            self.analysis.as_ref(),
            &structure,
        )
    }

    /// [`Compiled::tokens`] as formatted Rust source (what `dhkin emit` prints and the
    /// snapshot tests compare). An `Err` would mean the emitter produced tokens that are not
    /// a Rust file: a bug of the emitter, reported rather than panicked on.
    #[cfg(feature = "pretty")]
    pub fn source(&self) -> Result<String, syn::Error> {
        let file = syn::parse2::<syn::File>(self.tokens())?;
        Ok(prettyplease::unparse(&file))
    }
}

/// The macro's whole job: tokens of `arm!(...)` in, the arm's items (or `compile_error!`s) out.
pub fn expand(input: TokenStream) -> TokenStream {
    match parse::parse_macro_input(input) {
        Ok(input) => {
            let items = compile(&input.table).tokens();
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
