//! The sampled centroid of a plain grid under min or product implication
//! and max aggregation, for `N` rows at once: the scalar evaluator runs it
//! with one lane, the batch evaluator with a sub-group of eight. Both
//! evaluators therefore add the same numbers in the same order and agree to
//! the last bit.
//!
//! The grid's samples are visited run by run ([`Grid::runs`]): where one
//! term alone is nonzero and on a line ([`SampleLine`]), the run's area and
//! moment are closed sums in the count of samples the degree clips; where
//! several terms overlap, or the term is a curve, each sample's aggregate is
//! made from the terms nonzero there and added to [`PARTIALS`] partial
//! sums. Nothing is zeroed, stored or read back, and a run no fired term
//! reaches is not visited at all.
//!
//! The closed sums are the samples' sums with the memberships on their
//! line, associated differently: they differ from adding sample after
//! sample only by rounding (`a_line_s_sums_are_the_sums_of_its_samples`
//! and `the_centroid_by_runs_and_lines_is_the_curve_s` below hold them to
//! 1e-12).

use crate::defuzz::{max, min, total, PARTIALS};
use crate::model::IntegralMethod;
use crate::ops::TNorm;
use crate::table::{Grid, OutputPlan, SampleLine};

/// At most this many terms of an output are aggregated sample by sample in
/// [`centroid`] (the ones fired are listed on the stack); more take the
/// curve.
pub(crate) const FUSED_TERMS: usize = 16;

/// Each term's degree in `N` lanes: `N` values from `base + t * stride`.
/// The batch evaluator's lane groups have a stride of a group and a base at
/// the sub-group; the scalar evaluator's degrees have a stride of one.
#[derive(Clone, Copy)]
pub(crate) struct Degrees<'a> {
    /// The degrees.
    pub(crate) values: &'a [f64],
    /// Where term 0's lanes start.
    pub(crate) base: usize,
    /// From one term's lanes to the next's.
    pub(crate) stride: usize,
}

impl<'a> Degrees<'a> {
    /// Term `t`'s degrees.
    #[inline(always)]
    fn of<const N: usize>(self, t: usize) -> &'a [f64; N] {
        self.values[self.base + t * self.stride..][..N]
            .try_into()
            .expect("the slice is N long")
    }
}

/// A sample's aggregate in `N` lanes, from its index on the grid. A trait
/// with inlined methods rather than a closure: a closure is a function of
/// its own, compiled once without the vector instruction sets the batch
/// kernel is built for (`batch/kernel.rs`), and each sample then called it
/// and read its result back from memory.
pub(crate) trait Sample<const N: usize> {
    /// The aggregate at sample `c`.
    fn at(&self, c: usize) -> [f64; N];
}

/// One fired term.
struct One<'a, const PRODUCT: bool, const N: usize> {
    d: &'a [f64; N],
    mu: &'a [f64],
}

impl<const PRODUCT: bool, const N: usize> Sample<N> for One<'_, PRODUCT, N> {
    #[inline(always)]
    fn at(&self, c: usize) -> [f64; N] {
        first::<PRODUCT, N>(self.d, self.mu[c])
    }
}

/// Two fired terms (most overlaps: two neighbours), their degrees and
/// memberships held outside the sample loop.
struct Two<'a, const PRODUCT: bool, const N: usize> {
    d: [&'a [f64; N]; 2],
    mu: [&'a [f64]; 2],
}

impl<const PRODUCT: bool, const N: usize> Sample<N> for Two<'_, PRODUCT, N> {
    #[inline(always)]
    fn at(&self, c: usize) -> [f64; N] {
        let y = first::<PRODUCT, N>(self.d[0], self.mu[0][c]);
        implied::<PRODUCT, N>(&y, self.d[1], self.mu[1][c])
    }
}

/// Any number of fired terms, through their list.
struct Many<'a, const PRODUCT: bool> {
    terms: &'a [usize],
    degrees: Degrees<'a>,
    memberships: &'a [f64],
    n: usize,
}

impl<const PRODUCT: bool, const N: usize> Sample<N> for Many<'_, PRODUCT> {
    #[inline(always)]
    fn at(&self, c: usize) -> [f64; N] {
        // A loop, not a fold: `fold` is a function of its own too.
        let mut y = [0.0; N];
        for &t in self.terms {
            let mu = self.memberships[t * self.n + c];
            y = implied::<PRODUCT, N>(&y, self.degrees.of(t), mu);
        }
        y
    }
}

/// [`centroid`] where this scheme applies: a centroid of a plain grid under
/// max aggregation and min or product implication. False, and nothing
/// written, elsewhere: then the curve is summed. Both evaluators ask here,
/// so they take the same way for the same output.
#[inline(always)]
pub(crate) fn try_centroid<const N: usize>(
    plan: &OutputPlan,
    grid: &Grid,
    method: IntegralMethod,
    degrees: Degrees<'_>,
    raw: &mut [f64; N],
) -> bool {
    if !grid.plain || method != IntegralMethod::Centroid || !plan.by_term() {
        return false;
    }
    let terms = plan.terms.len();
    match plan.implication {
        TNorm::Minimum => centroid::<false, N>(grid, terms, degrees, raw),
        TNorm::Product => centroid::<true, N>(grid, terms, degrees, raw),
        _ => false,
    }
}

/// The centroid of every lane of a plain grid, from each term's degrees,
/// under min (`PRODUCT` false) or product implication and max aggregation;
/// NaN in a lane where nothing fired. False, and nothing written, for more
/// than [`FUSED_TERMS`] terms.
///
/// The numbers are exact to the scheme: a term left out of an overlap adds
/// `max(y, +0) = y` (a plain grid is finite and >= +0 everywhere, and so
/// are the degrees), a run left out adds +0 to sums that are never -0, and
/// every overlap sample goes to the partial sum [`run_sums`] gives it.
#[inline(always)]
fn centroid<const PRODUCT: bool, const N: usize>(
    grid: &Grid,
    terms: usize,
    degrees: Degrees<'_>,
    raw: &mut [f64; N],
) -> bool {
    let n = grid.xs.len();
    if terms > FUSED_TERMS {
        return false;
    }
    let mut fired = [false; FUSED_TERMS];
    for (t, fired) in fired.iter_mut().enumerate().take(terms) {
        *fired = degrees
            .of::<N>(t)
            .iter()
            .fold(false, |any, &d| any | (d != 0.0));
    }
    let (mut area, mut moment) = ([[0.0; N]; PARTIALS], [[0.0; N]; PARTIALS]);
    let mut solo = ([0.0; N], [0.0; N]);
    let mu = |t: usize| &grid.memberships[t * n..(t + 1) * n];
    let mut fired_here = [0usize; FUSED_TERMS];
    for run in &grid.runs {
        let (lo, hi) = (run.lo as usize, run.hi as usize);
        let run_terms = &grid.run_terms[run.terms.start as usize..run.terms.end as usize];
        let sums = (&mut area, &mut moment);
        // Most runs have one term: it fired or not, without a list.
        if let &[t] = run_terms {
            let t = t as usize;
            match (fired[t], run.line) {
                (false, _) => {}
                (true, Some(i)) => {
                    line::<PRODUCT, N>(&grid.lines[i as usize], degrees.of(t), &mut solo)
                }
                (true, None) => {
                    let one = One::<PRODUCT, N> {
                        d: degrees.of(t),
                        mu: mu(t),
                    };
                    run_sums(&grid.xs, lo, hi, &one, sums);
                }
            }
            continue;
        }
        let mut count = 0;
        for &t in run_terms {
            fired_here[count] = t as usize;
            count += usize::from(fired[t as usize]);
        }
        match fired_here[..count] {
            [] => {}
            [t] => {
                let one = One::<PRODUCT, N> {
                    d: degrees.of(t),
                    mu: mu(t),
                };
                run_sums(&grid.xs, lo, hi, &one, sums);
            }
            [t0, t1] => {
                let two = Two::<PRODUCT, N> {
                    d: [degrees.of(t0), degrees.of(t1)],
                    mu: [mu(t0), mu(t1)],
                };
                run_sums(&grid.xs, lo, hi, &two, sums);
            }
            _ => {
                let many = Many::<PRODUCT> {
                    terms: &fired_here[..count],
                    degrees,
                    memberships: &grid.memberships,
                    n,
                };
                run_sums(&grid.xs, lo, hi, &many, sums);
            }
        }
    }
    centroid_of_sums((&area, &moment), solo, raw);
    true
}

/// Each lane's centroid from its partial sums, added in
/// `crate::defuzz::grid_statistic`'s order, and its one-term runs' sums
/// (`solo`). With no such runs `solo` is +0, which leaves the totals as
/// they are: an area or moment sum that starts at +0 is never -0.
#[inline(always)]
pub(crate) fn centroid_of_sums<const N: usize>(
    (area, moment): (&[[f64; N]; PARTIALS], &[[f64; N]; PARTIALS]),
    solo: ([f64; N], [f64; N]),
    raw: &mut [f64; N],
) {
    for l in 0..N {
        let lane = |sums: &[[f64; N]; PARTIALS]| std::array::from_fn(|p| sums[p][l]);
        let a = total(&lane(area)) + solo.0[l];
        raw[l] = (total(&lane(moment)) + solo.1[l]) / a;
    }
}

/// Adds a linear run's area and moment under degree `d` to `solo`, lane by
/// lane ([`SampleLine`]): under product implication `d` times the whole
/// run's, under min the first `k` samples' own and `d` for each of the rest.
#[inline(always)]
fn line<const PRODUCT: bool, const N: usize>(
    line: &SampleLine,
    d: &[f64; N],
    (area, moment): &mut ([f64; N], [f64; N]),
) {
    if PRODUCT {
        // `max(+0, d * mu)` is `d * mu`: the run is `d` times its sums.
        for l in 0..N {
            area[l] += d[l] * line.whole.0;
            moment[l] += d[l] * line.whole.1;
        }
        return;
    }
    let t1_m = triangular(line.m);
    for l in 0..N {
        let k = not_above(line, d[l]);
        let (below_area, below_moment) = line_sums(line, k);
        let rest = line.m - k;
        // The positions of the clipped samples, `x0 + h * j` for `j = k..m`.
        let rest_x = line.x0 * rest + line.h * (t1_m - triangular(k));
        // A choice, not `d * 0`: an infinite degree times no samples would
        // be NaN.
        let (clipped_area, clipped_moment) = if rest > 0.0 {
            (d[l] * rest, d[l] * rest_x)
        } else {
            (0.0, 0.0)
        };
        area[l] += below_area + clipped_area;
        moment[l] += below_moment + clipped_moment;
    }
}

/// How many of a line's samples are not above `d` (`min(d, mu)` is then
/// `mu`): `floor((d - a) / b) + 1` held to `0..=m`, as a whole number in an
/// `f64`. A flat line gives all of them when `d` is above it and none when
/// below; `d` on it gives none (the same sums but for rounding).
///
/// A degree below the smallest membership gives none, whatever the
/// rounding: `(0 - a) / b + 1` is exactly 1 when `a / b` is below 2^-54,
/// and a lane whose term did not fire must add nothing, as the scalar
/// evaluator, which skips that term, does (a group of lanes sums a term's
/// line in every lane once one of them fired it).
#[inline(always)]
fn not_above(line: &SampleLine, d: f64) -> f64 {
    let v = (d - line.a) * line.inv_b + 1.0;
    // `max` then `min`, which also send a NaN (a flat line at `d`) to 0.
    let v = min(max(v, 0.0), line.m);
    // `floor` of 0 <= v < 2^51 without a library call: rounded to a whole
    // number by adding and taking away 2^52, then one less if that went up.
    const ROUND: f64 = 4_503_599_627_370_496.0;
    let r = (v + ROUND) - ROUND;
    let k = if r > v { r - 1.0 } else { r };
    if d < line.a {
        0.0
    } else {
        k
    }
}

/// `0 + 1 + ... + (k - 1)`, exact for any `k` a grid can have.
#[inline(always)]
fn triangular(k: f64) -> f64 {
    k * (k - 1.0) * 0.5
}

/// The area and moment of a line's first `k` samples at their own
/// memberships: `sum a + b j` and `sum (x0 + h j)(a + b j)` over `j < k`,
/// from the sums of `j` and `j^2`. Those are whole numbers, exact in an
/// `f64` up to 2^53 (the sum of `j` for any grid the checker allows, the
/// sum of `j^2` up to about 200 000 samples) and within a rounding beyond.
#[inline(always)]
pub(crate) fn line_sums(line: &SampleLine, k: f64) -> (f64, f64) {
    // `sum j^2 = t1 (2k - 1) / 3`, the third taken with the constant
    // factor: no division per lane.
    let t1 = triangular(k);
    let (x0, a, b, h) = (line.x0, line.a, line.b, line.h);
    let area = a * k + b * t1;
    let moment = x0 * a * k + (x0 * b + h * a) * t1 + (h * b / 3.0) * (t1 * (2.0 * k - 1.0));
    (area, moment)
}

/// `max(y, d * mu)` (`PRODUCT`) or `max(y, min(d, mu))` lane by lane: one
/// term's implied set added to a sample's aggregate.
#[inline(always)]
pub(crate) fn implied<const PRODUCT: bool, const N: usize>(
    y: &[f64; N],
    d: &[f64; N],
    mu: f64,
) -> [f64; N] {
    let mut next = [0.0; N];
    for l in 0..N {
        let v = if PRODUCT { d[l] * mu } else { min(d[l], mu) };
        next[l] = max(y[l], v);
    }
    next
}

/// [`implied`] on an empty aggregate: the implied value itself, which is
/// `max(+0, v)` to the bit (`v` is >= +0 and never NaN on a plain grid).
#[inline(always)]
fn first<const PRODUCT: bool, const N: usize>(d: &[f64; N], mu: f64) -> [f64; N] {
    let mut y = [0.0; N];
    for l in 0..N {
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
pub(crate) fn run_sums<const N: usize>(
    xs: &[f64],
    lo: usize,
    hi: usize,
    sample: &impl Sample<N>,
    (area_sums, moment_sums): (&mut [[f64; N]; PARTIALS], &mut [[f64; N]; PARTIALS]),
) {
    // Worked on as copies and written back at the end: sums that nothing
    // else can point at stay in registers through the loop (3 % fewer
    // instructions per anchor row than through the references).
    let (mut area, mut moment) = (*area_sums, *moment_sums);
    let whole = xs.len() / PARTIALS * PARTIALS;
    let end = hi.min(whole);
    let mut group = lo / PARTIALS * PARTIALS;
    let sums = (&mut area, &mut moment);
    let first = lo.div_ceil(PARTIALS) * PARTIALS;
    let last = end / PARTIALS * PARTIALS;
    if N == 1 && first < last {
        // One lane: the groups that lie wholly in the run are added without
        // the per-sample test, so their four samples go to the four sums as
        // one vector operation; the same additions in the same order. (For
        // eight lanes this third copy of the body compiled worse.)
        if group < first {
            add_partial_group(xs, (lo, end), group, sample, (&mut *sums.0, &mut *sums.1));
        }
        for g in (first..last).step_by(PARTIALS) {
            for p in 0..PARTIALS {
                add_to(
                    p,
                    xs[g + p],
                    &sample.at(g + p),
                    (&mut *sums.0, &mut *sums.1),
                );
            }
        }
        group = last;
    }
    while group < end {
        add_partial_group(xs, (lo, end), group, sample, (&mut *sums.0, &mut *sums.1));
        group += PARTIALS;
    }
    for c in lo.max(whole)..hi {
        add_to(0, xs[c], &sample.at(c), (&mut *sums.0, &mut *sums.1));
    }
    (*area_sums, *moment_sums) = (area, moment);
}

/// The samples of group `group` that are in `lo..end`, each to its
/// partial sum (what [`run_sums`]'s loop does for a group).
#[inline(always)]
fn add_partial_group<const N: usize>(
    xs: &[f64],
    (lo, end): (usize, usize),
    group: usize,
    sample: &impl Sample<N>,
    (area, moment): (&mut [[f64; N]; PARTIALS], &mut [[f64; N]; PARTIALS]),
) {
    for p in 0..PARTIALS {
        let c = group + p;
        if c >= lo && c < end {
            add_to(p, xs[c], &sample.at(c), (&mut *area, &mut *moment));
        }
    }
}

/// One sample `y` at `x` added to partial sum `p` of every lane.
#[inline(always)]
fn add_to<const N: usize>(
    p: usize,
    x: f64,
    y: &[f64; N],
    (area, moment): (&mut [[f64; N]; PARTIALS], &mut [[f64; N]; PARTIALS]),
) {
    for l in 0..N {
        area[p][l] += y[l];
        moment[p][l] += x * y[l];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defuzz::aligned;
    use crate::model::{IntegralMethod, Scheme};
    use crate::shape::{Shape, ShapeKind};

    use crate::test_rng::Rng;

    /// A line's area and moment under min and product implication are its
    /// samples' sums added one by one, to rounding: for rising, falling and
    /// flat lines, on positions of either sign, at degrees of 0, below,
    /// on, between and above the samples.
    #[test]
    fn a_line_s_sums_are_the_sums_of_its_samples() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        for case in 0..2000 {
            let m = 1 + rng.below(300);
            let a = rng.next() * 0.3;
            let b = if case % 7 == 0 {
                0.0
            } else {
                rng.next() * 0.7 / m as f64
            };
            let (x0, h) = (rng.next() * 20.0 - 10.0, (rng.next() - 0.5) * 0.2);
            let mu = |j: usize| a + b * j as f64;
            let d = match case % 5 {
                0 => 0.0,
                1 => mu(rng.below(m)),
                2 => a * rng.next(),
                _ => rng.next() * (mu(m - 1) * 1.2),
            };
            let mut fitted = SampleLine {
                m: m as f64,
                a,
                b,
                inv_b: 1.0 / b,
                x0,
                h,
                whole: (0.0, 0.0),
            };
            fitted.whole = line_sums(&fitted, m as f64);
            for product in [false, true] {
                let (mut area, mut moment) = (0.0, 0.0);
                let mut scale = 0.0;
                for j in 0..m {
                    let y = if product { d * mu(j) } else { min(d, mu(j)) };
                    let x = x0 + h * j as f64;
                    area += y;
                    moment += x * y;
                    scale += x.abs() * y;
                }
                let mut got = ([0.0], [0.0]);
                if product {
                    line::<true, 1>(&fitted, &[d], &mut got);
                } else {
                    line::<false, 1>(&fitted, &[d], &mut got);
                }
                let what = format!("case {case}: m {m} a {a} b {b} d {d} product {product}");
                assert!((got.0[0] - area).abs() <= 1e-12 * area, "area, {what}");
                assert!((got.1[0] - moment).abs() <= 1e-12 * scale, "moment, {what}");
            }
        }
    }

    /// Some terms of each kind the grid handles: lines with knots between
    /// and on samples, a jump, a flat top, and curves that are not lines.
    fn random_terms(rng: &mut Rng) -> Vec<Shape> {
        let mut terms = Vec::new();
        for _ in 0..2 + rng.below(4) {
            let mut p: Vec<f64> = (0..4)
                .map(|_| (rng.next() * 12.0 - 2.0).round() / 2.0)
                .collect();
            p.sort_by(f64::total_cmp);
            let [a, b, c, d] = [p[0], p[1], p[2], p[3]];
            let kind = match rng.below(5) {
                0 => ShapeKind::Triangle { a, b, c: d },
                1 => ShapeKind::Trapezoid { a, b, c, d },
                2 => ShapeKind::Rectangle { start: a, end: d },
                3 => ShapeKind::Gaussian {
                    mean: b,
                    sd: 0.2 + rng.next(),
                },
                _ => ShapeKind::Ramp { start: a, end: c },
            };
            let height = if rng.below(3) == 0 {
                0.5 + rng.next()
            } else {
                1.0
            };
            terms.push(Shape { kind, height });
        }
        terms
    }

    /// The centroid by runs and lines is the summed aggregate curve's to
    /// rounding, for random terms, grids of both schemes and degrees (some
    /// terms not fired), under both implications.
    #[test]
    fn the_centroid_by_runs_and_lines_is_the_curve_s() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut lines = 0;
        for case in 0..400 {
            let terms = random_terms(&mut rng);
            let resolution = 10 + rng.below(400);
            let scheme = if case % 2 == 0 {
                Scheme::Midpoint(resolution)
            } else {
                Scheme::Endpoint(resolution)
            };
            let grid = crate::compile::grid(&terms, -1.0, 5.0, scheme);
            assert!(grid.plain, "these shapes are finite and >= 0");
            lines += grid.lines.len();
            let n = grid.xs.len();
            for _ in 0..5 {
                let degrees: Vec<f64> = (0..terms.len())
                    .map(|_| if rng.below(3) == 0 { 0.0 } else { rng.next() })
                    .collect();
                let view = Degrees {
                    values: &degrees,
                    base: 0,
                    stride: 1,
                };
                for product in [false, true] {
                    let curve: Vec<f64> = (0..n)
                        .map(|c| {
                            (0..terms.len()).fold(0.0, |y, t| {
                                let mu = grid.memberships[t * n + c];
                                max(
                                    y,
                                    if product {
                                        degrees[t] * mu
                                    } else {
                                        min(degrees[t], mu)
                                    },
                                )
                            })
                        })
                        .collect();
                    let want =
                        crate::defuzz::grid_statistic(IntegralMethod::Centroid, &grid.xs, &curve);
                    let mut got = [0.0];
                    let fused = if product {
                        centroid::<true, 1>(&grid, terms.len(), view, &mut got)
                    } else {
                        centroid::<false, 1>(&grid, terms.len(), view, &mut got)
                    };
                    assert!(fused);
                    let what = format!("case {case}: {terms:?} {degrees:?} product {product}");
                    if want.is_nan() {
                        assert!(got[0].is_nan(), "{what}");
                    } else {
                        assert!(
                            (got[0] - want).abs() <= 1e-12 * 5.0,
                            "{} vs {want}, {what}",
                            got[0]
                        );
                    }
                }
            }
        }
        // The cases reached the lines, not only the sampled runs.
        assert!(lines > 100, "{lines} lines");
    }

    /// Disjoint runs summed by [`run_sums`] give the scalar centroid of
    /// the same samples (zero elsewhere) to the bit, on grids whose size is
    /// and is not a multiple of 4, with runs starting and ending anywhere.
    #[test]
    fn run_sums_add_as_the_scalar_centroid_does() {
        const W: usize = 8;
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
                struct Values<F>(F);
                impl<F: Fn(usize, usize) -> f64> Sample<W> for Values<F> {
                    fn at(&self, c: usize) -> [f64; W] {
                        std::array::from_fn(|l| (self.0)(c, l))
                    }
                }
                for &(lo, hi) in &runs {
                    run_sums(&xs, lo, hi, &Values(value), (&mut area, &mut moment));
                }
                for l in 0..W {
                    let lane = |sums: &[[f64; W]; PARTIALS]| std::array::from_fn(|p| sums[p][l]);
                    let got = total(&lane(&moment)) / total(&lane(&area));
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

    /// The centroid of each of eight lanes is the one-lane centroid of its
    /// own degrees, to the bit, with lanes that fired nothing beside lanes
    /// that fired: a group sums a term's runs in every lane once one lane
    /// fired it, so a lane at degree 0 must add exactly nothing. The first
    /// grid has a line whose smallest membership is 1e-300 times its step
    /// (a knot next to a sample), where `(0 - a) / b + 1` rounds to 1.
    #[test]
    fn eight_lanes_give_each_lane_s_own_centroid() {
        let mut rng = Rng(0xD1B5_4A32_D192_ED03);
        let tiny = vec![Shape {
            kind: ShapeKind::Triangle {
                a: -1e-300,
                b: 0.5,
                c: 1.0,
            },
            height: 1.0,
        }];
        let mut cases = vec![(tiny, -1.0, 1.0, Scheme::Endpoint(201))];
        for case in 0..300 {
            let resolution = 10 + rng.below(300);
            let scheme = if case % 2 == 0 {
                Scheme::Midpoint(resolution)
            } else {
                Scheme::Endpoint(resolution)
            };
            cases.push((random_terms(&mut rng), -1.0, 5.0, scheme));
        }
        for (case, (terms, lo, hi, scheme)) in cases.into_iter().enumerate() {
            let grid = crate::compile::grid(&terms, lo, hi, scheme);
            let n_terms = terms.len();
            // `degrees[t * 8 + l]`; half the lanes fire nothing at all.
            let degrees: Vec<f64> = (0..n_terms * 8)
                .map(|i| match (i % 8) % 2 {
                    0 => 0.0,
                    _ if rng.below(3) == 0 => 0.0,
                    _ => rng.next(),
                })
                .collect();
            for product in [false, true] {
                let lanes = Degrees {
                    values: &degrees,
                    base: 0,
                    stride: 8,
                };
                let mut got = [0.0; 8];
                if product {
                    centroid::<true, 8>(&grid, n_terms, lanes, &mut got);
                } else {
                    centroid::<false, 8>(&grid, n_terms, lanes, &mut got);
                }
                for (l, got) in got.into_iter().enumerate() {
                    let own: Vec<f64> = (0..n_terms).map(|t| degrees[t * 8 + l]).collect();
                    let one = Degrees {
                        values: &own,
                        base: 0,
                        stride: 1,
                    };
                    let mut want = [0.0];
                    if product {
                        centroid::<true, 1>(&grid, n_terms, one, &mut want);
                    } else {
                        centroid::<false, 1>(&grid, n_terms, one, &mut want);
                    }
                    assert!(
                        crate::same_bits(got, want[0]),
                        "case {case}, lane {l}, product {product}: {got} vs {}",
                        want[0]
                    );
                }
            }
        }
    }

    /// A triangle's one-term stretches are cut at its peak and become
    /// lines; a stretch with a sample on a rectangle's jump is not on a
    /// line and stays sampled; a Gaussian has no lines.
    #[test]
    fn lines_are_cut_at_knots_and_only_where_the_samples_lie_on_them() {
        let shape = |kind| Shape { kind, height: 1.0 };
        let triangle = [shape(ShapeKind::Triangle {
            a: 0.0,
            b: 0.5,
            c: 1.0,
        })];
        let grid = crate::compile::grid(&triangle, 0.0, 1.0, Scheme::Midpoint(100));
        let lines: Vec<(u32, u32)> = grid
            .runs
            .iter()
            .filter(|r| r.line.is_some())
            .map(|r| (r.lo, r.hi))
            .collect();
        assert_eq!(lines, [(0, 50), (50, 100)]);
        // Rising from the left end, falling from the right: both lines
        // start at their smallest membership.
        assert!(grid.lines.iter().all(|l| l.b > 0.0 && l.a < 0.02));
        assert!(grid.lines[1].h < 0.0 && grid.lines[0].h > 0.0);

        // Endpoint samples at 0, 0.1, ..., 1: the rectangle's jump at 0.3
        // is on a sample. Its membership there is the top's, so the
        // stretch that ends on it is on no line; the top is.
        let rectangle = [shape(ShapeKind::Rectangle {
            start: 0.3,
            end: 0.9,
        })];
        let grid = crate::compile::grid(&rectangle, 0.0, 1.0, Scheme::Endpoint(101));
        for run in &grid.runs {
            let (lo, hi) = (run.lo as usize, run.hi as usize);
            let flat = grid.memberships[lo..hi]
                .iter()
                .all(|&m| m == grid.memberships[lo]);
            assert_eq!(run.line.is_some(), flat && hi - lo >= 8, "{run:?}");
        }
        assert!(grid.runs.iter().any(|r| r.line.is_some()));

        let gaussian = [shape(ShapeKind::Gaussian { mean: 0.5, sd: 0.2 })];
        let grid = crate::compile::grid(&gaussian, 0.0, 1.0, Scheme::Midpoint(100));
        assert!(grid.lines.is_empty());
    }
}
