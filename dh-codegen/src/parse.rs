//! The table grammar, read from a token stream (the `arm!` macro) or from text (files, the
//! CLI). One grammar, one set of messages; every mistake is reported, each at its token.
//!
//! ```text
//! arm Jaco2 {
//!     convention: standard,            // or modified; required
//!     base: rot_y(pi),                 // optional; factors joined by `*`
//!     tool: rot_z(pi/2) * trans(0, 0, 0.1),
//!     joints: {
//!         j1: revolute { alpha: pi/2, a: 0, d: -0.2755, theta: q },
//!         j2: revolute { alpha: pi/2, a: 0, d: 0, theta: q, limits: [49, 311] deg },
//!         j3: prismatic { alpha: 0, a: 0, d: q + 0.1, theta: pi/2, limits: [0, 500] mm },
//!     },
//! }
//! ```
//!
//! Numbers are kept exact as `r0 + r1*pi` (rationals), so `pi/2` and `90*pi/180` become exact
//! multiples of pi in the model.

mod check;
mod cursor;
mod table;
mod urdf_input;
mod value;

pub use urdf_input::UrdfInput;

use crate::model::DhTable;
use proc_macro2::{Span, TokenStream, TokenTree};
use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

/// What `arm!` was given: the table, and the file it came from (absolute path), if any.
#[derive(Debug, Clone)]
pub struct MacroInput {
    /// The parsed table.
    pub table: DhTable,
    /// The file of a `file = "..."` invocation, absolute.
    pub file: Option<PathBuf>,
}

/// Parses the macro's input: either an inline table (`arm Name { ... }`) or `file = "path"`,
/// the path relative to the invoking crate's directory (env var CARGO_MANIFEST_DIR at macro
/// expansion time).
pub fn parse_macro_input(input: TokenStream) -> syn::Result<MacroInput> {
    let toks = cursor::Cursor::tokens_of(input.clone());
    match toks.as_slice() {
        [TokenTree::Ident(id), rest @ ..] if id == "file" => parse_file_input(id.span(), rest),
        _ => Ok(MacroInput {
            table: parse_tokens(input)?,
            file: None,
        }),
    }
}

/// What `arm!` was given, of either source.
#[derive(Debug, Clone)]
pub enum MacroSource {
    /// A table, inline or `file = "..."`.
    Table(MacroInput),
    /// `urdf = "...", ...`.
    Urdf(Box<UrdfInput>),
}

/// Parses the macro's input of either source: `urdf = "path/robot.urdf"` with the options
/// `base = "link"`, `tip = "link"`, `name = TypeName` (required) and `snap = 1e-9` or
/// `snap = off` (any order after `urdf`, comma-separated; the path relative to the invoking
/// crate's directory), or a table as [`parse_macro_input`] reads it.
pub fn parse_macro_source(input: TokenStream) -> syn::Result<MacroSource> {
    let toks = cursor::Cursor::tokens_of(input.clone());
    match toks.first() {
        Some(TokenTree::Ident(id)) if id == "urdf" => {
            urdf_input::parse_urdf_input(&toks).map(|u| MacroSource::Urdf(Box::new(u)))
        }
        _ => parse_macro_input(input).map(MacroSource::Table),
    }
}

/// `file = "path"`.
fn parse_file_input(file_span: Span, rest: &[TokenTree]) -> syn::Result<MacroInput> {
    let lit = match rest {
        [TokenTree::Punct(eq), TokenTree::Literal(lit), tail @ ..] if eq.as_char() == '=' => {
            let tail = match tail {
                [TokenTree::Punct(p)] if p.as_char() == ',' => &[],
                _ => tail,
            };
            if let Some(t) = tail.first() {
                return Err(syn::Error::new(
                    t.span(),
                    "unexpected tokens after `file = \"...\"`",
                ));
            }
            match syn::Lit::new(lit.clone()) {
                syn::Lit::Str(s) => s,
                _ => {
                    return Err(syn::Error::new(
                        lit.span(),
                        "expected a string: `file = \"path\"`",
                    ));
                }
            }
        }
        _ => {
            let span = rest.first().map_or(file_span, TokenTree::span);
            return Err(syn::Error::new(span, "expected `file = \"path\"`"));
        }
    };
    let span = lit.span();
    let rel = PathBuf::from(lit.value());
    let path = match std::env::var_os("CARGO_MANIFEST_DIR") {
        Some(dir) => PathBuf::from(dir).join(&rel),
        None => rel,
    };
    let src = std::fs::read_to_string(&path)
        .map_err(|e| syn::Error::new(span, format!("cannot read `{}`: {e}", path.display())))?;
    let path = std::fs::canonicalize(&path).unwrap_or(path);
    match parse_text(&src) {
        Ok(mut table) => {
            respan(&mut table, span);
            Ok(MacroInput {
                table,
                file: Some(path),
            })
        }
        Err(errs) => {
            let mut all: Option<syn::Error> = None;
            for e in errs.0 {
                let e = syn::Error::new(
                    span,
                    format!("{}:{}:{}: {}", path.display(), e.line, e.column, e.message),
                );
                match &mut all {
                    Some(a) => a.combine(e),
                    None => all = Some(e),
                }
            }
            Err(all.unwrap_or_else(|| syn::Error::new(span, "invalid table")))
        }
    }
}

/// Replaces every span in the table (they came from a text parse and must not meet the
/// compiler's tokens).
fn respan(table: &mut DhTable, span: Span) {
    table.name_span = span;
    for j in &mut table.joints {
        j.span = span;
        if let Some(l) = &mut j.limits {
            l.span = span;
        }
    }
}

/// Parses a table from tokens (the inline form). All errors are collected and combined
/// ([`syn::Error::combine`]), not fail-fast.
pub fn parse_tokens(input: TokenStream) -> syn::Result<DhTable> {
    table::parse_table(input)
}

/// One error of a text parse, at a 1-based line and column.
#[derive(Debug, Clone, PartialEq)]
pub struct TextError {
    /// Line, from 1.
    pub line: usize,
    /// Column (in characters), from 1.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// All errors of a text parse, by position.
#[derive(Debug, Clone, PartialEq)]
pub struct TextErrors(pub Vec<TextError>);

impl fmt::Display for TextError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl fmt::Display for TextErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for TextError {}
impl std::error::Error for TextErrors {}

/// Uses proc-macro2's own lexer (with real line/column information) while alive, even inside
/// a proc macro; restores the compiler's implementation when dropped (also on unwinding).
struct ForceFallback;

impl ForceFallback {
    fn new() -> Self {
        proc_macro2::fallback::force();
        ForceFallback
    }
}

impl Drop for ForceFallback {
    fn drop(&mut self) {
        proc_macro2::fallback::unforce();
    }
}

fn position(span: Span, message: String) -> TextError {
    let lc = span.start();
    TextError {
        line: lc.line.max(1),
        column: lc.column + 1,
        message,
    }
}

/// Parses a table from text (files, the CLI). Errors carry 1-based line and column.
///
/// The table's spans point into this text (they are proc-macro2's own spans, usable outside
/// a proc macro only).
pub fn parse_text(src: &str) -> Result<DhTable, TextErrors> {
    let _fallback = ForceFallback::new();
    let tokens = match TokenStream::from_str(src) {
        Ok(t) => t,
        Err(e) => {
            let message = "cannot read the table's tokens: unbalanced delimiter, unterminated \
                           string or comment, or a character that is not a Rust token"
                .to_owned();
            return Err(TextErrors(vec![position(e.span(), message)]));
        }
    };
    parse_tokens(tokens).map_err(|err| {
        let mut errs: Vec<TextError> = err
            .into_iter()
            .map(|e| position(e.span(), e.to_string()))
            .collect();
        errs.sort_by_key(|e| (e.line, e.column));
        TextErrors(errs)
    })
}
