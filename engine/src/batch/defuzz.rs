//! The integral defuzzifiers over lane groups: the grid curve and the exact
//! centroid's single-term intervals for all lanes at once, each lane adding
//! its numbers in the order `crate::defuzz` adds them for one row.
//!
//! The grid routines run [`W`] lanes at a time: a sample's running sums for
//! a whole lane group ([`PARTIALS`] partial sums of area and moment, the
//! active terms' degrees) would not fit in the vector registers, and spilled sums
//! made the sampled centroid slower than at eight lanes. The exact centroid
//! keeps two sums per lane and takes the whole group.

use super::{at, at_mut, group, Lanes, LANES};
use crate::defuzz::{
    aligned, centroid_of, crossing, grid_statistic, max, min, shared_moments, trapezoid_moments,
    Work, PARTIALS,
};
use crate::model::IntegralMethod;
use crate::ops::{SNorm, TNorm};
use crate::table::{Grid, OutputPlan, Pieces};

/// Lanes per sub-group: one AVX-512 register, two AVX2 ones.
pub(super) const W: usize = 8;

/// One `f64` per lane of a sub-group.
pub(super) type Sub = [f64; W];

/// Sub-group `k` of lane group `slot`.
#[inline(always)]
fn sub(v: &[f64], slot: usize, k: usize) -> &Sub {
    at(v, slot * LANES + k * W)
}

/// A grid output under max aggregation, for sub-group `k` of the lane
/// group. `degrees` are the per-term lane groups, `curve` holds a
/// sub-group per sample.
#[inline(always)]
pub(super) fn grid(
    plan: &OutputPlan,
    grid: &Grid,
    method: IntegralMethod,
    degrees: &[f64],
    k: usize,
    (curve, column): (&mut [f64], &mut [f64]),
    raw: &mut Sub,
) {
    let centroid = method == IntegralMethod::Centroid;
    if centroid && grid.plain {
        let fused = match plan.implication {
            TNorm::Minimum => fused_centroid::<false>(grid, plan, degrees, k, raw),
            TNorm::Product => fused_centroid::<true>(grid, plan, degrees, k, raw),
            _ => false,
        };
        if fused {
            return;
        }
    }
    let n = grid.xs.len();
    let offset = plan.degree_offset as usize;
    let active = |t: usize| sub(degrees, offset + t, k).iter().any(|&d| d != 0.0);
    let (mut lo_all, mut hi_all) = (n, 0);
    for t in (0..plan.terms.len()).filter(|&t| active(t)) {
        lo_all = lo_all.min(grid.support[t].0 as usize);
        hi_all = hi_all.max(grid.support[t].1 as usize);
    }
    let (lo, hi) = if centroid {
        aligned(lo_all, hi_all, n)
    } else {
        (0, n)
    };
    curve[lo * W..hi * W].fill(0.0);
    for t in (0..plan.terms.len()).filter(|&t| active(t)) {
        let d = *sub(degrees, offset + t, k);
        let (t_lo, t_hi) = (grid.support[t].0 as usize, grid.support[t].1 as usize);
        let m = &grid.memberships[t * n + t_lo..t * n + t_hi];
        for (i, &mu) in (t_lo..t_hi).zip(m) {
            let y = at_mut(curve, i * W);
            if grid.plain {
                *y = add_plain_term(y, &d, mu, plan.implication, plan.combine);
            } else {
                add_term(y, &d, mu, plan.implication, plan.combine);
            }
        }
    }
    if centroid {
        // `lo..hi` is `aligned`: it starts at a multiple of `PARTIALS` and
        // ends at one or at `n`, which is where `run_sums` puts the sums.
        let (mut area, mut moment) = ([[0.0; W]; PARTIALS], [[0.0; W]; PARTIALS]);
        let sample = |c| *at(curve, c * W);
        run_sums(&grid.xs, lo, hi, sample, (&mut area, &mut moment));
        centroid_of_partials(&area, &moment, raw);
        return;
    }
    for (l, r) in raw.iter_mut().enumerate() {
        for (i, y) in column[..n].iter_mut().enumerate() {
            *y = curve[i * W + l];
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
fn add_plain_term(y: &Sub, d: &Sub, mu: f64, implication: TNorm, combine: SNorm) -> Sub {
    match (implication, combine) {
        (TNorm::Minimum, SNorm::Maximum) => implied::<false>(y, d, mu),
        (TNorm::Product, SNorm::Maximum) => implied::<true>(y, d, mu),
        _ => {
            let mut next = *y;
            add_term(&mut next, d, mu, implication, combine);
            next
        }
    }
}

/// One term's implied set added to one sample, in the lanes where it fired.
#[inline(always)]
fn add_term(y: &mut Sub, d: &Sub, mu: f64, implication: TNorm, combine: SNorm) {
    match (implication, combine) {
        (TNorm::Minimum, SNorm::Maximum) => {
            for l in 0..W {
                let v = max(y[l], min(d[l], mu));
                y[l] = if d[l] == 0.0 { y[l] } else { v };
            }
        }
        (TNorm::Product, SNorm::Maximum) => {
            for l in 0..W {
                let v = max(y[l], d[l] * mu);
                y[l] = if d[l] == 0.0 { y[l] } else { v };
            }
        }
        _ => {
            for l in 0..W {
                if d[l] != 0.0 {
                    y[l] = combine.apply(y[l], implication.apply(d[l], mu));
                }
            }
        }
    }
}

/// At most this many terms of an output are aggregated sample by sample in
/// [`fused_centroid`] (their degrees are held on the stack); more take the
/// curve.
const FUSED_TERMS: usize = 16;

/// The centroid of a plain grid under min (`PRODUCT` false) or product
/// implication and max aggregation, without a curve: run by run
/// ([`Grid::runs`]), each sample's aggregate is made from the terms
/// nonzero there that fired in some lane, and added to the sums at once.
/// Nothing is zeroed, stored or read back, and a sample no fired term
/// reaches is not visited at all.
///
/// The numbers are the curve's, summed in its order: a term left out adds
/// `max(y, +0) = y` (a plain grid is finite and >= +0 everywhere, and so
/// are the degrees), a sample left out adds +0 to sums that are never -0,
/// and every sample goes to the partial sum the curve's sums give it, in
/// ascending order ([`run_sums`]). False, and nothing written, for more than
/// [`FUSED_TERMS`] terms.
#[inline(always)]
fn fused_centroid<const PRODUCT: bool>(
    grid: &Grid,
    plan: &OutputPlan,
    degrees: &[f64],
    k: usize,
    raw: &mut Sub,
) -> bool {
    let (n, terms) = (grid.xs.len(), plan.terms.len());
    if terms > FUSED_TERMS {
        return false;
    }
    let offset = plan.degree_offset as usize;
    // The degrees are read where they are (a copy of all sixteen terms'
    // was a kilobyte zeroed per call).
    let d = |t: usize| sub(degrees, offset + t, k);
    let mut fired = [false; FUSED_TERMS];
    for (t, fired) in fired.iter_mut().enumerate().take(terms) {
        *fired = d(t).iter().fold(false, |any, &d| any | (d != 0.0));
    }
    let (mut area, mut moment) = ([[0.0; W]; PARTIALS], [[0.0; W]; PARTIALS]);
    // A term's memberships over the grid.
    let mu = |t: usize| &grid.memberships[t * n..(t + 1) * n];
    let mut fired_here = [0usize; FUSED_TERMS];
    for run in &grid.runs {
        let mut count = 0;
        for &t in &grid.run_terms[run.terms.start as usize..run.terms.end as usize] {
            fired_here[count] = t as usize;
            count += usize::from(fired[t as usize]);
        }
        if count == 0 {
            continue;
        }
        let (lo, hi) = (run.lo as usize, run.hi as usize);
        let sums = (&mut area, &mut moment);
        // One or two terms (most runs: a term alone, or two neighbours
        // overlapping) with their degrees and memberships held outside the
        // sample loop; more through the list.
        match fired_here[..count] {
            [t] => {
                let (d, mu) = (d(t), mu(t));
                run_sums(&grid.xs, lo, hi, |c| first::<PRODUCT>(d, mu[c]), sums);
            }
            [t0, t1] => {
                let (d0, mu0) = (d(t0), mu(t0));
                let (d1, mu1) = (d(t1), mu(t1));
                let aggregate =
                    |c: usize| implied::<PRODUCT>(&first::<PRODUCT>(d0, mu0[c]), d1, mu1[c]);
                run_sums(&grid.xs, lo, hi, aggregate, sums);
            }
            _ => {
                let terms = &fired_here[..count];
                let aggregate = |c: usize| {
                    terms
                        .iter()
                        .fold([0.0; W], |y, &t| implied::<PRODUCT>(&y, d(t), mu(t)[c]))
                };
                run_sums(&grid.xs, lo, hi, aggregate, sums);
            }
        }
    }
    centroid_of_partials(&area, &moment, raw);
    true
}

/// `max(y, d * mu)` (`PRODUCT`) or `max(y, min(d, mu))` lane by lane: one
/// term's implied set added to a sample's aggregate.
#[inline(always)]
fn implied<const PRODUCT: bool>(y: &Sub, d: &Sub, mu: f64) -> Sub {
    let mut next = [0.0; W];
    for l in 0..W {
        let v = if PRODUCT { d[l] * mu } else { min(d[l], mu) };
        next[l] = max(y[l], v);
    }
    next
}

/// [`implied`] on an empty aggregate: the implied value itself, which is
/// `max(+0, v)` to the bit (`v` is >= +0 and never NaN on a plain grid).
#[inline(always)]
fn first<const PRODUCT: bool>(d: &Sub, mu: f64) -> Sub {
    let mut y = [0.0; W];
    for l in 0..W {
        y[l] = if PRODUCT { d[l] * mu } else { min(d[l], mu) };
    }
    y
}

/// Adds the samples `lo..hi` to the partial sums in ascending order, each
/// to the one `crate::defuzz::grid_statistic` gives it: sample `c` of `n`
/// to `c mod PARTIALS`, except the last `n mod PARTIALS` samples (its
/// tail), which go to the first (its summed range starts at a multiple of
/// `PARTIALS`, so this does not depend on where it starts). Whole groups
/// are added with constant indices, so the sums stay in registers.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // `c` is the sample's index for `sample` too
fn run_sums(
    xs: &[f64],
    lo: usize,
    hi: usize,
    sample: impl Fn(usize) -> Sub,
    (area_sums, moment_sums): (&mut [Sub; PARTIALS], &mut [Sub; PARTIALS]),
) {
    // Worked on as copies and written back at the end: sums that nothing
    // else can point at stay in registers through the loop (3 % fewer
    // instructions per anchor row than through the references).
    let (mut area, mut moment) = (*area_sums, *moment_sums);
    let whole = xs.len() / PARTIALS * PARTIALS;
    let end = hi.min(whole);
    let mut group = lo / PARTIALS * PARTIALS;
    while group < end {
        for p in 0..PARTIALS {
            let c = group + p;
            if c >= lo && c < end {
                let (x, y) = (xs[c], sample(c));
                for l in 0..W {
                    area[p][l] += y[l];
                    moment[p][l] += x * y[l];
                }
            }
        }
        group += PARTIALS;
    }
    for c in lo.max(whole)..hi {
        let (x, y) = (xs[c], sample(c));
        for l in 0..W {
            area[0][l] += y[l];
            moment[0][l] += x * y[l];
        }
    }
    (*area_sums, *moment_sums) = (area, moment);
}

/// The centroid of each lane from its partial sums, added in
/// `crate::defuzz::grid_statistic`'s order.
#[inline(always)]
fn centroid_of_partials(area: &[Sub; PARTIALS], moment: &[Sub; PARTIALS], raw: &mut Sub) {
    for l in 0..W {
        let lane = |sums: &[Sub; PARTIALS]| std::array::from_fn(|p| sums[p][l]);
        raw[l] = crate::defuzz::total(&lane(moment)) / crate::defuzz::total(&lane(area));
    }
}

/// The exact centroid under max aggregation: the intervals where a term is
/// alone for all lanes at once, the shared ones lane by lane. It keeps two
/// sums per lane, not eight, so it takes the whole lane group (in
/// sub-groups it walked the pieces four times as often, for 20 % more
/// instructions per row on Table II).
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
        // Every lane tested, no early exit: the loop is vector compares.
        let mut any = false;
        for l in 0..LANES {
            fired[l] |= d[l] > 0.0;
            any |= d[l] > 0.0;
        }
        if !any {
            continue;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Disjoint runs summed by [`run_sums`] give the scalar centroid of
    /// the same samples (zero elsewhere) to the bit, on grids whose size is
    /// and is not a multiple of 4, with runs starting and ending anywhere.
    #[test]
    fn run_sums_add_as_the_scalar_centroid_does() {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = |m: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % m as u64) as usize
        };
        for n in [1, 3, 4, 5, 8, 37, 100, 101, 102, 103] {
            let xs: Vec<f64> = (0..n).map(|i| -3.0 + (i as f64 + 0.5) * 0.37).collect();
            for _ in 0..50 {
                let mut runs = Vec::new();
                let mut c = next(3);
                while c < n {
                    let hi = (c + 1 + next(9)).min(n);
                    runs.push((c, hi));
                    c = hi + next(4);
                }
                let value = |c: usize, l: usize| ((c * 7 + l * 3) % 11) as f64 / 7.0 + 0.01;
                let (mut area, mut moment) = ([[0.0; W]; PARTIALS], [[0.0; W]; PARTIALS]);
                for &(lo, hi) in &runs {
                    let sample = |c: usize| std::array::from_fn(|l| value(c, l));
                    run_sums(&xs, lo, hi, sample, (&mut area, &mut moment));
                }
                let mut got = [0.0; W];
                centroid_of_partials(&area, &moment, &mut got);
                for (l, got) in got.into_iter().enumerate() {
                    let mut curve = vec![0.0; n];
                    for &(lo, hi) in &runs {
                        for (c, y) in curve.iter_mut().enumerate().take(hi).skip(lo) {
                            *y = value(c, l);
                        }
                    }
                    let (lo, hi) = (runs.first(), runs.last());
                    let Some((&(lo, _), &(_, hi))) = lo.zip(hi) else {
                        continue;
                    };
                    let (lo, hi) = aligned(lo, hi, n);
                    let want = crate::defuzz::grid_statistic(
                        IntegralMethod::Centroid,
                        &xs[lo..hi],
                        &curve[lo..hi],
                    );
                    assert_eq!(got.to_bits(), want.to_bits(), "n {n}, runs {runs:?}");
                }
            }
        }
    }
}
