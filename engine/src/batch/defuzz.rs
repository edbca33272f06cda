//! The integral defuzzifiers over lane groups: the grid curve and the exact
//! centroid's single-term intervals for all lanes at once, each lane adding
//! its numbers in the order `crate::defuzz` adds them for one row.

use super::{group, group_mut, Lanes, LANES};
use crate::defuzz::{
    aligned, centroid_of, crossing, grid_statistic, max, min, shared_moments, trapezoid_moments,
    Work,
};
use crate::model::IntegralMethod;
use crate::ops::{SNorm, TNorm};
use crate::table::{Grid, OutputPlan, Pieces};

/// A grid output under max aggregation. `degrees` are the per-term lane
/// groups, `curve` holds a lane group per sample.
#[inline(always)]
pub(super) fn grid(
    plan: &OutputPlan,
    grid: &Grid,
    method: IntegralMethod,
    degrees: &[f64],
    curve: &mut [f64],
    column: &mut [f64],
    raw: &mut Lanes,
) {
    let n = grid.xs.len();
    let offset = plan.degree_offset as usize;
    let active = |t: usize| group(degrees, offset + t).iter().any(|&d| d != 0.0);
    let (mut lo_all, mut hi_all) = (n, 0);
    for t in (0..plan.terms.len()).filter(|&t| active(t)) {
        lo_all = lo_all.min(grid.support[t].0 as usize);
        hi_all = hi_all.max(grid.support[t].1 as usize);
    }
    let centroid = method == IntegralMethod::Centroid;
    let (lo, hi) = if centroid {
        aligned(lo_all, hi_all, n)
    } else {
        (0, n)
    };
    if centroid && grid.plain {
        let terms = (0..plan.terms.len()).filter(|&t| active(t));
        let fused = match plan.implication {
            TNorm::Minimum => fused_centroid::<false>(grid, offset, degrees, terms, lo, hi, raw),
            TNorm::Product => fused_centroid::<true>(grid, offset, degrees, terms, lo, hi, raw),
            _ => false,
        };
        if fused {
            return;
        }
    }
    curve[lo * LANES..hi * LANES].fill(0.0);
    for t in (0..plan.terms.len()).filter(|&t| active(t)) {
        let d = *group(degrees, offset + t);
        let (t_lo, t_hi) = (grid.support[t].0 as usize, grid.support[t].1 as usize);
        let m = &grid.memberships[t * n + t_lo..t * n + t_hi];
        for (i, &mu) in (t_lo..t_hi).zip(m) {
            let y = group_mut(curve, i);
            if grid.plain {
                *y = add_plain_term(y, &d, mu, plan.implication, plan.combine);
            } else {
                add_term(y, &d, mu, plan.implication, plan.combine);
            }
        }
    }
    if centroid {
        centroid_sums(&grid.xs, lo, hi, |c| *group(curve, c), raw);
        return;
    }
    for (l, r) in raw.iter_mut().enumerate() {
        for (i, y) in column[..n].iter_mut().enumerate() {
            *y = curve[i * LANES + l];
        }
        *r = grid_statistic(method, &grid.xs, &column[..n]);
    }
}

/// [`add_term`] when the grid is plain ([`Grid::plain`]) and the norms are
/// min or product with max: a lane with degree 0 gets `max(y, 0) = y`, the
/// value it would keep, so every lane is computed and the group stored whole
/// (a per-lane choice between old and new became a masked store, which
/// stalls the next sample's load). Other norms go through [`add_term`].
#[inline(always)]
fn add_plain_term(y: &Lanes, d: &Lanes, mu: f64, implication: TNorm, combine: SNorm) -> Lanes {
    let mut next = *y;
    match (implication, combine) {
        (TNorm::Minimum, SNorm::Maximum) => {
            for l in 0..LANES {
                next[l] = max(y[l], min(d[l], mu));
            }
        }
        (TNorm::Product, SNorm::Maximum) => {
            for l in 0..LANES {
                next[l] = max(y[l], d[l] * mu);
            }
        }
        _ => add_term(&mut next, d, mu, implication, combine),
    }
    next
}

/// One term's implied set added to one sample, in the lanes where it fired.
#[inline(always)]
fn add_term(y: &mut Lanes, d: &Lanes, mu: f64, implication: TNorm, combine: SNorm) {
    match (implication, combine) {
        (TNorm::Minimum, SNorm::Maximum) => {
            for l in 0..LANES {
                let v = max(y[l], min(d[l], mu));
                y[l] = if d[l] == 0.0 { y[l] } else { v };
            }
        }
        (TNorm::Product, SNorm::Maximum) => {
            for l in 0..LANES {
                let v = max(y[l], d[l] * mu);
                y[l] = if d[l] == 0.0 { y[l] } else { v };
            }
        }
        _ => {
            for l in 0..LANES {
                if d[l] != 0.0 {
                    y[l] = combine.apply(y[l], implication.apply(d[l], mu));
                }
            }
        }
    }
}

/// At most this many active terms are aggregated sample by sample in
/// [`fused_centroid`] (they are held on the stack); more take the curve.
const FUSED_TERMS: usize = 8;

/// The centroid of a plain grid under min (`PRODUCT` false) or product
/// implication and max aggregation, without a curve: each sample's
/// aggregate is made from the active terms in term order and added to the
/// sums at once, so nothing is zeroed, stored or read back. The numbers are
/// the curve's: at a sample outside a term's support, or in a lane where
/// the term did not fire, the term adds `max(y, +0) = y` (a plain grid is
/// finite and >= +0 everywhere, and the degrees are too). False, and
/// nothing written, when more than [`FUSED_TERMS`] terms are active.
#[inline(always)]
fn fused_centroid<const PRODUCT: bool>(
    grid: &Grid,
    offset: usize,
    degrees: &[f64],
    terms: impl Iterator<Item = usize>,
    lo: usize,
    hi: usize,
    raw: &mut Lanes,
) -> bool {
    let n = grid.xs.len();
    let mut active = [(0usize, [0.0; LANES]); FUSED_TERMS];
    let mut count = 0;
    for t in terms {
        if count == FUSED_TERMS {
            return false;
        }
        active[count] = (t * n, *group(degrees, offset + t));
        count += 1;
    }
    let active = &active[..count];
    let aggregate = |c: usize| {
        let mut y = [0.0; LANES];
        for (row, d) in active {
            let mu = grid.memberships[row + c];
            for l in 0..LANES {
                y[l] = max(y[l], if PRODUCT { d[l] * mu } else { min(d[l], mu) });
            }
        }
        y
    };
    centroid_sums(&grid.xs, lo, hi, aggregate, raw);
    true
}

/// `crate::defuzz`'s centroid sums (four partial sums by sample index mod
/// 4, the tail in the first) over `lo..hi`, for every lane; `sample(c)` is
/// the aggregate at sample `c` (read from the curve, or made on the spot).
#[inline(always)]
fn centroid_sums(
    xs: &[f64],
    lo: usize,
    hi: usize,
    sample: impl Fn(usize) -> Lanes,
    raw: &mut Lanes,
) {
    let (mut area, mut moment) = ([[0.0; LANES]; 4], [[0.0; LANES]; 4]);
    let full = lo + (hi - lo) / 4 * 4;
    for c in (lo..full).step_by(4) {
        for k in 0..4 {
            let (x, y) = (xs[c + k], sample(c + k));
            for l in 0..LANES {
                area[k][l] += y[l];
                moment[k][l] += x * y[l];
            }
        }
    }
    for (c, &x) in xs.iter().enumerate().take(hi).skip(full) {
        let y = sample(c);
        for l in 0..LANES {
            area[0][l] += y[l];
            moment[0][l] += x * y[l];
        }
    }
    for l in 0..LANES {
        raw[l] = (moment[0][l] + moment[1][l] + moment[2][l] + moment[3][l])
            / (area[0][l] + area[1][l] + area[2][l] + area[3][l]);
    }
}

/// The exact centroid under max aggregation: the intervals where a term is
/// alone for all lanes at once, the shared ones lane by lane.
#[inline(always)]
pub(super) fn exact_centroid(
    plan: &OutputPlan,
    pieces: &Pieces,
    degrees: &[f64],
    work: &mut Work,
    raw: &mut Lanes,
) {
    let terms = plan.terms.len();
    let offset = plan.degree_offset as usize;
    let (mut area, mut moment) = ([0.0; LANES], [0.0; LANES]);
    let mut fired = [false; LANES];
    for t in 0..terms {
        let d = *group(degrees, offset + t);
        if d.iter().all(|&d| d <= 0.0) {
            continue;
        }
        for l in 0..LANES {
            fired[l] |= d[l] > 0.0;
        }
        let (j0, j1) = pieces.spans[t];
        for j in (j0 as usize..j1 as usize).filter(|&j| !pieces.shared[j]) {
            let (left, right) = pieces.lines[j * terms + t];
            let run = pieces.runs[j * terms + t];
            let (xa, xb) = (pieces.knots[j], pieces.knots[j + 1]);
            for l in 0..LANES {
                let (da, dm) = single_term(d[l], left, right, plan.implication, xa, xb, run);
                // The sums are never -0, so adding +0 leaves them as they are.
                area[l] += if d[l] > 0.0 { da } else { 0.0 };
                moment[l] += if d[l] > 0.0 { dm } else { 0.0 };
            }
        }
    }
    if pieces.shared_list.is_empty() {
        // No interval holds two terms: the single-term sums are the moments
        // (`shared_moments` would add nothing).
        for l in 0..LANES {
            raw[l] = if fired[l] {
                centroid_of(area[l], moment[l])
            } else {
                f64::NAN
            };
        }
        return;
    }
    for l in 0..LANES {
        if !fired[l] {
            raw[l] = f64::NAN;
            continue;
        }
        let lane_degree = |t: usize| (t, degrees[(offset + t) * LANES + l]);
        work.set_entries((0..terms).map(lane_degree).filter(|&(_, d)| d > 0.0));
        let (a, m) = shared_moments(plan, pieces, work, (area[l], moment[l]));
        raw[l] = centroid_of(a, m);
    }
}

/// `crate::defuzz::single_term_moments` with both cases computed and one
/// chosen, so a lane loop of it has no branches; the same numbers.
#[inline(always)]
fn single_term(
    d: f64,
    l: f64,
    r: f64,
    implication: TNorm,
    xa: f64,
    xb: f64,
    run: f64,
) -> (f64, f64) {
    if implication == TNorm::Product {
        return trapezoid_moments(xa, xb, d * l, d * r);
    }
    let crosses = (l - d) * (r - d) < 0.0;
    let xc = crossing(xa, d, l, run);
    let (a0, m0) = trapezoid_moments(xa, xc, min(d, l), d);
    let (a1, m1) = trapezoid_moments(xc, xb, d, min(d, r));
    let (a, m) = trapezoid_moments(xa, xb, min(d, l), min(d, r));
    if crosses {
        (a0 + a1, m0 + m1)
    } else {
        (a, m)
    }
}
