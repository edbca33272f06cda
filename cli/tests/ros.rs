//! `flexnav run` and `flexnav inspect` on ROS 2 bags written in the test.

// The nav tests' bag builder, shared by path rather than copied (clippy
// takes a file two test crates load for one loaded twice).
#[allow(clippy::duplicate_mod)]
#[path = "../../nav/tests/support/bag.rs"]
mod bag;
mod support;

use bag::{stamp, BagBuilder, LEVEL_ACC, STILL_GYRO};
use std::path::{Path, PathBuf};
use support::{flexnav, text};

const ROBOT: &str = "platform = \"rigid\"\nrules = \"ROOT/rulesets/flexnav.fuzz\"\n[ros]\nimu_topic = \"/imu/data\"\nodometry_topic = \"/odom\"\n";

struct Files {
    dir: tempfile::TempDir,
}

impl Files {
    fn new() -> Files {
        Files {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    fn put(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    fn robot(&self, text: &str) -> PathBuf {
        let root = support::root().canonicalize().unwrap();
        self.put(
            "robot.toml",
            text.replace("ROOT", &root.display().to_string()).as_bytes(),
        )
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Body rates and specific force of a drive: still for 6 s, then forward at
/// 1 m/s turning slowly; odometry at the IMU's own stamps.
fn drive(k: usize) -> (f64, [f64; 3], [f64; 3], f64, f64) {
    let t = 1000.0 + 0.02 * k as f64;
    let moving = k >= 300;
    let yaw_rate = if moving { 0.05 } else { 0.0 };
    let speed = if moving { 1.0 } else { 0.0 };
    let wobble = 0.001 * (k as f64 * 0.7).sin();
    (
        t,
        [wobble, -wobble, yaw_rate],
        [wobble, 0.02 * wobble, 9.80338],
        speed,
        yaw_rate,
    )
}

/// REP-103 base_link axes of a body vector (body x right, y forward).
fn base_link([x, y, z]: [f64; 3]) -> [f64; 3] {
    [y, -x, z]
}

fn drive_bag(n: usize) -> Vec<u8> {
    let mut b = BagBuilder::new();
    for k in 0..n {
        let (t, gyro, acc, speed, yaw) = drive(k);
        b.imu("/imu/data", t, base_link(gyro), base_link(acc));
        b.odometry("/odom", t, speed, yaw);
    }
    b.finish()
}

/// The same drive as a CSV log, the distance integrated as the bag reader does.
fn drive_csv(n: usize) -> String {
    let mut out =
        String::from("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist,wheel_yaw_rate\n");
    let (mut dist, mut last) = (0.0, None::<(f64, f64)>);
    for k in 0..n {
        let (t, g, a, speed, yaw) = drive(k);
        let t = stamp(t).seconds();
        if let Some((t0, v0)) = last {
            dist += 0.5 * (v0 + speed) * (t - t0);
        }
        last = Some((t, speed));
        out.push_str(&format!(
            "{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{dist:?},{yaw:?}\n",
            g[0], g[1], g[2], a[0], a[1], a[2]
        ));
    }
    out
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_str(&text(&out.stdout)).unwrap()
}

#[test]
fn a_bag_replays_as_its_csv_log_does() {
    let f = Files::new();
    let n = 1500;
    let bag = f.put("drive.mcap", &drive_bag(n));
    let csv = f.put("drive.csv", drive_csv(n).as_bytes());
    let robot = f.robot(ROBOT);
    let from_bag = json(&flexnav(&[
        "run",
        s(&bag),
        "--robot",
        s(&robot),
        "--summary",
        "json",
    ]));
    let from_csv = json(&flexnav(&[
        "run",
        s(&csv),
        "--robot",
        s(&robot),
        "--summary",
        "json",
    ]));
    assert_eq!(from_bag["samples"], n);
    assert_eq!(from_bag["samples"], from_csv["samples"]);
    assert!(from_bag["distance_m"].as_f64().unwrap() > 20.0);
    let (a, b) = (
        from_bag["distance_m"].as_f64().unwrap(),
        from_csv["distance_m"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-6, "distance_m: {a} vs {b}");
    for axis in ["x", "y", "z"] {
        let (a, b) = (
            from_bag["final"][axis].as_f64().unwrap(),
            from_csv["final"][axis].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-6, "final.{axis}: {a} vs {b}");
    }
    assert_eq!(from_bag["calibration"], from_csv["calibration"]);
}

#[test]
fn inspect_lists_topics_types_counts_and_rates() {
    let f = Files::new();
    let bag = f.put("drive.mcap", &drive_bag(101));
    let out = flexnav(&["inspect", s(&bag)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("202 messages on 2 topics"), "{stdout}");
    let imu = stdout.lines().find(|l| l.starts_with("/imu/data")).unwrap();
    let cells: Vec<&str> = imu.split_whitespace().collect();
    assert_eq!(&cells[1..3], ["sensor_msgs/msg/Imu", "101"], "{imu}");
    let rate: f64 = cells[3].parse().unwrap();
    assert!((rate - 50.0).abs() < 1e-3, "{imu}");
    assert!(stdout.contains("/odom") && stdout.contains("nav_msgs/msg/Odometry"));
}

#[test]
fn refused_messages_are_reported_by_topic_number_and_log_time() {
    let f = Files::new();
    let mut b = BagBuilder::new();
    for t in [1.0, 1.02, 1.01, 1.04] {
        b.imu("/imu/data", t, STILL_GYRO, LEVEL_ACC);
        b.odometry("/odom", t, 0.0, 0.0);
    }
    let bag = f.put("b.mcap", &b.finish());
    let robot = f.robot(ROBOT);
    let out = flexnav(&["run", s(&bag), "--robot", s(&robot)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    let want = format!(
        "{}:/imu/data message 3 (log time 1.010000 s): field `header.stamp`:",
        s(&bag)
    );
    assert!(
        stderr.contains(&want) && stderr.contains("out of order: message skipped"),
        "{stderr}"
    );
    assert!(stderr.contains("/odom message 3"), "{stderr}");
    assert!(
        text(&out.stdout).contains("samples 3 "),
        "{}",
        text(&out.stdout)
    );
    let strict = flexnav(&["run", s(&bag), "--robot", s(&robot), "--strict"]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(
        text(&strict.stderr).contains("/imu/data message 3"),
        "{}",
        text(&strict.stderr)
    );
}

#[test]
fn a_robot_without_ros_section_or_with_a_wrong_topic_is_told_so() {
    let f = Files::new();
    let bag = f.put("drive.mcap", &drive_bag(20));
    let plain = f.robot("platform = \"rigid\"\n");
    let out = flexnav(&["run", s(&bag), "--robot", s(&plain)]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("no [ros] section") && stderr.contains("flexnav inspect"),
        "{stderr}"
    );

    let wrong = f.robot("platform = \"rigid\"\n[ros]\nimu_topic = \"/odom\"\n");
    let out = flexnav(&["run", s(&bag), "--robot", s(&wrong)]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("[ros] imu_topic = \"/odom\": the topic carries `nav_msgs/msg/Odometry`"),
        "{stderr}"
    );

    let missing = f.robot("platform = \"rigid\"\n[ros]\nimu_topic = \"/imu\"\n");
    let out = flexnav(&["run", s(&bag), "--robot", s(&missing)]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("no such topic in the bag (it has /imu/data (sensor_msgs/msg/Imu), /odom (nav_msgs/msg/Odometry))"), "{stderr}");
}

#[test]
fn a_cut_bag_replays_with_a_warning_and_fails_under_strict() {
    let f = Files::new();
    let mut b = BagBuilder::with_chunks(false);
    for k in 0..200 {
        b.imu("/imu/data", 1.0 + 0.01 * k as f64, STILL_GYRO, LEVEL_ACC);
    }
    let bytes = b.finish();
    let bag = f.put("cut.mcap", &bytes[..bytes.len() / 2]);
    let robot = f.robot("platform = \"rigid\"\n[ros]\nimu_topic = \"/imu/data\"\n");
    let out = flexnav(&["run", s(&bag), "--robot", s(&robot), "--mode", "gyro3d"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("warning: the bag ends in the middle of a record"),
        "{}",
        text(&out.stderr)
    );
    let strict = flexnav(&[
        "run",
        s(&bag),
        "--robot",
        s(&robot),
        "--mode",
        "gyro3d",
        "--strict",
    ]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(
        text(&strict.stderr).contains("truncated"),
        "{}",
        text(&strict.stderr)
    );
    let inspect = flexnav(&["inspect", s(&bag)]);
    assert!(inspect.status.success());
    assert!(text(&inspect.stderr).contains("truncated"));
}

#[test]
fn output_bag_holds_one_odometry_and_one_gains_message_per_sample() {
    let f = Files::new();
    let n = 400;
    let robot = f.robot(ROBOT);
    let traj = f.dir.path().join("traj.mcap");
    for input in [
        f.put("drive.mcap", &drive_bag(n)),
        f.put("drive.csv", drive_csv(n).as_bytes()),
    ] {
        let out = flexnav(&["run", s(&input), "--robot", s(&robot), "-o", s(&traj)]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let inspect = flexnav(&["inspect", s(&traj)]);
        let stdout = text(&inspect.stdout);
        for (topic, ty) in [
            ("/flexnav/odometry", "nav_msgs/msg/Odometry"),
            ("/flexnav/gains", "std_msgs/msg/Float64MultiArray"),
        ] {
            let line = stdout
                .lines()
                .find(|l| l.starts_with(topic))
                .unwrap_or_else(|| panic!("{stdout}"));
            let cells: Vec<&str> = line.split_whitespace().collect();
            assert_eq!(&cells[1..3], [ty, &n.to_string()], "{line}");
        }
    }
}

/// A record whose length field is garbage is refused as a damaged bag: the
/// reader allocated what the field said (a capacity overflow panic, or an
/// abort on exabytes). Now no record may be longer than the file allows.
#[test]
fn a_bag_with_a_garbage_record_length_is_refused_not_a_crash() {
    let f = Files::new();
    let robot = f.robot(ROBOT);
    let magic = b"\x89MCAP0\r\n";
    for (name, record) in [
        ("huge.mcap", &b"\x01\xff\xff\xff\xff\xff\xff\xff\x7f"[..]),
        ("garbage.mcap", &b"\x00\x01\x02\x03\x04\x05\x06\x07\x08"[..]),
    ] {
        let bag = f.put(name, &[&magic[..], record].concat());
        refused_by_inspect_and_run(&bag, &robot, |err, _| {
            assert!(err.contains("not a readable MCAP bag"), "{err}");
            assert!(!err.contains("panicked"), "{err}");
        });
    }
}

/// Runs `inspect BAG` and `run BAG --robot ROBOT`: each must exit 1, and
/// `check` is asked of its stderr and stdout.
fn refused_by_inspect_and_run(bag: &Path, robot: &Path, check: impl Fn(&str, &str)) {
    for args in [
        vec!["inspect", s(bag)],
        vec!["run", s(bag), "--robot", s(robot)],
    ] {
        let out = flexnav(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        check(&err, &text(&out.stdout));
    }
}

/// An empty file, or one that is no MCAP file, given as a bag: `inspect`
/// listed no topics and exited 0 (the mcap reader took it for a bag cut
/// short before its first message), and `run` blamed the robot file's topic.
#[test]
fn a_file_that_is_no_bag_is_refused_as_not_an_mcap_bag() {
    let f = Files::new();
    let robot = f.robot(ROBOT);
    for (name, bytes, why) in [
        ("empty.mcap", &b""[..], "the file is empty (0 bytes)"),
        (
            "cut.mcap",
            &b"\x89MC"[..],
            "the file ends after 3 bytes, inside MCAP's 8-byte magic",
        ),
        (
            "log.mcap",
            &b"t,gyro_x\n0,0\n"[..],
            "its first bytes are not MCAP's magic (\\x89MCAP0\\r\\n): bad magic",
        ),
    ] {
        let bag = f.put(name, bytes);
        let want = format!("{}: error: not an MCAP bag: {why}", s(&bag));
        refused_by_inspect_and_run(&bag, &robot, |err, out| {
            assert!(err.contains(&want), "{err}\nwanted {want}");
            assert_eq!(out, "", "nothing on stdout");
        });
    }
}
