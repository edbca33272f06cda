//! The command line as users meet it: clean pipes, built-in rulesets and
//! robots usable from any directory, refusals of what cannot work, and
//! warnings about what is suspicious.

mod support;

use std::path::Path;
use std::process::Output;
use support::{flexnav, flexnav_in, flexnav_stdin, text};

fn simulated(dir: &Path, scenario: &str) -> String {
    let log = dir.join(format!("{scenario}.csv")).display().to_string();
    let out = flexnav(&["simulate", "--scenario", scenario, "-o", &log]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    log
}

#[test]
fn run_to_stdout_pipes_one_csv_table_and_the_summary_goes_to_stderr() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let csv = std::fs::read_to_string(&log).expect("log");
    for summary in ["text", "json"] {
        let out = flexnav_stdin(&["run", "-", "-o", "-", "--summary", summary], &csv);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let stdout = text(&out.stdout);
        let mut lines = stdout.lines();
        let header = lines.next().expect("header");
        assert!(header.starts_with("t,x,y,z,"), "{header}");
        let width = header.split(',').count();
        let rows: Vec<&str> = lines.collect();
        assert!(rows.len() > 1000);
        for row in &rows {
            assert_eq!(row.split(',').count(), width, "not a CSV row: {row}");
            assert!(row.split(',').all(|c| c.parse::<f64>().is_ok()), "{row}");
        }
        let stderr = text(&out.stderr);
        let expected = if summary == "json" {
            "\"samples\":"
        } else {
            "samples "
        };
        assert!(stderr.contains(expected), "summary not on stderr: {stderr}");
    }
}

#[test]
fn built_in_rulesets_and_robots_work_from_an_empty_directory() {
    let logs = tempfile::tempdir().expect("tempdir");
    let log = simulated(logs.path(), "carpet");
    let empty = tempfile::tempdir().expect("tempdir");
    let list = flexnav_in(empty.path(), &["list"]);
    assert_eq!(list.status.code(), Some(0));
    for name in [
        "flexnav",
        "flexnav-imu",
        "segway-rmp",
        "rigid-mems",
        "husky",
    ] {
        assert!(text(&list.stdout).contains(name), "{}", text(&list.stdout));
    }
    let printed = flexnav_in(empty.path(), &["list", "--print", "flexnav"]);
    let shipped =
        std::fs::read_to_string(support::root().join("rulesets/flexnav.fuzz")).expect("shipped");
    assert_eq!(text(&printed.stdout), shipped);

    let defaults = flexnav_in(empty.path(), &["run", &log, "--summary", "json"]);
    let named = flexnav_in(
        empty.path(),
        &[
            "run",
            &log,
            "--rules",
            "flexnav",
            "--robot",
            "segway-rmp",
            "--summary",
            "json",
        ],
    );
    let from_files = flexnav(&[
        "run",
        &log,
        "--rules",
        "rulesets/flexnav.fuzz",
        "--robot",
        "robots/segway-rmp.toml",
        "--summary",
        "json",
    ]);
    for out in [&defaults, &named, &from_files] {
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    }
    // The same robot and rules, by name or by file: the same navigation,
    // and the same ruleset by content; only the names differ.
    let summary = |out: &Output| -> serde_json::Value {
        serde_json::from_slice(&out.stdout).expect("summary JSON")
    };
    let without_names = |mut v: serde_json::Value| {
        let map = v.as_object_mut().expect("object");
        map.remove("ruleset");
        map.remove("robot");
        v
    };
    let (d, n, f) = (summary(&defaults), summary(&named), summary(&from_files));
    assert_eq!(n["ruleset"], "built-in flexnav");
    assert_eq!(f["ruleset"], "rulesets/flexnav.fuzz");
    assert_eq!(d["robot"], "built-in segway-rmp (default)");
    assert_eq!(n["ruleset_fnv1a"], f["ruleset_fnv1a"]);
    assert_eq!(without_names(n), without_names(f.clone()));
    assert_eq!(without_names(d), without_names(f));
    assert_eq!(
        flexnav_in(empty.path(), &["check", "flexnav-imu"])
            .status
            .code(),
        Some(0)
    );

    let unknown = flexnav_in(empty.path(), &["run", &log, "--robot", "segway"]);
    assert_eq!(unknown.status.code(), Some(2));
    let message = text(&unknown.stderr);
    assert!(message.contains("no built-in robot `segway`"), "{message}");
    assert!(message.contains("segway-rmp"), "{message}");
    let watched = flexnav_in(
        empty.path(),
        &["run", &log, "--rules", "flexnav", "--watch"],
    );
    assert_eq!(watched.status.code(), Some(2));
    assert!(text(&watched.stderr).contains("list --print flexnav"));
}

#[test]
fn a_rules_key_error_says_which_robot_file_it_came_from() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let robot = std::fs::read_to_string(support::root().join("robots/segway-rmp.toml"))
        .expect("robot")
        .replace("../rulesets/flexnav.fuzz", "missing.fuzz");
    let path = dir.path().join("robot.toml");
    std::fs::write(&path, robot).expect("write");
    let out = flexnav(&["run", &log, "--robot", &path.display().to_string()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("missing.fuzz: error: cannot read"),
        "{stderr}"
    );
    assert!(stderr.contains("is the `rules` key of"), "{stderr}");
}

#[test]
fn what_cannot_work_is_refused_with_its_reason() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let refused = |args: &[&str], code: i32, says: &str| {
        let out = flexnav(args);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    };
    refused(
        &["run", &log, "--mode", "wheel"],
        1,
        "no `wheel_yaw_rate` column",
    );

    // A log without IR columns, and a robot file asking for IR terrain.
    let csv = std::fs::read_to_string(&log).expect("log");
    let no_ir = support::drop_columns(&csv, |h| h.starts_with("ir_"));
    let no_ir_log = dir.path().join("no-ir.csv").display().to_string();
    std::fs::write(&no_ir_log, no_ir).expect("write");
    refused(
        &["run", &no_ir_log, "--terrain", "ir"],
        1,
        "--terrain ir asks for the IR terrain pitch",
    );
    refused(
        &["run", &no_ir_log, "--robot", "robots/segway-rmp.toml"],
        1,
        "no `ir_front` or `ir_rear`",
    );
    let implicit = flexnav(&["run", &no_ir_log]);
    assert_eq!(
        implicit.status.code(),
        Some(0),
        "{}",
        text(&implicit.stderr)
    );
    assert!(text(&implicit.stderr).contains("terrain pitch is the platform's"));

    let segway = "platform = \"segway\"\nterrain = \"ir\"\n";
    let robot = dir.path().join("bare-segway.toml");
    std::fs::write(&robot, segway).expect("write");
    refused(
        &["run", &log, "--robot", &robot.display().to_string()],
        1,
        "needs their geometry",
    );

    refused(
        &[
            "surface",
            "rulesets/flexnav.fuzz",
            "--x",
            "dax",
            "--y",
            "dax",
            "--output",
            "phi_tau",
        ],
        2,
        "both `dax`",
    );
    refused(
        &[
            "surface",
            "rulesets/flexnav.fuzz",
            "--x",
            "dax",
            "--y",
            "day",
            "--output",
            "phi_tau",
            "--set",
            "dax=0.1",
        ],
        2,
        "is an axis of the surface",
    );
    refused(
        &["bench", "rulesets/flexnav.fuzz", "--evals", "0"],
        2,
        "--evals must be at least 1",
    );
    refused(
        &["eval", "rulesets/flexnav.fuzz", "--csv", "-", "--trace"],
        2,
        "cannot be used with",
    );
}

#[test]
fn what_is_suspicious_is_said() {
    let set = flexnav(&[
        "eval",
        "rulesets/flexnav.fuzz",
        "--set",
        "omega_t=500",
        "--set",
        "dax=0",
        "--set",
        "day=0",
        "--set",
        "ae=0",
    ]);
    assert_eq!(set.status.code(), Some(0));
    let stderr = text(&set.stderr);
    assert!(
        stderr.contains("omega_t=500 is outside its range [0, 60]"),
        "{stderr}"
    );
    assert!(stderr.contains("evaluated as given"), "{stderr}");

    let csv = "omega_t,dax,day,ae,note\n1,0,0,0,first\n";
    let out = flexnav_stdin(&["eval", "rulesets/flexnav.fuzz", "--csv", "-"], csv);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("note"), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with("omega_t,dax,day,ae,note,phi_tau,theta_tau\n"),
        "{stdout}"
    );
    assert!(
        stdout.lines().nth(1).expect("row").contains(",first,"),
        "{stdout}"
    );

    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let rigid = dir.path().join("rigid.toml");
    std::fs::write(&rigid, "platform = \"rigid\"\n").expect("write");
    let out = flexnav(&["run", &log, "--robot", &rigid.display().to_string()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("no [calibration] section"), "{stderr}");
    assert!(stderr.contains("no [site] section"), "{stderr}");

    let header_only = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist\n";
    let out = flexnav_stdin(&["run", "-"], header_only);
    assert!(
        text(&out.stderr).contains("error: the log has a header and no usable rows"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(1), "nothing navigated is a refusal");
    // Every row refused: the same, after the rows are named.
    let all_bad = format!("{header_only}0.01,x,0,0,0,0,9.8,0\n0.02,y,0,0,0,0,9.8,0\n");
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &all_bad);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("<stdin>:3:") && err.contains("no usable rows"),
        "{err}"
    );
    assert!(
        out.stdout.is_empty(),
        "no summary of zeros: {}",
        text(&out.stdout)
    );
}

#[test]
fn a_summary_holds_what_the_log_supports_and_says_what_made_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let csv = std::fs::read_to_string(&log).expect("log");
    let json = |csv: &str, extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["run", "-", "--summary", "json"];
        args.extend_from_slice(extra);
        let out = flexnav_stdin(&args, csv);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        serde_json::from_slice(&out.stdout).expect("summary JSON")
    };
    let full = json(&csv, &[]);
    for key in [
        "distance_m",
        "return_error",
        "error_pct_of_distance",
        "mode",
        "ruleset_fnv1a",
        "version",
    ] {
        assert!(full.get(key).is_some(), "{key}: {full}");
    }
    assert!(full.get("final_error").is_none());
    // Every numeric field (or object of numbers) has its unit in `units`,
    // and `units` names no field that is not there.
    let units = full["units"].as_object().expect("units object");
    for (key, value) in full.as_object().expect("object") {
        let numeric = value.is_number()
            || value
                .as_object()
                .is_some_and(|o| o.values().all(|v| v.is_number()));
        if key != "units" && numeric {
            assert!(units.contains_key(key), "no unit for {key}: {full}");
        }
    }
    assert!(units.keys().all(|k| full.get(k).is_some()), "{full}");
    assert_eq!(units["final"], "m");

    // Cut the loop short: the truth no longer returns to its start.
    let half: String = csv
        .lines()
        .take(csv.lines().count() / 3)
        .map(|l| format!("{l}\n"))
        .collect();
    let open = json(&half, &[]);
    assert!(open.get("return_error").is_none(), "{open}");
    assert!(open.get("error_pct_of_distance").is_none(), "{open}");
    assert!(open.get("final_error").is_some(), "{open}");
    let out = flexnav_stdin(&["run", "-"], &half);
    assert!(
        text(&out.stdout).contains("does not return to its start"),
        "{}",
        text(&out.stdout)
    );

    // Without encoders there is no distance.
    assert!(csv.lines().next().expect("header").contains("odo_dist"));
    let no_odo = support::drop_columns(&csv, |h| h == "odo_dist");
    let imu = json(&no_odo, &["--mode", "gyro3d"]);
    assert!(imu.get("distance_m").is_none(), "{imu}");
    assert_eq!(imu["mode"], "gyro3d");
    assert!(imu.get("ruleset").is_none(), "gyro3d reads no rules: {imu}");
    let out = flexnav_stdin(&["run", "-", "--mode", "gyro3d"], &no_odo);
    let summary = text(&out.stdout);
    assert!(!summary.contains("distance"), "{summary}");
    assert!(!summary.contains(" mm"), "one unit system: {summary}");
}

#[test]
fn with_truth_adds_the_logs_truth_beside_the_estimate() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let traj = dir.path().join("t.csv").display().to_string();
    let out = flexnav(&["run", &log, "-o", &traj, "--with-truth"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(&traj).expect("trajectory");
    let mut lines = written.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(
        &header[header.len() - 6..],
        [
            "true_x",
            "true_y",
            "true_z",
            "true_roll",
            "true_pitch",
            "true_yaw"
        ]
    );
    // The truth written is the log's, row for row.
    let logged = std::fs::read_to_string(&log).expect("log");
    let mut log_lines = logged.lines();
    let log_header: Vec<&str> = log_lines.next().expect("header").split(',').collect();
    let col = |name: &str| log_header.iter().position(|h| *h == name).expect(name);
    let (tx, tyaw) = (col("true_x"), col("true_yaw"));
    for (row, log_row) in lines.zip(log_lines).take(500) {
        let cells: Vec<&str> = row.split(',').collect();
        let log_cells: Vec<&str> = log_row.split(',').collect();
        assert_eq!(cells.len(), header.len());
        let same = |a: &str, b: &str| a.parse::<f64>().ok() == b.parse::<f64>().ok();
        assert!(
            same(cells[header.len() - 6], log_cells[tx]),
            "{row}\n{log_row}"
        );
        assert!(
            same(cells[header.len() - 1], log_cells[tyaw]),
            "{row}\n{log_row}"
        );
    }
    let without_output = flexnav(&["run", &log, "--with-truth"]);
    assert_eq!(without_output.status.code(), Some(2));
}

#[test]
fn header_units_names_each_columns_unit_and_keeps_the_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let plain = dir.path().join("plain.csv").display().to_string();
    let units = dir.path().join("units.csv").display().to_string();
    let out = flexnav(&["run", &log, "-o", &plain]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let out = flexnav(&["run", &log, "-o", &units, "--header-units", "--with-truth"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let plain = std::fs::read_to_string(&plain).expect("plain");
    let units = std::fs::read_to_string(&units).expect("units");
    let header = units.lines().next().expect("header");
    assert!(header.starts_with("t_s,x_m,y_m,z_m,roll_rad,"), "{header}");
    assert!(header.ends_with(",true_yaw_rad"), "{header}");
    // Same estimate columns row for row; only the header differs.
    let plain_width = plain.lines().next().expect("header").split(',').count();
    for (a, b) in plain.lines().zip(units.lines()).skip(1).take(200) {
        let b: Vec<&str> = b.split(',').take(plain_width).collect();
        assert_eq!(a, b.join(","));
    }
    // The plot reads either header.
    let svg = dir.path().join("run.svg").display().to_string();
    let drawn = dir.path().join("units.csv").display().to_string();
    let out = flexnav(&["plot", "run", &drawn, "-o", &svg]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn a_file_replay_on_three_threads_gives_what_stdin_gives_on_one() {
    // A file is read ahead and written behind on threads of their own; the
    // same bytes on stdin go through the one-thread loop. Bad rows, so the
    // rejections are compared too, and enough rows for many blocks.
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let mut csv = String::new();
    for (i, line) in std::fs::read_to_string(&log)
        .expect("log")
        .lines()
        .enumerate()
    {
        if i % 997 == 500 {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells[1] = "x";
            csv.push_str(&cells.join(","));
        } else {
            csv.push_str(line);
        }
        csv.push('\n');
    }
    let damaged = dir.path().join("damaged.csv");
    std::fs::write(&damaged, &csv).expect("write");
    let (file_traj, stdin_traj) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    let s = |p: &Path| p.display().to_string();
    let by_file = flexnav(&[
        "run",
        &s(&damaged),
        "-o",
        &s(&file_traj),
        "--with-truth",
        "--summary",
        "json",
    ]);
    let by_stdin = flexnav_stdin(
        &[
            "run",
            "-",
            "-o",
            &s(&stdin_traj),
            "--with-truth",
            "--summary",
            "json",
        ],
        &csv,
    );
    assert_eq!(by_file.status.code(), Some(0), "{}", text(&by_file.stderr));
    assert_eq!(
        by_stdin.status.code(),
        Some(0),
        "{}",
        text(&by_stdin.stderr)
    );
    let (a, b) = (
        std::fs::read(&file_traj).expect("a"),
        std::fs::read(&stdin_traj).expect("b"),
    );
    assert!(a.len() > 100_000, "a long trajectory: {} bytes", a.len());
    assert!(a == b, "the trajectories differ");
    assert_eq!(
        text(&by_file.stdout),
        text(&by_stdin.stdout),
        "the summaries differ"
    );
    let warnings = |out: &std::process::Output| {
        text(&out.stderr)
            .lines()
            .filter(|l| l.contains("row skipped"))
            .map(|l| l.split_once(':').map_or(l, |(_, rest)| rest).to_string())
            .collect::<Vec<_>>()
    };
    assert!(!warnings(&by_file).is_empty());
    assert_eq!(warnings(&by_file), warnings(&by_stdin));
}

/// An output that is one of the inputs is refused before anything is
/// written: `run LOG -o LOG` truncated the log, navigated the little left
/// of it and exited 0. Another spelling of the path and a hard link are
/// the same file; the log is untouched each time.
#[test]
fn an_output_that_would_overwrite_its_input_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let before = std::fs::read(&log).expect("log");
    let linked = dir.path().join("linked.csv");
    std::fs::hard_link(&log, &linked).expect("hard link");
    let respelled = dir.path().join(".").join("carpet.csv");
    for out in [
        log.clone(),
        respelled.display().to_string(),
        linked.display().to_string(),
    ] {
        let refused = flexnav(&["run", &log, "-o", &out]);
        let err = text(&refused.stderr);
        assert_eq!(refused.status.code(), Some(2), "{out}: {err}");
        assert!(err.contains("would overwrite the input"), "{err}");
        assert_eq!(std::fs::read(&log).expect("log"), before, "{out}");
    }
    // A trajectory plotted onto itself, likewise.
    let traj = dir.path().join("traj.csv").display().to_string();
    let ran = flexnav(&["run", &log, "-o", &traj]);
    assert_eq!(ran.status.code(), Some(0), "{}", text(&ran.stderr));
    let traj_before = std::fs::read(&traj).expect("trajectory");
    let plotted = flexnav(&["plot", "run", &traj, "-o", &traj]);
    assert_eq!(plotted.status.code(), Some(2), "{}", text(&plotted.stderr));
    assert_eq!(std::fs::read(&traj).expect("trajectory"), traj_before);
}

/// A grid asked for by hand is held to `diff::GRID_MAX_POINTS`: a hundred
/// million steps aborted `surface` and `snapshot` (an allocation of 160 PB)
/// and ran `lint` for hours. `surface` and `snapshot` refuse, naming the
/// flag; `lint` says it skips the never-fires check and does the rest.
#[test]
fn a_grid_too_fine_to_build_is_refused() {
    let fuzz = support::root()
        .join("rulesets/flexnav.fuzz")
        .display()
        .to_string();
    let huge = "100000000";
    for args in [
        vec![
            "surface", &fuzz, "--x", "omega_t", "--y", "dax", "--output", "phi_tau", "--steps",
            huge,
        ],
        vec!["snapshot", &fuzz, "--steps", huge],
    ] {
        let out = flexnav(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--steps 100000000 makes a grid past"), "{err}");
    }
    let out = flexnav(&["lint", &fuzz, "--steps", huge]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("rules that never fire are not looked for"),
        "{stdout}"
    );
    assert!(
        stdout.contains("no term of `omega_t` covers"),
        "the other checks ran: {stdout}"
    );
}

/// A robot file's `rules` may name a built-in ruleset, wherever the robot
/// file is: the robot's directory was put before the name, so it worked
/// only for a robot file in the current directory. A file of that name
/// beside the robot file still wins.
#[test]
fn a_robot_file_anywhere_may_name_a_built_in_ruleset() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let robots = dir.path().join("robots");
    std::fs::create_dir(&robots).expect("dir");
    let robot = robots.join("builtin-rules.toml");
    std::fs::write(
        &robot,
        "platform = \"segway\"\nterrain = \"platform\"\nrules = \"flexnav\"\n[calibration]\nstill_window_s = 5.0\n[site]\nlatitude_deg = 42\n",
    )
    .expect("robot");
    let out = flexnav(&["run", &log, "--robot", &robot.display().to_string()]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(stdout.contains("ruleset built-in flexnav"), "{stdout}");
    // A file of that name beside the robot file is the one meant.
    let beside = support::root().join("rulesets/flexnav.fuzz");
    std::fs::copy(beside, robots.join("flexnav")).expect("copy");
    let out = flexnav(&["run", &log, "--robot", &robot.display().to_string()]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(!stdout.contains("ruleset built-in"), "{stdout}");
}

/// `--rules` in a mode that takes none is said to be unread (it was
/// silently ignored, even a file that does not exist).
#[test]
fn rules_in_a_mode_without_rules_are_said_to_be_unread() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let out = flexnav(&["run", &log, "--mode", "gyro3d", "--rules", "nosuch.fuzz"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("--rules nosuch.fuzz is not read: --mode gyro3d takes no rules"),
        "{err}"
    );
}

/// A write error names the file it could not write (it said
/// `<trajectory>` or `<output>`). `/dev/full` fails every write, where
/// there is one.
#[test]
fn a_write_error_names_the_output() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    for args in [
        vec!["run", log.as_str(), "-o", "/dev/full"],
        vec!["simulate", "--scenario", "carpet", "-o", "/dev/full"],
    ] {
        let out = flexnav(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("/dev/full: error:"), "{args:?}: {err}");
    }
}

/// A Segway's IR geometry in part is refused, naming what it lacks: the
/// rest was taken from defaults that describe no real robot, in silence.
#[test]
fn a_partial_ir_geometry_names_what_it_lacks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let robot = dir.path().join("partial.toml");
    std::fs::write(
        &robot,
        "platform = \"segway\"\nterrain = \"ir\"\n[geometry]\nH_CR = 0.2462\n[calibration]\n[site]\n",
    )
    .expect("robot");
    let out = flexnav(&["run", &log, "--robot", &robot.display().to_string()]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("[geometry] lacks H_S, R_D, F_D"), "{err}");
}

/// `csv` with every data row's `t` (the first column) passed through `f`.
fn map_time(csv: &str, f: impl Fn(f64) -> f64) -> String {
    let mut lines = csv.lines();
    let mut out = format!("{}\n", lines.next().expect("header"));
    for line in lines {
        let (t, rest) = line.split_once(',').expect("cells");
        out += &format!("{},{rest}\n", f(t.parse().expect("t")));
    }
    out
}

#[test]
fn a_log_whose_rows_are_mostly_refused_is_an_error_not_a_summary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = std::fs::read_to_string(simulated(dir.path(), "carpet")).expect("log");
    // `t` in milliseconds: every step is 10 "s", past max_time_step_s.
    let ms = map_time(&csv, |t| t * 1000.0);
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &ms);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("more refused than kept") && err.contains("`t` must be in seconds"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "no summary: {}", text(&out.stdout));

    // Every third row corrupt: fewer refused than kept, a summary as before,
    // with the refusals counted.
    let rows = csv.lines().count() - 1;
    let mut lines = csv.lines();
    let mut third = format!("{}\n", lines.next().expect("header"));
    for (k, line) in lines.enumerate() {
        let (_, rest) = line.split_once(',').expect("cells");
        let row = if k % 3 == 1 {
            format!("x,{rest}")
        } else {
            line.to_string()
        };
        third += &format!("{row}\n");
    }
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &third);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("summary");
    let corrupt = (0..rows).filter(|k| k % 3 == 1).count();
    assert_eq!(json["rows_rejected"].as_u64(), Some(corrupt as u64));
}

#[test]
fn an_imu_only_log_gets_no_position_scores() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = std::fs::read_to_string(simulated(dir.path(), "carpet")).expect("log");
    // The truth positions stay; without `odo_dist` nothing moves the estimate.
    let imu = support::drop_columns(&csv, |c| c == "odo_dist");
    let out = flexnav_stdin(&["run", "-", "--summary", "json"], &imu);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("summary");
    for key in [
        "return_error",
        "final_error",
        "error_pct_of_distance",
        "track_rmse_m",
        "distance_m",
    ] {
        assert!(json.get(key).is_none(), "{key}: {json}");
        assert!(json["units"].get(key).is_none(), "{key}: {json}");
    }
    assert!(json["tilt_rmse_deg"].is_f64(), "{json}");
    let out = flexnav_stdin(&["run", "-"], &imu);
    let summary = text(&out.stdout);
    assert!(summary.contains("tilt RMS error"), "{summary}");
    for absent in ["return error", "final position error", "track error"] {
        assert!(!summary.contains(absent), "{absent}: {summary}");
    }
}

/// An FLL or FCL ruleset carries no units, and the misfit said
/// "input `omega_t` is in ``", naming the file alone (found by the
/// bad-input campaign, F11 and F21). Each problem is now a diagnostic at
/// the variable's own line and name.
#[test]
fn a_ruleset_without_units_is_refused_at_each_inputs_declaration() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    for (to, declaration) in [("fll", "InputVariable: "), ("fcl", "")] {
        let rules = dir.path().join(format!("t2.{to}"));
        let rules = rules.to_str().expect("UTF-8");
        let export = flexnav(&[
            "export",
            "flexnav",
            "--to",
            to,
            "--resolution",
            "200",
            "-o",
            rules,
        ]);
        assert_eq!(export.status.code(), Some(0), "{}", text(&export.stderr));
        let out = flexnav(&["run", &log, "--rules", rules]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(!err.contains("``"), "{err}");
        let source = std::fs::read_to_string(rules).expect("exported");
        for input in ["omega_t", "dax", "day", "ae"] {
            // The declaration's line and the name's column in it.
            let (line, col) = source
                .lines()
                .enumerate()
                .find_map(|(n, l)| {
                    let at = l.find(&format!("{declaration}{input}"))?;
                    let rest = &l[at + declaration.len()..];
                    let after = rest[input.len()..].chars().next();
                    after
                        .is_none_or(|c| !c.is_alphanumeric() && c != '_')
                        .then_some((n + 1, at + declaration.len() + 1))
                })
                .expect("declared");
            let want = format!("{rules}:{line}:{col}: error: input `{input}` has no unit");
            assert!(err.contains(&want), "{err}\nwanted {want}");
        }
        assert!(err.contains("cannot write a unit"), "{err}");
    }
}

/// A rule, robot or snapshot file with a byte that is not UTF-8 exited 2
/// as if it could not be read, saying not where (found by the bad-input
/// campaign, F15). It is a wrong file (exit 1), named at that byte.
#[test]
fn a_file_that_is_not_text_is_named_at_its_first_byte_that_is_not() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = simulated(dir.path(), "carpet");
    let shipped = |p: &str| std::fs::read(support::root().join(p)).expect("shipped");
    let snap = dir.path().join("t2.snap");
    let snap_s = snap.to_str().expect("UTF-8").to_string();
    let rules = dir.path().join("r.fuzz");
    std::fs::write(&rules, shipped("rulesets/flexnav.fuzz")).expect("written");
    let rules = rules.to_str().expect("UTF-8");
    let made = flexnav(&["snapshot", rules, "-o", &snap_s]);
    assert_eq!(made.status.code(), Some(0), "{}", text(&made.stderr));
    let cases = [
        ("t2.fuzz", shipped("rulesets/flexnav.fuzz"), "SLOW"),
        ("husky.toml", shipped("robots/husky.toml"), "platform"),
        ("t2.snap", std::fs::read(&snap).expect("snap"), "phi_tau"),
    ];
    for (name, mut bytes, word) in cases {
        let at = bytes
            .windows(word.len())
            .position(|w| w == word.as_bytes())
            .expect("the word")
            + 1;
        bytes[at] = 0xff;
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        let col = 1 + bytes[..at]
            .iter()
            .rev()
            .take_while(|&&b| b != b'\n')
            .count();
        let path = dir.path().join(name);
        std::fs::write(&path, &bytes).expect("written");
        let p = path.to_str().expect("UTF-8");
        let out = match name {
            "husky.toml" => flexnav(&["run", &log, "--robot", p]),
            "t2.snap" => flexnav(&["snapshot", "--check", p]),
            _ => flexnav(&["check", p]),
        };
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        let want = format!("{p}:{line}:{col}: error: not UTF-8 text");
        assert!(err.contains(&want), "{err}\nwanted {want}");
    }
}

/// A byte-order mark (what Windows editors start a UTF-8 file with) made
/// FLL, FCL and FIS imports fail at 1:1 on a stray character (found by the
/// bad-input campaign, F16); `.fuzz` files already skipped it.
#[test]
fn a_rule_file_that_starts_with_a_byte_order_mark_reads_as_without_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    for to in ["fll", "fcl", "fis"] {
        let plain = dir.path().join(format!("plain.{to}"));
        let plain_s = plain.to_str().expect("UTF-8");
        if to == "fis" {
            let fixture = support::root().join("tests/fixtures/fis/mamdani.fis");
            std::fs::copy(fixture, &plain).expect("copied");
        } else {
            let export = ["export", "flexnav", "--to", to, "--resolution", "200"];
            let made = flexnav(&[&export[..], &["-o", plain_s]].concat());
            assert_eq!(made.status.code(), Some(0), "{to}: {}", text(&made.stderr));
        }
        let mut bytes = b"\xef\xbb\xbf".to_vec();
        bytes.extend(std::fs::read(&plain).expect("exported"));
        let marked = dir.path().join(format!("marked.{to}"));
        std::fs::write(&marked, bytes).expect("written");
        let marked_s = marked.to_str().expect("UTF-8");
        let check = flexnav(&["check", marked_s]);
        assert_eq!(
            check.status.code(),
            Some(0),
            "{to}: {}",
            text(&check.stderr)
        );
        let import = |p: &str| text(&flexnav(&["import", p]).stdout);
        assert_eq!(import(marked_s), import(plain_s), "{to}");
    }
}
