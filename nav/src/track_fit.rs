//! How far an estimated track is from the true one once the best 2-D rigid
//! motion (a rotation and a translation) has been taken out, as a running
//! fit: a replay of any length keeps a count and a dozen numbers, not
//! its whole track.
//!
//! Dead reckoning starts with an arbitrary heading and origin, so the raw
//! distance between the tracks mostly measures the initial heading. The
//! aligned RMS is what is left after the rigid motion that fits best in the
//! least-squares sense (Kabsch/Umeyama in the plane).
//!
//! For centred estimates `a_i` and truths `b_i`, rotating the `a_i` by θ
//! leaves `Σ|R a − b|² = Σ|a|² + Σ|b|² − 2 (cos θ · D + sin θ · C)`, with
//! `D = Σ a·b` and `C = Σ a×b`. The best θ makes the bracket `hypot(D, C)`,
//! so the fit needs only the count, the two means and the four sums
//! `Σ|a|²`, `Σ|b|²`, `D` and `C`. Those are updated sample by sample in
//! Welford's form (each deviation taken from the running mean), so a track
//! kilometres from its origin loses nothing to the size of its coordinates,
//! and each sum is compensated (Neumaier), so a million roundings do not
//! add up.
//!
//! The residual is still a difference of spreads, so its error is a few
//! roundings of the track's spread: on a walk of a million samples several
//! kilometres wide, fitted to 0.41 mm, the RMS comes out 1 % high (without
//! the compensation it came out 0: every digit lost); on a 400 m walk of
//! 60 000 samples fitted to 2 cm, to 1e-7 of itself. Dead reckoning's
//! residuals are centimetres to metres, where this is far below what the
//! summary prints.

/// The running fit (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrackFit {
    n: usize,
    mean_estimate: [f64; 2],
    mean_truth: [f64; 2],
    /// `Σ|a|²`, `Σ|b|²`, `D = Σ a·b`, `C = Σ a×b` about the means.
    spread_estimate: Sum,
    spread_truth: Sum,
    dot: Sum,
    cross: Sum,
}

/// A sum with Neumaier's compensation: the rounding error of each addition
/// is kept and added back at the end, so a sum of millions of terms is
/// good to about one rounding of its value, not a rounding per term.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sum {
    sum: f64,
    compensation: f64,
}

impl Sum {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    fn value(self) -> f64 {
        self.sum + self.compensation
    }
}

impl TrackFit {
    /// Adds one estimated position and the true one at the same time, m.
    pub fn add(&mut self, estimate: [f64; 2], truth: [f64; 2]) {
        self.n += 1;
        let n = self.n as f64;
        let before_e = sub(estimate, self.mean_estimate);
        let before_t = sub(truth, self.mean_truth);
        self.mean_estimate = [
            self.mean_estimate[0] + before_e[0] / n,
            self.mean_estimate[1] + before_e[1] / n,
        ];
        self.mean_truth = [
            self.mean_truth[0] + before_t[0] / n,
            self.mean_truth[1] + before_t[1] / n,
        ];
        // Welford: the deviation from the old mean times the one from the
        // new mean adds exactly what the sample adds about the final mean.
        let after_e = sub(estimate, self.mean_estimate);
        let after_t = sub(truth, self.mean_truth);
        self.spread_estimate.add(dot(before_e, after_e));
        self.spread_truth.add(dot(before_t, after_t));
        self.dot.add(dot(before_e, after_t));
        self.cross
            .add(before_e[0] * after_t[1] - before_e[1] * after_t[0]);
    }

    /// Pairs added so far.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether nothing has been added.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The aligned RMS distance, m; `None` for fewer than three pairs,
    /// which any rigid motion fits.
    pub fn rmse_m(&self) -> Option<f64> {
        if self.n < 3 {
            return None;
        }
        let best = self.dot.value().hypot(self.cross.value());
        // Each spread less the best overlap first: for a close fit these
        // are the small numbers. Rounding can leave a perfect fit a hair
        // below zero.
        let (e, t) = (self.spread_estimate, self.spread_truth);
        let residual = ((e.sum - best) + (t.sum - best) + e.compensation + t.compensation).max(0.0);
        Some((residual / self.n as f64).sqrt())
    }
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An estimated position and the true one.
    type Pair = ([f64; 2], [f64; 2]);

    /// The fit as the textbook does it: means, the best angle from `D`
    /// and `C`, then each estimate moved and its distance measured.
    fn three_passes(pairs: &[Pair]) -> f64 {
        let n = pairs.len() as f64;
        let mean = |pick: fn(&Pair) -> [f64; 2]| {
            let s = pairs
                .iter()
                .map(pick)
                .fold([0.0; 2], |s, p| [s[0] + p[0], s[1] + p[1]]);
            [s[0] / n, s[1] / n]
        };
        let (me, mt) = (mean(|p| p.0), mean(|p| p.1));
        let (mut d, mut c) = (0.0, 0.0);
        for (e, t) in pairs {
            let (a, b) = (sub(*e, me), sub(*t, mt));
            d += dot(a, b);
            c += a[0] * b[1] - a[1] * b[0];
        }
        let (s, co) = c.atan2(d).sin_cos();
        let sq: f64 = pairs
            .iter()
            .map(|(e, t)| {
                let a = sub(*e, me);
                let moved = [co * a[0] - s * a[1] + mt[0], s * a[0] + co * a[1] + mt[1]];
                let r = sub(moved, *t);
                dot(r, r)
            })
            .sum();
        (sq / n).sqrt()
    }

    fn stream(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// A wandering true track, and an estimate of it turned by `angle`,
    /// moved by `offset` and off by up to `noise_m` at each point.
    fn tracks(n: usize, angle: f64, offset: [f64; 2], noise_m: f64) -> Vec<Pair> {
        tracks_with_step(n, angle, offset, noise_m, 3.0)
    }

    /// [`tracks`] with steps of up to `step_m` / 2 on each axis.
    fn tracks_with_step(
        n: usize,
        angle: f64,
        offset: [f64; 2],
        noise_m: f64,
        step_m: f64,
    ) -> Vec<Pair> {
        let mut r = stream(0x2545_F491_4F6C_DD1D ^ n as u64);
        let (s, c) = angle.sin_cos();
        let mut p = [1_000.0, -2_000.0];
        (0..n)
            .map(|_| {
                p = [p[0] + step_m * r(), p[1] + step_m * r()];
                let turned = [c * p[0] - s * p[1], s * p[0] + c * p[1]];
                let e = [
                    turned[0] + offset[0] + noise_m * r(),
                    turned[1] + offset[1] + noise_m * r(),
                ];
                (e, p)
            })
            .collect()
    }

    fn fit(pairs: &[Pair]) -> TrackFit {
        let mut f = TrackFit::default();
        for &(e, t) in pairs {
            f.add(e, t);
        }
        f
    }

    #[test]
    fn the_running_fit_agrees_with_the_three_pass_one() {
        for (n, noise) in [(3, 1.0), (10, 0.5), (1_000, 0.2), (60_000, 0.05)] {
            let pairs = tracks(n, 0.7, [50.0, -20.0], noise);
            let (running, direct) = (fit(&pairs).rmse_m().expect("n >= 3"), three_passes(&pairs));
            // Module docs: the residual's error scales with the spread.
            assert!(
                (running - direct).abs() <= 1e-6 * direct,
                "{n} pairs: {running} vs {direct}"
            );
            assert!(running > 0.0 && running < noise, "{n} pairs: {running}");
        }
    }

    #[test]
    fn a_rigidly_moved_copy_of_the_track_fits_to_nothing() {
        // Kilometres from the origin and 60 000 samples long: the fit's
        // residual is not lost in the spread of the track.
        let pairs = tracks(60_000, -2.3, [5_000.0, 7_000.0], 0.0);
        let rmse = fit(&pairs).rmse_m().expect("n >= 3");
        assert!(rmse < 1e-5, "{rmse}");
    }

    #[test]
    fn a_long_wide_drive_keeps_a_millimetre_fit() {
        // A million samples over a walk kilometres wide, fitted to under a
        // millimetre: the spreads are 1e14 times the residual.
        let pairs = tracks_with_step(1_000_000, 1.1, [300.0, -700.0], 1e-3, 30.0);
        let (running, direct) = (fit(&pairs).rmse_m().expect("n >= 3"), three_passes(&pairs));
        assert!(
            (running - direct).abs() <= 0.05 * direct,
            "{running} vs {direct}"
        );
    }

    #[test]
    fn fewer_than_three_pairs_have_no_fit() {
        let pairs = tracks(2, 0.1, [0.0; 2], 1.0);
        assert_eq!(fit(&pairs).rmse_m(), None);
        assert_eq!(fit(&pairs).len(), 2);
        assert!(TrackFit::default().is_empty());
    }
}
