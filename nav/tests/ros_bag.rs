//! The ROS 2 bag reader on small bags written here: every message type,
//! the mounting, asynchronous rates, refused stamps and values, a cut
//! file, a missing topic and a topic of the wrong type.

#[allow(dead_code)]
mod support;

use flexnav_nav::limits::Limits;
use flexnav_nav::log::Sample;
use flexnav_nav::robot::Robot;
use flexnav_nav::ros::msgs::{self, Float64MultiArray, Header, Imu, MultiArrayDimension};
use flexnav_nav::ros::msgs::{MultiArrayLayout, NavSatFix, Odometry};
use flexnav_nav::ros::{BagError, BagReader, Mounting, RosConfig};
use std::io::Cursor;
use std::path::Path;
use support::bag::{stamp, vec3, BagBuilder, LEVEL_ACC, STILL_GYRO};

const IMU: &str = "/imu/data";
const ODOM: &str = "/odom";
const FIX: &str = "/fix";

fn config() -> RosConfig {
    RosConfig {
        odometry_topic: Some(ODOM.into()),
        fix_topic: Some(FIX.into()),
        ..RosConfig::imu_only(IMU)
    }
}

fn reader(bytes: Vec<u8>, config: RosConfig) -> BagReader<Cursor<Vec<u8>>> {
    BagReader::new(Cursor::new(bytes), config, Limits::default())
}

/// Every sample, panicking on an error.
fn samples(r: &mut BagReader<Cursor<Vec<u8>>>) -> Vec<Sample> {
    std::iter::from_fn(|| r.next_sample(false))
        .map(|s| s.expect("sample"))
        .collect()
}

#[test]
fn header_is_encoded_as_ros2_writes_it() {
    let h = Header {
        stamp: msgs::Time { sec: 1, nanosec: 2 },
        frame_id: "ab".into(),
    };
    // Encapsulation (CDR little-endian), sec, nanosec, string length with
    // its NUL, the bytes and the NUL.
    let expected = [
        0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, b'a', b'b', 0,
    ];
    assert_eq!(msgs::encode(&h).unwrap(), expected);
    assert_eq!(msgs::decode::<Header>(&expected).unwrap(), h);
}

#[test]
fn every_message_type_round_trips_and_big_endian_decodes() {
    let mut imu = Imu::default();
    imu.header.frame_id = "imu_link".into();
    imu.angular_velocity = vec3([0.1, -0.2, 0.3]);
    imu.linear_acceleration_covariance[8] = 0.5;
    let back: Imu = msgs::decode(&msgs::encode(&imu).unwrap()).unwrap();
    assert_eq!(back, imu);

    let mut odom = Odometry {
        child_frame_id: "base_link".into(),
        ..Odometry::default()
    };
    odom.pose.covariance.0[35] = 7.0;
    odom.twist.twist.linear.x = 1.5;
    let back: Odometry = msgs::decode(&msgs::encode(&odom).unwrap()).unwrap();
    assert_eq!(back, odom);

    let fix = NavSatFix {
        latitude: 42.3,
        longitude: -83.7,
        position_covariance_type: 2,
        ..NavSatFix::default()
    };
    let back: NavSatFix = msgs::decode(&msgs::encode(&fix).unwrap()).unwrap();
    assert_eq!(back, fix);

    let gains = Float64MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: "g".into(),
                size: 2,
                stride: 2,
            }],
            data_offset: 0,
        },
        data: vec![0.25, 0.75],
    };
    let back: Float64MultiArray = msgs::decode(&msgs::encode(&gains).unwrap()).unwrap();
    assert_eq!(back, gains);

    // Big-endian: header 00 00 and every number byte-swapped.
    let be = [0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, 0];
    let h: Header = msgs::decode(&be).unwrap();
    assert_eq!(
        (h.stamp.sec, h.stamp.nanosec, h.frame_id.as_str()),
        (1, 2, "")
    );
}

#[test]
fn bad_payloads_are_errors_not_panics() {
    assert!(msgs::decode::<Imu>(&[0, 1])
        .unwrap_err()
        .contains("shorter than the CDR header"));
    assert!(msgs::decode::<Imu>(&[0, 1, 0, 0, 1, 2]).is_err());
    assert!(msgs::decode::<Imu>(&[0, 2, 0, 0, 0, 0, 0, 0])
        .unwrap_err()
        .contains("not plain CDR"));
    // A string length far past the message.
    let mut huge = vec![0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    huge.extend_from_slice(&u32::MAX.to_le_bytes());
    assert!(msgs::decode::<Header>(&huge).is_err());
}

#[test]
fn mounting_rotates_the_imu_into_body_axes() {
    let mut cfg = RosConfig::imu_only(IMU);
    cfg.imu_mounting = Mounting::parse(&["x", "-z", "y"]).unwrap();
    let mut b = BagBuilder::new();
    b.imu(IMU, 10.0, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
    let s = samples(&mut reader(b.finish(), cfg));
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].gyro, [1.0, -3.0, 2.0]);
    assert_eq!(s[0].acc, [Some(4.0), Some(-6.0), Some(5.0)]);
    assert_eq!(s[0].t, stamp(10.0).seconds());

    // REP-103 base_link (x forward, y left): body right is -y, forward x.
    let mut b = BagBuilder::new();
    b.imu(IMU, 10.0, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
    let s = samples(&mut reader(b.finish(), RosConfig::imu_only(IMU)));
    assert_eq!(s[0].gyro, [-2.0, 1.0, 3.0]);
    assert_eq!(Mounting::default(), Mounting::REP103);
}

#[test]
fn mounting_that_is_no_rotation_is_refused() {
    let mirror = Mounting::parse(&["x", "y", "-z"]).unwrap_err();
    assert!(mirror.contains("mirror image"), "{mirror}");
    let twice = Mounting::parse(&["x", "x", "z"]).unwrap_err();
    assert!(twice.contains("names the IMU's x axis twice"), "{twice}");
    let name = Mounting::parse(&["x", "up", "z"]).unwrap_err();
    assert!(name.contains("`up`"), "{name}");
    assert!(Mounting::parse(&["x", "y"]).is_err());
    // Every proper signed permutation is accepted: 24 of the 48.
    let axes = ["x", "-x", "y", "-y", "z", "-z"];
    let mut proper = 0;
    for a in axes {
        for b in axes {
            for c in axes {
                proper += usize::from(Mounting::parse(&[a, b, c]).is_ok());
            }
        }
    }
    assert_eq!(proper, 24);

    let toml = "platform = \"rigid\"\n[ros]\nimu_topic = \"/imu\"\nimu_mounting = [\"x\", \"y\", \"-z\"]\n";
    let err = Robot::from_toml(toml, Path::new("r.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("r.toml:4") && err.contains("mirror image"),
        "{err}"
    );
    let toml = "platform = \"rigid\"\n[ros]\nimu_topic = \"/imu\"\nodometry_gap_s = -1\n";
    let err = Robot::from_toml(toml, Path::new("r.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("r.toml:4") && err.contains("[ros] odometry_gap_s"),
        "{err}"
    );
    let toml = "platform = \"rigid\"\n[ros]\nimu_topic = \"/imu\"\nimu_topics = \"/x\"\n";
    let err = Robot::from_toml(toml, Path::new("r.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("imu_topics"), "{err}");
}

/// IMU at 30 Hz, odometry at 10 Hz with its own phase, speed rising
/// linearly: the interpolated distance is the exact integral.
#[test]
fn odometry_is_interpolated_at_imu_stamps() {
    let (t0, accel) = (100.0, 0.5);
    let mut b = BagBuilder::new();
    let mut t_imu = t0;
    for k in 0..20 {
        let t_odo = t0 + 0.05 + 0.1 * k as f64;
        while t_imu < t_odo {
            b.imu(IMU, t_imu, STILL_GYRO, LEVEL_ACC);
            t_imu += 1.0 / 30.0;
        }
        b.odometry(ODOM, t_odo, accel * (t_odo - t0), 0.1 * k as f64);
    }
    let mut cfg = config();
    cfg.fix_topic = None;
    let mut r = reader(b.finish(), cfg);
    let s = samples(&mut r);
    assert!(s.len() > 50);
    let first_odo = stamp(t0 + 0.05).seconds();
    let last_odo = stamp(t0 + 0.05 + 1.9).seconds();
    for x in &s {
        if x.t < first_odo || x.t > last_odo {
            assert_eq!(x.odo_dist, None, "no odometry around t = {}", x.t);
            continue;
        }
        let exact = 0.5 * accel * ((x.t - t0).powi(2) - (first_odo - t0).powi(2));
        let d = x.odo_dist.expect("interpolated");
        assert!((d - exact).abs() < 1e-9, "t = {}: {d} vs {exact}", x.t);
        // The yaw rate lies on the line through the readings.
        let w = x.wheel_yaw_rate.unwrap();
        assert!((w - (x.t - first_odo)).abs() < 1e-6, "{w}");
    }
    assert_eq!(r.rejected, 0);
}

/// Four seconds at 10 Hz, driving at 1 m/s, with a second without
/// odometry from t = 11; no fix topic.
fn gap_bag() -> (Vec<u8>, RosConfig) {
    let mut b = BagBuilder::new();
    for k in 0..40 {
        let t = 10.0 + 0.1 * k as f64;
        b.imu(IMU, t + 0.01, STILL_GYRO, LEVEL_ACC);
        if !(11.05..12.0).contains(&t) {
            b.odometry(ODOM, t, 1.0, 0.0);
        }
    }
    let mut cfg = config();
    cfg.fix_topic = None;
    (b.finish(), cfg)
}

#[test]
fn odometry_gap_is_no_reading_not_zero() {
    let (bag, cfg) = gap_bag();
    let s = samples(&mut reader(bag, cfg));
    assert_eq!(s.len(), 40);
    let inside: Vec<&Sample> = s.iter().filter(|x| x.t > 11.0 && x.t < 12.0).collect();
    assert!(!inside.is_empty());
    assert!(inside.iter().all(|x| x.odo_dist.is_none()));
    // After the gap the distance goes on from where it was, plus the gap.
    let after = s.iter().find(|x| x.t > 12.0).unwrap().odo_dist.unwrap();
    let before = s
        .iter()
        .rev()
        .find(|x| x.t < 11.0)
        .unwrap()
        .odo_dist
        .unwrap();
    assert!(after - before > 0.9, "{before} -> {after}");
}

/// One dropout longer than `odo_step_m` can explain at the robot's speed
/// must not make every later message a "jump": the odometry recovers.
#[test]
fn odometry_recovers_after_a_gap_longer_than_its_step_limit() {
    let (bag, cfg) = gap_bag();
    // 1 m/s over the 1 s gap is 1 m, past a 0.5 m per-message limit.
    let limits = Limits {
        odo_step_m: 0.5,
        ..Limits::default()
    };
    let mut r = BagReader::new(Cursor::new(bag), cfg, limits);
    let s = samples(&mut r);
    assert_eq!(r.rejected, 0, "{:?}", r.rejections);
    let late = s
        .iter()
        .filter(|x| x.t > 12.5 && x.t < 13.5)
        .collect::<Vec<_>>();
    assert!(!late.is_empty() && late.iter().all(|x| x.odo_dist.is_some()));
}

#[test]
fn late_odometry_is_a_gap_once_it_lags_past_max_lag() {
    let mut b = BagBuilder::new();
    for k in 0..60 {
        b.imu(IMU, 10.0 + 0.05 * k as f64, STILL_GYRO, LEVEL_ACC);
    }
    // The odometry stream starts 2 s late in the bag's order, stamped at the start.
    for k in 0..31 {
        b.odometry(ODOM, 10.0 + 0.1 * k as f64, 1.0, 0.0);
    }
    let mut cfg = config();
    cfg.fix_topic = None;
    let s = samples(&mut reader(b.finish(), cfg));
    assert_eq!(s.len(), 60);
    assert!(s[0].odo_dist.is_none(), "waited only max_lag_s, then a gap");
    assert!(s.last().unwrap().odo_dist.is_some());
}

#[test]
fn out_of_order_and_repeated_stamps_are_reported_and_skipped() {
    let mut b = BagBuilder::new();
    for t in [1.0, 1.1, 1.05, 1.1, 1.2] {
        b.imu(IMU, t, STILL_GYRO, LEVEL_ACC);
    }
    let bytes = b.finish();
    let mut r = reader(bytes.clone(), RosConfig::imu_only(IMU));
    let s = samples(&mut r);
    let ts: Vec<f64> = s.iter().map(|x| x.t).collect();
    assert_eq!(ts, [1.0, 1.1, 1.2].map(|t| stamp(t).seconds()));
    assert_eq!(r.rejected, 2);
    let (a, b) = (&r.rejections[0], &r.rejections[1]);
    assert_eq!(
        (a.topic.as_str(), a.index, a.field.as_deref()),
        (IMU, 3, Some("header.stamp"))
    );
    assert!(a.message.contains("out of order"), "{a}");
    assert_eq!(b.index, 4);
    assert!(b.message.contains("repeats"), "{b}");
    assert!(
        a.to_string()
            .starts_with("/imu/data message 3 (log time 1.050000 s): field `header.stamp`"),
        "{a}"
    );

    let mut strict = reader(bytes, RosConfig::imu_only(IMU));
    let results: Vec<_> = std::iter::from_fn(|| strict.next_sample(true)).collect();
    assert!(matches!(results.last(), Some(Err(BagError::Message(r))) if r.index == 3));
}

/// IMU stamps at 100 Hz from `t0`, with the message at each `(k, t)` of
/// `odd` stamped `t` instead.
fn imu_bag(t0: f64, n: usize, odd: &[(usize, f64)]) -> Vec<u8> {
    let mut b = BagBuilder::new();
    for k in 0..n {
        let t = odd
            .iter()
            .find(|(j, _)| *j == k)
            .map_or(t0 + 0.01 * k as f64, |(_, t)| *t);
        b.imu(IMU, t, STILL_GYRO, LEVEL_ACC);
    }
    b.finish()
}

#[test]
fn a_stamp_in_the_future_costs_its_own_message_not_the_rest_of_the_bag() {
    // One message 1000 s ahead (a clock glitch), another at the end that
    // nothing confirms: the CSV log's rule for `t` (`timeline.rs`).
    let bytes = imu_bag(100.0, 300, &[(40, 1140.0), (299, 2000.0)]);
    let mut r = reader(bytes.clone(), RosConfig::imu_only(IMU));
    let s = samples(&mut r);
    assert_eq!(s.len(), 298, "{:#?}", r.rejections);
    assert!(s.iter().all(|x| x.t < 104.0));
    let indices: Vec<u64> = r.rejections.iter().map(|x| x.index).collect();
    assert_eq!(indices, [41, 300], "{:#?}", r.rejections);
    let (a, b) = (&r.rejections[0], &r.rejections[1]);
    assert_eq!(a.field.as_deref(), Some("header.stamp"));
    assert!(
        a.message.contains("more than max_time_step_s = 1")
            && a.message.contains("the next message (message 42")
            && a.message.contains("an outlier"),
        "{a}"
    );
    assert!(b.message.contains("no message follows"), "{b}");

    // A real dropout is kept: the messages after it follow at the rate.
    let dropout = imu_bag(
        100.0,
        100,
        &(50..100)
            .map(|k| (k, 105.0 + 0.01 * k as f64))
            .collect::<Vec<_>>(),
    );
    let mut r = reader(dropout, RosConfig::imu_only(IMU));
    assert_eq!(samples(&mut r).len(), 100, "{:#?}", r.rejections);

    // Under --strict the outlier is the error, once the next message shows it.
    let mut strict = reader(bytes, RosConfig::imu_only(IMU));
    let results: Vec<_> = std::iter::from_fn(|| strict.next_sample(true)).collect();
    assert!(matches!(results.last(), Some(Err(BagError::Message(r))) if r.index == 41));
}

#[test]
fn a_first_imu_stamp_of_zero_before_unix_times_is_the_outlier() {
    let bytes = imu_bag(1.4e9, 50, &[(0, 0.0)]);
    let mut r = reader(bytes, RosConfig::imu_only(IMU));
    let s = samples(&mut r);
    assert_eq!(s.len(), 49, "{:#?}", r.rejections);
    assert!(s[0].t > 1e9);
    assert_eq!(r.rejections.len(), 1);
    let a = &r.rejections[0];
    assert_eq!(a.index, 1);
    assert!(a.message.contains("first message is an outlier"), "{a}");
}

#[test]
fn the_robot_files_max_time_step_holds_for_bags() {
    // Stamps 2 s apart are a jump by the default step and confirmed by
    // none of their successors; a robot whose IMU logs at 0.5 Hz says so.
    let mut b = BagBuilder::new();
    for k in 0..10 {
        b.imu(IMU, 1.0 + 2.0 * k as f64, STILL_GYRO, LEVEL_ACC);
    }
    let bytes = b.finish();
    let mut r = reader(bytes.clone(), RosConfig::imu_only(IMU));
    assert_eq!(samples(&mut r).len(), 1);
    let limits = Limits {
        max_time_step_s: 3.0,
        ..Limits::default()
    };
    let mut r = BagReader::new(Cursor::new(bytes), RosConfig::imu_only(IMU), limits);
    assert_eq!(samples(&mut r).len(), 10, "{:#?}", r.rejections);
}

#[test]
fn implausible_values_and_bad_payloads_are_refused_by_field() {
    let mut b = BagBuilder::new();
    b.imu(IMU, 1.0, [f64::NAN, 0.0, 0.0], LEVEL_ACC);
    b.imu(IMU, 1.1, STILL_GYRO, [0.0, 1e9, 0.0]);
    b.raw(IMU, msgs::IMU, 1.2, &[0, 1, 0]);
    b.imu(IMU, 1.3, STILL_GYRO, LEVEL_ACC);
    b.odometry(ODOM, 1.0, 0.0, 0.0);
    b.odometry(ODOM, 1.1, 1e6, 0.0);
    b.odometry(ODOM, 1.4, 0.0, 0.0);
    b.fix(FIX, 1.0, 42.0, -83.0, -1);
    b.fix(FIX, 1.35, 142.0, -83.0, 0);
    let mut r = reader(b.finish(), config());
    let s = samples(&mut r);
    assert_eq!(s.len(), 1);
    let fields: Vec<Option<&str>> = r.rejections.iter().map(|x| x.field.as_deref()).collect();
    for want in [
        Some("angular_velocity.x"),
        Some("linear_acceleration.y"),
        None,
        Some("twist.twist.linear.x"),
        Some("status.status"),
        Some("latitude"),
    ] {
        assert!(fields.contains(&want), "{want:?} in {fields:?}");
    }
    assert_eq!(r.rejected, 6);
}

#[test]
fn fixes_are_metres_east_and_north_of_the_first() {
    let mut b = BagBuilder::new();
    let fixes = [(5.0, 45.0, 7.0), (5.95, 45.001, 7.0), (6.95, 45.0, 7.001)];
    for k in 0..30 {
        let t = 5.0 + 0.1 * k as f64;
        b.imu(IMU, t, STILL_GYRO, LEVEL_ACC);
        // In the bag's order, as a recorder interleaves them.
        for (tf, lat, lon) in fixes.iter().filter(|f| f.0 > t - 0.1 && f.0 <= t) {
            b.fix(FIX, *tf, *lat, *lon, 0);
        }
    }
    let mut cfg = config();
    cfg.odometry_topic = None;
    let s = samples(&mut reader(b.finish(), cfg));
    let truth: Vec<(f64, [f64; 3])> = s
        .iter()
        .filter_map(|x| x.true_pos.map(|p| (x.t, p)))
        .collect();
    assert_eq!(truth.len(), 3);
    assert_eq!(truth[0].1[..2], [0.0, 0.0]);
    // Each on the first IMU sample at or after its stamp.
    assert_eq!(truth[1].0, stamp(6.0).seconds());
    // Against the great-circle distance on a sphere of the mean radius (0.5 %).
    let arc = |dlat: f64, dlon: f64| {
        let (p1, p2) = (45f64.to_radians(), (45.0 + dlat).to_radians());
        let h = ((p2 - p1) / 2.0).sin().powi(2)
            + p1.cos() * p2.cos() * (dlon.to_radians() / 2.0).sin().powi(2);
        2.0 * 6_371_008.8 * h.sqrt().asin()
    };
    let north = truth[1].1;
    assert!(
        north[0].abs() < 1e-6 && (north[1] / arc(0.001, 0.0) - 1.0).abs() < 5e-3,
        "{north:?}"
    );
    let east = truth[2].1;
    assert!(
        east[1].abs() < 1e-6 && (east[0] / arc(0.0, 0.001) - 1.0).abs() < 5e-3,
        "{east:?}"
    );
}

#[test]
fn a_cut_bag_replays_what_it_has_and_says_so() {
    let mut b = BagBuilder::with_chunks(false);
    for k in 0..50 {
        b.imu(IMU, 1.0 + 0.01 * k as f64, STILL_GYRO, LEVEL_ACC);
    }
    let bytes = b.finish();
    let cut = bytes[..bytes.len() / 2].to_vec();
    let mut r = reader(cut.clone(), RosConfig::imu_only(IMU));
    let s = samples(&mut r);
    assert!(!s.is_empty() && s.len() < 50, "{}", s.len());
    assert!(r.truncated.as_deref().unwrap().contains("truncated"));
    let mut strict = reader(cut, RosConfig::imu_only(IMU));
    let last = std::iter::from_fn(|| strict.next_sample(true)).last();
    assert!(
        matches!(last, Some(Err(BagError::Truncated(_)))),
        "{last:?}"
    );

    // Cut anywhere, chunked or not: an answer, never a panic or a hang.
    let mut chunked = BagBuilder::new();
    for k in 0..50 {
        chunked.imu(IMU, 1.0 + 0.01 * k as f64, STILL_GYRO, LEVEL_ACC);
    }
    for bytes in [bytes, chunked.finish()] {
        for end in (0..bytes.len()).step_by(37) {
            let mut r = reader(bytes[..end].to_vec(), RosConfig::imu_only(IMU));
            let n = std::iter::from_fn(|| r.next_sample(false))
                .take(100)
                .count();
            assert!(n <= 51);
        }
    }
}

#[test]
fn a_missing_topic_names_the_key_and_lists_the_bag() {
    let mut b = BagBuilder::new();
    b.imu(IMU, 1.0, STILL_GYRO, LEVEL_ACC);
    let bytes = b.finish();
    let cfg = RosConfig {
        odometry_topic: Some("/wheels".into()),
        ..RosConfig::imu_only(IMU)
    };
    // Streamed: found missing at the end.
    let mut r = reader(bytes.clone(), cfg.clone());
    let last = std::iter::from_fn(|| r.next_sample(false)).last().unwrap();
    let err = last.unwrap_err().to_string();
    assert!(
        err.contains("[ros] odometry_topic = \"/wheels\": no such topic"),
        "{err}"
    );
    assert!(err.contains("/imu/data (sensor_msgs/msg/Imu)"), "{err}");
    // From a file: the summary says so before anything is replayed.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("b.mcap");
    std::fs::write(&path, &bytes).unwrap();
    let err = flexnav_nav::ros::open(&path, cfg, Limits::default()).unwrap_err();
    assert!(
        matches!(
            err,
            BagError::MissingTopic {
                key: "odometry_topic",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn a_topic_of_another_type_is_an_error() {
    let mut b = BagBuilder::new();
    b.fix(IMU, 1.0, 42.0, -83.0, 0);
    let bytes = b.finish();
    let mut r = reader(bytes.clone(), RosConfig::imu_only(IMU));
    let err = r.next_sample(false).unwrap().unwrap_err();
    assert_eq!(
        err.to_string(),
        "[ros] imu_topic = \"/imu/data\": the topic carries `sensor_msgs/msg/NavSatFix`, expected `sensor_msgs/msg/Imu`"
    );
    assert!(r.next_sample(false).is_none());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("b.mcap");
    std::fs::write(&path, &bytes).unwrap();
    let err =
        flexnav_nav::ros::open(&path, RosConfig::imu_only(IMU), Limits::default()).unwrap_err();
    assert!(
        matches!(
            err,
            BagError::WrongType {
                key: "imu_topic",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn not_an_mcap_file_is_a_format_error() {
    let mut r = reader(b"t,gyro_x\n1,2\n".to_vec(), RosConfig::imu_only(IMU));
    let err = r.next_sample(false).unwrap().unwrap_err();
    assert!(matches!(err, BagError::Format { messages: 0, .. }), "{err}");
}

#[test]
fn trajectory_bag_reads_back_with_frames_orientation_and_gains() {
    use flexnav_nav::navigator::Estimate;
    use flexnav_nav::ros::output::{TrajectoryBag, GAINS_TOPIC, ODOMETRY_TOPIC};
    let mut cursor = Cursor::new(Vec::new());
    let mut bag = TrajectoryBag::new(&mut cursor).unwrap();
    // Facing north, then turned a quarter left (facing west).
    for (k, yaw) in [0.0, std::f64::consts::FRAC_PI_2].into_iter().enumerate() {
        let e = Estimate {
            t: 50.0 + k as f64,
            position: [1.0, 2.0 + k as f64, 3.0],
            attitude: [0.0, 0.0, yaw],
            phi_tau: 0.25,
            theta_tau: 0.5,
            ..Estimate::default()
        };
        bag.write(&e).unwrap();
    }
    bag.finish().unwrap();
    let bytes = cursor.into_inner();
    let mut forward = Vec::new();
    let mut gains = Vec::new();
    for m in mcap::io::MessageReader::new(Cursor::new(&bytes)) {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "ros2msg");
        assert_eq!(m.channel.message_encoding, "cdr");
        assert_eq!(
            msgs::schema_text(&schema.name).unwrap().as_bytes(),
            &schema.data[..]
        );
        if m.channel.topic == ODOMETRY_TOPIC {
            let o: Odometry = msgs::decode(&m.data).unwrap();
            assert_eq!(
                (o.header.frame_id.as_str(), o.child_frame_id.as_str()),
                ("odom", "base_link")
            );
            assert_eq!(o.header.stamp.nanos(), m.log_time);
            let q = o.pose.pose.orientation;
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q.w, q.x, q.y, q.z,
            ));
            // base_link's x axis (forward) in odom (ENU).
            forward.push(q * nalgebra::Vector3::x());
        } else {
            assert_eq!(m.channel.topic, GAINS_TOPIC);
            let g: Float64MultiArray = msgs::decode(&m.data).unwrap();
            gains.push(g.data);
        }
    }
    assert_eq!(gains, vec![vec![0.25, 0.5]; 2]);
    let north = nalgebra::Vector3::y();
    let west = -nalgebra::Vector3::x();
    assert!((forward[0] - north).norm() < 1e-12, "{:?}", forward[0]);
    assert!((forward[1] - west).norm() < 1e-12, "{:?}", forward[1]);
}

/// Input that is no MCAP file is refused by `inspect` and `open` alike,
/// and a bag's own first eight bytes are no reason to refuse it.
#[test]
fn input_without_mcap_s_magic_is_not_a_bag() {
    let mut b = BagBuilder::new();
    b.imu(IMU, 1.0, STILL_GYRO, LEVEL_ACC);
    let bag = b.finish();
    assert!(flexnav_nav::ros::inspect::inspect(Cursor::new(&bag)).is_ok());
    let dir = tempfile::tempdir().unwrap();
    for bytes in [&b""[..], &bag[..5], b"PK\x03\x04 a zip file"] {
        let err = flexnav_nav::ros::inspect::inspect(Cursor::new(bytes)).unwrap_err();
        assert!(matches!(err, BagError::NotMcap(_)), "{err}");
        let path = dir.path().join("b.mcap");
        std::fs::write(&path, bytes).unwrap();
        let err =
            flexnav_nav::ros::open(&path, RosConfig::imu_only(IMU), Limits::default()).unwrap_err();
        assert!(matches!(err, BagError::NotMcap(_)), "{err}");
    }
}
