//! `tilt_gap_mean`: how far, over the last seconds, the measured gravity
//! has leant in the nav frame, i.e. how wrong the tilt estimate is on
//! average.
//!
//! `tilt_gap` (one sample's disagreement between predicted and measured
//! gravity) cannot tell a tilt error from a horizontal acceleration: both
//! lean the specific force the same way. Over seconds they part. A
//! platform's mean horizontal acceleration over T is its change of
//! horizontal velocity over T, divided by T: over [`MEAN_GRAVITY_S`] a hand
//! shaking an IMU hard or a ground robot accelerating leans the mean by a
//! few degrees, and back-and-forth motion averages to nothing. A tilt error
//! leans every sample the same way and stays. So a
//! ruleset can let the accelerometers pull an attitude that has gone far
//! off (after a dropout, an unknown bias, a start in motion) back to
//! gravity, where `tilt_gap` alone would call every sample an acceleration
//! and leave the gyros to carry the error for ever.

use crate::attitude::Orientation;
use nalgebra::Vector3;

/// Time constant of the mean, s (module docs).
pub const MEAN_GRAVITY_S: f64 = 5.0;

/// The measured specific force seen in the nav frame through the
/// estimated attitude, low-passed.
#[derive(Debug, Clone, Copy, Default)]
pub struct MeanGravity {
    f_nav: Option<Vector3<f64>>,
}

impl MeanGravity {
    /// Adds a sample's specific force `f_body`, seen through attitude `q`,
    /// `dt` seconds after the last; returns the angle between the mean and
    /// nav up, rad.
    pub fn update(&mut self, q: &Orientation, f_body: &Vector3<f64>, dt: f64) -> f64 {
        let f = q * f_body;
        let mean = self.f_nav.get_or_insert(f);
        *mean += (dt / MEAN_GRAVITY_S).min(1.0) * (f - *mean);
        mean.xy().norm().atan2(mean.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::orientation;

    #[test]
    fn a_tilt_error_shows_in_full_and_a_swinging_acceleration_averages_out() {
        let g = Vector3::new(0.0, 0.0, 9.81);
        // Level and right, the IMU swings along body x at 1 Hz with 2 m/s^2.
        let mut swinging = MeanGravity::default();
        let level = orientation([0.0, 0.0, 0.0]);
        let mut worst: f64 = 0.0;
        for k in 0..3000 {
            let a = 2.0 * (std::f64::consts::TAU * k as f64 * 0.01).sin();
            let gap = swinging.update(&level, &(g + Vector3::new(a, 0.0, 0.0)), 0.01);
            if k > 500 {
                worst = worst.max(gap);
            }
        }
        assert!(worst.to_degrees() < 0.5, "{} deg", worst.to_degrees());
        // At rest, but estimated 10 degrees off in roll: the mean shows it.
        let mut off = MeanGravity::default();
        let wrong = orientation([10f64.to_radians(), 0.0, 0.0]);
        let gap = (0..3000).fold(0.0, |_, _| off.update(&wrong, &g, 0.01));
        assert!((gap.to_degrees() - 10.0).abs() < 1e-9, "{gap}");
    }
}
