//! Physical plausibility limits per sensor-log column. A finite number far
//! beyond anything the sensor can report (a corrupt cell, `1e308`) would
//! otherwise pass the reader and turn the estimate into inf/NaN; a row with
//! a value past its column's limit is rejected like any other bad row.
//! Defaults below; a robot file's optional `[limits]` section overrides any
//! of them (every limit must be a finite number > 0).

use serde::Deserialize;

/// Largest plausible magnitude of each column (and of the time step).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Largest |t|, s. 1e10 s is the year 2286 in Unix time, so a log
    /// stamped with epoch seconds passes; epoch milliseconds (the wrong
    /// unit) or a corrupt stamp do not.
    pub time_s: f64,
    /// Largest step forward from the last accepted row before a row must be
    /// confirmed by its successor, s. An IMU logs at 50-1000 Hz, so one
    /// second without a sample is a dropout or a corrupt stamp; the reader
    /// tells them apart by the next row (see `log.rs`).
    pub max_time_step_s: f64,
    /// Largest |gyro_x|, |gyro_y|, |gyro_z|, rad/s. The widest-range MEMS
    /// gyros saturate at 4000 deg/s (70 rad/s); a ground robot turns at a
    /// few hundred deg/s at most.
    pub gyro_rad_s: f64,
    /// Largest |acc_x|, |acc_y|, |acc_z|, m/s². Navigation and consumer MEMS
    /// accelerometers saturate at 2-16 g, tactical ones at 50 g (490 m/s²).
    pub acc_m_s2: f64,
    /// Largest |odo_dist|, m. 1000 km is longer than any ground robot's
    /// mission in one log.
    pub odo_dist_m: f64,
    /// Largest change of `odo_dist` from the last accepted reading, m. A
    /// robot's odometer does not jump by 100 m in one sample: even after a
    /// one-second dropout at 30 m/s it moves 30 m.
    pub odo_step_m: f64,
    /// Largest speed an odometer increment may imply, m/s. 30 m/s (108
    /// km/h) is past any ground robot's top speed, so a faster increment is
    /// no motion: the count was reset (a driver restart, two logs joined),
    /// and the navigator counts on from the new reading instead of moving
    /// the robot by the jump. `odo_step_m` cannot tell: a count reset from
    /// 50 m to 0 is a step it allows.
    pub odo_speed_m_s: f64,
    /// Largest |ir_front|, |ir_rear|, m. The downward rangers read 0.1-0.8 m
    /// (GP2D12) and out-of-range readings are simply unused; ten metres is no
    /// downward range on a robot.
    pub ir_range_m: f64,
    /// Largest |true_x|, |true_y|, |true_z|, m. Projected coordinates stay
    /// under 1e7 m (UTM northings) and Earth-centred ones under 6.4e6 m.
    pub true_position_m: f64,
    /// Largest |true_roll|, |true_pitch|, |true_yaw|, rad. Truth yaw may be
    /// unwrapped over many laps; 1e4 rad is 1600 turns.
    pub true_angle_rad: f64,
    /// Largest |true_terrain_pitch|, rad: a terrain inclination is within
    /// ±90 degrees.
    pub true_terrain_pitch_rad: f64,
    /// Largest |wheel_yaw_rate|, rad/s: the gyro's own limit, since the
    /// wheels cannot turn the robot faster than a gyro can measure.
    pub wheel_yaw_rate_rad_s: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            time_s: 1e10,
            max_time_step_s: 1.0,
            gyro_rad_s: 70.0,
            acc_m_s2: 490.0,
            odo_dist_m: 1e6,
            odo_step_m: 100.0,
            odo_speed_m_s: 30.0,
            ir_range_m: 10.0,
            true_position_m: 1e8,
            true_angle_rad: 1e4,
            true_terrain_pitch_rad: std::f64::consts::FRAC_PI_2,
            wheel_yaw_rate_rad_s: 70.0,
        }
    }
}

impl Limits {
    /// Every limit with its `[limits]` key, for validation and messages.
    pub fn entries(&self) -> [(&'static str, f64); 12] {
        [
            ("time_s", self.time_s),
            ("max_time_step_s", self.max_time_step_s),
            ("gyro_rad_s", self.gyro_rad_s),
            ("acc_m_s2", self.acc_m_s2),
            ("odo_dist_m", self.odo_dist_m),
            ("odo_step_m", self.odo_step_m),
            ("odo_speed_m_s", self.odo_speed_m_s),
            ("ir_range_m", self.ir_range_m),
            ("true_position_m", self.true_position_m),
            ("true_angle_rad", self.true_angle_rad),
            ("true_terrain_pitch_rad", self.true_terrain_pitch_rad),
            ("wheel_yaw_rate_rad_s", self.wheel_yaw_rate_rad_s),
        ]
    }
}

/// One column's limit as the reader applies it: the largest magnitude and
/// the `[limits]` key that sets it (named in the rejection).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Largest |value|.
    pub max_abs: f64,
    /// The `[limits]` key.
    pub key: &'static str,
}

impl Bound {
    /// Whether `v` is within the limit.
    pub fn admits(&self, v: f64) -> bool {
        v.abs() <= self.max_abs
    }
}
