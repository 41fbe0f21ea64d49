//! Why a minor of the wrist-centre Jacobian vanishes for every configuration, decided on the
//! exact polynomials.
//!
//! The axis of joint `j` is the line with direction `z_j` (`J21`'s column) and moment
//! `m_j = z_j x (w - o_j)` about the wrist centre `w` (`J11`'s column): its Pluecker
//! coordinates, so parallel and meeting axes are polynomial identities.

use super::vector::{cross, dot};
use super::{Minor, Vanishing};
use crate::poly::{Poly, PolyResult, VarSet, determinant};

/// Why the minor of `J11` on `columns` (0-based joints) is identically zero.
pub(super) fn arm_minor(
    j11: &[[Poly; 3]],
    j21: &[[Poly; 3]],
    columns: &[usize],
    vars: &VarSet,
) -> Vanishing {
    // An overflow leaves the plain statement, which is true of every vanishing minor.
    geometry(j11, j21, columns, vars)
        .ok()
        .flatten()
        .unwrap_or(Vanishing::DependentColumns)
}

fn geometry(
    j11: &[[Poly; 3]],
    j21: &[[Poly; 3]],
    columns: &[usize],
    vars: &VarSet,
) -> PolyResult<Option<Vanishing>> {
    if let Some(&c) = columns.iter().find(|&&c| j11[c].iter().all(Poly::is_zero)) {
        return Ok(Some(Vanishing::CentreOnAxis(c)));
    }
    let mut parallel = true;
    let mut meet = true;
    for (i, &x) in columns.iter().enumerate() {
        for &y in &columns[i + 1..] {
            parallel &= cross(&j21[x], &j21[y], vars)?.iter().all(Poly::is_zero);
            // Reciprocal product z_x . m_y + z_y . m_x: zero iff the lines meet (or are parallel).
            let r = dot(&j21[x], &j11[y])?.checked_add(&dot(&j21[y], &j11[x])?)?;
            meet &= r.trig_reduce(vars)?.is_zero();
        }
    }
    if parallel {
        return Ok(Some(Vanishing::ParallelAxes));
    }
    if meet {
        let rows: Vec<Vec<Poly>> = (0..3)
            .map(|r| columns.iter().map(|&c| j21[c][r].clone()).collect())
            .collect();
        // Pairwise-meeting lines with independent directions pass through one point.
        return Ok(Some(if determinant(&rows, vars)?.is_zero() {
            Vanishing::AxesMeetCoplanar
        } else {
            Vanishing::AxesMeet
        }));
    }
    Ok(None)
}

/// Why the maximal minor of `Jw` on `columns` is identically zero, given the minors of `J11`
/// of an arm with `n` joints: with all three wrist columns it is `det(J11 of the other
/// columns) * det(J22)`, as the block `J12` is zero.
pub(super) fn full_minor(minors: &[Minor], columns: &[usize], n: usize) -> Vanishing {
    let arm: Vec<usize> = columns.iter().copied().filter(|&c| c < n - 3).collect();
    if arm.len() == 3
        && let Some(i) = minors.iter().position(|m| m.columns == arm)
    {
        return Vanishing::ArmMinorTimesWrist(i);
    }
    Vanishing::DependentColumns
}
