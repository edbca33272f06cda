//! `flexnav run` on logs and robot files with implausible values: every bad
//! row is named on stderr, the summary holds only finite numbers, `--strict`
//! stops, and a robot file's bad keys are all listed with their lines.

mod support;

use support::{flexnav, flexnav_stdin, text};

const HEADER: &str =
    "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist,true_x,true_y,true_z,true_roll,true_pitch,true_yaw";

/// Eight seconds of a robot standing, then creeping east, as CSV rows.
fn rows() -> Vec<Vec<String>> {
    (0..800)
        .map(|k| {
            let t = k as f64 * 0.01;
            let d = (t - 6.0).max(0.0) * 0.2;
            [
                t, 0.0, 0.0, 0.0, 0.0, 0.0, 9.80338, d, 0.0, d, 0.0, 0.0, 0.0, 0.0,
            ]
            .iter()
            .map(|v| v.to_string())
            .collect()
        })
        .collect()
}

fn log_of(rows: &[Vec<String>]) -> String {
    support::csv(HEADER, rows)
}

fn numbers_in(v: &serde_json::Value, out: &mut Vec<String>, at: &str) {
    match v {
        serde_json::Value::Object(m) => m
            .iter()
            .for_each(|(k, v)| numbers_in(v, out, &format!("{at}.{k}"))),
        serde_json::Value::Null => out.push(at.to_string()),
        _ => {}
    }
}

#[test]
fn huge_cells_are_rejected_and_the_summary_stays_finite() {
    let mut rows = rows();
    let huge = [
        ("t", 0),
        ("gyro_z", 3),
        ("odo_dist", 7),
        ("true_x", 8),
        ("true_yaw", 13),
    ];
    for (k, (_, col)) in huge.iter().enumerate() {
        rows[650 + 10 * k][*col] = "1e308".into();
    }
    let log = log_of(&rows);
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &log);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    for (k, (name, col)) in huge.iter().enumerate() {
        let line = 652 + 10 * k;
        // The cell's byte column: the cells and commas before it, plus one.
        let text_line = log.lines().nth(line - 1).expect("line");
        let at: usize = text_line
            .split(',')
            .take(*col)
            .map(|c| c.len() + 1)
            .sum::<usize>()
            + 1;
        let want = format!("<stdin>:{line}:{at}: warning: column `{name}`: `1e308` is past");
        assert!(err.contains(&want), "{err}\nwanted {want}");
    }
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(json["rows_rejected"].as_u64(), Some(huge.len() as u64));
    let mut nulls = Vec::new();
    numbers_in(&json, &mut nulls, "");
    assert!(nulls.is_empty(), "null fields {nulls:?} in {json}");
    assert!(json["return_error"]["x"]
        .as_f64()
        .is_some_and(f64::is_finite));

    let strict = flexnav_stdin(&["run", "-", "--strict"], &log);
    assert_eq!(strict.status.code(), Some(1));
    assert!(
        text(&strict.stderr).contains("<stdin>:652:1: error: column `t`"),
        "{}",
        text(&strict.stderr)
    );
}

/// A file is read ahead on another thread (on a machine with two cores or
/// more), a pipe row by row on this one: under `--strict` both stop at the
/// first bad row, with the same error and the same trajectory up to it,
/// though the file's reader has read blocks past it (and past more bad
/// rows) by then.
#[test]
fn strict_stops_a_file_replay_where_it_stops_a_pipe() {
    let mut rows = rows();
    rows[600][1] = "oops".into();
    for k in 0..5 {
        rows[650 + 7 * k][2] = "x".into();
    }
    let log = log_of(&rows);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("log.csv");
    std::fs::write(&path, &log).expect("written");
    let (file_out, pipe_out) = (dir.path().join("file.csv"), dir.path().join("pipe.csv"));
    let s = |p: &std::path::Path| p.to_str().expect("UTF-8").to_string();
    let file = flexnav(&["run", &s(&path), "--strict", "-o", &s(&file_out)]);
    let pipe = flexnav_stdin(&["run", "-", "--strict", "-o", &s(&pipe_out)], &log);
    assert_eq!(file.status.code(), Some(1), "{}", text(&file.stderr));
    assert_eq!(pipe.status.code(), Some(1), "{}", text(&pipe.stderr));
    let err = text(&pipe.stderr);
    assert!(err.contains("<stdin>:602:"), "{err}");
    // The output says what it holds: the rows before the stop.
    let note = format!(
        "note: {} holds the trajectory of the 600 samples before the stop",
        s(&pipe_out)
    );
    assert!(err.contains(&note), "{err}");
    assert_eq!(
        text(&file.stderr)
            .replace(&s(&path), "<stdin>")
            .replace(&s(&file_out), &s(&pipe_out)),
        err
    );
    let (file_rows, pipe_rows) = (
        std::fs::read_to_string(&file_out).expect("file trajectory"),
        std::fs::read_to_string(&pipe_out).expect("pipe trajectory"),
    );
    assert_eq!(file_rows, pipe_rows);
    assert_eq!(
        pipe_rows.lines().count(),
        1 + 600,
        "the header and the rows before it"
    );
}

#[test]
fn more_than_twenty_bad_rows_end_with_a_count_of_the_rest() {
    let mut rows = rows();
    for k in 0..33 {
        rows[100 + 3 * k][1] = "oops".into();
    }
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &log_of(&rows));
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches(": row skipped").count(), 20, "{err}");
    assert!(
        err.contains("<stdin>: ... and 13 more rejected rows (by column: gyro_x 13)"),
        "{err}"
    );
}

#[test]
fn a_robot_file_with_bad_values_names_each_file_line_and_key() {
    let dir = tempfile::tempdir().expect("tempdir");
    let robot = dir.path().join("x.toml");
    std::fs::write(
        &robot,
        "platform = \"rigid\"\n\n[geometry]\nH_CR = nan\n\n[calibration]\nstill_window_s = -5\n",
    )
    .unwrap();
    let robot = robot.display().to_string();
    let out = flexnav_stdin(&["run", "-", "--robot", &robot], &log_of(&rows()));
    // A robot file that says something wrong is a data error.
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains(&format!(
            "{robot}:4:8: error: [geometry] H_CR = nan: must be a finite number > 0"
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "{robot}:7:18: error: [calibration] still_window_s = -5: must be a finite number > 0"
        )),
        "{err}"
    );
}

/// The summary's `samples` and `rows_rejected` of a lenient JSON run.
fn counts(out: &std::process::Output) -> (u64, u64) {
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let n = |k: &str| json[k].as_u64().expect("a count");
    (n("samples"), n("rows_rejected"))
}

/// A stray quote opened a cell the csv crate let run on to the end of the
/// file: the rows after it vanished into one bad row, and the run said it
/// rejected one (found by the bad-input campaign, F5). The quote's line is
/// refused where the quote opened, and every later row is navigated.
#[test]
fn a_quote_left_open_costs_its_own_row_only() {
    let mut rows = rows();
    let total = rows.len() as u64;
    rows[300][2] = "\"0".into();
    let log = log_of(&rows);
    let line = 302;
    let at = rows[300][..2].iter().map(|c| c.len() + 1).sum::<usize>() + 1;
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &log);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    let want = format!("<stdin>:{line}:{at}: warning: column `gyro_y`: a quote opens a cell");
    assert!(err.contains(&want), "{err}\nwanted {want}");
    assert_eq!(counts(&out), (total - 1, 1), "{err}");

    let strict = flexnav_stdin(&["run", "-", "--strict"], &log);
    assert_eq!(strict.status.code(), Some(1));
    let want = format!("<stdin>:{line}:{at}: error: column `gyro_y`: a quote opens a cell");
    assert!(
        text(&strict.stderr).contains(&want),
        "{}",
        text(&strict.stderr)
    );
}

/// Lines that end in `\r` alone (old Mac software) were counted at `\n`
/// only, so every refusal in such a log said line 1 (found by the
/// bad-input campaign, F17). A `\r` ends a line as `\n` does.
#[test]
fn a_log_of_carriage_return_lines_names_each_refusals_own_line() {
    let mut rows = rows();
    let total = rows.len() as u64;
    rows[400][1] = "oops".into();
    let log = log_of(&rows).replace('\n', "\r");
    assert!(!log.contains('\n'));
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &log);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    let at = rows[400][0].len() + 2;
    let want = format!("<stdin>:402:{at}: warning: column `gyro_x`: `oops` is not a number");
    assert!(err.contains(&want), "{err}\nwanted {want}");
    assert_eq!(counts(&out), (total - 1, 1), "{err}");
}

/// A directory opens like a file and fails at its first read, which read
/// as a bad line 1 with the exit status of a wrong file (found by the
/// bad-input campaign, F18). It is no file at all: a usage error, named.
#[test]
fn a_directory_given_as_a_log_is_refused_as_no_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().to_str().expect("UTF-8");
    for args in [
        vec!["run", path],
        vec!["calibrate-ir", "--robot", "segway-rmp", path],
        vec!["inspect", path],
    ] {
        let out = flexnav(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("{path}: error: cannot read: it is a directory")),
            "{args:?}: {err}"
        );
    }
}
