//! Placeholder: the table grammar (being written).
use crate::model::DhTable;
use proc_macro2::TokenStream;
/// Parses the macro's input.
pub fn parse_macro_input(input: TokenStream) -> syn::Result<DhTable> {
    Err(syn::Error::new(proc_macro2::Span::call_site(), format!("not yet: {input}")))
}
