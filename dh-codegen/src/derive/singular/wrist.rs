//! Spherical-wrist detection and the blocks of the wrist-centre Jacobian.

use super::chain::{PFrame, PolyChain, frames_in};
use super::vector::{cross, sub};
use super::{Factor, Minor, Wrist, file_factors, vanishing};
use crate::model::JointKind;
use crate::poly::{Poly, PolyResult, VarSet, determinant};

/// Whether `w` lies on the axis `(z, o)` for every configuration: `(w - o) x z == 0`
/// identically, decided on the exact normal forms.
fn on_axis(w: &[Poly; 3], z: &[Poly; 3], o: &[Poly; 3], vars: &VarSet) -> PolyResult<bool> {
    Ok(cross(&sub(w, o)?, z, vars)?.iter().all(Poly::is_zero))
}

/// The spherical wrist of `chain`, if its last three axes meet in one point for every `q`
/// (the origin of one of its last frames) and are not parallel (`det(J22)` not identically
/// zero), with the blocks, minors and determinants. Factors found are filed into `factors`.
pub(super) fn analyse(chain: &PolyChain, factors: &mut Vec<Factor>) -> PolyResult<Option<Wrist>> {
    let n = chain.joints.len();
    // The frames are 0..=m.
    let m = chain.links.len();
    // A spherical wrist is three revolute joints.
    if n < 6
        || chain.joints[n - 3..]
            .iter()
            .any(|j| j.kind != JointKind::Revolute)
    {
        // J11 needs three arm columns for its 3x3 minors.
        return Ok(None);
    }
    let symbols = &chain.symbols;
    let vars = &symbols.vars;
    let links = &chain.links;
    let base_frames = frames_in(links, 0, vars)?;
    let wrist_axes = (n - 3..n)
        .map(|j| chain.axis(&base_frames, j, vars))
        .collect::<PolyResult<Vec<_>>>()?;
    // The candidate centres: the frame origins around the wrist.
    let mut centre = None;
    for c in m.saturating_sub(4)..=m {
        let w = &base_frames[c].p;
        let mut all = true;
        for (z, o) in &wrist_axes {
            all &= on_axis(w, z, o, vars)?;
        }
        if all {
            centre = Some(c);
            break;
        }
    }
    let Some(centre) = centre else {
        return Ok(None);
    };

    // Express the blocks in the frame that makes J11 simplest; minors do not depend on it.
    let mut best: Option<(usize, usize, Vec<PFrame>)> = None;
    for k in 0..=m {
        let frames = frames_in(links, k, vars)?;
        let w = frames[centre].p.clone();
        let mut size = 0;
        for j in 0..n - 3 {
            let (z, o) = chain.axis(&frames, j, vars)?;
            size += cross(&z, &sub(&w, &o)?, vars)?
                .iter()
                .map(Poly::len)
                .sum::<usize>();
        }
        if best.as_ref().is_none_or(|b| size < b.1) {
            best = Some((k, size, frames));
        }
    }
    let Some((frame, _, frames)) = best else {
        return Ok(None);
    };
    let w = frames[centre].p.clone();
    let mut j11 = Vec::with_capacity(n - 3);
    let mut j21 = Vec::with_capacity(n - 3);
    for j in 0..n - 3 {
        let (z, o) = chain.axis(&frames, j, vars)?;
        match chain.joints[j].kind {
            JointKind::Revolute => {
                j11.push(cross(&z, &sub(&w, &o)?, vars)?);
                j21.push(z);
            }
            // A sliding joint moves the wrist centre along its axis and turns nothing.
            JointKind::Prismatic => {
                j11.push(z);
                j21.push([Poly::zero(), Poly::zero(), Poly::zero()]);
            }
        }
    }
    let j22 = [
        chain.axis(&frames, n - 3, vars)?.0,
        chain.axis(&frames, n - 2, vars)?.0,
        chain.axis(&frames, n - 1, vars)?.0,
    ];

    let det_j22 = determinant(&columns_to_rows(&j22), vars)?;
    if det_j22.is_zero() {
        // Parallel wrist axes: not a spherical wrist in the useful sense.
        return Ok(None);
    }
    let det_j22 = file_factors(&det_j22, symbols, factors)?;

    let mut minors = Vec::new();
    for cols in subsets(n - 3, 3) {
        let m: Vec<[Poly; 3]> = cols.iter().map(|&c| j11[c].clone()).collect();
        let d = determinant(&columns_to_rows(&m), vars)?;
        let value = file_factors(&d, symbols, factors)?;
        let why_zero = value
            .constant
            .is_zero()
            .then(|| vanishing::arm_minor(&j11, &j21, &cols, vars));
        minors.push(Minor {
            columns: cols,
            value,
            vanishing: why_zero,
        });
    }

    // Maximal minors of Jw = [[J11, 0], [J21, J22]] (6 x N).
    let column = |j: usize| -> Vec<Poly> {
        if j < n - 3 {
            j11[j].iter().chain(&j21[j]).cloned().collect()
        } else {
            let z = &j22[j - (n - 3)];
            [Poly::zero(), Poly::zero(), Poly::zero()]
                .iter()
                .chain(z)
                .cloned()
                .collect()
        }
    };
    let mut full_minors = Vec::new();
    for cols in subsets(n, 6) {
        let rows: Vec<Vec<Poly>> = (0..6)
            .map(|r| cols.iter().map(|&c| column(c)[r].clone()).collect())
            .collect();
        let d = determinant(&rows, vars)?;
        let value = file_factors(&d, symbols, factors)?;
        let why_zero = value
            .constant
            .is_zero()
            .then(|| vanishing::full_minor(&minors, &cols, n));
        full_minors.push(Minor {
            columns: cols,
            value,
            vanishing: why_zero,
        });
    }
    Ok(Some(Wrist {
        centre_frame: centre,
        frame,
        j11,
        j21,
        j22,
        minors,
        det_j22,
        full_minors,
    }))
}

fn columns_to_rows(cols: &[[Poly; 3]]) -> Vec<Vec<Poly>> {
    (0..3)
        .map(|r| cols.iter().map(|c| c[r].clone()).collect())
        .collect()
}

/// The `k`-subsets of `0..n` in lexicographic order.
pub(crate) fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::with_capacity(k);
    fn rec(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            rec(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    rec(0, n, k, &mut cur, &mut out);
    out
}
