//! The robot file's `[ros]` section: which bag topic plays which part, the
//! IMU's mounting, and how long the reader waits for the slower streams.

use super::mount::Mounting;
use serde::Deserialize;

/// `[ros]`: how a ROS 2 bag maps onto the sensor-log schema.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosConfig {
    /// sensor_msgs/msg/Imu topic: gyro and specific force, one sample each.
    pub imu_topic: String,
    /// nav_msgs/msg/Odometry topic: forward speed (integrated to
    /// `odo_dist`) and yaw rate (`wheel_yaw_rate`). Without it the log has
    /// no encoders, as a CSV log without `odo_dist`.
    pub odometry_topic: Option<String>,
    /// sensor_msgs/msg/NavSatFix topic: position truth in metres east and
    /// north of the first fix, for scoring only.
    pub fix_topic: Option<String>,
    /// The IMU frame's axes as body x, y, z (see `ros/mount.rs`); default
    /// REP-103 `base_link`, `["-y", "x", "z"]`.
    #[serde(default)]
    pub imu_mounting: Mounting,
    /// The longest interval between two odometry stamps the encoder
    /// distance is interpolated across, s. IMU samples inside a longer one
    /// get no encoder reading (a gap: the distance arrives with the next
    /// reading), never a made-up one. Default 0.5 s: five periods of a
    /// 10 Hz wheel controller.
    #[serde(default = "default_odometry_gap_s")]
    pub odometry_gap_s: f64,
    /// How far the odometry and fix streams may lag the IMU (header stamps,
    /// in the bag's order) before an IMU sample is replayed without them, s.
    /// It bounds what the reader holds: `max_lag_s` of IMU samples. Default
    /// 1 s, past any transport latency and a 2.5 Hz GPS's period.
    #[serde(default = "default_max_lag_s")]
    pub max_lag_s: f64,
}

fn default_odometry_gap_s() -> f64 {
    0.5
}

fn default_max_lag_s() -> f64 {
    1.0
}

impl RosConfig {
    /// A configuration reading `imu_topic` only, REP-103 mounting.
    pub fn imu_only(imu_topic: &str) -> RosConfig {
        RosConfig {
            imu_topic: imu_topic.to_string(),
            odometry_topic: None,
            fix_topic: None,
            imu_mounting: Mounting::default(),
            odometry_gap_s: default_odometry_gap_s(),
            max_lag_s: default_max_lag_s(),
        }
    }
}
