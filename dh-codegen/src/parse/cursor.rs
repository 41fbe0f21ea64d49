//! A cursor over a slice of token trees, the error accumulator, and small helpers.

use proc_macro2::{Delimiter, Ident, Punct, Spacing, Span, TokenStream, TokenTree};

/// All errors found so far, combined (the parser reports every mistake, not the first).
#[derive(Debug, Default)]
pub(crate) struct Errors(Option<syn::Error>);

impl Errors {
    pub(crate) fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }

    /// Adds `e` and returns everything found so far.
    pub(crate) fn fail<T>(mut self, e: syn::Error) -> syn::Result<T> {
        self.push(e);
        match self.0 {
            Some(all) => Err(all),
            None => unreachable_error(),
        }
    }

    pub(crate) fn finish<T>(self, value: T) -> syn::Result<T> {
        match self.0 {
            Some(e) => Err(e),
            None => Ok(value),
        }
    }
}

fn unreachable_error<T>() -> syn::Result<T> {
    Err(syn::Error::new(
        Span::call_site(),
        "internal error: no error recorded",
    ))
}

/// An error covering the tokens from `start` to `end` (compilers underline the whole range).
pub(crate) fn error_range(start: Span, end: Span, message: impl std::fmt::Display) -> syn::Error {
    let mut a = Punct::new('.', Spacing::Alone);
    a.set_span(start);
    let mut b = Punct::new('.', Spacing::Alone);
    b.set_span(end);
    let tokens: TokenStream = [TokenTree::Punct(a), TokenTree::Punct(b)]
        .into_iter()
        .collect();
    syn::Error::new_spanned(tokens, message)
}

/// A short description of a token for messages: `` `foo` ``, `` `(...)` ``.
pub(crate) fn describe(tt: &TokenTree) -> String {
    match tt {
        TokenTree::Group(g) => match g.delimiter() {
            Delimiter::Parenthesis => "`(...)`".to_owned(),
            Delimiter::Brace => "`{...}`".to_owned(),
            Delimiter::Bracket => "`[...]`".to_owned(),
            Delimiter::None => "an expression".to_owned(),
        },
        other => format!("`{other}`"),
    }
}

/// Keywords of Rust (2015-2024, strict and reserved): not usable as arm or joint names.
const KEYWORDS: &[&str] = &[
    "_", "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum",
    "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod",
    "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait",
    "true", "try", "type", "unsafe", "use", "where", "while", "abstract", "become", "box", "do",
    "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield",
];

/// Checks that `id` can name an arm or joint in generated Rust: not a keyword, not raw.
pub(crate) fn check_name(id: &Ident, what: &str) -> syn::Result<String> {
    let s = id.to_string();
    if s.starts_with("r#") {
        return Err(syn::Error::new(
            id.span(),
            format!("raw identifier `{s}` cannot name {what}: use a plain identifier"),
        ));
    }
    if KEYWORDS.contains(&s.as_str()) {
        return Err(syn::Error::new(
            id.span(),
            format!("`{s}` is a Rust keyword and cannot name {what}"),
        ));
    }
    Ok(s)
}

/// A position in a list of token trees; `end` is the span errors at the end point at (the
/// closing delimiter of the group, or the last token of the input).
#[derive(Debug)]
pub(crate) struct Cursor<'a> {
    toks: &'a [TokenTree],
    pos: usize,
    end: Span,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(toks: &'a [TokenTree], end: Span) -> Self {
        Cursor { toks, pos: 0, end }
    }

    /// The token trees of a stream, with invisible groups around a single token (from
    /// `macro_rules!` fragments like `$name:ident`) unwrapped.
    pub(crate) fn tokens_of(stream: TokenStream) -> Vec<TokenTree> {
        stream
            .into_iter()
            .map(|tt| match tt {
                TokenTree::Group(ref g) if g.delimiter() == Delimiter::None => {
                    let mut inner = g.stream().into_iter();
                    match (inner.next(), inner.next()) {
                        (Some(only), None) => only,
                        _ => tt,
                    }
                }
                other => other,
            })
            .collect()
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.pos >= self.toks.len()
    }

    pub(crate) fn peek(&self) -> Option<&'a TokenTree> {
        self.toks.get(self.pos)
    }

    pub(crate) fn next(&mut self) -> Option<&'a TokenTree> {
        let t = self.toks.get(self.pos);
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    /// The span of the current token, or the end span.
    pub(crate) fn span(&self) -> Span {
        self.peek().map_or(self.end, TokenTree::span)
    }

    pub(crate) fn error(&self, message: impl std::fmt::Display) -> syn::Error {
        syn::Error::new(self.span(), message)
    }

    /// "expected X, found Y" at the current token.
    pub(crate) fn expected(&self, what: &str) -> syn::Error {
        match self.peek() {
            Some(tt) => self.error(format!("expected {what}, found {}", describe(tt))),
            None => self.error(format!("expected {what}")),
        }
    }

    pub(crate) fn peek_punct(&self, ch: char) -> bool {
        matches!(self.peek(), Some(TokenTree::Punct(p)) if p.as_char() == ch)
    }

    pub(crate) fn peek_one_of(&self, chars: &[char]) -> Option<char> {
        match self.peek() {
            Some(TokenTree::Punct(p)) if chars.contains(&p.as_char()) => Some(p.as_char()),
            _ => None,
        }
    }

    pub(crate) fn eat_one_of(&mut self, chars: &[char]) -> Option<char> {
        let c = self.peek_one_of(chars)?;
        self.pos += 1;
        Some(c)
    }

    pub(crate) fn eat_punct(&mut self, ch: char) -> Option<Span> {
        if self.peek_punct(ch) {
            let s = self.span();
            self.pos += 1;
            Some(s)
        } else {
            None
        }
    }

    pub(crate) fn peek_ident(&self) -> Option<&'a Ident> {
        match self.peek() {
            Some(TokenTree::Ident(id)) => Some(id),
            _ => None,
        }
    }

    /// Skips to the next `,` of this level (not consuming it).
    pub(crate) fn skip_to_comma(&mut self) {
        while !self.is_empty() && !self.peek_punct(',') {
            self.pos += 1;
        }
    }

    /// Parses `item (, item)* ,?`, recovering at commas: an error in one item is recorded and
    /// parsing resumes at the next. Returns how many items were attempted, and whether the
    /// list had no syntax error.
    pub(crate) fn comma_list(
        &mut self,
        errors: &mut Errors,
        between: &str,
        mut item: impl FnMut(&mut Cursor<'a>, &mut Errors) -> syn::Result<()>,
    ) -> (usize, bool) {
        let mut count = 0;
        let mut clean = true;
        while !self.is_empty() {
            if self.peek_punct(',') {
                errors.push(self.error("unexpected `,`: empty entry"));
                clean = false;
                self.pos += 1;
                continue;
            }
            count += 1;
            if let Err(e) = item(self, errors) {
                errors.push(e);
                clean = false;
                self.skip_to_comma();
            }
            if self.is_empty() {
                break;
            }
            if self.eat_punct(',').is_none() {
                errors.push(self.expected(&format!("`,` {between}")));
                clean = false;
                // `name:` starts the next entry (only the comma is missing); else skip ahead.
                let next_entry = self.peek_ident().is_some()
                    && matches!(self.toks.get(self.pos + 1), Some(TokenTree::Punct(p)) if p.as_char() == ':');
                if !next_entry {
                    self.skip_to_comma();
                    self.eat_punct(',');
                }
            }
        }
        (count, clean)
    }
}
