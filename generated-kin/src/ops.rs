//! Operation counts of emitted functions, as the macro measured them.

// Defined in `dh-core`, shared with the compiler that counts.
#[doc(inline)]
pub use dh_core::OpCounts;
