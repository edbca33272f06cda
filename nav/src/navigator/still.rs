//! Stillness: the static calibration before the mission (Section 2.3) and
//! Rule 2's re-estimation of the gyro bias after several still seconds.

use crate::robot::Calibration;

/// Running means over an uninterrupted still stretch, and the sums of a
/// line fit for a platform that sways while it stands (see `swaying_bias`).
#[derive(Debug, Clone, Copy, Default)]
pub struct StillRun {
    /// Start time of the stretch, if the robot is still now.
    pub since: Option<f64>,
    gyro_sum: [f64; 3],
    acc_sum: [f64; 3],
    count: f64,
    last_t: f64,
    /// ∫ raw ω_x, ω_y dt since the start of the stretch, rad.
    integral: [f64; 2],
    /// Σt, Σt², and Σy, Σt·y for y = ∫ω − (accelerometer pitch, roll).
    sum_t: f64,
    sum_tt: f64,
    sum_y: [f64; 2],
    sum_ty: [f64; 2],
}

impl StillRun {
    /// Adds a sample if still; otherwise ends the stretch. Returns whether
    /// still. A gap of more than `max_gap_s` (the log's `max_time_step_s`,
    /// a dropout the reader let through) starts the stretch again at `t`:
    /// nothing was measured in it, and the robot may have moved, so it is
    /// no still time.
    pub fn update(
        &mut self,
        t: f64,
        still: bool,
        gyro: [f64; 3],
        acc: [f64; 3],
        max_gap_s: f64,
    ) -> bool {
        let gap = self.count > 0.0 && t - self.last_t > max_gap_s;
        if !still || gap {
            *self = StillRun::default();
        }
        if !still {
            return false;
        }
        let start = *self.since.get_or_insert(t);
        if self.count > 0.0 {
            let dt = t - self.last_t;
            self.integral[0] += gyro[0] * dt;
            self.integral[1] += gyro[1] * dt;
        }
        self.last_t = t;
        for k in 0..3 {
            self.gyro_sum[k] += gyro[k];
            self.acc_sum[k] += acc[k];
        }
        self.count += 1.0;
        // Small-angle Eq. 1 at rest: pitch follows ω_x, roll follows ω_y.
        let pitch_a = acc[1].atan2(acc[0].hypot(acc[2]));
        let roll_a = (-acc[0]).atan2(acc[2]);
        let tau = t - start;
        self.sum_t += tau;
        self.sum_tt += tau * tau;
        for (k, angle) in [pitch_a, roll_a].into_iter().enumerate() {
            let y = self.integral[k] - angle;
            self.sum_y[k] += y;
            self.sum_ty[k] += tau * y;
        }
        true
    }

    /// The gyro bias of a platform that sways while it stands (a balancing
    /// Segway rocks about 0.3° at 1.2 Hz): its true pitch and roll rates do
    /// not average to zero over a window that is not a whole number of
    /// periods, so the plain mean is off by up to 2·amplitude / window
    /// (0.1 °/s over 5 s, fifty times the FOG's bias stability). Instead fit
    /// ∫ω dt − angle_accel = b·t + c over the stretch: the sway is in both
    /// terms and cancels, and the slope is the bias. ω_z has no absolute
    /// reference and keeps the mean.
    pub fn swaying_bias(&self) -> [f64; 3] {
        let n = self.count;
        let denominator = n * self.sum_tt - self.sum_t * self.sum_t;
        let mean = self.mean_gyro();
        if n < 3.0 || denominator <= 0.0 {
            return mean;
        }
        let slope = |k: usize| (n * self.sum_ty[k] - self.sum_t * self.sum_y[k]) / denominator;
        [slope(0), slope(1), mean[2]]
    }

    /// Seconds from the stretch's first sample to its last.
    pub fn length(&self) -> f64 {
        self.since.map_or(0.0, |s| self.last_t - s)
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
/// larger than any sensible threshold. The rates are judged as
/// [`rates_still`] says.
pub fn is_still(
    c: &Calibration,
    rate_rad_s: [f64; 3],
    rate_mean_rad_s: Option<[f64; 3]>,
    f_norm_fast_slow: Option<(f64, f64)>,
    speed_m_s: Option<f64>,
) -> bool {
    let accel_ok =
        f_norm_fast_slow.is_none_or(|(fast, slow)| (fast - slow).abs() <= c.still_accel_m_s2);
    let speed_ok = speed_m_s.is_none_or(|v| v.abs() <= c.still_speed_m_s);
    rates_still(c, rate_rad_s, rate_mean_rad_s) && accel_ok && speed_ok
}

/// Whether the rates are those of a gyro at rest. Without their mean (the
/// bias known, or no `turn_on_bias_deg_s` wider than the threshold: see
/// `Navigator::rate_mean`), a rest rate is noise: each within
/// `still_rate_deg_s`. Before it, a gyro at rest reads its turn-on bias,
/// which may be far above that (MEMS datasheets give several deg/s): a
/// rest rate is then one that stays within `still_rate_deg_s` of its
/// recent mean (the bias, constant over seconds, plus noise), with that
/// mean within `turn_on_bias_deg_s`. A rotation that steady and that slow
/// for seconds is what the bound cannot tell from a bias; motion by hand
/// or on wheels is neither.
fn rates_still(c: &Calibration, rate_rad_s: [f64; 3], rate_mean_rad_s: Option<[f64; 3]>) -> bool {
    let within = |w: f64, bound_deg_s: f64| w.abs().to_degrees() <= bound_deg_s;
    match (rate_mean_rad_s, c.turn_on_bias_deg_s) {
        (Some(mean), Some(bound)) => rate_rad_s
            .iter()
            .zip(mean)
            .all(|(&w, m)| within(w - m, c.still_rate_deg_s) && within(m, bound)),
        _ => rate_rad_s.iter().all(|&w| within(w, c.still_rate_deg_s)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A platform rocking in pitch, sampled at 100 Hz for `seconds`, with gyro bias `b`.
    fn swaying(seconds: f64, b: [f64; 3]) -> StillRun {
        let g = 9.81;
        let (amplitude, hz) = (0.3f64.to_radians(), 1.2);
        let mut run = StillRun::default();
        for k in 0..=(seconds * 100.0) as usize {
            let t = k as f64 * 0.01;
            let w = std::f64::consts::TAU * hz;
            let pitch = amplitude * (w * t).sin();
            let rate = amplitude * w * (w * t).cos();
            let acc = [0.0, g * pitch.sin(), g * pitch.cos()];
            run.update(t, true, [rate + b[0], b[1], b[2]], acc, 1.0);
        }
        run
    }

    #[test]
    fn a_gap_longer_than_a_time_step_is_no_still_time() {
        let (gyro, acc) = ([0.0; 3], [0.0, 0.0, 9.81]);
        let mut run = StillRun::default();
        for t in [0.0, 0.01, 0.02] {
            run.update(t, true, gyro, acc, 1.0);
        }
        assert!((run.duration(0.02) - 0.02).abs() < 1e-12);
        // A 45-year gap (a first stamp of 0, then Unix time) starts again.
        let unix = 1.432e9;
        assert!(run.update(unix, true, gyro, acc, 1.0));
        run.update(unix + 0.5, true, gyro, acc, 1.0);
        assert!((run.duration(unix + 0.5) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn the_fit_removes_the_sway_the_mean_keeps() {
        let b = [
            0.002f64.to_radians(),
            -0.001f64.to_radians(),
            0.0015f64.to_radians(),
        ];
        // 5.1 s is not a whole number of 1.2 Hz periods.
        let run = swaying(5.1, b);
        let mean_error = (run.mean_gyro()[0] - b[0]).abs().to_degrees();
        let fit = run.swaying_bias();
        assert!(
            mean_error > 0.02,
            "the plain mean is off by {mean_error} deg/s"
        );
        // The residue is this test's point-sampled rate integrated by
        // rectangles; a hundred times below what the mean is off by.
        for k in 0..3 {
            let err = (fit[k] - b[k]).abs().to_degrees();
            assert!(err < 5e-4, "axis {k}: {err} deg/s");
        }
    }
}
