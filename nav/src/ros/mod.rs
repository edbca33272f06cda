//! ROS 2 bags (MCAP storage, CDR messages): replayed as the same
//! [`crate::log::Sample`]s the CSV reader yields, so a
//! [`crate::session::Session`] runs them unchanged, and the estimate
//! written back as a bag ROS tools can show.
//!
//! Frames. This project's body frame is x right, y forward, z up; ROS's
//! REP-103 `base_link` is x forward, y left, z up. So body x = -base_link y,
//! body y = base_link x, body z = base_link z: the IMU mounting
//! `["-y", "x", "z"]`, the default (`mount.rs`). An IMU reported in its own
//! frame (`imu_link`) names its axes in the robot file's `[ros]
//! imu_mounting`. Odometry twists are in their child frame (REP-105), so
//! the forward speed is `twist.linear.x` and the yaw rate `twist.angular.z`
//! (z up in both frames: the same sign). The nav frame (x east, y north,
//! z up) is REP-103's ENU for `odom`.
//!
//! - `msgs.rs`: the message structs, CDR decoding and `ros2msg` schemas.
//! - `mount.rs`: the IMU mounting as signed axis names.
//! - `config.rs`: the robot file's `[ros]` section.
//! - `bag.rs`: the streaming reader (asynchronous topics merged on the IMU).
//! - `odometer.rs`: odometry integrated and interpolated at IMU stamps.
//! - `geo.rs`: fixes as metres east/north of the first.
//! - `inspect.rs`: topics, types, counts, rates and spans.
//! - `output.rs`: the trajectory bag.

pub mod bag;
pub mod config;
pub mod error;
pub mod geo;
pub mod inspect;
pub mod mount;
pub mod msgs;
mod odometer;
pub mod output;

pub use bag::{open, BagReader};
pub use config::RosConfig;
pub use error::{BagError, Rejection};
pub use mount::Mounting;
