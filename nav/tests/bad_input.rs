//! Every way a sensor log or robot file can be wrong is reported with its
//! line (and column or key), and never reaches the estimate.

use flexnav_nav::error::RobotError;
use flexnav_nav::log::{LogError, LogReader};
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use std::path::Path;

const HEADER: &str = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist";
const GOOD: [&str; 3] = [
    "0.00,0.001,0.002,0.003,0.01,0.02,9.8,0.0",
    "0.01,0.001,0.002,0.003,0.01,0.02,9.8,0.01",
    "0.02,0.001,0.002,0.003,0.01,0.02,9.8,0.02",
];

/// Reads a log whose line 3 is `bad` among good rows; returns the samples
/// kept and the refusals.
fn read_with(bad: &str) -> (Vec<f64>, Vec<LogError>) {
    let text = format!("{HEADER}\n{}\n{bad}\n{}\n{}\n", GOOD[0], GOOD[1], GOOD[2]);
    read_leniently(text.as_bytes())
}

/// The times of the samples kept and the refusals, every refusal listed.
fn read_leniently(text: &[u8]) -> (Vec<f64>, Vec<LogError>) {
    let mut reader = LogReader::new(text).expect("header");
    let mut times = Vec::new();
    while let Some(s) = reader.next_sample(false) {
        times.push(s.expect("lenient mode skips bad rows").t);
    }
    assert_eq!(reader.rejected, reader.rejections.len());
    (times, reader.rejections)
}

fn assert_rejected(bad: &str, column: Option<&str>, words: &str) {
    let (times, errors) = read_with(bad);
    assert_eq!(times, [0.0, 0.01, 0.02], "good rows kept for {bad:?}");
    assert_eq!(errors.len(), 1, "{bad:?}: {errors:?}");
    let e = &errors[0];
    assert_eq!(e.line, 3, "{bad:?}");
    assert_eq!(e.column.as_deref(), column, "{bad:?}");
    assert!(e.message.contains(words), "{bad:?}: {}", e.message);
}

#[test]
fn unparsable_numbers_are_rejected_with_line_and_column() {
    assert_rejected(
        "0.005,0.001,abc,0.003,0.01,0.02,9.8,0.0",
        Some("gyro_y"),
        "`abc` is not a number",
    );
}

#[test]
fn nan_and_infinity_are_rejected() {
    assert_rejected(
        "0.005,0.001,0.002,NaN,0.01,0.02,9.8,0.0",
        Some("gyro_z"),
        "not finite",
    );
    assert_rejected(
        "0.005,0.001,0.002,0.003,inf,0.02,9.8,0.0",
        Some("acc_x"),
        "not finite",
    );
}

/// The line a refusal names is the file's own, whatever ends its lines
/// and however many blank lines come before it (the csv crate, which read
/// the logs before, counted each `\r\n` row, and a row after a blank line,
/// one line early).
#[test]
fn a_refused_row_is_named_by_its_own_line_in_crlf_files_and_after_blank_lines() {
    let bad = "0.005,0.001,abc,0.003,0.01,0.02,9.8,0.0";
    for newline in ["\n", "\r\n"] {
        let text = [HEADER, GOOD[0], "", GOOD[1], bad, GOOD[2]].join(newline);
        let mut reader = LogReader::new(text.as_bytes()).expect("header");
        let mut lines = Vec::new();
        while let Some(s) = reader.next_sample(false) {
            s.expect("lenient mode skips bad rows");
            lines.push(reader.line());
        }
        assert_eq!(lines, [2, 4, 6], "{newline:?}");
        let e = &reader.rejections[0];
        assert_eq!((e.line, e.position), (5, Some(13)), "{newline:?}");
    }
}

#[test]
fn a_quoted_row_is_read_as_csv_and_the_lines_after_it_still_count() {
    let text = format!(
        "{HEADER}\n{}\n\"0.005\",0.001,0.002,0.003,0.01,0.02,9.8,0.005\n{}\n0.03,x,0,0,0,0,9.8,0.03\n",
        GOOD[0], GOOD[1]
    );
    let (times, rejections) = read_leniently(text.as_bytes());
    assert_eq!(times, [0.0, 0.005, 0.01]);
    let e = &rejections[0];
    assert_eq!((e.line, e.column.as_deref()), (5, Some("gyro_x")));
}

#[test]
fn a_row_that_is_not_utf8_is_rejected_naming_its_cell() {
    let mut text = format!("{HEADER}\n{}\n", GOOD[0]).into_bytes();
    text.extend_from_slice(b"0.005,0.001,0.002,0.003,0.01,0.02,9.8,0.0\xff\n");
    text.extend_from_slice(format!("{}\n", GOOD[1]).as_bytes());
    let (times, rejections) = read_leniently(&text);
    assert_eq!(times, [0.0, 0.01]);
    let e = &rejections[0];
    assert_eq!((e.line, e.column.as_deref()), (3, Some("odo_dist")));
    assert!(e.message.contains("not UTF-8"), "{}", e.message);
}

#[test]
fn cells_are_trimmed_of_whitespace_as_str_trim_trims_it() {
    // A vertical tab, a no-break space and an ideographic space are all
    // whitespace to `str::trim`, and so to the reader.
    let (times, errors) =
        read_with("0.005,\u{b}0.001 ,\u{a0}0.002\u{3000},\t0.003,0.01,0.02,9.8,0.0");
    assert_eq!(times, [0.0, 0.005, 0.01, 0.02], "{errors:?}");
    assert!(errors.is_empty(), "{errors:?}");
}

#[test]
fn time_that_does_not_increase_is_rejected() {
    assert_rejected(
        "0.0,0.001,0.002,0.003,0.01,0.02,9.8,0.0",
        Some("t"),
        "does not increase",
    );
    assert_rejected(
        "-1,0.001,0.002,0.003,0.01,0.02,9.8,0.0",
        Some("t"),
        "does not increase",
    );
}

#[test]
fn a_missing_required_cell_is_rejected_but_an_optional_one_is_no_reading() {
    assert_rejected(
        "0.005,,0.002,0.003,0.01,0.02,9.8,0.0",
        Some("gyro_x"),
        "required",
    );
    let (times, errors) = read_with("0.005,0.001,0.002,0.003,0.01,0.02,9.8,");
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(times, [0.0, 0.005, 0.01, 0.02]);
}

#[test]
fn a_log_with_acc_z_needs_it_in_every_row() {
    // Without it the row's gravity would be made up from g (as for a
    // two-axis log) and trusted as unaccelerated.
    assert_rejected(
        "0.005,0.001,0.002,0.003,0.01,0.02,,0.0",
        Some("acc_z"),
        "required",
    );
    // A log without the column is a two-axis one, and reads.
    let text = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y\n0,0.001,0.002,0.003,0.01,0.02\n";
    let (times, errors) = read_leniently(text.as_bytes());
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(times, [0.0]);
}

#[test]
fn a_truncated_line_is_rejected() {
    let text = format!("{HEADER}\n{}\n{}\n0.02,0.001,0.0", GOOD[0], GOOD[1]);
    let mut reader = LogReader::new(text.as_bytes()).expect("header");
    let mut n = 0;
    while let Some(s) = reader.next_sample(false) {
        s.expect("lenient");
        n += 1;
    }
    assert_eq!(n, 2);
    assert_eq!(reader.rejections[0].line, 4);
    assert!(
        reader.rejections[0].message.contains("truncated"),
        "{:?}",
        reader.rejections
    );
}

#[test]
fn missing_required_columns_are_named() {
    let err = LogReader::new("t,gyro_x,gyro_z,acc_x\n0,0,0,0\n".as_bytes()).expect_err("refused");
    assert_eq!(err.line, 1);
    assert!(err.message.contains("gyro_y, acc_y"), "{}", err.message);
}

#[test]
fn strict_mode_stops_at_the_first_bad_row() {
    let text = format!(
        "{HEADER}\n{}\n0.005,x,0,0,0,0,9.8,0\n{}\n",
        GOOD[0], GOOD[1]
    );
    let mut reader = LogReader::new(text.as_bytes()).expect("header");
    assert!(reader.next_sample(true).expect("row").is_ok());
    let err = reader.next_sample(true).expect("row").expect_err("strict");
    assert_eq!((err.line, err.column.as_deref()), (3, Some("gyro_x")));
}

#[test]
fn bad_rows_never_reach_the_estimate() {
    let mut text = format!("{HEADER}\n");
    for k in 0..200 {
        let t = k as f64 * 0.01;
        text.push_str(&format!(
            "{t},0.001,0.002,0.003,0.01,0.02,9.8,{}\n",
            t * 0.5
        ));
        if k % 17 == 5 {
            text.push_str(&format!("{t},nan,1e400,zz,,,,\n"));
        }
    }
    let mut reader = LogReader::new(text.as_bytes()).expect("header");
    let mut session =
        Session::new(Robot::default_for(Platform::Rigid), Mode::Gyro3d, None).unwrap();
    while let Some(s) = reader.next_sample(false) {
        let e = session.step(&s.expect("lenient"));
        assert!(
            e.position.iter().chain(&e.attitude).all(|v| v.is_finite()),
            "{e:?}"
        );
    }
    assert_eq!(reader.rejected, 12);
}

#[test]
fn an_unknown_robot_key_is_an_error_naming_it_and_its_line() {
    let text = "platform = \"rigid\"\n\n[calibration]\nstill_windw_s = 5.0\n";
    let err = Robot::from_toml(text, Path::new("bot.toml")).expect_err("refused");
    assert!(matches!(err, RobotError::Syntax { line: 4, .. }), "{err:?}");
    let err = err.to_string();
    assert!(err.starts_with("bot.toml:4:"), "{err}");
    assert!(err.contains("still_windw_s"), "{err}");
    let err = Robot::from_toml("platform = \"hovercraft\"\n", Path::new("b.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("hovercraft") && err.starts_with("b.toml:1:"),
        "{err}"
    );
}

#[test]
fn the_shipped_robots_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    for name in [
        "segway-rmp.toml",
        "rigid-4wd.toml",
        "husky.toml",
        "broad-imu.toml",
    ] {
        let robot = Robot::load(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(robot.rules.is_some_and(|r| r.exists()), "{name}");
    }
}

#[test]
fn empty_encoder_cells_lose_no_distance() {
    let run = |gaps: bool| {
        let mut text = format!("{HEADER}\n");
        for k in 0..300 {
            let t = k as f64 * 0.01;
            let odo = if gaps && k % 3 != 0 && k != 299 {
                String::new()
            } else {
                format!("{}", t * 0.4)
            };
            text.push_str(&format!("{t},0,0,0.01,0,0,9.8,{odo}\n"));
        }
        let mut reader = LogReader::new(text.as_bytes()).expect("header");
        let mut session =
            Session::new(Robot::default_for(Platform::Rigid), Mode::Flat2d, None).unwrap();
        let mut last = None;
        while let Some(s) = reader.next_sample(true) {
            last = Some(session.step(&s.expect("valid")));
        }
        last.expect("samples")
    };
    let (full, gappy) = (run(false), run(true));
    assert!(
        (full.distance - gappy.distance).abs() < 1e-12,
        "{} vs {}",
        full.distance,
        gappy.distance
    );
    let moved = full.position[0].hypot(full.position[1]);
    assert!((moved - 0.4 * 2.99).abs() < 0.05, "{moved}");
}
