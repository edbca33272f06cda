//! Defuzzifiers: integral methods on a precomputed grid or exactly on
//! piecewise-linear pieces, and the weighted methods of Takagi-Sugeno and
//! Tsukamoto outputs. A result of NaN means "no rule fired".

use crate::model::{IntegralMethod, WeightedKind};
use crate::ops::{SNorm, TNorm};
use crate::table::{Grid, OutputPlan, Pieces};

/// Reusable buffers for the integral methods.
#[derive(Debug, Clone)]
pub(crate) struct Work {
    curve: Vec<f64>,
    breaks: Vec<f64>,
    segments: Vec<Segment>,
    active: Vec<Activated>,
    entries: Vec<(usize, f64)>,
}

impl Work {
    /// Replaces the activations the exact routines read (the batch
    /// evaluator's way in, one lane at a time).
    pub(crate) fn set_entries(&mut self, entries: impl Iterator<Item = (usize, f64)>) {
        self.entries.clear();
        self.entries.extend(entries);
    }

    pub(crate) fn new(curve: usize, breaks: usize, segments: usize, terms: usize) -> Self {
        Work {
            curve: vec![0.0; curve],
            breaks: Vec::with_capacity(breaks),
            segments: Vec::with_capacity(segments),
            active: Vec::with_capacity(terms),
            entries: Vec::with_capacity(terms),
        }
    }
}

/// A linear stretch of the aggregated set: (x, y) at both ends.
#[derive(Debug, Clone, Copy)]
struct Segment {
    xa: f64,
    xb: f64,
    ya: f64,
    yb: f64,
}

/// A term's line on one interval, with its activation degree.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Activated {
    pub(crate) degree: f64,
    pub(crate) left: f64,
    pub(crate) right: f64,
}

/// Defuzzifies an integral output from its (term, degree) activations and,
/// where one degree per term is read ([`OutputPlan::by_term`]), the same
/// as one degree per term (which the sampled centroid by runs reads).
pub(crate) fn integral(
    plan: &OutputPlan,
    method: IntegralMethod,
    (activations, degrees): (impl Iterator<Item = (usize, f64)> + Clone, Option<&[f64]>),
    work: &mut Work,
) -> f64 {
    match (&plan.grid, &plan.pieces) {
        (Some(grid), _) => {
            if let Some(v) = degrees.and_then(|d| sampled_centroid(plan, grid, method, d)) {
                return v;
            }
            let n = grid.xs.len();
            let curve = &mut work.curve[..n];
            let (lo, hi) = sample_curve(grid, plan.implication, plan.combine, activations, curve);
            if method == IntegralMethod::Centroid {
                // Outside the active terms' supports the curve is zero. The
                // range is widened to multiples of `PARTIALS`, so every sample
                // lands in the partial sum it would get over the whole grid:
                // the batch evaluator (`batch/defuzz.rs`) then sums the same
                // numbers in the same order and agrees to the last bit.
                let (lo, hi) = aligned(lo, hi, n);
                grid_statistic(method, &grid.xs[lo..hi], &curve[lo..hi])
            } else {
                grid_statistic(method, &grid.xs, curve)
            }
        }
        // The exact centroid from one degree per term is the evaluator's
        // own call (`OutputPlan::exact_centroid_by_degrees`), before this.
        (None, Some(pieces)) => exact(plan, pieces, method, activations, work),
        (None, None) => f64::NAN,
    }
}

/// The sampled centroid of a plain grid by runs (`sampled.rs`), from the
/// output's term degrees: the one the batch evaluator computes for each
/// lane. `None` where that scheme does not apply and the curve is summed.
fn sampled_centroid(
    plan: &OutputPlan,
    grid: &Grid,
    method: IntegralMethod,
    degrees: &[f64],
) -> Option<f64> {
    let degrees = crate::sampled::Degrees {
        values: degrees,
        base: 0,
        stride: 1,
    };
    let mut raw = [f64::NAN];
    crate::sampled::try_centroid(plan, grid, method, degrees, &mut raw).then_some(raw[0])
}

/// How many partial sums a sampled centroid keeps: sample `c` of a grid of
/// `n` goes to sum `c mod PARTIALS`, except the last `n mod PARTIALS`
/// samples, which go to the first. Independent chains of adds keep the
/// scalar sum from waiting on each add; the batch evaluator keeps the same
/// sums per lane (`batch/defuzz.rs`), which is why both read this one
/// constant. Changing it changes every sampled centroid in its last bits
/// (two sums instead of four took 3 % fewer batch instructions on the
/// anchor model and no less time).
pub(crate) const PARTIALS: usize = 4;

/// `lo..hi` widened to multiples of [`PARTIALS`] (the end clipped at `n`).
pub(crate) fn aligned(lo: usize, hi: usize, n: usize) -> (usize, usize) {
    if lo >= hi {
        return (0, 0);
    }
    let up = hi.div_ceil(PARTIALS) * PARTIALS;
    (lo / PARTIALS * PARTIALS, if up > n { n } else { up })
}

/// The partial sums added up in order, the first to the last.
#[inline(always)]
pub(crate) fn total(partials: &[f64; PARTIALS]) -> f64 {
    partials[1..].iter().fold(partials[0], |sum, &p| sum + p)
}

/// False for zero, negatives and NaN: "is there any area (or height) at all".
fn is_positive(v: f64) -> bool {
    v > 0.0
}

#[inline]
pub(crate) fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[inline]
pub(crate) fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The aggregated set on the grid: `curve[i] = A_t I(d_t, mu_t(x_i))`.
/// Returns the index range outside which it is zero.
fn sample_curve(
    grid: &Grid,
    implication: TNorm,
    combine: SNorm,
    activations: impl Iterator<Item = (usize, f64)>,
    curve: &mut [f64],
) -> (usize, usize) {
    let n = curve.len();
    curve.fill(0.0);
    let (mut lo_all, mut hi_all) = (n, 0);
    for (t, d) in activations {
        if d == 0.0 {
            continue;
        }
        // Beyond the term's support its membership is 0, and so is the
        // implied set, unless `T(d, 0)` is not (`bounded_difference` above
        // 1, `einstein`'s 0/0 at 2): fuzzylite implies over the whole range.
        let (lo, hi) = if implication.apply(d, 0.0) == 0.0 {
            (grid.support[t].0 as usize, grid.support[t].1 as usize)
        } else {
            (0, n)
        };
        lo_all = lo_all.min(lo);
        hi_all = hi_all.max(hi);
        let m = &grid.memberships[t * n + lo..t * n + hi];
        let curve = &mut curve[lo..hi];
        match (implication, combine) {
            (TNorm::Minimum, SNorm::Maximum) => curve
                .iter_mut()
                .zip(m)
                .for_each(|(y, &mu)| *y = max(*y, min(d, mu))),
            (TNorm::Product, SNorm::Maximum) => curve
                .iter_mut()
                .zip(m)
                .for_each(|(y, &mu)| *y = max(*y, d * mu)),
            _ => curve
                .iter_mut()
                .zip(m)
                .for_each(|(y, &mu)| *y = combine.apply(*y, implication.apply(d, mu))),
        }
    }
    if lo_all >= hi_all {
        (0, 0)
    } else {
        (lo_all, hi_all)
    }
}

/// fuzzylite's statistics of a sampled set (see pyfuzzylite's defuzzifiers).
pub(crate) fn grid_statistic(method: IntegralMethod, xs: &[f64], ys: &[f64]) -> f64 {
    match method {
        IntegralMethod::Centroid => {
            // Independent partial sums ([`PARTIALS`]): the adds pipeline
            // instead of waiting on each other (the order differs from
            // fuzzylite's only by rounding).
            let (mut area, mut moment) = ([0.0; PARTIALS], [0.0; PARTIALS]);
            let (xc, yc) = (xs.chunks_exact(PARTIALS), ys.chunks_exact(PARTIALS));
            let (xr, yr) = (xc.remainder(), yc.remainder());
            for (xk, yk) in xc.zip(yc) {
                for k in 0..PARTIALS {
                    area[k] += yk[k];
                    moment[k] += xk[k] * yk[k];
                }
            }
            for (&x, &y) in xr.iter().zip(yr) {
                area[0] += y;
                moment[0] += x * y;
            }
            total(&moment) / total(&area)
        }
        IntegralMethod::Bisector => grid_bisector(xs, ys),
        _ => grid_maximum(method, xs, ys),
    }
}

/// The sample(s) where the cumulative area is closest to half, averaged.
/// A NaN sample (an implication's 0/0) adds no area, as pyfuzzylite's
/// `nancumsum` counts it, and ties with the sample before it. The area may
/// be negative (an implication below 0); a NaN share (a total of 0 or
/// infinity) makes the value NaN, as numpy's `min` over the shares does.
fn grid_bisector(xs: &[f64], ys: &[f64]) -> f64 {
    let area = |y: f64| if y.is_nan() { 0.0 } else { y };
    let total: f64 = ys.iter().map(|&y| area(y)).sum();
    let mut best = f64::INFINITY;
    let (mut sum_x, mut count, mut cumulative) = (0.0, 0.0, 0.0);
    for (&x, &y) in xs.iter().zip(ys) {
        cumulative += area(y);
        let gap = (cumulative / total - 0.5).abs();
        if gap.is_nan() {
            return f64::NAN;
        }
        if gap < best {
            best = gap;
            sum_x = x;
            count = 1.0;
        } else if gap == best {
            sum_x += x;
            count += 1.0;
        }
    }
    sum_x / count
}

/// The smallest, largest or mean sample at the set's top. A NaN sample
/// makes the top NaN, as numpy's `max` does in pyfuzzylite, and then no
/// sample is at it: the value is NaN.
fn grid_maximum(method: IntegralMethod, xs: &[f64], ys: &[f64]) -> f64 {
    let top = ys.iter().copied().fold(0.0, max);
    if !is_positive(top) || ys.iter().any(|y| y.is_nan()) {
        return f64::NAN;
    }
    let mut at_top = xs
        .iter()
        .zip(ys)
        .filter(|(_, &y)| y == top)
        .map(|(&x, _)| x);
    match method {
        IntegralMethod::SmallestOfMaximum => at_top.next().unwrap_or(f64::NAN),
        IntegralMethod::LargestOfMaximum => at_top.next_back().unwrap_or(f64::NAN),
        _ => {
            let (sum, count) = at_top.fold((0.0, 0.0), |(s, c), x| (s + x, c + 1.0));
            sum / count
        }
    }
}

/// Exact integration over the piecewise-linear aggregated set.
fn exact(
    plan: &OutputPlan,
    pieces: &Pieces,
    method: IntegralMethod,
    activations: impl Iterator<Item = (usize, f64)>,
    work: &mut Work,
) -> f64 {
    let terms = plan.terms.len();
    let centroid_only = method == IntegralMethod::Centroid;
    // Activations with a positive degree. Under max aggregation each term
    // arrives once, already merged; under sum every activation stays separate
    // (sum of clipped sets is not the clip of the summed degree).
    work.entries.clear();
    work.entries.extend(activations.filter(|&(_, d)| d > 0.0));
    if work.entries.is_empty() {
        return f64::NAN;
    }
    if centroid_only {
        return exact_centroid(plan, pieces, work);
    }
    let (mut area, mut moment) = (0.0, 0.0);
    work.segments.clear();
    for (j, w) in pieces.knots.windows(2).enumerate() {
        let (xa, xb) = (w[0], w[1]);
        let lines = &pieces.lines[j * terms..(j + 1) * terms];
        work.active.clear();
        for &(t, degree) in &work.entries {
            let (left, right) = lines[t];
            if left > 0.0 || right > 0.0 {
                work.active.push(Activated {
                    degree,
                    left,
                    right,
                });
            }
        }
        if work.active.is_empty() {
            continue;
        }
        interval_breaks(
            &work.active,
            plan.implication,
            plan.combine,
            &mut work.breaks,
        );
        let mut u0 = 0.0;
        let mut y0 = aggregate_at(&work.active, plan.implication, plan.combine, 0.0);
        for k in 0..=work.breaks.len() {
            let u1 = work.breaks.get(k).copied().unwrap_or(1.0);
            let y1 = aggregate_at(&work.active, plan.implication, plan.combine, u1);
            let (x0, x1) = (xa + (xb - xa) * u0, xa + (xb - xa) * u1);
            let h = x1 - x0;
            area += 0.5 * (y0 + y1) * h;
            moment += h * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)) / 6.0;
            if !centroid_only {
                work.segments.push(Segment {
                    xa: x0,
                    xb: x1,
                    ya: y0,
                    yb: y1,
                });
            }
            u0 = u1;
            y0 = y1;
        }
    }
    match method {
        IntegralMethod::Centroid => moment / area,
        IntegralMethod::Bisector => exact_bisector(&work.segments, area),
        _ => exact_maximum(method, &work.segments),
    }
}

/// Exact centroid, visiting each activated term's own intervals: where a term
/// is alone its clipped pieces integrate in closed form; only the intervals
/// that several terms share go through the general break-point routine.
fn exact_centroid(plan: &OutputPlan, pieces: &Pieces, work: &mut Work) -> f64 {
    let mut sums = (0.0, 0.0);
    for &(t, degree) in &work.entries {
        sums = add_lone_intervals(plan, pieces, (t, degree), sums);
    }
    let (area, moment) = shared_moments(plan, pieces, work, sums);
    centroid_of(area, moment)
}

/// [`exact_centroid`] from one degree per term (max aggregation), read in
/// place: the replay's hot path (Table II defuzzifies two outputs a
/// sample). The terms and intervals are visited in the order the entries
/// would visit them, so the sums are the same to the bit; the entries are
/// only built when an interval is shared.
pub(crate) fn exact_centroid_of_degrees(
    plan: &OutputPlan,
    pieces: &Pieces,
    degrees: &[f64],
    work: &mut Work,
) -> f64 {
    let mut fired = false;
    let mut sums = (0.0, 0.0);
    for (t, &d) in degrees.iter().enumerate() {
        if is_positive(d) {
            fired = true;
            sums = add_lone_intervals(plan, pieces, (t, d), sums);
        }
    }
    if !fired {
        return f64::NAN;
    }
    if !pieces.shared_list.is_empty() {
        work.entries.clear();
        let positive = degrees.iter().copied().enumerate();
        work.entries
            .extend(positive.filter(|&(_, d)| is_positive(d)));
        sums = shared_moments(plan, pieces, work, sums);
    }
    centroid_of(sums.0, sums.1)
}

/// Adds to `(area, moment)` the moments of term `t` clipped at `degree` on
/// each interval of its span that no other term shares.
#[inline(always)]
fn add_lone_intervals(
    plan: &OutputPlan,
    pieces: &Pieces,
    (t, degree): (usize, f64),
    (mut area, mut moment): (f64, f64),
) -> (f64, f64) {
    for piece in pieces.lone_of(t) {
        let (left, right) = piece.line;
        let a = Activated {
            degree,
            left,
            right,
        };
        let (da, dm) = single_term_moments(&a, plan.implication, piece.xa, piece.xb, piece.run);
        area += da;
        moment += dm;
    }
    (area, moment)
}

/// The centroid from [`trapezoid_moments`]' scaled sums (twice the area,
/// six times the moment).
#[inline]
pub(crate) fn centroid_of(area_x2: f64, moment_x6: f64) -> f64 {
    moment_x6 / (3.0 * area_x2)
}

/// Adds the intervals several terms share to `(area, moment)` (the terms
/// are `work`'s entries): the general break-point routine, continuing the
/// caller's sums so that every path adds in one order.
pub(crate) fn shared_moments(
    plan: &OutputPlan,
    pieces: &Pieces,
    work: &mut Work,
    (mut area, mut moment): (f64, f64),
) -> (f64, f64) {
    let terms = plan.terms.len();
    for &j in &pieces.shared_list {
        let j = j as usize;
        let (xa, xb) = (pieces.knots[j], pieces.knots[j + 1]);
        let lines = &pieces.lines[j * terms..(j + 1) * terms];
        work.active.clear();
        for &(t, degree) in &work.entries {
            let (left, right) = lines[t];
            if left > 0.0 || right > 0.0 {
                work.active.push(Activated {
                    degree,
                    left,
                    right,
                });
            }
        }
        let (da, dm) = match work.active.as_slice() {
            [] => (0.0, 0.0),
            [one] => {
                let run = run_per_rise(xa, xb, one.left, one.right);
                single_term_moments(one, plan.implication, xa, xb, run)
            }
            _ => {
                interval_breaks(
                    &work.active,
                    plan.implication,
                    plan.combine,
                    &mut work.breaks,
                );
                let mut acc = (0.0, 0.0);
                let mut u0 = 0.0;
                let mut y0 = aggregate_at(&work.active, plan.implication, plan.combine, 0.0);
                for k in 0..=work.breaks.len() {
                    let u1 = work.breaks.get(k).copied().unwrap_or(1.0);
                    let y1 = aggregate_at(&work.active, plan.implication, plan.combine, u1);
                    let (x0, x1) = (xa + (xb - xa) * u0, xa + (xb - xa) * u1);
                    let (da, dm) = trapezoid_moments(x0, x1, y0, y1);
                    acc = (acc.0 + da, acc.1 + dm);
                    u0 = u1;
                    y0 = y1;
                }
                acc
            }
        };
        area += da;
        moment += dm;
    }
    (area, moment)
}

/// Twice the area and six times the first moment under the line from
/// `(x0, y0)` to `(x1, y1)`. The constant factors cancel in the centroid
/// ([`centroid_of`]), so the sums skip them: a division per interval is
/// the most expensive step of the batch path's exact centroid.
#[inline]
pub(crate) fn trapezoid_moments(x0: f64, x1: f64, y0: f64, y1: f64) -> (f64, f64) {
    let h = x1 - x0;
    (
        (y0 + y1) * h,
        h * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)),
    )
}

/// Twice the area and six times the moment (as [`trapezoid_moments`]) of
/// one activated term alone on `[xa, xb]`.
#[inline]
pub(crate) fn single_term_moments(
    a: &Activated,
    implication: TNorm,
    xa: f64,
    xb: f64,
    run: f64,
) -> (f64, f64) {
    let trapezoid = trapezoid_moments;
    let (l, r, d) = (a.left, a.right, a.degree);
    if implication == TNorm::Product {
        return trapezoid(xa, xb, d * l, d * r);
    }
    if (l - d) * (r - d) < 0.0 {
        // The line crosses the clip level inside the interval.
        let xc = crossing(xa, d, l, run);
        let (a0, m0) = trapezoid(xa, xc, min(d, l), d);
        let (a1, m1) = trapezoid(xc, xb, d, min(d, r));
        (a0 + a1, m0 + m1)
    } else {
        trapezoid(xa, xb, min(d, l), min(d, r))
    }
}

/// `(xb - xa) / (r - l)` for the line from `l` at `xa` to `r` at `xb`
/// (infinite when it is flat, and then never used: a flat line does not
/// cross a clip level).
pub(crate) fn run_per_rise(xa: f64, xb: f64, l: f64, r: f64) -> f64 {
    (xb - xa) / (r - l)
}

/// Where the line from `l` at `xa` with [`run_per_rise`] `run` reaches the
/// clip level `d`. Both evaluators compute it so, and agree to the bit.
#[inline(always)]
pub(crate) fn crossing(xa: f64, d: f64, l: f64, run: f64) -> f64 {
    xa + (d - l) * run
}

/// The activated term's value at fraction `u` of the interval.
#[inline]
fn activated_at(a: &Activated, implication: TNorm, u: f64) -> f64 {
    let line = a.left + (a.right - a.left) * u;
    match implication {
        TNorm::Product => a.degree * line,
        _ => min(a.degree, line),
    }
}

#[inline]
fn aggregate_at(active: &[Activated], implication: TNorm, combine: SNorm, u: f64) -> f64 {
    active.iter().fold(0.0, |y, a| match combine {
        SNorm::Sum => y + activated_at(a, implication, u),
        _ => max(y, activated_at(a, implication, u)),
    })
}

/// Where inside (0, 1) the aggregated set may change slope: clip crossings,
/// and (for max) crossings between the linear pieces of any two terms.
fn interval_breaks(
    active: &[Activated],
    implication: TNorm,
    combine: SNorm,
    breaks: &mut Vec<f64>,
) {
    breaks.clear();
    let mut add = |u: f64| {
        if u > 0.0 && u < 1.0 {
            breaks.push(u);
        }
    };
    // Each activated term as linear pieces p + q u.
    let pieces = |a: &Activated| -> [(f64, f64); 2] {
        match implication {
            TNorm::Product => [(a.degree * a.left, a.degree * (a.right - a.left)); 2],
            _ => [(a.left, a.right - a.left), (a.degree, 0.0)],
        }
    };
    for a in active {
        if implication != TNorm::Product && a.right != a.left {
            add((a.degree - a.left) / (a.right - a.left));
        }
    }
    if combine == SNorm::Maximum {
        for (i, a) in active.iter().enumerate() {
            for b in &active[i + 1..] {
                for (p1, q1) in pieces(a) {
                    for (p2, q2) in pieces(b) {
                        if q1 != q2 {
                            add((p2 - p1) / (q1 - q2));
                        }
                    }
                }
            }
        }
    }
    insertion_sort(breaks);
    breaks.dedup();
}

/// Sorts the few break points of an interval (faster than a general sort at this size).
fn insertion_sort(v: &mut [f64]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

fn exact_bisector(segments: &[Segment], area: f64) -> f64 {
    if !is_positive(area) {
        return f64::NAN;
    }
    let mut remaining = 0.5 * area;
    for s in segments {
        let h = s.xb - s.xa;
        let a = 0.5 * (s.ya + s.yb) * h;
        if a >= remaining && a > 0.0 {
            // Solve ya s + (yb - ya) / (2h) s^2 = remaining for s in [0, h].
            let k = (s.yb - s.ya) / (2.0 * h);
            let root = (s.ya * s.ya + 4.0 * k * remaining).max(0.0).sqrt();
            return s.xa + 2.0 * remaining / (s.ya + root);
        }
        remaining -= a;
    }
    segments.last().map_or(f64::NAN, |s| s.xb)
}

fn exact_maximum(method: IntegralMethod, segments: &[Segment]) -> f64 {
    let top = segments.iter().fold(0.0, |m, s| max(m, max(s.ya, s.yb)));
    if !is_positive(top) {
        return f64::NAN;
    }
    let tol = 1e-12 * top.max(1.0);
    let near = |y: f64| (y - top).abs() <= tol;
    let points = segments
        .iter()
        .flat_map(|s| [(s.xa, s.ya), (s.xb, s.yb)])
        .filter(|&(_, y)| near(y));
    let smallest = points.clone().map(|p| p.0).fold(f64::INFINITY, min);
    let largest = points.map(|p| p.0).fold(f64::NEG_INFINITY, max);
    match method {
        IntegralMethod::SmallestOfMaximum => smallest,
        IntegralMethod::LargestOfMaximum => largest,
        _ => {
            let (len, weighted) = segments
                .iter()
                .filter(|s| near(s.ya) && near(s.yb))
                .fold((0.0, 0.0), |(l, w), s| {
                    (l + (s.xb - s.xa), w + (s.xb - s.xa) * 0.5 * (s.xa + s.xb))
                });
            if len > 0.0 {
                weighted / len
            } else {
                0.5 * (smallest + largest)
            }
        }
    }
}

/// Weighted average or sum over the terms some rule activated (a degree
/// slot not NaN: `OutputPlan::presence`), as fuzzylite's over its list of
/// activated terms: every one takes part, at any degree (at 0 a Tsukamoto
/// term's infinite `z` makes the sum NaN, as there); with none, NaN.
pub(crate) fn weighted(
    plan: &OutputPlan,
    kind: WeightedKind,
    degrees: &[f64],
    inputs: &[f64],
    average: bool,
) -> f64 {
    let (mut sum_wz, mut sum_w, mut any) = (0.0, 0.0, false);
    for (shape, &w) in plan.terms.iter().zip(degrees) {
        if w.is_nan() {
            continue;
        }
        any = true;
        let z = match kind {
            WeightedKind::TakagiSugeno => shape.kind.membership(w, inputs),
            WeightedKind::Tsukamoto => shape.tsukamoto(w),
        };
        sum_wz += w * z;
        sum_w += w;
    }
    if !any || sum_w == 0.0 {
        f64::NAN
    } else if average {
        sum_wz / sum_w
    } else {
        sum_wz
    }
}

/// The aggregated set's membership at one point, for traces and plots.
pub(crate) fn aggregated_membership(
    plan: &OutputPlan,
    x: f64,
    activations: impl Iterator<Item = (usize, f64)>,
) -> f64 {
    activations.fold(0.0, |y, (t, d)| {
        plan.combine.apply(
            y,
            plan.implication.apply(d, plan.terms[t].membership(x, &[])),
        )
    })
}
