//! Eq. 12-17 per mode, on SO(3): the gyro prediction, the blending gains
//! (the fuzzy table in `flexnav` mode, with the inputs of Eq. 8-11 and the
//! gravity gap), and the accelerometer correction as a rotation.

use super::{inputs, AccelInput, Mode, Navigator};
use crate::attitude::{self, Orientation};
use crate::log::Sample;
use flexnav_engine::{Scratch, Table};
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
    /// Angle between the predicted and the measured gravity, rad (the 3-D modes).
    pub gap_rad: Option<f64>,
    /// Sample interval, s.
    pub dt: f64,
}

impl Navigator {
    /// The blending gains (φ_τ, θ_τ) for this sample, per mode.
    pub(super) fn gains(
        &mut self,
        cues: &Cues,
        rules: Option<(&Table, &mut Scratch)>,
    ) -> (f64, f64) {
        let steps = self.robot.site.gain_rate_hz * cues.dt;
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
                let Some((table, scratch)) = rules else {
                    return (0.0, 0.0);
                };
                let Some([phi, theta]) = self.evaluate_rules(cues, table, scratch) else {
                    return (0.0, 0.0);
                };
                self.est.phi_tau = phi;
                self.est.theta_tau = theta;
                let clean = |v: f64| if v.is_finite() { rescale(v) } else { 0.0 };
                (clean(phi), clean(theta))
            }
        }
    }

    /// Feeds the bound inputs and evaluates the table: (φ_τ, θ_τ) as the
    /// rules give them, or `None` if the table cannot be evaluated.
    fn evaluate_rules(
        &mut self,
        cues: &Cues,
        table: &Table,
        scratch: &mut Scratch,
    ) -> Option<[f64; 2]> {
        let b = self.binding?;
        let sig = table.signature();
        // Sized by the table (a reload may change the count); no allocation
        // while the count stays the same.
        self.inputs.resize(sig.inputs.len(), 0.0);
        self.outputs.resize(sig.outputs.len(), 0.0);
        let inputs = &mut self.inputs[..];
        let (dax, day) = inputs::accel_changes([cues.acc[0], cues.acc[1]], cues.prev_acc);
        let mut feed = |slot: Option<usize>, value: f64| {
            if let Some(i) = slot {
                inputs[i] = value;
            }
        };
        feed(b.omega_t, inputs::omega_t_deg_s(cues.w));
        feed(b.dax, dax);
        feed(b.day, day);
        feed(b.tilt_gap, cues.gap_rad.unwrap_or(0.0).to_degrees());
        match b.accel {
            Some(AccelInput::Encoder(i)) => {
                inputs[i] =
                    inputs::encoder_accel(self.velocity_filtered, self.prev_velocity, cues.dt)
            }
            Some(AccelInput::SpecificForce(i)) => {
                inputs[i] = cues.f_norm.map_or(0.0, |f| {
                    inputs::specific_force_deviation(f, self.g_ref_m_s2)
                })
            }
            None => {}
        }
        let outputs = &mut self.outputs[..];
        table.eval(inputs, outputs, scratch).ok()?;
        Some([outputs[b.phi_tau], outputs[b.theta_tau]])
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
    /// toward the measured gravity `f` by the gains.
    pub(super) fn fuse(
        &mut self,
        predicted: Orientation,
        f: &Vector3<f64>,
        tau_roll: f64,
        tau_pitch: f64,
    ) {
        self.q = if self.mode == Mode::Accel {
            // The accelerometer-only baseline: its tilt, and the heading
            // the gyros give with it (Eq. 1 with that tilt), unmoved by
            // the accelerometer noise a full correction would turn into it.
            let (roll, pitch) = attitude::accel_tilt_3d([f.x, f.y, f.z]);
            let yaw = attitude::euler_of_orientation(&predicted)[2];
            attitude::orientation([roll, pitch, yaw])
        } else {
            let up = attitude::body_up(&predicted);
            let c = attitude::tilt_correction(&up, f, tau_pitch, tau_roll);
            attitude::correct(&predicted, &c)
        };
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
