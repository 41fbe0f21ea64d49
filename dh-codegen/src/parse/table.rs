//! The grammar: `arm Name { convention: .., base: .., tool: .., joints: { .. } }`.

use super::check::{self, Column};
use super::cursor::{Cursor, Errors, check_name, describe, error_range};
use super::value::{Expr, Num, parse_expr};
use crate::model::{Convention, DhTable, Elementary, Joint, JointKind, Limits, Transform, Value};
use proc_macro2::{Delimiter, Group, Ident, Span, TokenStream, TokenTree};

/// Parses a whole table, collecting every error.
pub(crate) fn parse_table(input: TokenStream) -> syn::Result<DhTable> {
    let toks = Cursor::tokens_of(input);
    let end = toks.last().map_or_else(Span::call_site, TokenTree::span);
    let mut c = Cursor::new(&toks, end);
    let mut errors = Errors::default();

    if c.is_empty() {
        return Err(c.error("empty table: expected `arm Name { ... }`"));
    }
    match c.peek_ident() {
        Some(id) if id == "arm" => {
            c.next();
        }
        _ => return Err(c.expected("`arm Name { ... }`")),
    }
    // `shown` is the name for messages, also when it is not a valid one.
    let (name, shown, name_span) = match c.peek() {
        Some(TokenTree::Ident(id)) => {
            c.next();
            match check_name(id, "an arm") {
                Ok(s) => (s.clone(), s, id.span()),
                Err(e) => {
                    errors.push(e);
                    (String::new(), id.to_string(), id.span())
                }
            }
        }
        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => {
            errors.push(c.error("expected the arm's name (an identifier) before `{`"));
            (String::new(), String::new(), g.span_open())
        }
        None => return Err(c.error("expected the arm's name and `{ ... }` after `arm`")),
        Some(tt) => {
            errors.push(c.expected("the arm's name (an identifier)"));
            c.next();
            (String::new(), tt.to_string(), tt.span())
        }
    };
    let body = match c.peek() {
        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => {
            c.next();
            g
        }
        _ => {
            return errors.fail(c.expected("`{` after the arm's name"));
        }
    };
    if let Some(tt) = c.peek() {
        errors.push(syn::Error::new(
            tt.span(),
            format!("unexpected {} after the arm's table", describe(tt)),
        ));
    }

    let mut items = Items::default();
    let toks = Cursor::tokens_of(body.stream());
    let mut b = Cursor::new(&toks, body.span_close());
    b.comma_list(&mut errors, "between items", |c, errors| {
        items.item(c, errors)
    });

    if items.convention.is_none() && !items.convention_seen {
        errors.push(syn::Error::new(
            name_span,
            format!(
                "arm `{shown}` is missing `convention: standard` or `convention: modified` (the \
                 convention is never guessed)"
            ),
        ));
    }
    if items.joints_key.is_none() {
        errors.push(syn::Error::new(
            name_span,
            format!("arm `{shown}` is missing `joints`"),
        ));
    }
    check::duplicate_names(&items.names, &mut errors);
    errors.finish(())?;
    match items.convention {
        Some(convention) => Ok(DhTable {
            name,
            name_span,
            convention,
            joints: items.joints,
            base: items.base.unwrap_or_default(),
            tool: items.tool.unwrap_or_default(),
        }),
        None => Err(syn::Error::new(name_span, "missing convention")),
    }
}

#[derive(Default)]
struct Items {
    convention: Option<Convention>,
    convention_seen: bool,
    base: Option<Transform>,
    base_seen: bool,
    tool: Option<Transform>,
    tool_seen: bool,
    joints_key: Option<Span>,
    joints: Vec<Joint>,
    /// Every joint name that parsed, with its span (for the duplicate check).
    names: Vec<(String, Span)>,
}

impl Items {
    fn item(&mut self, c: &mut Cursor<'_>, errors: &mut Errors) -> syn::Result<()> {
        let Some(key) = c.peek_ident() else {
            return Err(c.expected("an item (`convention`, `base`, `tool` or `joints`)"));
        };
        c.next();
        let k = key.to_string();
        if c.eat_punct(':').is_none() {
            // Counts as given: no "missing" error on top of this one.
            match k.as_str() {
                "convention" => self.convention_seen = true,
                "joints" => self.joints_key = self.joints_key.or(Some(key.span())),
                _ => {}
            }
            return Err(c.expected(&format!("`:` after `{k}`")));
        }
        let dup = |seen: bool, errors: &mut Errors| {
            if seen {
                errors.push(syn::Error::new(
                    key.span(),
                    format!("duplicate `{k}`: it is already given above"),
                ));
            }
            seen
        };
        match k.as_str() {
            "convention" => {
                let was = dup(self.convention_seen, errors);
                self.convention_seen = true;
                let conv = parse_convention(c)?;
                if !was {
                    self.convention = Some(conv);
                }
            }
            "base" | "tool" => {
                let seen = if k == "base" {
                    &mut self.base_seen
                } else {
                    &mut self.tool_seen
                };
                let was = dup(*seen, errors);
                *seen = true;
                let t = parse_transform(c, errors)?;
                if !was {
                    *(if k == "base" {
                        &mut self.base
                    } else {
                        &mut self.tool
                    }) = Some(t);
                }
            }
            "joints" => {
                let was = dup(self.joints_key.is_some(), errors);
                if !was {
                    self.joints_key = Some(key.span());
                }
                let Some(TokenTree::Group(g)) = c.peek().filter(|t| is_brace(t)) else {
                    return Err(c.expected("`{` with the joints (`j1: revolute { .. }, ..`)"));
                };
                c.next();
                let toks = Cursor::tokens_of(g.stream());
                let mut j = Cursor::new(&toks, g.span_close());
                let mut joints = Vec::new();
                let mut names = Vec::new();
                let (n, _) = j.comma_list(errors, "between joints", |c, errors| {
                    parse_joint(c, errors, &mut joints, &mut names)
                });
                if n == 0 {
                    errors.push(syn::Error::new(
                        key.span(),
                        "an arm needs at least one joint",
                    ));
                }
                if !was {
                    self.joints = joints;
                    self.names = names;
                }
            }
            _ => {
                c.skip_to_comma();
                return Err(syn::Error::new(
                    key.span(),
                    format!(
                        "unknown item `{k}`: expected `convention`, `base`, `tool` or `joints`"
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn is_brace(tt: &TokenTree) -> bool {
    matches!(tt, TokenTree::Group(g) if g.delimiter() == Delimiter::Brace)
}

fn parse_convention(c: &mut Cursor<'_>) -> syn::Result<Convention> {
    match c.peek_ident() {
        Some(id) => {
            c.next();
            match id.to_string().as_str() {
                "standard" => Ok(Convention::Standard),
                "modified" => Ok(Convention::Modified),
                other => Err(syn::Error::new(
                    id.span(),
                    format!("unknown convention `{other}`: expected `standard` or `modified`"),
                )),
            }
        }
        None => Err(c.expected("a convention (`standard` or `modified`)")),
    }
}

const TRANSFORMS: &str = "`rot_x`, `rot_y`, `rot_z`, `trans`, `trans_x`, `trans_y` or `trans_z`";

/// `factor (* factor)*` with `factor := name(args)`.
fn parse_transform(c: &mut Cursor<'_>, errors: &mut Errors) -> syn::Result<Transform> {
    let mut factors = Vec::new();
    loop {
        let Some(name) = c.peek_ident() else {
            return Err(c.expected(&format!("a transform ({TRANSFORMS})")));
        };
        c.next();
        let f = name.to_string();
        let Some(TokenTree::Group(g)) = c.peek() else {
            return Err(c.expected(&format!("`(` after `{f}`")));
        };
        if g.delimiter() != Delimiter::Parenthesis {
            return Err(c.expected(&format!("`(` after `{f}`")));
        }
        c.next();
        let Some(args) = parse_args(g, errors) else {
            if c.eat_punct('*').is_none() {
                break;
            }
            continue;
        };
        let arity = match f.as_str() {
            "rot_x" | "rot_y" | "rot_z" | "trans_x" | "trans_y" | "trans_z" => Some(1),
            "trans" => Some(3),
            _ => None,
        };
        match arity {
            None => errors.push(syn::Error::new(
                name.span(),
                format!("unknown transform `{f}`: expected {TRANSFORMS}"),
            )),
            Some(n) if n != args.len() => {
                let what = match f.as_str() {
                    "trans" => "3 values (x, y, z in metres)",
                    "trans_x" | "trans_y" | "trans_z" => "1 value (a length in metres)",
                    _ => "1 value (an angle in radians)",
                };
                errors.push(error_range(
                    name.span(),
                    g.span(),
                    format!("`{f}` takes {what}, found {}", args.len()),
                ));
            }
            Some(_) => {
                let vals: Option<Vec<Value>> = args
                    .iter()
                    .map(|e| check::constant(e, "a transform", errors))
                    .collect();
                if let Some(v) = vals {
                    let z = Value::ZERO;
                    let factor = match (f.as_str(), v.as_slice()) {
                        ("rot_x", [a]) => Some(Elementary::RotX(*a)),
                        ("rot_y", [a]) => Some(Elementary::RotY(*a)),
                        ("rot_z", [a]) => Some(Elementary::RotZ(*a)),
                        ("trans_x", [x]) => Some(Elementary::Trans([*x, z, z])),
                        ("trans_y", [y]) => Some(Elementary::Trans([z, *y, z])),
                        ("trans_z", [w]) => Some(Elementary::Trans([z, z, *w])),
                        ("trans", [x, y, w]) => Some(Elementary::Trans([*x, *y, *w])),
                        _ => None,
                    };
                    factors.extend(factor);
                }
            }
        }
        if c.eat_punct('*').is_none() {
            break;
        }
    }
    Ok(Transform { factors })
}

/// The comma-separated expressions inside a `(...)` or `[...]` group; `None` when one of them
/// had a syntax error (already reported).
fn parse_args(g: &Group, errors: &mut Errors) -> Option<Vec<Expr>> {
    let toks = Cursor::tokens_of(g.stream());
    let mut a = Cursor::new(&toks, g.span_close());
    let mut args = Vec::new();
    let (_, clean) = a.comma_list(errors, "between values", |c, errors| {
        args.push(parse_expr(c, errors)?);
        Ok(())
    });
    clean.then_some(args)
}

/// `name: kind { field: value, ... }`.
fn parse_joint(
    c: &mut Cursor<'_>,
    errors: &mut Errors,
    joints: &mut Vec<Joint>,
    names: &mut Vec<(String, Span)>,
) -> syn::Result<()> {
    let Some(id) = c.peek_ident() else {
        return Err(c.expected("a joint name (an identifier)"));
    };
    c.next();
    let name_span = id.span();
    let name = match check_name(id, "a joint") {
        Ok(s) => {
            names.push((s.clone(), name_span));
            Some(s)
        }
        Err(e) => {
            errors.push(e);
            None
        }
    };
    let shown = id.to_string();
    if c.eat_punct(':').is_none() {
        return Err(c.expected(&format!("`:` after the joint name `{shown}`")));
    }
    let Some(kind_id) = c.peek_ident() else {
        return Err(c.expected("a joint kind (`revolute` or `prismatic`)"));
    };
    c.next();
    let kind = match kind_id.to_string().as_str() {
        "revolute" => Some(JointKind::Revolute),
        "prismatic" => Some(JointKind::Prismatic),
        other => {
            errors.push(syn::Error::new(
                kind_id.span(),
                format!("unknown joint kind `{other}`: expected `revolute` or `prismatic`"),
            ));
            None
        }
    };
    let Some(TokenTree::Group(g)) = c.peek().filter(|t| is_brace(t)) else {
        return Err(c.expected(&format!(
            "`{{ alpha: .., a: .., d: .., theta: .. }}` after `{kind_id}`"
        )));
    };
    c.next();

    let mut fields = Fields::default();
    let toks = Cursor::tokens_of(g.stream());
    let mut f = Cursor::new(&toks, g.span_close());
    f.comma_list(errors, "between fields", |c, errors| {
        fields.field(c, errors, kind, &shown)
    });

    let mut values = [None; 4];
    for (i, col) in Column::ALL.into_iter().enumerate() {
        if let (Some(Some(e)), Some(slot)) = (fields.columns.get(i), values.get_mut(i)) {
            *slot = check::column(e, col, kind, &shown, errors);
        } else if !fields.seen.get(i).copied().unwrap_or(false) {
            errors.push(syn::Error::new(
                name_span,
                format!("joint `{shown}` is missing `{}`", col.name()),
            ));
        }
    }
    if let (Some(name), Some(kind), [Some(alpha), Some(a), Some(d), Some(theta)], Some(limits)) =
        (name, kind, values, fields.limits_ok())
    {
        // Only the variable's column can hold `q`, so the flag of `d` and `theta` is its sign.
        let reversed = d.1 || theta.1;
        joints.push(Joint {
            name,
            kind,
            alpha: alpha.0,
            a: a.0,
            d: d.0,
            theta: theta.0,
            reversed,
            limits,
            span: name_span,
        });
    }
    Ok(())
}

#[derive(Default)]
struct Fields {
    /// alpha, a, d, theta.
    columns: [Option<Expr>; 4],
    /// Which columns were written (validly or not).
    seen: [bool; 4],
    limits: Option<Limits>,
    limits_seen: bool,
    /// The limits had an error (already reported).
    limits_bad: bool,
}

impl Fields {
    fn limits_ok(&self) -> Option<Option<Limits>> {
        if self.limits_bad {
            None
        } else {
            Some(self.limits)
        }
    }

    fn field(
        &mut self,
        c: &mut Cursor<'_>,
        errors: &mut Errors,
        kind: Option<JointKind>,
        joint: &str,
    ) -> syn::Result<()> {
        let Some(key) = c.peek_ident() else {
            return Err(c.expected("a field (`alpha`, `a`, `d`, `theta` or `limits`)"));
        };
        c.next();
        let k = key.to_string();
        let column = Column::ALL.iter().position(|col| col.name() == k);
        let duplicate = || {
            syn::Error::new(
                key.span(),
                format!("duplicate field `{k}` in joint `{joint}`"),
            )
        };
        let mut first = true;
        if let Some(slot) = column.and_then(|i| self.seen.get_mut(i)) {
            first = !*slot;
            *slot = true; // given, even if its value turns out invalid: not "missing"
        }
        if c.eat_punct(':').is_none() {
            return Err(c.expected(&format!("`:` after `{k}`")));
        }
        if let Some(i) = column {
            if !first {
                errors.push(duplicate());
            }
            let e = parse_expr(c, errors)?;
            if let (true, Some(slot)) = (first, self.columns.get_mut(i)) {
                *slot = Some(e);
            }
        } else if k == "limits" {
            let first = !self.limits_seen;
            if !first {
                errors.push(duplicate());
            }
            self.limits_seen = true;
            match parse_limits(c, errors, kind, joint) {
                Ok(Some(l)) => {
                    if first {
                        self.limits = Some(l);
                    }
                }
                Ok(None) => self.limits_bad = true,
                Err(e) => {
                    self.limits_bad = true;
                    return Err(e);
                }
            }
        } else {
            c.skip_to_comma();
            return Err(syn::Error::new(
                key.span(),
                format!(
                    "unknown field `{k}` in joint `{joint}`: expected `alpha`, `a`, `d`, \
                     `theta` or `limits`"
                ),
            ));
        }
        Ok(())
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Unit {
    Deg,
    Rad,
    M,
    Mm,
}

/// `[lower, upper] unit`; `Ok(None)` when an error was reported.
fn parse_limits(
    c: &mut Cursor<'_>,
    errors: &mut Errors,
    kind: Option<JointKind>,
    joint: &str,
) -> syn::Result<Option<Limits>> {
    let Some(TokenTree::Group(g)) = c.peek() else {
        return Err(c.expected("`[lower, upper]` and a unit"));
    };
    if g.delimiter() != Delimiter::Bracket {
        return Err(c.expected("`[lower, upper]` and a unit"));
    }
    c.next();
    let Some(args) = parse_args(g, errors) else {
        c.skip_to_comma();
        return Ok(None);
    };
    let mut ok = true;
    if args.len() != 2 {
        errors.push(syn::Error::new(
            g.span(),
            format!(
                "limits take two values, `[lower, upper]`, found {}",
                args.len()
            ),
        ));
        ok = false;
    }
    let units = match kind {
        Some(JointKind::Revolute) => "`deg` or `rad`",
        Some(JointKind::Prismatic) => "`m` or `mm`",
        None => "`deg` or `rad` (revolute) or `m` or `mm` (prismatic)",
    };
    let unit_id: Option<&Ident> = c.peek_ident();
    let unit = match unit_id {
        None => {
            errors.push(syn::Error::new(
                g.span(),
                format!("limits need a unit after `[lower, upper]`: {units}"),
            ));
            None
        }
        Some(id) => {
            c.next();
            let unit = match id.to_string().as_str() {
                "deg" => Some(Unit::Deg),
                "rad" => Some(Unit::Rad),
                "m" => Some(Unit::M),
                "mm" => Some(Unit::Mm),
                other => {
                    errors.push(syn::Error::new(
                        id.span(),
                        format!("unknown unit `{other}`: expected {units}"),
                    ));
                    None
                }
            };
            let angle = matches!(unit, Some(Unit::Deg | Unit::Rad));
            match (unit, kind) {
                (Some(_), Some(JointKind::Prismatic)) if angle => {
                    errors.push(syn::Error::new(
                        id.span(),
                        format!(
                            "unit `{id}` is an angle, but joint `{joint}` is prismatic: use {units}"
                        ),
                    ));
                    None
                }
                (Some(_), Some(JointKind::Revolute)) if !angle => {
                    errors.push(syn::Error::new(
                        id.span(),
                        format!(
                            "unit `{id}` is a length, but joint `{joint}` is revolute: use {units}"
                        ),
                    ));
                    None
                }
                (u, _) => u,
            }
        }
    };
    let nums: Vec<Option<Num>> = args
        .iter()
        .map(|e| check::constant_num(e, "limits", errors))
        .collect();
    let (Some(unit), [Some(lo), Some(hi)], true) = (unit, nums.as_slice(), ok) else {
        return Ok(None);
    };
    let convert = |n: Num| match unit {
        Unit::Deg => n.deg_to_rad().f,
        Unit::Mm => n.mm_to_m().f,
        Unit::Rad | Unit::M => n.to_value().value,
    };
    let (lower, upper) = (convert(*lo), convert(*hi));
    let unit_span = unit_id.map_or(g.span(), Ident::span);
    if lower > upper {
        errors.push(error_range(
            g.span(),
            unit_span,
            format!(
                "limits are reversed: the lower limit {} is greater than the upper limit {}",
                lo.f, hi.f
            ),
        ));
        return Ok(None);
    }
    let span = g.span().join(unit_span).unwrap_or(g.span());
    Ok(Some(Limits { lower, upper, span }))
}
