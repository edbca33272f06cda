//! The estimate as a ROS 2 bag, for Foxglove or rviz beside the recording:
//! nav_msgs/msg/Odometry on [`ODOMETRY_TOPIC`] (frame `odom`, child
//! `base_link`) and the two fuzzy gains as a std_msgs/msg/Float64MultiArray
//! on [`GAINS_TOPIC`] (`data[0]` the roll gain φτ, `data[1]` the pitch gain
//! θτ, as the layout's label says), each with its `ros2msg` schema.
//!
//! Frames: the nav frame (x east, y north, z up) is REP-103's ENU, so it is
//! `odom` as it is; the orientation is of `base_link` (x forward, y left),
//! which is the body frame (x right, y forward) turned +90° about z. The
//! twist is not estimated and is written as zero.

use super::msgs::{self, Float64MultiArray, Header, MultiArrayDimension, MultiArrayLayout};
use super::msgs::{Odometry, Pose, PoseWithCovariance, Quaternion, Time, Vector3};
use crate::attitude;
use crate::navigator::Estimate;
use nalgebra::{UnitQuaternion, Vector3 as V3};
use std::collections::BTreeMap;
use std::io::{Seek, Write};

/// The estimate's topic.
pub const ODOMETRY_TOPIC: &str = "/flexnav/odometry";
/// The gains' topic.
pub const GAINS_TOPIC: &str = "/flexnav/gains";

/// Why a trajectory bag could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct WriteError(pub String);

fn mcap_err(e: mcap::McapError) -> WriteError {
    WriteError(e.to_string())
}

/// A trajectory bag being written.
pub struct TrajectoryBag<W: Write + Seek> {
    writer: mcap::Writer<W>,
    odometry: u16,
    gains: u16,
    sequence: u32,
}

impl<W: Write + Seek> std::fmt::Debug for TrajectoryBag<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrajectoryBag")
            .field("messages", &self.sequence)
            .finish_non_exhaustive()
    }
}

impl<W: Write + Seek> TrajectoryBag<W> {
    /// Starts the bag: header, schemas and channels (profile `ros2`).
    pub fn new(out: W) -> Result<Self, WriteError> {
        let options = mcap::WriteOptions::new().profile("ros2");
        let mut writer = options.create(out).map_err(mcap_err)?;
        let odometry = channel(&mut writer, ODOMETRY_TOPIC, msgs::ODOMETRY)?;
        let gains = channel(&mut writer, GAINS_TOPIC, msgs::FLOAT64_MULTI_ARRAY)?;
        Ok(TrajectoryBag {
            writer,
            odometry,
            gains,
            sequence: 0,
        })
    }

    /// Writes one estimate, stamped with its time.
    pub fn write(&mut self, e: &Estimate) -> Result<(), WriteError> {
        let stamp = Time::from_seconds(e.t).ok_or_else(|| {
            WriteError(format!(
                "t = {} s cannot be a ROS 2 stamp (0 to 2^31 s)",
                e.t
            ))
        })?;
        let odometry = msgs::encode(&odometry_message(e, stamp)).map_err(WriteError)?;
        let gains = msgs::encode(&gains_message(e)).map_err(WriteError)?;
        self.put(self.odometry, stamp, &odometry)?;
        self.put(self.gains, stamp, &gains)
    }

    fn put(&mut self, channel_id: u16, stamp: Time, data: &[u8]) -> Result<(), WriteError> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: stamp.nanos(),
            publish_time: stamp.nanos(),
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(mcap_err)
    }

    /// Writes the summary and the footer; the bag is complete only after this.
    pub fn finish(mut self) -> Result<(), WriteError> {
        self.writer.finish().map_err(mcap_err)?;
        Ok(())
    }
}

fn channel<W: Write + Seek>(
    writer: &mut mcap::Writer<W>,
    topic: &str,
    type_name: &str,
) -> Result<u16, WriteError> {
    let text = msgs::schema_text(type_name).unwrap_or_default();
    let schema = writer
        .add_schema(type_name, "ros2msg", text.as_bytes())
        .map_err(mcap_err)?;
    writer
        .add_channel(schema, topic, "cdr", &BTreeMap::new())
        .map_err(mcap_err)
}

/// The body -> nav orientation as the `base_link` -> `odom` one.
pub fn base_link_orientation(e: &Estimate) -> Quaternion {
    let body_from_base =
        UnitQuaternion::from_axis_angle(&V3::z_axis(), std::f64::consts::FRAC_PI_2);
    let q = attitude::orientation(e.attitude) * body_from_base;
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn odometry_message(e: &Estimate, stamp: Time) -> Odometry {
    let [x, y, z] = e.position;
    Odometry {
        header: Header {
            stamp,
            frame_id: "odom".into(),
        },
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Vector3 { x, y, z },
                orientation: base_link_orientation(e),
            },
            ..PoseWithCovariance::default()
        },
        ..Odometry::default()
    }
}

fn gains_message(e: &Estimate) -> Float64MultiArray {
    Float64MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: "phi_tau,theta_tau".into(),
                size: 2,
                stride: 2,
            }],
            data_offset: 0,
        },
        data: vec![e.phi_tau, e.theta_tau],
    }
}
