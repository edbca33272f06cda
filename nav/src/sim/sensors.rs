//! Sensor error models: KVH RA1100/RA2100 fiber-optic gyros (Table I),
//! ADXL105-class accelerometers, wheel encoders with quantization and slip;
//! a MEMS gyro and the wheels' yaw rate for the long-drive bias test.

use super::rng::Rng;

/// Whether sensors are perfect (for consistency checks) or realistic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Noise {
    /// Truth, exactly.
    None,
    /// The models below.
    Realistic,
}

/// Which gyros the simulated robot carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroGrade {
    /// The paper's KVH fiber-optic gyros (Table I).
    Fog,
    /// A MEMS IMU: a yaw bias of 0.2 deg/s at the start that drifts by
    /// 0.1 deg/s over the drive, and a wheel-odometry yaw rate beside it.
    Mems,
}

/// One gyro axis.
#[derive(Debug, Clone)]
pub struct Gyro {
    bias_rad_s: f64,
    bias_walk_rad_s: f64,
    /// A steady drift of the bias (a MEMS gyro warming up), rad/s per sample.
    bias_ramp_rad_s: f64,
    scale_error: f64,
    white_rad_s: f64,
}

impl Gyro {
    /// RA1100 (`yaw` false) or RA2100 (`yaw` true), sampled at `rate_hz`.
    pub fn new(rng: &mut Rng, yaw: bool, rate_hz: f64) -> Gyro {
        // Table I: angle random walk 0.33 (RA1100) / 0.08 (RA2100) deg/sqrt(hr);
        // bias stability 0.001-0.002 deg/s at constant temperature; scale factor
        // non-linearity < 0.5 % rms (after the calibration of [Ojeda 2000], about 0.05 %).
        let arw_deg_sqrt_hr: f64 = if yaw { 0.08 } else { 0.33 };
        let arw_rad_sqrt_s = arw_deg_sqrt_hr.to_radians() / 60.0;
        Gyro {
            bias_rad_s: (0.05 * rng.normal()).to_radians(),
            bias_walk_rad_s: (0.002f64).to_radians() / (600.0 * rate_hz).sqrt(),
            bias_ramp_rad_s: 0.0,
            scale_error: 0.0005 * rng.normal(),
            white_rad_s: arw_rad_sqrt_s * rate_hz.sqrt(),
        }
    }

    /// A MEMS axis whose bias starts at `bias_deg_s` and moves by `drift_deg_s`
    /// over `samples` samples: a consumer-grade gyro warming up in the sun.
    /// Its noise density is 0.01 deg/s/√Hz, a consumer MEMS's (0.1 deg/s
    /// rms at 100 Hz).
    pub fn mems(
        rng: &mut Rng,
        bias_deg_s: f64,
        drift_deg_s: f64,
        samples: f64,
        rate_hz: f64,
    ) -> Gyro {
        Gyro {
            bias_rad_s: bias_deg_s.to_radians(),
            bias_walk_rad_s: 0.0,
            bias_ramp_rad_s: drift_deg_s.to_radians() / samples.max(1.0),
            scale_error: 0.002 * rng.normal(),
            white_rad_s: 0.01f64.to_radians() * rate_hz.sqrt(),
        }
    }

    /// A reading of true rate `w`.
    pub fn read(&mut self, rng: &mut Rng, w: f64) -> f64 {
        self.bias_rad_s += self.bias_walk_rad_s * rng.normal() + self.bias_ramp_rad_s;
        w * (1.0 + self.scale_error) + self.bias_rad_s + self.white_rad_s * rng.normal()
    }
}

/// One accelerometer axis (ADXL105: 225 ug/sqrt(Hz) noise, a few mg of bias).
#[derive(Debug, Clone)]
pub struct Accelerometer {
    bias_m_s2: f64,
    scale_error: f64,
    white_m_s2: f64,
}

impl Accelerometer {
    /// An axis with a bandwidth of `bandwidth_hz`.
    pub fn new(rng: &mut Rng, bandwidth_hz: f64) -> Accelerometer {
        let g = 9.80665;
        Accelerometer {
            bias_m_s2: 0.002 * g * rng.normal(),
            scale_error: 0.002 * rng.normal(),
            white_m_s2: 225e-6 * g * bandwidth_hz.sqrt(),
        }
    }

    /// A reading of true specific force `f` plus vibration `v`.
    pub fn read(&mut self, rng: &mut Rng, f: f64, v: f64) -> f64 {
        f * (1.0 + self.scale_error) + self.bias_m_s2 + self.white_m_s2 * rng.normal() + v
    }
}

/// Wheel encoders: the counted distance, with slip and quantization.
#[derive(Debug, Clone)]
pub struct Encoder {
    quantum_m: f64,
    scale_error: f64,
    slip_sigma: f64,
    slip_m: f64,
    counted_m: f64,
    last_true_m: f64,
}

impl Encoder {
    /// An encoder; `slip_sigma` is the fraction of each step lost or gained at random.
    pub fn new(rng: &mut Rng, quantum_m: f64, slip_sigma: f64) -> Encoder {
        Encoder {
            quantum_m,
            scale_error: 0.001 * rng.normal(),
            slip_sigma,
            slip_m: 0.0,
            counted_m: 0.0,
            last_true_m: 0.0,
        }
    }

    /// The reading after the wheel has travelled `true_m` in all.
    pub fn read(&mut self, rng: &mut Rng, true_m: f64) -> f64 {
        let step = true_m - self.last_true_m;
        self.last_true_m = true_m;
        self.slip_m += step.abs() * self.slip_sigma * rng.normal();
        self.counted_m = true_m * (1.0 + self.scale_error) + self.slip_m;
        (self.counted_m / self.quantum_m).round() * self.quantum_m
    }
}

/// The yaw rate a wheeled robot's odometry reports: (v_r - v_l) / B.
/// Its errors are those left after a UMBmark-style odometry calibration:
/// a wheel-diameter mismatch E_d of about 0.03 % (a yaw rate v E_d / B,
/// 0.03 deg/s at 1 m/s), a track-width error E_b of about 1 % (a fraction of
/// every turn), slip while turning in place, and encoder quantization.
#[derive(Debug, Clone)]
pub struct WheelYawRate {
    diameter_mismatch: f64,
    track_error: f64,
    slip: f64,
    track_m: f64,
    white_rad_s: f64,
}

impl WheelYawRate {
    /// Wheels `track_m` apart, read at `rate_hz`.
    pub fn new(rng: &mut Rng, track_m: f64, rate_hz: f64) -> WheelYawRate {
        WheelYawRate {
            diameter_mismatch: 0.0003 * rng.normal(),
            track_error: 0.01 * rng.normal(),
            slip: 0.05,
            track_m,
            // A 0.2 mm encoder quantum per wheel over one sample, across the track.
            white_rad_s: 0.0002 * rate_hz / track_m / 3f64.sqrt(),
        }
    }

    /// The reading for a true yaw rate `w` at forward speed `v`.
    pub fn read(&mut self, rng: &mut Rng, w: f64, v: f64) -> f64 {
        let slip = self.slip * w.abs() * rng.normal();
        w * (1.0 + self.track_error)
            + v * self.diameter_mismatch / self.track_m
            + slip
            + self.white_rad_s * rng.normal()
    }
}
