//! The ROS 2 messages the bag reader and writer use, as serde structs in
//! field order (CDR is not self-describing: the order *is* the format), and
//! their `ros2msg` schema texts for the bags we write.
//!
//! A CDR payload starts with a 4-byte encapsulation header: `00 01` is
//! little-endian plain CDR (what every ROS 2 middleware writes on x86 and
//! ARM), `00 00` big-endian; the two option bytes are ignored. Alignment
//! counts from after the header, which is why the body is handed to the
//! decoder on its own.

use byteorder::{BigEndian, LittleEndian};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// builtin_interfaces/msg/Time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// The stamp in seconds (f64 keeps 0.2 µs at today's epoch seconds).
    pub fn seconds(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }

    /// The stamp of `t` seconds, rounded to the nanosecond; `None` outside
    /// the i32 seconds ROS 2 can stamp.
    pub fn from_seconds(t: f64) -> Option<Time> {
        let ns = (t * 1e9).round();
        if !(0.0..=f64::from(i32::MAX) * 1e9).contains(&ns) {
            return None;
        }
        let ns = ns as u64;
        Some(Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        })
    }

    /// Nanoseconds since the epoch (MCAP's log time).
    pub fn nanos(&self) -> u64 {
        (self.sec.max(0) as u64) * 1_000_000_000 + u64::from(self.nanosec)
    }
}

/// std_msgs/msg/Header.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken (not when it was logged).
    pub stamp: Time,
    /// The frame the data is expressed in.
    pub frame_id: String,
}

/// geometry_msgs/msg/Vector3 (also Point: the same three doubles).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl Vector3 {
    /// As an array.
    pub fn array(&self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

/// geometry_msgs/msg/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// sensor_msgs/msg/Imu.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and IMU frame.
    pub header: Header,
    /// The IMU's own attitude estimate (unused: the navigator makes its own).
    pub orientation: Quaternion,
    /// Row-major covariance.
    pub orientation_covariance: [f64; 9],
    /// Body rates in the IMU frame, rad/s.
    pub angular_velocity: Vector3,
    /// Row-major covariance.
    pub angular_velocity_covariance: [f64; 9],
    /// Specific force in the IMU frame, m/s².
    pub linear_acceleration: Vector3,
    /// Row-major covariance.
    pub linear_acceleration_covariance: [f64; 9],
}

/// A 6x6 covariance, row-major: serde derives arrays only up to 32, and
/// CDR writes a fixed array as its elements (no length), a tuple to serde.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance6(pub [f64; 36]);

impl Default for Covariance6 {
    fn default() -> Self {
        Covariance6([0.0; 36])
    }
}

impl Serialize for Covariance6 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance6 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Elements;
        impl<'de> serde::de::Visitor<'de> for Elements {
            type Value = Covariance6;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("36 doubles")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance6, A::Error> {
                let mut out = [0.0; 36];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance6(out))
            }
        }
        d.deserialize_tuple(36, Elements)
    }
}

/// geometry_msgs/msg/Pose.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (a geometry_msgs/Point), m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// geometry_msgs/msg/PoseWithCovariance.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Row-major 6x6 covariance.
    pub covariance: Covariance6,
}

/// geometry_msgs/msg/Twist.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity, m/s.
    pub linear: Vector3,
    /// Angular velocity, rad/s.
    pub angular: Vector3,
}

/// geometry_msgs/msg/TwistWithCovariance.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Row-major 6x6 covariance.
    pub covariance: Covariance6,
}

/// nav_msgs/msg/Odometry.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Odometry {
    /// Stamp and the pose's frame (`odom`).
    pub header: Header,
    /// The twist's frame (`base_link`).
    pub child_frame_id: String,
    /// Pose in `header.frame_id`.
    pub pose: PoseWithCovariance,
    /// Twist in `child_frame_id` (REP-105), so `linear.x` is the forward speed.
    pub twist: TwistWithCovariance,
}

/// sensor_msgs/msg/NavSatStatus.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NavSatStatus {
    /// -1 no fix, 0 fix, 1 SBAS, 2 GBAS.
    pub status: i8,
    /// Bit mask of the constellations used.
    pub service: u16,
}

/// sensor_msgs/msg/NavSatFix.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NavSatFix {
    /// Stamp and antenna frame.
    pub header: Header,
    /// Fix status.
    pub status: NavSatStatus,
    /// Degrees north.
    pub latitude: f64,
    /// Degrees east.
    pub longitude: f64,
    /// Metres above the WGS 84 ellipsoid.
    pub altitude: f64,
    /// Row-major ENU covariance, m².
    pub position_covariance: [f64; 9],
    /// How the covariance was obtained.
    pub position_covariance_type: u8,
}

/// std_msgs/msg/MultiArrayDimension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Name of the dimension.
    pub label: String,
    /// Its length.
    pub size: u32,
    /// Its stride.
    pub stride: u32,
}

/// std_msgs/msg/MultiArrayLayout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// The dimensions.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of `data`.
    pub data_offset: u32,
}

/// std_msgs/msg/Float64MultiArray (the fuzzy gains, labelled).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// Layout.
    pub layout: MultiArrayLayout,
    /// Values.
    pub data: Vec<f64>,
}

/// Decodes one CDR message (encapsulation header included).
pub fn decode<T: DeserializeOwned>(data: &[u8]) -> Result<T, String> {
    let (header, body) = data
        .split_first_chunk::<4>()
        .ok_or_else(|| format!("{} bytes: shorter than the CDR header", data.len()))?;
    let decoded = match header[..2] {
        [0, 1] => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        [0, 0] => cdr_encoding::from_bytes::<T, BigEndian>(body),
        _ => {
            return Err(format!(
                "encapsulation {:02x} {:02x} is not plain CDR (00 00 or 00 01)",
                header[0], header[1]
            ))
        }
    };
    decoded
        .map(|(v, _)| v)
        .map_err(|e| format!("not a valid CDR message of this type: {e}"))
}

/// Encodes one message as little-endian CDR with its encapsulation header.
pub fn encode<T: Serialize>(msg: &T) -> Result<Vec<u8>, String> {
    let body = cdr_encoding::to_vec::<T, LittleEndian>(msg).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(body.len() + 4);
    out.extend_from_slice(&[0, 1, 0, 0]);
    out.extend_from_slice(&body);
    Ok(out)
}

const SEPARATOR: &str =
    "================================================================================\n";

fn schema(top: &str, deps: &[&str]) -> String {
    let mut text = top.to_string();
    for d in deps {
        text.push_str(SEPARATOR);
        text.push_str(d);
    }
    text
}

const TIME: &str = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
const HEADER: &str = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
const VECTOR3: &str = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
const POINT: &str = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n";
const QUATERNION: &str =
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";

/// The `ros2msg` schema of a message type we write or test with, in the
/// concatenated form `ros2 bag record` stores (the type's own fields, then
/// every type it uses after a separator line); `None` for other types.
pub fn schema_text(type_name: &str) -> Option<String> {
    Some(match type_name {
        IMU => schema(
            "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
            &[HEADER, TIME, QUATERNION, VECTOR3],
        ),
        ODOMETRY => schema(
            "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
            &[
                HEADER,
                TIME,
                "MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n",
                "MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
                POINT,
                QUATERNION,
                "MSG: geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance\n",
                "MSG: geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
                VECTOR3,
            ],
        ),
        NAV_SAT_FIX => schema(
            "std_msgs/Header header\nsensor_msgs/NavSatStatus status\nfloat64 latitude\nfloat64 longitude\nfloat64 altitude\nfloat64[9] position_covariance\nuint8 position_covariance_type\n",
            &[
                HEADER,
                TIME,
                "MSG: sensor_msgs/NavSatStatus\nint8 status\nuint16 service\n",
            ],
        ),
        FLOAT64_MULTI_ARRAY => schema(
            "std_msgs/MultiArrayLayout layout\nfloat64[] data\n",
            &[
                "MSG: std_msgs/MultiArrayLayout\nstd_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n",
                "MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride\n",
            ],
        ),
        _ => return None,
    })
}

/// The IMU message type.
pub const IMU: &str = "sensor_msgs/msg/Imu";
/// The odometry message type.
pub const ODOMETRY: &str = "nav_msgs/msg/Odometry";
/// The GNSS fix message type.
pub const NAV_SAT_FIX: &str = "sensor_msgs/msg/NavSatFix";
/// The gains' message type.
pub const FLOAT64_MULTI_ARRAY: &str = "std_msgs/msg/Float64MultiArray";
