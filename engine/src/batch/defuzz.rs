//! The integral defuzzifiers over lane groups: the grid curve and the exact
//! centroid's single-term intervals for all lanes at once, each lane adding
//! its numbers in the order `crate::defuzz` adds them for one row. The
//! sampled centroid of a plain grid is `crate::sampled`'s, which both
//! evaluators run.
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
use crate::sampled;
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
    let lanes = sampled::Degrees {
        values: degrees,
        base: plan.degree_offset as usize * LANES + k * W,
        stride: LANES,
    };
    if sampled::try_centroid(plan, grid, method, lanes, raw) {
        return;
    }
    let centroid = method == IntegralMethod::Centroid;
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
        sampled::run_sums(&grid.xs, lo, hi, &Curve(curve), (&mut area, &mut moment));
        sampled::centroid_of_sums((&area, &moment), ([0.0; W], [0.0; W]), raw);
        return;
    }
    for (l, r) in raw.iter_mut().enumerate() {
        for (i, y) in column[..n].iter_mut().enumerate() {
            *y = curve[i * W + l];
        }
        *r = grid_statistic(method, &grid.xs, &column[..n]);
    }
}

/// A sampled aggregate, a sub-group per sample.
struct Curve<'a>(&'a [f64]);

impl sampled::Sample<W> for Curve<'_> {
    #[inline(always)]
    fn at(&self, c: usize) -> Sub {
        *at(self.0, c * W)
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
        (TNorm::Minimum, SNorm::Maximum) => sampled::implied::<false, W>(y, d, mu),
        (TNorm::Product, SNorm::Maximum) => sampled::implied::<true, W>(y, d, mu),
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
    // The largest degree of each lane so far, > 0 where a term fired: a
    // vector maximum (degrees are >= +0 and never NaN), where a `bool`
    // per lane was compiled differently from one build to the next.
    let mut fired = [0.0; LANES];
    for t in 0..terms {
        let d = *group(degrees, offset + t);
        // Every lane tested, no early exit: the loop is vector compares.
        let mut any = false;
        for l in 0..LANES {
            fired[l] = max(fired[l], d[l]);
            any |= d[l] > 0.0;
        }
        if !any {
            continue;
        }
        for piece in pieces.lone_of(t) {
            let ((left, right), run) = (piece.line, piece.run);
            let (xa, xb) = (piece.xa, piece.xb);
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
            raw[l] = if fired[l] > 0.0 {
                centroid_of(area[l], moment[l])
            } else {
                f64::NAN
            };
        }
        return;
    }
    for l in 0..LANES {
        if fired[l] <= 0.0 {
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
