//! Eq. 12-17 per mode: the blending gains (the fuzzy table in `flexnav`
//! mode, with the inputs of Eq. 8-11) and the gyro/accelerometer fusion.

use super::{inputs, AccelInput, Mode, Navigator};
use crate::attitude;
use crate::log::Sample;
use flexnav_engine::{Scratch, Table};

/// Below this cos θ (|θ| above about 84°) Eq. 1's 1/cos θ is steep and the
/// attitude steps on the rotation matrix instead.
const MIN_COS_PITCH_EQ1: f64 = 0.1;

impl Navigator {
    /// The blending gains for this sample, per mode.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn gains(
        &mut self,
        prev: &Sample,
        acc: [f64; 3],
        f_norm: Option<f64>,
        w: [f64; 3],
        dt: f64,
        rules: Option<(&Table, &mut Scratch)>,
    ) -> (f64, f64) {
        let steps = self.robot.site.gain_rate_hz * dt;
        let rescale = |tau: f64| {
            // A per-sample gain tuned at `gain_rate_hz` keeps its time constant at this rate.
            let tau = tau.clamp(0.0, 1.0);
            if (steps - 1.0).abs() < 1e-6 {
                tau
            } else {
                1.0 - (1.0 - tau).powf(steps)
            }
        };
        match self.mode {
            Mode::Flat2d | Mode::Gyro3d | Mode::Wheel => (0.0, 0.0),
            Mode::Accel => (1.0, 1.0),
            Mode::Complementary => {
                let k = rescale(self.robot.site.complementary_gain);
                (k, k)
            }
            Mode::Flexnav => {
                let (Some(b), Some((table, scratch))) = (self.binding, rules) else {
                    return (0.0, 0.0);
                };
                let prev_acc = [prev.acc[0].unwrap_or(acc[0]), prev.acc[1].unwrap_or(acc[1])];
                let sig = table.signature();
                // Sized by the table (a reload may change the count); no
                // allocation while the count stays the same.
                self.inputs.resize(sig.inputs.len(), 0.0);
                self.outputs.resize(sig.outputs.len(), 0.0);
                let inputs = &mut self.inputs[..];
                inputs[b.omega_t] = inputs::omega_t_deg_s(w);
                (inputs[b.dax], inputs[b.day]) = inputs::accel_changes([acc[0], acc[1]], prev_acc);
                match b.accel {
                    AccelInput::Encoder(i) => {
                        inputs[i] =
                            inputs::encoder_accel(self.velocity_filtered, self.prev_velocity, dt)
                    }
                    AccelInput::SpecificForce(i) => {
                        inputs[i] = f_norm.map_or(0.0, |f| {
                            inputs::specific_force_deviation(f, self.g_ref_m_s2)
                        })
                    }
                }
                let outputs = &mut self.outputs[..];
                if table.eval(inputs, outputs, scratch).is_err() {
                    return (0.0, 0.0);
                }
                let clean = |v: f64| if v.is_finite() { rescale(v) } else { 0.0 };
                self.est.phi_tau = outputs[b.phi_tau];
                self.est.theta_tau = outputs[b.theta_tau];
                (clean(outputs[b.phi_tau]), clean(outputs[b.theta_tau]))
            }
        }
    }

    pub(super) fn integrate_attitude(
        &mut self,
        s: &Sample,
        w: [f64; 3],
        acc: [f64; 3],
        dt: f64,
        tau_roll: f64,
        tau_pitch: f64,
    ) {
        let att = self.est.attitude;
        match self.mode {
            Mode::Flat2d => {
                self.est.attitude = [0.0, 0.0, att[2] + w[2] * dt];
                return;
            }
            Mode::Wheel => {
                let yaw_rate = s.wheel_yaw_rate.unwrap_or(0.0);
                self.est.attitude = [0.0, 0.0, att[2] + yaw_rate * dt];
                return;
            }
            _ => {}
        }
        // Eq. 14-15: gyro angles from the previous fused attitude.
        let gyro = if att[1].cos() >= MIN_COS_PITCH_EQ1 {
            let rates = attitude::euler_rates(att, w);
            [
                att[0] + rates[0] * dt,
                att[1] + rates[1] * dt,
                attitude::angle_difference(att[2] + rates[2] * dt, 0.0),
            ]
        } else {
            attitude::integrate_rotation(att, w, dt)
        };
        // Eq. 16-17 with θ[k-1].
        let (roll_a, pitch_a) = self.accel_angles(acc, s.acc[2].is_some(), att[1]);
        self.est.attitude = [
            attitude::blend(gyro[0], roll_a, tau_roll),
            attitude::blend(gyro[1], pitch_a, tau_pitch),
            gyro[2],
        ];
        if self.mode != Mode::Flexnav {
            self.est.phi_tau = tau_roll;
            self.est.theta_tau = tau_pitch;
        }
    }
}
