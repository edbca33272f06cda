//! Stillness: the static calibration before the mission (Section 2.3) and
//! Rule 2's re-estimation of the gyro bias after several still seconds.

use crate::robot::Calibration;

/// Running means over an uninterrupted still stretch.
#[derive(Debug, Clone, Copy, Default)]
pub struct StillRun {
    /// Start time of the stretch, if the robot is still now.
    pub since: Option<f64>,
    gyro_sum: [f64; 3],
    acc_sum: [f64; 3],
    count: f64,
}

impl StillRun {
    /// Adds a sample if still; otherwise ends the stretch. Returns whether still.
    pub fn update(&mut self, t: f64, still: bool, gyro: [f64; 3], acc: [f64; 3]) -> bool {
        if !still {
            *self = StillRun::default();
            return false;
        }
        if self.since.is_none() {
            self.since = Some(t);
        }
        for k in 0..3 {
            self.gyro_sum[k] += gyro[k];
            self.acc_sum[k] += acc[k];
        }
        self.count += 1.0;
        true
    }

    /// Seconds of uninterrupted stillness at `t`.
    pub fn duration(&self, t: f64) -> f64 {
        self.since.map_or(0.0, |s| t - s)
    }

    /// Mean raw gyro over the stretch.
    pub fn mean_gyro(&self) -> [f64; 3] {
        self.gyro_sum.map(|s| s / self.count.max(1.0))
    }

    /// Mean specific force over the stretch.
    pub fn mean_acc(&self) -> [f64; 3] {
        self.acc_sum.map(|s| s / self.count.max(1.0))
    }
}

/// Whether a sample looks still: small rates, a steady specific-force
/// magnitude, no wheel motion. ‖f‖ (low-passed fast, against low-passed
/// slow) is compared with its own recent level, not with g: a real
/// accelerometer's scale error (the BROAD IMU reads 9.87 m/s² at rest) is
/// larger than any sensible threshold.
pub fn is_still(
    c: &Calibration,
    rate_rad_s: [f64; 3],
    f_norm_fast_slow: Option<(f64, f64)>,
    speed_m_s: Option<f64>,
) -> bool {
    let rate_ok = rate_rad_s
        .iter()
        .all(|w| w.abs().to_degrees() <= c.still_rate_deg_s);
    let accel_ok =
        f_norm_fast_slow.is_none_or(|(fast, slow)| (fast - slow).abs() <= c.still_accel_m_s2);
    let speed_ok = speed_m_s.is_none_or(|v| v.abs() <= c.still_speed_m_s);
    rate_ok && accel_ok && speed_ok
}
