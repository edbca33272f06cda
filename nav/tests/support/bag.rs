//! Small ROS 2 bags written in the test with the `mcap` crate's writer.

#![allow(dead_code)] // each test file uses its own subset

use flexnav_nav::ros::msgs::{self, Header, Imu, NavSatFix, NavSatStatus, Odometry, Time, Vector3};
use std::collections::{BTreeMap, HashMap};
use std::io::Cursor;

pub struct BagBuilder {
    writer: mcap::Writer<Cursor<Vec<u8>>>,
    channels: HashMap<String, u16>,
    sequence: u32,
}

pub fn stamp(t: f64) -> Time {
    Time::from_seconds(t).expect("stamp")
}

impl BagBuilder {
    pub fn new() -> BagBuilder {
        BagBuilder::with_chunks(true)
    }

    pub fn with_chunks(chunks: bool) -> BagBuilder {
        let options = mcap::WriteOptions::new()
            .profile("ros2")
            .use_chunks(chunks)
            .compression(None);
        BagBuilder {
            writer: options.create(Cursor::new(Vec::new())).expect("writer"),
            channels: HashMap::new(),
            sequence: 0,
        }
    }

    fn channel(&mut self, topic: &str, type_name: &str) -> u16 {
        if let Some(id) = self.channels.get(topic) {
            return *id;
        }
        let text = msgs::schema_text(type_name).unwrap_or_default();
        let schema = self
            .writer
            .add_schema(type_name, "ros2msg", text.as_bytes())
            .expect("schema");
        let id = self
            .writer
            .add_channel(schema, topic, "cdr", &BTreeMap::new())
            .expect("channel");
        self.channels.insert(topic.to_string(), id);
        id
    }

    /// A message of `type_name` on `topic`, logged at `log_t` seconds.
    pub fn raw(&mut self, topic: &str, type_name: &str, log_t: f64, data: &[u8]) -> &mut Self {
        let channel_id = self.channel(topic, type_name);
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: stamp(log_t).nanos(),
            publish_time: stamp(log_t).nanos(),
        };
        self.writer
            .write_to_known_channel(&header, data)
            .expect("message");
        self
    }

    pub fn imu(&mut self, topic: &str, t: f64, gyro: [f64; 3], acc: [f64; 3]) -> &mut Self {
        let msg = Imu {
            header: Header {
                stamp: stamp(t),
                frame_id: "imu_link".into(),
            },
            angular_velocity: vec3(gyro),
            linear_acceleration: vec3(acc),
            ..Imu::default()
        };
        let data = msgs::encode(&msg).expect("encode");
        self.raw(topic, msgs::IMU, t, &data)
    }

    pub fn odometry(&mut self, topic: &str, t: f64, speed: f64, yaw_rate: f64) -> &mut Self {
        let mut msg = Odometry {
            header: Header {
                stamp: stamp(t),
                frame_id: "odom".into(),
            },
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        msg.twist.twist.linear.x = speed;
        msg.twist.twist.angular.z = yaw_rate;
        let data = msgs::encode(&msg).expect("encode");
        self.raw(topic, msgs::ODOMETRY, t, &data)
    }

    pub fn fix(&mut self, topic: &str, t: f64, lat: f64, lon: f64, status: i8) -> &mut Self {
        let msg = NavSatFix {
            header: Header {
                stamp: stamp(t),
                frame_id: "gps".into(),
            },
            status: NavSatStatus { status, service: 1 },
            latitude: lat,
            longitude: lon,
            altitude: 200.0,
            ..NavSatFix::default()
        };
        let data = msgs::encode(&msg).expect("encode");
        self.raw(topic, msgs::NAV_SAT_FIX, t, &data)
    }

    pub fn finish(mut self) -> Vec<u8> {
        self.writer.finish().expect("finish");
        self.writer.into_inner().into_inner()
    }
}

pub fn vec3([x, y, z]: [f64; 3]) -> Vector3 {
    Vector3 { x, y, z }
}

/// Still, level IMU readings in REP-103 axes.
pub const STILL_GYRO: [f64; 3] = [0.0, 0.0, 0.0];
pub const LEVEL_ACC: [f64; 3] = [0.0, 0.0, 9.81];
