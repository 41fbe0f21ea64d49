//! The compiler's front door: one arm through every stage, from a D-H table ([`compile`]) or
//! from any general joint chain ([`compile_chain`], a URDF's), and the macro's token-to-token
//! wrapper around it ([`expand`]).

use proc_macro2::TokenStream;
use quote::quote;

use crate::derive::singular::{self, Analysis};
use crate::derive::{derive_chain, predicates};
use crate::joints::JointChain;
use crate::lanes::ArmLanes;
use crate::lower::{ArmCounts, ArmPrograms};
use crate::model::DhTable;
use crate::urdf::{Snapped, UrdfChain};
use crate::{emit, parse};

/// One arm, compiled: what `arm!` emits for it, before it is turned into tokens.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// The general joint chain compiled (a table's lowering, or the chain given).
    pub chain: JointChain,
    /// The D-H table, when the arm came from one: emitted as `TABLE` beside `CHAIN`, and the
    /// analysis names its constants and frames as the D-H literature does.
    pub table: Option<DhTable>,
    /// The singularity analysis; `None` when its exact arithmetic overflowed (`det(J J^T)` is
    /// then derived numerically, without factored predicates).
    pub analysis: Option<Analysis>,
    /// The lowered `fk`, `jacobian`, `fk_jacobian` and `singularity`.
    pub programs: ArmPrograms,
    /// The values a URDF source had snapped to exact ones ([`crate::urdf::Snap`]), listed in
    /// the generated docs and by `dhkin derive`; empty for any other source.
    pub snapped: Vec<Snapped>,
    /// Where a URDF arm came from (named in its generated docs); `None` for any other source.
    pub urdf: Option<UrdfSource>,
    /// The lane form of `fk`, `jacobian` and `fk_jacobian` (the `f64` code of AVX2 targets).
    pub lanes: ArmLanes,
}

/// The file and links a URDF arm was taken from.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfSource {
    /// The file as its user wrote it (`None` when the caller had only the text).
    pub file: Option<String>,
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
}

/// Derives, analyses and lowers `table` (through its general chain). Total: every validated
/// table compiles.
pub fn compile(table: &DhTable) -> Compiled {
    let chain = JointChain::from_dh(table);
    let analysis = singular::analyse(table).ok();
    finish(chain, Some(table.clone()), analysis)
}

/// Derives, analyses and lowers a general joint chain (one that no D-H table wrote: a URDF's,
/// or one built directly), as [`compile`] does a table's. Total.
pub fn compile_chain(chain: &JointChain) -> Compiled {
    let analysis = singular::analyse_chain(chain).ok();
    finish(chain.clone(), None, analysis)
}

/// Compiles a URDF's chain ([`crate::urdf::Urdf::chain`]) as [`compile_chain`] does, keeping
/// the list of snapped values.
pub fn compile_urdf(urdf: &UrdfChain) -> Compiled {
    Compiled {
        snapped: urdf.snapped.clone(),
        urdf: Some(UrdfSource {
            file: None,
            base: urdf.base.clone(),
            tip: urdf.tip.clone(),
        }),
        ..compile_chain(&urdf.chain)
    }
}

fn finish(chain: JointChain, table: Option<DhTable>, analysis: Option<Analysis>) -> Compiled {
    let mut derived = derive_chain(&chain);
    let predicates = predicates::build(&mut derived, analysis.as_ref());
    let programs = ArmPrograms::new(&derived, &predicates);
    let lanes = ArmLanes::new(&chain);
    Compiled {
        chain,
        table,
        analysis,
        programs,
        snapped: Vec::new(),
        urdf: None,
        lanes,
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
        let structure = crate::geometry::Structure::of_chain(&self.chain);
        emit::arm_items(
            &self.chain,
            self.table.as_ref(),
            &self.programs,
            &self.lanes,
            self.analysis.as_ref(),
            &structure,
            self.urdf
                .as_ref()
                .map(|source| (source, self.snapped.as_slice())),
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
    let (compiled, file) = match parse::parse_macro_source(input) {
        Ok(parse::MacroSource::Table(input)) => (compile(&input.table), input.file),
        Ok(parse::MacroSource::Urdf(input)) => {
            let mut compiled = compile_urdf(&input.chain);
            if let Some(source) = &mut compiled.urdf {
                source.file = Some(input.written);
            }
            (compiled, Some(input.file))
        }
        Err(err) => return err.to_compile_error(),
    };
    let items = compiled.tokens();
    // Make Cargo rebuild the invoking crate when the source file changes.
    let track = file.map(|path| {
        let path = path.to_string_lossy().into_owned();
        quote! { const _: &str = ::core::include_str!(#path); }
    });
    quote! { #items #track }
}
