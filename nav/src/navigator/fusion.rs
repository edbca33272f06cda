//! Eq. 12-17 per mode, on SO(3): the gyro prediction, the blending gains
//! (the fuzzy table in `flexnav` mode, with the inputs of Eq. 8-11 and the
//! gravity gap), and the accelerometer correction as a rotation.

use super::{inputs, AccelInput, Mode, Navigator};
use crate::attitude::{self, Orientation};
use crate::log::Sample;
use flexnav_engine::{InputId, Scratch, Table};
use nalgebra::Vector3;

/// What one sample offers the gain rules.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cues {
    /// Body rates, bias and Earth rate removed, rad/s.
    pub w: [f64; 3],
    /// Specific force, m/s² (a missing `acc_z` filled with g).
    pub acc: [f64; 3],
    /// The previous sample's f_x, f_y, m/s².
    pub prev_acc: [f64; 2],
    /// ‖f‖ when the log has three axes, m/s².
    pub f_norm: Option<f64>,
    /// Nav up in the body frame at the predicted attitude.
    pub up: Vector3<f64>,
    /// Angle between the predicted and the measured gravity, rad (the 3-D
    /// modes, when the ruleset reads it).
    pub gap_rad: Option<f64>,
    pub gap_mean_rad: Option<f64>,
    /// Yaw rate about nav up from the gyros (bias removed), rad/s.
    pub yaw_rate_gyro: f64,
    /// The wheel odometry's yaw rate, rad/s, when the log has one.
    pub yaw_rate_wheel: Option<f64>,
    /// Sample interval, s.
    pub dt: f64,
}

/// What the rules decide for one sample.
#[derive(Debug, Clone, Copy)]
pub(super) struct Gains {
    /// φ_τ, per sample at this sample's rate.
    pub roll: f64,
    /// θ_τ, per sample at this sample's rate.
    pub pitch: f64,
    /// The rules' trust in the wheel yaw rate for learning the bias, 0 to 1.
    pub bias: f64,
}

/// A gain or trust from the rules, held to [0, 1]; non-finite is 0.
fn unit(v: f64) -> f64 {
    if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl Navigator {
    /// A per-sample gain tuned at `gain_rate_hz`, at this sample's
    /// interval: the same time constant at any rate. Non-finite is 0.
    fn per_sample(&self, tau: f64, dt: f64) -> f64 {
        let tau = unit(tau);
        let steps = self.robot.site.gain_rate_hz * dt;
        if (steps - 1.0).abs() < 1e-6 {
            tau
        } else {
            1.0 - (1.0 - tau).powf(steps)
        }
    }

    /// The blending gains (φ_τ, θ_τ) and the bias gain for this sample, per mode.
    pub(super) fn gains(&mut self, cues: &Cues, rules: Option<(&Table, &mut Scratch)>) -> Gains {
        let both = |k: f64| Gains {
            roll: k,
            pitch: k,
            bias: 0.0,
        };
        match self.mode {
            Mode::Flat2d | Mode::Gyro3d | Mode::Wheel => both(0.0),
            Mode::Accel => both(1.0),
            Mode::Complementary => {
                both(self.per_sample(self.robot.site.complementary_gain, cues.dt))
            }
            Mode::Flexnav => {
                let Some((table, scratch)) = rules else {
                    return both(0.0);
                };
                let Some([phi, theta, bias]) = self.evaluate_rules(cues, table, scratch) else {
                    return both(0.0);
                };
                self.est.phi_tau = phi;
                self.est.theta_tau = theta;
                Gains {
                    roll: self.per_sample(phi, cues.dt),
                    pitch: self.per_sample(theta, cues.dt),
                    bias: unit(bias),
                }
            }
        }
    }

    /// Feeds the bound inputs and evaluates the table: (φ_τ, θ_τ, bias_tau)
    /// as the rules give them (bias_tau 0 without wheels or without the
    /// output), or `None` if the table cannot be evaluated.
    fn evaluate_rules(
        &mut self,
        cues: &Cues,
        table: &Table,
        scratch: &mut Scratch,
    ) -> Option<[f64; 3]> {
        let b = self.binding?;
        let sig = table.signature();
        // Sized by the table (a reload may change the count); no allocation
        // while the count stays the same.
        self.inputs.resize(sig.inputs.len(), 0.0);
        self.outputs.resize(sig.outputs.len(), 0.0);
        let inputs = &mut self.inputs[..];
        let (dax, day) = inputs::accel_changes([cues.acc[0], cues.acc[1]], cues.prev_acc);
        let mut feed = |slot: Option<InputId>, value: f64| {
            if let Some(i) = slot {
                inputs[i.index()] = value;
            }
        };
        feed(b.omega_t, inputs::omega_t_deg_s(cues.w));
        feed(b.dax, dax);
        feed(b.day, day);
        feed(b.tilt_gap, cues.gap_rad.unwrap_or(0.0).to_degrees());
        feed(
            b.tilt_gap_mean,
            cues.gap_mean_rad.unwrap_or(0.0).to_degrees(),
        );
        let wheel = cues.yaw_rate_wheel.unwrap_or(0.0);
        feed(b.yaw_rate_wheel, wheel.abs().to_degrees());
        feed(
            b.yaw_rate_gap,
            (cues.yaw_rate_gyro - wheel).abs().to_degrees(),
        );
        match b.accel {
            Some(AccelInput::Encoder(i)) => {
                inputs[i.index()] =
                    inputs::encoder_accel(self.velocity_filtered, self.prev_velocity, cues.dt)
            }
            Some(AccelInput::SpecificForce(i)) => {
                inputs[i.index()] = cues.f_norm.map_or(0.0, |f| {
                    inputs::specific_force_deviation(f, self.g_ref_m_s2)
                })
            }
            None => {}
        }
        self.fed = true;
        let outputs = &mut self.outputs[..];
        table.eval(inputs, outputs, scratch).ok()?;
        let bias = match (b.bias_tau, cues.yaw_rate_wheel) {
            (Some(o), Some(_)) => outputs[o.index()],
            _ => 0.0,
        };
        Some([
            outputs[b.phi_tau.index()],
            outputs[b.theta_tau.index()],
            bias,
        ])
    }

    /// The gyro step: the attitude this sample's rates carry the last one
    /// to (Eq. 14-15 on SO(3)). The flat modes integrate heading alone and
    /// return `None`: they have no tilt to correct.
    pub(super) fn predict(&mut self, s: &Sample, w: [f64; 3], dt: f64) -> Option<Orientation> {
        let yaw_rate = match self.mode {
            Mode::Flat2d => w[2],
            Mode::Wheel => s.wheel_yaw_rate.unwrap_or(0.0),
            _ => return Some(attitude::propagate(&self.q, w, dt)),
        };
        let yaw = self.est.attitude[2] + yaw_rate * dt;
        self.est.attitude = [0.0, 0.0, yaw];
        self.q = attitude::orientation(self.est.attitude);
        None
    }

    /// Eq. 12-13 and 16-17 as one rotation: the predicted attitude turned
    /// toward the measured gravity `f` by the gains, heading kept. The
    /// `accel` baseline's gains of 1 land on the accelerometer tilt exactly,
    /// with the gyros' heading (Eq. 1 with that tilt).
    pub(super) fn fuse(
        &mut self,
        predicted: Orientation,
        up: &Vector3<f64>,
        f: &Vector3<f64>,
        tau_roll: f64,
        tau_pitch: f64,
        dt: f64,
    ) {
        self.held = self.held.follow(&(self.q.inverse() * predicted), up, dt);
        self.q = attitude::turn_toward(&predicted, up, f, tau_pitch, tau_roll, self.held);
        // Products of unit quaternions drift off the unit sphere by
        // rounding, a little every sample; millions of samples would add up.
        self.q.renormalize_fast();
        self.est.attitude = attitude::euler_of_orientation(&self.q);
        if self.mode != Mode::Flexnav {
            self.est.phi_tau = tau_roll;
            self.est.theta_tau = tau_pitch;
        }
    }
}
