//! Learning the gyro bias while driving: a scalar Kalman filter on the bias
//! about nav up, measured by the wheel odometry's yaw rate.
//!
//! The wheels are a second, bias-free yaw rate, but a biased one of their
//! own: slip in turns, a wheel-diameter mismatch (a yaw rate proportional to
//! speed), a track-width error (proportional to the turn rate). Those errors
//! do not average out the way white noise does, so trusting the wheels is
//! worth only what the gyro does not already know. The filter keeps that
//! balance explicit: the bias has a variance (large at a start without a
//! still stretch, small after a static calibration, growing with the
//! gyro's in-run drift), each sample's wheel evidence has one (the wheels'
//! error over its correlation time), and the gain follows from the two. The
//! ruleset says *when* the wheels may be believed at all (its `bias_tau`
//! output, 0 to 1: driving straight and steady, the gyro agreeing); the
//! robot file says *how good* gyro and wheels are (`[bias]`).

use serde::Deserialize;

/// How good the gyro and the wheel yaw rate are: the `[bias]` section of a
/// robot file. Without it the bias is learned only at rest.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BiasModel {
    /// 1σ of the yaw gyro's bias before any calibration (its turn-on bias),
    /// deg/s: what a robot that starts moving does not know.
    pub initial_deg_s: f64,
    /// 1σ of the bias after a still calibration, deg/s: the white rate noise
    /// averaged over the still window, plus what the window's own motion left.
    pub calibrated_deg_s: f64,
    /// The bias's in-run random walk, deg/s per √s: 0.1 deg/s over a
    /// 10-minute drive is 0.1 / √600 ≈ 0.004.
    pub drift_deg_s_per_sqrt_s: f64,
    /// 1σ of the wheel yaw rate's error on a trusted stretch, deg/s, after
    /// averaging over `wheel_correlation_s`.
    pub wheel_deg_s: f64,
    /// How long the wheel error keeps its sign, s (a patch of slippery
    /// ground, a drift in tyre pressure): evidence from within one such
    /// stretch is one measurement, not many.
    pub wheel_correlation_s: f64,
}

/// The bias filter's state: the variance of the bias estimate about nav up.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BiasFilter {
    model: BiasModel,
    variance_rad2_s2: f64,
}

impl BiasFilter {
    /// A filter that knows nothing yet: the turn-on variance.
    pub fn new(model: BiasModel) -> BiasFilter {
        BiasFilter {
            model,
            variance_rad2_s2: model.initial_deg_s.to_radians().powi(2),
        }
    }

    /// A still stretch measured the bias: its variance is the calibrated one.
    pub fn calibrated(&mut self) {
        self.variance_rad2_s2 = self.model.calibrated_deg_s.to_radians().powi(2);
    }

    /// The gain for this sample's residual (gyro minus wheel yaw rate), with
    /// the rules' `trust` in the wheels (0 to 1), over `dt` seconds; it also
    /// grows the variance by the drift and shrinks it by what was learned.
    pub fn gain(&mut self, trust: f64, dt: f64) -> f64 {
        let drift = self.model.drift_deg_s_per_sqrt_s.to_radians();
        self.variance_rad2_s2 += drift * drift * dt;
        if trust <= 0.0 || !trust.is_finite() || dt <= 0.0 {
            return 0.0;
        }
        // White-equivalent noise of a correlated error: averaging N samples
        // over the correlation time must leave the wheels' own σ.
        let wheel = self.model.wheel_deg_s.to_radians();
        let per_sample = wheel * wheel * self.model.wheel_correlation_s.max(dt) / dt;
        let r = per_sample / trust.min(1.0);
        let k = self.variance_rad2_s2 / (self.variance_rad2_s2 + r);
        self.variance_rad2_s2 *= 1.0 - k;
        k
    }

    /// 1σ of the bias estimate, deg/s (what the tests check the pace by).
    #[cfg(test)]
    fn sigma_deg_s(&self) -> f64 {
        self.variance_rad2_s2.sqrt().to_degrees()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(initial: f64, wheel: f64) -> BiasModel {
        BiasModel {
            initial_deg_s: initial,
            calibrated_deg_s: 0.01,
            drift_deg_s_per_sqrt_s: 0.0,
            wheel_deg_s: wheel,
            wheel_correlation_s: 10.0,
        }
    }

    /// Fed a constant residual, the estimate converges on it at the pace the
    /// two variances set, and stops at the wheels' floor, not at zero.
    fn learnt(initial: f64, wheel: f64, seconds: f64) -> (f64, f64) {
        let mut f = BiasFilter::new(model(initial, wheel));
        let (truth, dt) = (0.2f64, 0.01);
        let mut b = 0.0;
        for _ in 0..(seconds / dt) as usize {
            b += f.gain(1.0, dt) * (truth - b);
        }
        (b, f.sigma_deg_s())
    }

    #[test]
    fn good_wheels_teach_an_unknown_bias_quickly() {
        let (b, sigma) = learnt(0.5, 0.05, 120.0);
        assert!((b - 0.2).abs() < 0.01, "learnt {b}");
        // 12 correlation times: σ_w / √12 ≈ 0.014.
        assert!(sigma < 0.02 && sigma > 0.01, "sigma {sigma}");
    }

    #[test]
    fn wheels_worse_than_the_gyro_move_it_little() {
        // A bias known to 0.01 deg/s, wheels good to 0.5: after a minute the
        // estimate has moved a few percent of the way.
        let mut f = BiasFilter::new(model(0.5, 0.5));
        f.calibrated();
        let mut b = 0.0;
        for _ in 0..6000 {
            b += f.gain(1.0, 0.01) * (0.2 - b);
        }
        assert!(b < 0.01, "moved to {b}");
    }

    #[test]
    fn no_trust_learns_nothing_and_drift_grows_the_variance() {
        let mut f = BiasFilter::new(BiasModel {
            drift_deg_s_per_sqrt_s: 0.004,
            ..model(0.5, 0.05)
        });
        f.calibrated();
        for _ in 0..60_000 {
            assert_eq!(f.gain(0.0, 0.01), 0.0);
        }
        // 0.01 deg/s, plus 0.004 √600 ≈ 0.098 of drift, in quadrature.
        let expected = (0.01f64.powi(2) + 0.004f64.powi(2) * 600.0).sqrt();
        assert!((f.sigma_deg_s() - expected).abs() < 1e-6);
    }
}
