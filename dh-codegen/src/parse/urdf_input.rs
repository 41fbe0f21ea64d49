//! `arm!(urdf = "path", base = "link", tip = "link", name = Name, snap = 1e-9 | off)`: the
//! macro's URDF options, read into a lowered chain. Each mistake is an error at its token; a
//! mistake of the file is an error at the path, `path:line:col: message`.

use super::cursor::{Cursor, Errors, check_name, describe};
use crate::urdf::{Snap, Urdf, UrdfChain, UrdfErrorKind};
use proc_macro2::{Ident, Literal, Span, TokenTree};
use std::path::PathBuf;

/// What `arm!(urdf = ...)` was given, read and lowered.
#[derive(Debug, Clone)]
pub struct UrdfInput {
    /// The chain from `base` to `tip`, named `name`.
    pub chain: UrdfChain,
    /// The file, absolute (for Cargo's rebuild tracking).
    pub file: PathBuf,
    /// The path as the invocation wrote it (for the generated docs: no machine's directories).
    pub written: String,
}

/// The options as written, before the file is read.
#[derive(Default)]
struct Options {
    urdf: Option<(String, Span)>,
    base: Option<String>,
    tip: Option<String>,
    name: Option<Ident>,
    snap: Option<(Snap, Span)>,
}

const KEYS: &str = "`urdf`, `base`, `tip`, `name` or `snap`";

/// Parses `urdf = "path", ...` (the whole input, `urdf` its first key) and reads the file,
/// relative to CARGO_MANIFEST_DIR.
pub(super) fn parse_urdf_input(toks: &[TokenTree]) -> syn::Result<UrdfInput> {
    let first = toks.first().map_or_else(Span::call_site, TokenTree::span);
    let end = toks.last().map_or(first, TokenTree::span);
    let mut cur = Cursor::new(toks, end);
    let mut errs = Errors::default();
    let mut opts = Options::default();
    // Whether `name` was written at all (a bad value is its own error, not a missing name).
    let mut named = false;
    while !cur.is_empty() {
        let key = match cur.next() {
            Some(TokenTree::Ident(id)) => id,
            Some(other) => {
                return errs.fail(syn::Error::new(
                    other.span(),
                    format!("expected an option ({KEYS}), found {}", describe(other)),
                ));
            }
            None => break,
        };
        match cur.next() {
            Some(TokenTree::Punct(p)) if p.as_char() == '=' => {}
            other => {
                let span = other.map_or(key.span(), TokenTree::span);
                return errs.fail(syn::Error::new(span, format!("expected `=` after `{key}`")));
            }
        }
        let Some(value) = cur.next() else {
            return errs.fail(syn::Error::new(
                key.span(),
                format!("`{key} =` needs a value"),
            ));
        };
        let duplicate =
            |set: bool| set.then(|| syn::Error::new(key.span(), format!("`{key}` is given twice")));
        let dup = match key.to_string().as_str() {
            "urdf" => duplicate(opts.urdf.is_some()).or_else(|| {
                match string(value, "urdf = \"path/robot.urdf\"") {
                    Ok(s) => opts.urdf = Some((s, value.span())),
                    Err(e) => errs.push(e),
                }
                None
            }),
            "base" | "tip" => {
                let slot = if key == "base" {
                    &mut opts.base
                } else {
                    &mut opts.tip
                };
                duplicate(slot.is_some()).or_else(|| {
                    match string(value, &format!("{key} = \"link\"")) {
                        Ok(s) => *slot = Some(s),
                        Err(e) => errs.push(e),
                    }
                    None
                })
            }
            "name" => duplicate(std::mem::replace(&mut named, true)).or_else(|| {
                match value {
                    TokenTree::Ident(id) => match check_name(id, "an arm") {
                        Ok(_) => opts.name = Some(id.clone()),
                        Err(e) => errs.push(e),
                    },
                    other => errs.push(syn::Error::new(
                        other.span(),
                        format!(
                            "expected the arm's type name (`name = Ur5Urdf`), found {}",
                            describe(other)
                        ),
                    )),
                }
                None
            }),
            "snap" => duplicate(opts.snap.is_some()).or_else(|| {
                match snap(value) {
                    Ok(s) => opts.snap = Some((s, value.span())),
                    Err(e) => errs.push(e),
                }
                None
            }),
            _ => Some(syn::Error::new(
                key.span(),
                format!("unknown option `{key}`: expected {KEYS}"),
            )),
        };
        if let Some(e) = dup {
            errs.push(e);
        }
        match cur.next() {
            None => break,
            Some(TokenTree::Punct(p)) if p.as_char() == ',' => {}
            Some(other) => {
                return errs.fail(syn::Error::new(
                    other.span(),
                    format!("expected `,` between options, found {}", describe(other)),
                ));
            }
        }
    }
    if !named {
        errs.push(syn::Error::new(
            first,
            "missing `name = TypeName`: a URDF arm needs the name of its generated type",
        ));
    }
    // A bad `urdf` value was reported where it is.
    errs.finish(())?;
    match (&opts.urdf, &opts.name) {
        (Some((rel, path_span)), Some(name)) => read(rel, *path_span, name, &opts),
        _ => Err(syn::Error::new(
            first,
            "expected `urdf = \"path/robot.urdf\"`",
        )),
    }
}

/// Reads and lowers the file.
fn read(rel: &str, span: Span, name: &Ident, opts: &Options) -> syn::Result<UrdfInput> {
    let path = match std::env::var_os("CARGO_MANIFEST_DIR") {
        Some(dir) => PathBuf::from(dir).join(rel),
        None => PathBuf::from(rel),
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| syn::Error::new(span, format!("cannot read `{}`: {e}", path.display())))?;
    let path = std::fs::canonicalize(&path).unwrap_or(path);
    let at_file =
        |e: crate::urdf::UrdfError| syn::Error::new(span, format!("{}:{e}", path.display()));
    let urdf = Urdf::parse(&text).map_err(at_file)?;
    let (snap, snap_span) = opts.snap.unwrap_or((Snap::default(), span));
    let mut chain = urdf
        .chain(opts.base.as_deref(), opts.tip.as_deref(), snap)
        .map_err(|e| match e.kind {
            // A tolerance out of range is the invocation's mistake, not the file's.
            UrdfErrorKind::InvalidSnap { .. } => syn::Error::new(snap_span, e.kind.to_string()),
            _ => at_file(e),
        })?;
    chain.chain.name = name.to_string();
    Ok(UrdfInput {
        chain,
        file: path,
        written: rel.to_owned(),
    })
}

fn string(value: &TokenTree, form: &str) -> syn::Result<String> {
    let wrong = || syn::Error::new(value.span(), format!("expected a string: `{form}`"));
    match value {
        TokenTree::Literal(lit) => match syn::Lit::new(lit.clone()) {
            syn::Lit::Str(s) => Ok(s.value()),
            _ => Err(wrong()),
        },
        _ => Err(wrong()),
    }
}

/// `off`, or a tolerance in radians written as a number literal (its range is the reader's
/// to check).
fn snap(value: &TokenTree) -> syn::Result<Snap> {
    let number = |lit: &Literal| match syn::Lit::new(lit.clone()) {
        syn::Lit::Float(f) if f.suffix().is_empty() => f.base10_parse::<f64>().ok(),
        syn::Lit::Int(i) if i.suffix().is_empty() => i.base10_parse::<f64>().ok(),
        _ => None,
    };
    match value {
        TokenTree::Ident(id) if id == "off" => Ok(Snap::Off),
        TokenTree::Literal(lit) => number(lit).map(Snap::Tolerance).ok_or_else(|| {
            syn::Error::new(
                lit.span(),
                format!("snap: `{lit}` is not a tolerance: write radians (`snap = 1e-9`) or `off`"),
            )
        }),
        other => Err(syn::Error::new(
            other.span(),
            format!(
                "snap: expected a tolerance in radians (`snap = 1e-9`) or `off`, found {}",
                describe(other)
            ),
        )),
    }
}
