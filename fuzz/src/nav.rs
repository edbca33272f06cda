//! The navigator-side targets: the sensor-log reader and the robot file.

use flexnav_engine::{compile_source, Scratch, Table};
use flexnav_nav::log::LogReader;
use flexnav_nav::navigator::{Estimate, Mode, Navigator};
use flexnav_nav::robot::{Platform, Robot};
use std::path::Path;
use std::sync::OnceLock;

const RULES: &str = include_str!("../../rulesets/flexnav.fuzz");
const IMU_RULES: &str = include_str!("../../rulesets/flexnav-imu.fuzz");

/// Arbitrary bytes split into rows by the log reader's splitter, whole and
/// a few bytes per read, and line by line by the csv crate: the same
/// header, cells and line numbers, and the same lines refused for a quote
/// left open (`log::rows` in the nav crate).
pub fn log_rows(data: &[u8]) {
    if let Err(e) = flexnav_nav::log::rows::check::against_csv_crate(data, data.len()) {
        panic!("{:?}: {e}", String::from_utf8_lossy(data));
    }
}

/// Arbitrary bytes as a sensor log: every sample the reader accepts is
/// stepped through navigators of both platforms and a rule-free mode, and
/// every estimate must be finite (the reader is what keeps bad rows out).
/// The same bytes read cell by cell (no row in one pass) give the same
/// samples, refusals and lines, leniently and strictly.
pub fn log_reader(data: &[u8]) {
    let Ok(mut reader) = LogReader::new(data) else {
        return;
    };
    if let Err(e) = flexnav_nav::log::check::one_pass_against_cell_by_cell(data) {
        panic!("{e}");
    }
    // As `flexnav run` picks: the IMU-only ruleset when there are no encoders.
    let rules = if reader.has_encoders() {
        rules()
    } else {
        imu_rules()
    };
    let mut navs = [
        (Platform::Rigid, Mode::Flexnav),
        (Platform::Segway, Mode::Flexnav),
        (Platform::Rigid, Mode::Complementary),
    ]
    .map(|(platform, mode)| {
        let nav = navigator(Robot::default_for(platform), mode, rules);
        (nav, Scratch::new(rules))
    });
    while let Some(next) = reader.next_sample(false) {
        let Ok(sample) = next else { continue };
        for (nav, scratch) in &mut navs {
            let e = nav.step(&sample, Some((rules, scratch)));
            assert_finite(&e, reader.line());
        }
    }
}

/// Robot TOML: parsing and range validation never panic, and a robot they
/// accept navigates a short still-then-turning log to finite estimates.
pub fn robot(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(robot) = Robot::from_toml(text, Path::new("fuzz.toml")) else {
        return;
    };
    let rules = rules();
    let Ok(mut reader) = LogReader::with_limits(short_log().as_bytes(), robot.limits) else {
        return;
    };
    let mut nav = navigator(robot, Mode::Flexnav, rules);
    let mut scratch = Scratch::new(rules);
    while let Some(next) = reader.next_sample(false) {
        let Ok(sample) = next else { continue };
        let e = nav.step(&sample, Some((rules, &mut scratch)));
        assert_finite(&e, reader.line());
    }
}

/// Compiled once per process: the targets fuzz the log and the robot file,
/// not the shipped rulesets, and compiling per input cost most of each run.
fn rules() -> &'static Table {
    static RULES_TABLE: OnceLock<Table> = OnceLock::new();
    RULES_TABLE.get_or_init(|| table(RULES))
}

fn imu_rules() -> &'static Table {
    static IMU_TABLE: OnceLock<Table> = OnceLock::new();
    IMU_TABLE.get_or_init(|| table(IMU_RULES))
}

fn table(source: &str) -> Table {
    compile_source(source)
        .expect("shipped ruleset compiles")
        .table
}

fn navigator(robot: Robot, mode: Mode, rules: &Table) -> Navigator {
    Navigator::new(robot, mode, Some(rules.signature())).expect("shipped ruleset binds")
}

/// Six seconds at 100 Hz: still, then driving a slow left turn.
fn short_log() -> &'static str {
    static LOG: OnceLock<String> = OnceLock::new();
    LOG.get_or_init(build_short_log)
}

fn build_short_log() -> String {
    let mut log = String::from("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist\n");
    for i in 0..600 {
        let t = f64::from(i) * 0.01;
        let moving = t > 3.0;
        let yaw_rate_rad_s = if moving { 0.2 } else { 0.0 };
        let odo_m = if moving { (t - 3.0) * 0.5 } else { 0.0 };
        log.push_str(&format!(
            "{t},0.001,-0.002,{yaw_rate_rad_s},0.01,0.02,9.81,{odo_m}\n"
        ));
    }
    log
}

fn assert_finite(e: &Estimate, line: usize) {
    let ir = [e.ir.rear, e.ir.front, e.ir.both];
    let finite = [e.t, e.terrain_pitch, e.phi_tau, e.theta_tau, e.distance]
        .iter()
        .chain(&e.position)
        .chain(&e.attitude)
        .chain(ir.iter().flatten())
        .all(|v| v.is_finite());
    assert!(finite, "non-finite estimate after line {line}: {e:?}");
}

/// Arbitrary bytes as the eleven numbers of a trajectory row (8 bytes
/// each, any bit pattern) and its truth: a row with a non-finite number is
/// refused with nothing written, any other is written with every field
/// reading back to its number's bits, and its text is the text of the
/// numbers written one at a time (`number::Line`'s one-go and one-by-one
/// ways agree).
pub fn trajectory_row(data: &[u8]) {
    let mut words = data
        .chunks_exact(8)
        .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes"))));
    let mut v = [0.0; 17];
    for (v, w) in v.iter_mut().zip(&mut words) {
        *v = w;
    }
    let e = Estimate {
        t: v[0],
        position: [v[1], v[2], v[3]],
        attitude: [v[4], v[5], v[6]],
        terrain_pitch: v[7],
        phi_tau: v[8],
        theta_tau: v[9],
        distance: v[10],
        ..Estimate::default()
    };
    let with_truth = data.len() > 11 * 8;
    let truth = flexnav_nav::log::Sample {
        true_pos: Some([v[11], v[12], v[13]]),
        true_att: Some([v[14], v[15], v[16]]),
        ..Default::default()
    };
    let row = flexnav_nav::trajectory::Row::new(&e, 7, with_truth.then_some(&truth));
    let mut out = Vec::new();
    let numbers = &v[..11];
    let result = row.write(&mut out);
    if numbers.iter().any(|n| !n.is_finite()) {
        assert!(result.is_err() && out.is_empty(), "{numbers:?}");
        return;
    }
    result.expect("a finite row is written");
    let text = String::from_utf8(out).expect("ASCII");
    let fields: Vec<&str> = text.trim_end_matches('\n').split(',').collect();
    assert_eq!(fields.len(), if with_truth { 18 } else { 12 }, "{text}");
    let back = |k: usize| fields[k].parse::<f64>().map(f64::to_bits);
    for (k, n) in numbers.iter().enumerate() {
        assert_eq!(back(k), Ok(n.to_bits()), "field {k} of {text}");
    }
    assert_eq!(fields[11], "7");
    let mut one_by_one = Vec::new();
    let mut line = flexnav_nav::number::Line::new(&mut one_by_one);
    for &n in numbers {
        line.number(n).expect("a Vec");
        line.byte(b',').expect("a Vec");
    }
    line.finish().expect("a Vec");
    assert!(text.as_bytes().starts_with(&one_by_one), "{text}");
    // A block of such rows goes through one buffer of a few kilobytes and
    // out in parts: the same text as the rows one by one.
    let rows = vec![row; 40];
    let mut block = Vec::new();
    flexnav_nav::trajectory::Row::write_all(&rows, &mut block).expect("a Vec");
    assert_eq!(block, text.repeat(40).into_bytes());
}
