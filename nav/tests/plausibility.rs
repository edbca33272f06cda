//! Rows that parse but cannot be true (a huge finite cell, a corrupt time
//! stamp, an odometer spike, a shifted column) are rejected one by one, with
//! their line and column, and never cost the good rows around them.

mod support;

use flexnav_nav::limits::Limits;
use flexnav_nav::log::{LogError, LogReader};
use flexnav_nav::navigator::{Estimate, Mode};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::trajectory::{non_finite_field, write_row};
use std::path::Path;

const HEADER: &str = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist,ir_front,ir_rear,true_x,true_y,true_z,true_roll,true_pitch,true_yaw,true_terrain_pitch,wheel_yaw_rate";

/// Row `k` of a steady drive at 100 Hz, 0.5 m/s.
fn row(k: usize) -> Vec<String> {
    let t = k as f64 * 0.01;
    [
        t,
        0.001,
        0.002,
        0.003,
        0.01,
        0.02,
        9.8,
        0.5 * t,
        0.3,
        0.3,
        0.5 * t,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.003,
    ]
    .iter()
    .map(|v| v.to_string())
    .collect()
}

fn log_of(rows: &[Vec<String>]) -> String {
    support::csv(HEADER, rows)
}

/// Every sample's time and every rejection, lenient.
fn read(text: &str, limits: Limits) -> (Vec<f64>, Vec<LogError>, LogReader<&[u8]>) {
    let mut reader = LogReader::with_limits(text.as_bytes(), limits).expect("header");
    let mut times = Vec::new();
    while let Some(s) = reader.next_sample(false) {
        times.push(s.expect("lenient").t);
    }
    let errors = reader.rejections.clone();
    (times, errors, reader)
}

fn drive(n: usize) -> Vec<Vec<String>> {
    (0..n).map(row).collect()
}

fn times_except(n: usize, skipped: &[usize]) -> Vec<f64> {
    (0..n)
        .filter(|k| !skipped.contains(k))
        .map(|k| k as f64 * 0.01)
        .collect()
}

#[test]
fn a_huge_finite_cell_is_rejected_in_every_column_and_the_estimate_stays_finite() {
    let columns: Vec<&str> = HEADER.split(',').collect();
    let mut rows = drive(200);
    for (j, _) in columns.iter().enumerate() {
        rows[20 + 5 * j][j] = "1e308".into();
    }
    let text = log_of(&rows);
    let (times, errors, _) = read(&text, Limits::default());
    assert_eq!(errors.len(), columns.len(), "{errors:#?}");
    for (j, (e, name)) in errors.iter().zip(&columns).enumerate() {
        assert_eq!(e.line, 22 + 5 * j, "{e}");
        assert_eq!(e.column.as_deref(), Some(*name), "{e}");
        assert!(e.message.contains("past the plausible limit"), "{e}");
    }
    let skipped: Vec<usize> = (0..columns.len()).map(|j| 20 + 5 * j).collect();
    assert_eq!(times, times_except(200, &skipped));

    let mut reader = LogReader::new(text.as_bytes()).expect("header");
    let mut session =
        Session::new(Robot::default_for(Platform::Rigid), Mode::Gyro3d, None).unwrap();
    while let Some(s) = reader.next_sample(false) {
        let e = session.step(&s.expect("lenient"));
        assert_eq!(non_finite_field(&e), None, "{e:?}");
    }
    let mut strict = LogReader::new(text.as_bytes()).expect("header");
    let err = std::iter::from_fn(|| strict.next_sample(true))
        .find_map(Result::err)
        .expect("strict stops");
    assert_eq!((err.line, err.column.as_deref()), (22, Some("t")));
}

#[test]
fn the_robot_files_limits_override_the_defaults() {
    let mut rows = drive(50);
    rows[10][1] = "2.0".into(); // 115 deg/s: plausible by default
    let text = log_of(&rows);
    assert!(read(&text, Limits::default()).1.is_empty());
    let robot = Robot::from_toml(
        "platform = \"rigid\"\n[limits]\ngyro_rad_s = 1.5\n",
        Path::new("bot.toml"),
    )
    .expect("valid");
    let (times, errors, _) = read(&text, robot.limits);
    assert_eq!(times.len(), 49);
    assert_eq!(errors[0].column.as_deref(), Some("gyro_x"));
    assert!(errors[0].message.contains("gyro_rad_s"), "{}", errors[0]);
}

#[test]
fn a_row_with_more_cells_than_the_header_is_rejected_even_when_lenient_and_fatal_when_strict() {
    let mut rows = drive(10);
    // A decimal comma: "0,002" shifts every later column one to the right.
    rows[4][2] = "0,002".into();
    let text = log_of(&rows);
    let (times, errors, _) = read(&text, Limits::default());
    assert_eq!(times, times_except(10, &[4]));
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].line, 6);
    assert!(
        errors[0].message.contains("19 cells, the header has 18"),
        "{}",
        errors[0]
    );
    let mut strict = LogReader::new(text.as_bytes()).expect("header");
    let err = std::iter::from_fn(|| strict.next_sample(true))
        .find_map(Result::err)
        .expect("strict stops");
    assert_eq!(err.line, 6);
}

#[test]
fn a_duplicate_header_column_is_an_error_naming_both_positions() {
    let text = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,gyro_x\n0,0,0,0,0,0,0\n";
    let err = LogReader::new(text.as_bytes()).expect_err("refused");
    assert_eq!((err.line, err.column.as_deref()), (1, Some("gyro_x")));
    assert!(
        err.message
            .contains("`gyro_x` is both column 2 and column 7"),
        "{err}"
    );
}

#[test]
fn a_single_outlier_timestamp_costs_only_its_own_row() {
    let mut rows = drive(100);
    rows[40][0] = "1000000".into();
    let (times, errors, _) = read(&log_of(&rows), Limits::default());
    assert_eq!(times, times_except(100, &[40]));
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(
        (errors[0].line, errors[0].column.as_deref()),
        (42, Some("t"))
    );
    assert!(errors[0].message.contains("outlier"), "{}", errors[0]);
}

#[test]
fn an_outlier_first_row_or_last_row_is_rejected_alone() {
    let mut rows = drive(30);
    rows[0][0] = "1000000".into();
    rows[29][0] = "2000000".into();
    let (times, errors, _) = read(&log_of(&rows), Limits::default());
    assert_eq!(times, times_except(30, &[0, 29]));
    let lines: Vec<usize> = errors.iter().map(|e| e.line).collect();
    assert_eq!(lines, [2, 31], "{errors:#?}");
    assert!(
        errors[1].message.contains("no row follows"),
        "{}",
        errors[1]
    );
}

#[test]
fn a_first_row_stamped_zero_before_unix_times_is_the_outlier() {
    // A logger that wrote its first row before its clock was set: the
    // second row is 45 years ahead of the first, the rest follow the second.
    let unix = 1_432_235_498.0;
    let mut rows = drive(50);
    for r in &mut rows[1..] {
        let t: f64 = r[0].parse().unwrap();
        r[0] = (unix + t).to_string();
    }
    let (times, errors, _) = read(&log_of(&rows), Limits::default());
    assert_eq!(times.len(), 49, "{errors:#?}");
    assert!(times[0] > unix, "{times:?}");
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(
        (errors[0].line, errors[0].column.as_deref()),
        (2, Some("t"))
    );
    assert!(
        errors[0].message.contains("first row is an outlier")
            && errors[0].message.contains("ahead of it"),
        "{}",
        errors[0]
    );
}

#[test]
fn a_real_dropout_keeps_every_row() {
    let mut rows = drive(60);
    for r in &mut rows[30..] {
        let t: f64 = r[0].parse().unwrap();
        r[0] = (t + 5.0).to_string();
    }
    let (times, errors, _) = read(&log_of(&rows), Limits::default());
    assert!(errors.is_empty(), "{errors:#?}");
    assert_eq!(times.len(), 60);
}

#[test]
fn an_odometer_spike_costs_only_its_own_row_and_a_reset_costs_one() {
    let mut rows = drive(60);
    rows[20][7] = "50000".into();
    for r in &mut rows[40..] {
        let odo: f64 = r[7].parse().unwrap();
        r[7] = (odo - 0.2).to_string(); // 0.2 m: within a step, kept
    }
    let (times, errors, _) = read(&log_of(&rows), Limits::default());
    assert_eq!(times, times_except(60, &[20]));
    assert_eq!(errors[0].column.as_deref(), Some("odo_dist"));
    assert!(errors[0].message.contains("odo_step_m"), "{}", errors[0]);

    let mut reset = drive(60);
    for r in &mut reset[30..] {
        let t: f64 = r[0].parse().unwrap();
        r[7] = (1000.0 + 0.5 * t).to_string();
    }
    let (times, errors, _) = read(&log_of(&reset), Limits::default());
    assert_eq!(times, times_except(60, &[30]), "{errors:#?}");
}

#[test]
fn after_twenty_listed_rejections_the_rest_are_counted_by_column() {
    let mut rows = drive(200);
    for k in 0..25 {
        rows[2 + 4 * k][1] = "x".into();
    }
    for k in 0..10 {
        rows[120 + 4 * k][3] = "nan".into();
    }
    let text = log_of(&rows);
    let (times, errors, reader) = read(&text, Limits::default());
    assert_eq!(times.len(), 165);
    assert_eq!(errors.len(), 20);
    assert_eq!(reader.rejected, 35);
    let more = reader.unlisted_summary().expect("a closing line");
    assert!(
        more.contains("... and 15 more rejected rows") && more.contains("gyro_x 5, gyro_z 10"),
        "{more}"
    );
    let few = drive(10);
    assert_eq!(
        read(&log_of(&few), Limits::default()).2.unlisted_summary(),
        None
    );
}

#[test]
fn the_trajectory_writer_refuses_a_non_finite_estimate() {
    let e = Estimate {
        position: [1.0, f64::NAN, 0.0],
        ..Estimate::default()
    };
    assert_eq!(non_finite_field(&e).map(|f| f.0), Some("y"));
    let mut out = Vec::new();
    let err = write_row(&mut out, &e, 1).expect_err("refused");
    assert!(err.to_string().contains("`y` is NaN"), "{err}");
    assert!(out.is_empty());
    write_row(&mut out, &Estimate::default(), 1).expect("finite");
}
