//! The fuzzy inputs of Eq. 8-11, and `af` for IMU-only rulesets. Kept apart
//! from the step so each can be checked against hand-computed values.

/// Eq. 8: ω_t = |ω_x| + |ω_y| + |ω_z|, from rad/s to the ruleset's deg/s.
pub fn omega_t_deg_s(w_rad_s: [f64; 3]) -> f64 {
    (w_rad_s[0].abs() + w_rad_s[1].abs() + w_rad_s[2].abs()).to_degrees()
}

/// Eq. 9-10 as magnitudes: `|a[k] − a[k−1]|` per axis, m/s². LOW/MED/HIGH of
/// a signed change would make braking look like standing still.
pub fn accel_changes(acc: [f64; 2], prev: [f64; 2]) -> (f64, f64) {
    ((acc[0] - prev[0]).abs(), (acc[1] - prev[1]).abs())
}

/// Eq. 11 as a magnitude: `|v_e[k] − v_e[k−1]| / T_s`, m/s².
pub fn encoder_accel(v_m_s: f64, prev_v_m_s: f64, dt_s: f64) -> f64 {
    ((v_m_s - prev_v_m_s) / dt_s).abs()
}

/// ‖f‖, m/s².
pub fn norm(f: [f64; 3]) -> f64 {
    (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
}

/// `af` = | ‖f‖ − g |, m/s²: what an IMU alone knows of linear acceleration.
pub fn specific_force_deviation(f_norm_m_s2: f64, g: f64) -> f64 {
    (f_norm_m_s2 - g).abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq8_sums_the_absolute_rates_in_degrees() {
        // 0.01 + 0.02 + 0.03 rad/s = 0.06 rad/s = 3.4377468 deg/s.
        let w = omega_t_deg_s([0.01, -0.02, 0.03]);
        assert!((w - 3.437_746_8).abs() < 1e-6, "{w}");
    }

    #[test]
    fn eq9_10_are_magnitudes_of_the_change() {
        assert_eq!(accel_changes([0.5, -0.25], [0.75, 0.25]), (0.25, 0.5));
    }

    #[test]
    fn eq11_differentiates_the_encoder_speed() {
        // 0.40 -> 0.41 m/s in 10 ms is 1 m/s^2, braking or not.
        assert!((encoder_accel(0.41, 0.40, 0.01) - 1.0).abs() < 1e-12);
        assert!((encoder_accel(0.40, 0.41, 0.01) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn af_is_zero_at_rest_at_any_tilt() {
        // 30 deg of roll: f = (-g/2, 0, g cos 30).
        let g = 9.81;
        let f = [-g * 0.5, 0.0, g * 3f64.sqrt() / 2.0];
        assert!(specific_force_deviation(norm(f), g) < 1e-12);
        // A 1 m/s^2 push, level: sqrt(9.81^2 + 1) - 9.81 = 0.0508367.
        let pushed = specific_force_deviation(norm([0.0, 1.0, g]), g);
        assert!((pushed - 0.050_836_7).abs() < 1e-6, "{pushed}");
    }
}
