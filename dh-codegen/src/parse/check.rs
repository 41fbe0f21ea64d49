//! Rules across the parts of a row and across rows: where the joint variable `q` may appear,
//! constants, and unique joint names.

use super::cursor::{Errors, error_range};
use super::value::{Expr, Num};
use crate::model::{JointKind, Value};
use proc_macro2::Span;
use std::collections::HashMap;

/// A column of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Column {
    Alpha,
    A,
    D,
    Theta,
}

impl Column {
    pub(crate) const ALL: [Column; 4] = [Column::Alpha, Column::A, Column::D, Column::Theta];

    /// The field's name in the table.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Column::Alpha => "alpha",
            Column::A => "a",
            Column::D => "d",
            Column::Theta => "theta",
        }
    }
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

/// The column of a kind that holds the joint variable.
fn variable_column(kind: JointKind) -> Column {
    match kind {
        JointKind::Revolute => Column::Theta,
        JointKind::Prismatic => Column::D,
    }
}

/// A column's constant (its offset, for the variable's column) and whether `q` enters it
/// negated (`-q + offset`: a reversed joint), checking where `q` appears. `kind` is `None` when
/// the joint kind was invalid (then only `alpha` and `a` are checked).
pub(crate) fn column(
    e: &Expr,
    col: Column,
    kind: Option<JointKind>,
    joint: &str,
    errors: &mut Errors,
) -> Option<(Value, bool)> {
    let (num, q) = e.val?;
    let holds_q = match (kind, col) {
        (_, Column::Alpha | Column::A) => Some(false),
        (Some(k), col) => Some(variable_column(k) == col),
        (None, _) => None,
    };
    match (holds_q, q) {
        (Some(true), None) => {
            let kind = kind.map_or("", kind_name);
            let c = col.name();
            errors.push(error_range(
                e.start,
                e.end,
                format!(
                    "joint `{joint}` is {kind}, so `{c}` must contain the joint variable `q` \
                     (e.g. `{c}: q` or `{c}: q + offset`)"
                ),
            ));
            None
        }
        (Some(true), Some(q)) => Some((num.to_value(), !q.positive)),
        (Some(false), Some(q)) => {
            let message = match (kind, col) {
                (Some(k), Column::D | Column::Theta) => format!(
                    "`q` in the wrong column: joint `{joint}` is {}, so its variable goes in \
                     `{}`, not `{}`",
                    kind_name(k),
                    variable_column(k).name(),
                    col.name()
                ),
                _ => format!(
                    "`q` is not allowed in `{}`: the joint variable goes in `theta` (revolute) \
                     or `d` (prismatic)",
                    col.name()
                ),
            };
            errors.push(syn::Error::new(q.span, message));
            None
        }
        _ => Some((num.to_value(), false)),
    }
}

/// A constant outside the columns (limits, transforms): `q` is an error there.
pub(crate) fn constant_num(e: &Expr, place: &str, errors: &mut Errors) -> Option<Num> {
    let (num, q) = e.val?;
    match q {
        Some(q) => {
            errors.push(syn::Error::new(
                q.span,
                format!("`q` is not allowed in {place}"),
            ));
            None
        }
        None => Some(num),
    }
}

/// [`constant_num`] as a model value.
pub(crate) fn constant(e: &Expr, place: &str, errors: &mut Errors) -> Option<Value> {
    constant_num(e, place, errors).map(Num::to_value)
}

/// Each joint name at most once (the second and later ones are errors).
pub(crate) fn duplicate_names(names: &[(String, Span)], errors: &mut Errors) {
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for (name, span) in names {
        if seen.contains_key(name.as_str()) {
            errors.push(syn::Error::new(
                *span,
                format!("duplicate joint name `{name}`"),
            ));
        } else {
            seen.insert(name, *span);
        }
    }
}
