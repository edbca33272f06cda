//! The `flexnav` command line, run as a user would: exit codes, output
//! formats and error messages.

mod support;

use std::ffi::OsStr;
use support::{flexnav, flexnav_stdin, root, spawn_streaming, text};

#[test]
fn check_exit_codes() {
    let ok = flexnav(&["check", "rulesets/flexnav.fuzz"]);
    assert_eq!(ok.status.code(), Some(0), "{}", text(&ok.stderr));
    let bad = flexnav(&["check", "tests/invalid/unknown_term.fuzz"]);
    assert_eq!(bad.status.code(), Some(1));
    let err = text(&bad.stderr);
    assert!(
        err.contains(
            "tests/invalid/unknown_term.fuzz:16:37: error: unknown term `MEDIUM` for input `dax`"
        ),
        "{err}"
    );
    assert!(err.contains("did you mean `MED`?"), "{err}");
    let missing = flexnav(&["check", "no/such/file.fuzz"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(text(&missing.stderr).contains("no/such/file.fuzz: error: cannot read"));
    let warn = flexnav(&["check", "tests/invalid/warnings_only.fuzz"]);
    assert_eq!(warn.status.code(), Some(0));
    assert!(text(&warn.stderr).contains("warning: input `unused` is not used by any rule"));
}

#[test]
fn eval_set_prints_one_line_per_output() {
    let out = flexnav(&[
        "eval",
        "rulesets/flexnav.fuzz",
        "--set",
        "omega_t=0",
        "--set",
        "dax=0",
        "--set",
        "day=0",
        "--set",
        "ae=0",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0].starts_with("phi_tau=") && lines[1].starts_with("theta_tau="));
    let missing = flexnav(&["eval", "rulesets/flexnav.fuzz", "--set", "omega_t=0"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(text(&missing.stderr).contains("dax, day, ae"));
    let typo = flexnav(&["eval", "rulesets/flexnav.fuzz", "--set", "omega=0"]);
    assert!(text(&typo.stderr).contains("did you mean `omega_t`?"));
}

#[test]
fn eval_trace_lists_rules() {
    let out = flexnav(&[
        "eval",
        "rulesets/flexnav.fuzz",
        "--set",
        "omega_t=1",
        "--set",
        "dax=0",
        "--set",
        "day=0",
        "--set",
        "ae=0",
        "--trace",
    ]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("R5=1") && stdout.contains("R1=0") && stdout.contains("phi_tau.ACCEL=1"),
        "{stdout}"
    );
    // The rule viewer's view: each input term's degree, each rule by its text.
    assert!(
        stdout.contains("# omega_t = 1\nomega_t.SLOW=1\nomega_t.MED=0\n"),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "R1=0  # R1: if omega_t is not SLOW then phi_tau is GYRO and theta_tau is GYRO\n"
        ),
        "{stdout}"
    );
}

#[test]
fn eval_csv_round_trips_numbers() {
    let input = "dax,omega_t,day,ae\n0,0,0,0\n0.4,1,0.02,0.03\n0,3.5,0.25,0.1\n";
    let out = flexnav_stdin(&["eval", "rulesets/flexnav.fuzz", "--csv", "-"], input);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    assert_eq!(lines.next(), Some("dax,omega_t,day,ae,phi_tau,theta_tau"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3);
    // Every printed output parses back to exactly what --set computes.
    for row in &rows {
        let cells: Vec<&str> = row.split(',').collect();
        let set = flexnav(&[
            "eval",
            "rulesets/flexnav.fuzz",
            "--set",
            &format!("dax={}", cells[0]),
            "--set",
            &format!("omega_t={}", cells[1]),
            "--set",
            &format!("day={}", cells[2]),
            "--set",
            &format!("ae={}", cells[3]),
        ]);
        let expected: Vec<f64> = text(&set.stdout)
            .lines()
            .map(|l| l.split('=').nth(1).expect("value").parse().expect("number"))
            .collect();
        let got: Vec<f64> = cells[4..]
            .iter()
            .map(|c| c.parse().expect("number"))
            .collect();
        assert_eq!(got, expected);
    }
}

#[test]
fn eval_csv_reports_bad_cells_with_line_and_column() {
    let out = flexnav_stdin(
        &["eval", "rulesets/flexnav.fuzz", "--csv", "-"],
        "omega_t,dax,day,ae\n0,0,0,0\n1,x,0,0\n",
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("<stdin>:3: error: column `dax`: `x` is not a number"),
        "{}",
        text(&out.stderr)
    );
    let unknown = flexnav_stdin(
        &["eval", "rulesets/flexnav.fuzz", "--csv", "-"],
        "omega_t,dx,day,ae\n",
    );
    assert_eq!(unknown.status.code(), Some(1));
    assert!(
        text(&unknown.stderr).contains("no column for input `dax` (is `dx` it, misspelt?)"),
        "{}",
        text(&unknown.stderr)
    );
}

/// Only the first of two columns of one name was read, and the other
/// passed through unread, in silence (found by the bad-input campaign,
/// F13).
#[test]
fn eval_csv_refuses_a_column_named_twice_naming_both_positions() {
    for header in ["omega_t,dax,day,ae,dax", "omega_t,dax,day,ae,note,note"] {
        let out = flexnav_stdin(
            &["eval", "rulesets/flexnav.fuzz", "--csv", "-"],
            &format!("{header}\n0,0,0,0,0,0\n"),
        );
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        let names: Vec<&str> = header.split(',').collect();
        let second = names.len();
        let name = names[second - 1];
        let first = names.iter().position(|n| *n == name).expect("named") + 1;
        let want = format!(
            "<stdin>:1: error: duplicate column: `{name}` is both column {first} and column {second}"
        );
        assert!(err.contains(&want), "{err}\nwanted {want}");
        assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    }
}

#[test]
fn nan_outputs_print_as_nan() {
    let out = flexnav(&[
        "eval",
        "rulesets/examples/chained_dimmer.fuzz",
        "--set",
        "ambient=0",
    ]);
    assert!(
        text(&out.stdout).contains("power=nan"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn surface_prints_a_full_grid_and_svg() {
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("s.svg");
    let out = flexnav(&[
        "surface",
        "rulesets/flexnav.fuzz",
        "--x",
        "omega_t",
        "--y",
        "ae",
        "--output",
        "phi_tau",
        "--steps",
        "5",
        "--svg",
        svg.to_str().expect("path"),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert_eq!(stdout.lines().next(), Some("omega_t,ae,phi_tau"));
    assert_eq!(stdout.lines().count(), 1 + 25);
    assert!(std::fs::read_to_string(&svg)
        .expect("svg")
        .starts_with("<svg"));
}

#[test]
fn fmt_check_and_rewrite() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("messy.fuzz");
    std::fs::copy(root().join("tests/format/messy.fuzz"), &path).expect("copy");
    let p = path.to_str().expect("path");
    assert_eq!(flexnav(&["fmt", "--check", p]).status.code(), Some(1));
    assert_eq!(flexnav(&["fmt", p]).status.code(), Some(0));
    assert_eq!(flexnav(&["fmt", "--check", p]).status.code(), Some(0));
    assert_eq!(
        flexnav(&["fmt", "--check", "rulesets/flexnav.fuzz"])
            .status
            .code(),
        Some(0)
    );
}

#[test]
fn bench_reports_nanoseconds() {
    let out = flexnav(&["bench", "rulesets/flexnav.fuzz", "--evals", "2000"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("ns per evaluation"));
}

#[test]
fn fll_and_fcl_files_work_everywhere() {
    let out = flexnav_stdin(
        &["eval", "tests/fixtures/fll/sugeno.fll", "--csv", "-"],
        "a,b\n0.5,0.25\n1,-1\n",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout).lines().next(), Some("a,b,avg,sum"));
    assert_eq!(
        flexnav(&["check", "tests/fixtures/fcl/tipper.fcl"])
            .status
            .code(),
        Some(0)
    );
    let import = flexnav(&["import", "tests/fixtures/fcl/tipper.fcl"]);
    assert!(text(&import.stdout)
        .contains("rules No1 (and: min, or: max, implication: min, aggregation: max)"));
    let export = flexnav(&["export", "rulesets/examples/tipper.fuzz", "--to", "fll"]);
    assert_eq!(export.status.code(), Some(0), "{}", text(&export.stderr));
    assert!(text(&export.stdout).contains("defuzzifier: Centroid 200"));
    let refused = flexnav(&["export", "rulesets/flexnav.fuzz", "--to", "fll"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(text(&refused.stderr).contains("--resolution"));
    let conformance = flexnav(&["conformance", "tests/fixtures"]);
    assert_eq!(
        conformance.status.code(),
        Some(0),
        "{}",
        text(&conformance.stdout)
    );
    let summary = text(&conformance.stdout)
        .lines()
        .last()
        .unwrap_or("")
        .to_string();
    let (passed, total) = summary
        .trim_end_matches(" engines match")
        .split_once('/')
        .expect("n/m");
    assert_eq!(passed, total, "{summary}");
    assert!(total.parse::<usize>().expect("count") >= 6);
}

fn simulated(args: &[&str]) -> String {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    let out = flexnav(&all);
    assert!(out.status.success(), "{}", text(&out.stderr));
    text(&out.stdout)
}

#[test]
fn simulate_piped_into_run_prints_the_json_summary() {
    let log = simulated(&["--scenario", "ramp-3", "--seed", "9", "--platform", "rigid"]);
    assert!(
        log.starts_with("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist"),
        "{}",
        &log[..80]
    );
    let out = flexnav_stdin(
        &[
            "run",
            "-",
            "--robot",
            "robots/rigid-4wd.toml",
            "--summary",
            "json",
        ],
        &log,
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for key in [
        "samples",
        "duration_s",
        "distance_m",
        "final",
        "rows_rejected",
        "reloads",
    ] {
        assert!(json.get(key).is_some(), "{key} missing: {json}");
    }
    for key in [
        "return_error",
        "error_pct_of_distance",
        "tilt_rmse_deg",
        "heading_rmse_deg",
    ] {
        assert!(json[key].is_object() || json[key].is_f64(), "{key}: {json}");
    }
    assert_eq!(
        json["samples"].as_u64(),
        Some(log.lines().count() as u64 - 1)
    );
    assert_eq!(json["rows_rejected"].as_u64(), Some(0));
}

#[test]
fn run_writes_the_trajectory_csv() {
    let log = simulated(&["--scenario", "pitch-in-place", "--seed", "2"]);
    let out = flexnav_stdin(&["run", "-", "-o", "-", "--mode", "complementary"], &log);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let traj = text(&out.stdout);
    let mut lines = traj.lines();
    assert_eq!(
        lines.next(),
        Some("t,x,y,z,roll,pitch,yaw,terrain_pitch,phi_tau,theta_tau,dist,generation")
    );
    let rows: Vec<&str> = lines.take_while(|l| !l.starts_with("samples")).collect();
    assert_eq!(rows.len(), log.lines().count() - 1);
    assert!(rows
        .iter()
        .all(|r| r.split(',').count() == 12 && r.ends_with(",1")));
}

#[test]
fn run_reports_bad_rows_on_stderr_and_counts_them() {
    let log = simulated(&["--scenario", "ramp-3", "--seed", "1"]);
    let mut lines: Vec<String> = log.lines().map(str::to_string).collect();
    lines[2] = lines[2].replacen(',', ",oops", 1);
    lines.insert(10, lines[9].clone());
    let out = flexnav_stdin(
        &["run", "-", "--summary", "json"],
        &(lines.join("\n") + "\n"),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    // Line and byte column of the cell, as every diagnostic: the first
    // cell (`t`) and its comma come before `gyro_x`.
    let t_width = lines[2].split(',').next().expect("t cell").len();
    let at = format!("<stdin>:3:{}: warning: column `gyro_x`", t_width + 2);
    assert!(err.contains(&at), "{err}");
    assert!(
        err.contains("<stdin>:11: warning: column `t`: time"),
        "{err}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(json["rows_rejected"].as_u64(), Some(2));
    let strict = flexnav_stdin(&["run", "-", "--strict"], &(lines.join("\n") + "\n"));
    assert_eq!(strict.status.code(), Some(1), "{}", text(&strict.stderr));
    assert!(
        text(&strict.stderr).contains(&at.replace("warning", "error")),
        "{}",
        text(&strict.stderr)
    );
}

#[test]
fn an_imu_only_log_needs_the_imu_ruleset() {
    let log = simulated(&["--scenario", "pitch-in-place", "--seed", "4"]);
    let imu_only: String = log
        .lines()
        .map(|l| l.split(',').take(7).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let refused = flexnav_stdin(&["run", "-", "--rules", "rulesets/flexnav.fuzz"], &imu_only);
    assert_eq!(refused.status.code(), Some(1));
    assert!(
        text(&refused.stderr).contains("rulesets/flexnav-imu.fuzz"),
        "{}",
        text(&refused.stderr)
    );
    let ok = flexnav_stdin(
        &[
            "run",
            "-",
            "--rules",
            "rulesets/flexnav-imu.fuzz",
            "--summary",
            "json",
        ],
        &imu_only,
    );
    assert!(ok.status.success(), "{}", text(&ok.stderr));
}

#[test]
fn a_ruleset_that_does_not_fit_says_what_is_missing() {
    let out = flexnav_stdin(
        &["run", "-", "--rules", "rulesets/examples/tipper.fuzz"],
        "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y\n0,0,0,0,0,0\n",
    );
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("input `service` is not one the navigator feeds")
            && err.contains("no output `phi_tau`"),
        "{err}"
    );
}

#[test]
fn simulate_refuses_an_unknown_scenario() {
    let out = flexnav(&["simulate", "--scenario", "moon"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("scenarios are carpet, asphalt"),
        "{}",
        text(&out.stderr)
    );
}

/// Lines from a child's pipe, as they come.
fn lines_of(pipe: impl std::io::Read + Send + 'static) -> std::sync::mpsc::Receiver<String> {
    use std::io::BufRead;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(pipe).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits (generously: a loaded CI machine is slow) for a line matching `want`.
fn wait_for(rx: &std::sync::mpsc::Receiver<String>, want: impl Fn(&str) -> bool) -> String {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(line) if want(&line) => return line,
            Ok(_) => {}
            Err(e) => panic!("no matching line before the timeout: {e}"),
        }
    }
}

#[test]
fn run_watch_reloads_an_edited_ruleset_while_it_streams() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("my.fuzz");
    let original = std::fs::read_to_string(root().join("rulesets/flexnav.fuzz")).unwrap();
    std::fs::write(&rules, &original).unwrap();
    let log = simulated(&["--scenario", "carpet", "--seed", "3"]);
    let args = ["run", "-", "--watch", "--realtime", "-o", "-", "--rules"];
    let args = args.iter().map(OsStr::new).chain([rules.as_os_str()]);
    let (mut child, _writer) = spawn_streaming(args, &log);
    let out = lines_of(child.stdout.take().unwrap());
    let err = lines_of(child.stderr.take().unwrap());
    wait_for(&out, |l| l.ends_with(",1") && !l.starts_with("t,"));
    // Save as an editor does: a temporary file renamed over the original.
    let tmp = dir.path().join(".my.fuzz.swp");
    std::fs::write(
        &tmp,
        original.replace(
            "SLOW = trapezoid(0, 0, 2, 5)",
            "SLOW = trapezoid(0, 0, 2, 6)",
        ),
    )
    .unwrap();
    std::fs::rename(&tmp, &rules).unwrap();
    let line = wait_for(&err, |l| l.starts_with("reloaded"));
    assert!(
        line.contains("my.fuzz: generation 2 (compiled in"),
        "{line}"
    );
    wait_for(&out, |l| l.ends_with(",2"));
    std::fs::write(
        &rules,
        original.replace("omega_t is not SLOW", "omega_t is not SLUW"),
    )
    .unwrap();
    let kept = wait_for(&err, |l| l.contains("keeping generation"));
    assert!(
        kept.ends_with("edit rejected, keeping generation 2"),
        "{kept}"
    );
    child.kill().expect("kill");
    let _ = child.wait();
}

/// Runs a one-row log with the shipped Table II after `edit`; returns the
/// exit code and stderr.
fn run_with_edited_table_ii(edit: impl Fn(&str) -> String) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = dir.path().join("edited.fuzz");
    let shipped = std::fs::read_to_string(root().join("rulesets/flexnav.fuzz")).unwrap();
    let edited = edit(&shipped);
    assert_ne!(shipped, edited, "the edit must change the ruleset");
    std::fs::write(&rules, edited).unwrap();
    let out = flexnav_stdin(
        &["run", "-", "--rules", rules.to_str().unwrap()],
        "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,odo_dist\n0,0,0,0,0,0,0\n",
    );
    (out.status.code(), text(&out.stderr))
}

#[test]
fn a_ruleset_whose_gain_range_is_not_a_gain_is_refused() {
    let (code, err) = run_with_edited_table_ii(|s| {
        s.replace(
            "output theta_tau \"pitch blending gain, 0 = gyro only\" [0, 0.02] 1",
            "output theta_tau \"pitch blending gain, 0 = gyro only\" [0, 2] 1",
        )
    });
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("output `theta_tau` ranges over [0, 2]"),
        "{err}"
    );
}

#[test]
fn a_ruleset_with_an_input_the_navigator_does_not_feed_is_refused() {
    let (code, err) = run_with_edited_table_ii(|s| {
        s.replacen(
            "input omega_t",
            "input speed [0, 2] m/s\n  FAST = ramp(0.5, 1)\n\ninput omega_t",
            1,
        )
    });
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("input `speed` is not one the navigator feeds"),
        "{err}"
    );
}

#[test]
fn calibrate_ir_solves_and_writes_back_keeping_comments() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = dir.path().join("rock.csv");
    let out = flexnav(&[
        "simulate",
        "--scenario",
        "pitch-in-place",
        "--seed",
        "5",
        "-o",
        log.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let robot = dir.path().join("segway.toml");
    let shipped = std::fs::read_to_string(root().join("robots/segway-rmp.toml")).unwrap();
    std::fs::write(
        &robot,
        shipped.replace(
            "../rulesets/flexnav.fuzz",
            root().join("rulesets/flexnav.fuzz").to_str().unwrap(),
        ),
    )
    .unwrap();
    let out = flexnav(&[
        "calibrate-ir",
        log.to_str().unwrap(),
        "--robot",
        robot.to_str().unwrap(),
        "--write",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report = text(&out.stdout);
    for key in [
        "H_CR  =",
        "H_S   =",
        "R_D   =",
        "F_D   =",
        "residual rear:",
        "condition",
    ] {
        assert!(report.contains(key), "{key}: {report}");
    }
    let written = std::fs::read_to_string(&robot).unwrap();
    assert!(
        written.contains("# height of the axle (centre of rotation) above the ground, m"),
        "{written}"
    );
    let r = flexnav_nav::robot::Robot::from_toml(&written, &robot).expect("still a robot file");
    assert!((r.geometry.R_D - 0.32).abs() < 0.005, "{:?}", r.geometry);
    // A log without pitch excitation is refused, and the file is left alone.
    let flat = dir.path().join("flat.csv");
    let out = flexnav(&[
        "simulate",
        "--scenario",
        "ramp-3",
        "-o",
        flat.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let head: String = std::fs::read_to_string(&flat)
        .unwrap()
        .lines()
        .take(900)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&flat, head).unwrap();
    let out = flexnav(&[
        "calibrate-ir",
        flat.to_str().unwrap(),
        "--robot",
        robot.to_str().unwrap(),
        "--write",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("not enough pitch excitation"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(std::fs::read_to_string(&robot).unwrap(), written);
}

#[test]
fn experiments_json_is_one_array_of_rows() {
    let out = flexnav(&["experiments", "--runs", "1", "--seed", "4", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let rows = rows.as_array().expect("an array");
    assert_eq!(rows.len(), 4 * 2 * 5 + 3 * 3);
    let find = |e: &str, d: Option<&str>, m: &str| {
        rows.iter()
            .find(|r| r["experiment"] == e && r["direction"].as_str() == d && r["method"] == m)
            .unwrap_or_else(|| panic!("{e} {d:?} {m}"))
    };
    let carpet = find("carpet", Some("ccw"), "flexnav");
    assert_eq!(carpet["paper"]["y_e_mm"].as_f64(), Some(305.0));
    assert!(carpet["x_e_mm"].is_f64() && carpet["pct_of_distance"].is_f64() && carpet["runs"] == 1);
    assert!(find("carpet", Some("ccw"), "gyro3d").get("paper").is_none());
    let ramp = find("ramp-6", None, "both");
    assert!(ramp["error_deg"].is_f64() && ramp["direction"].is_null());
    assert_eq!(ramp["paper"]["error_deg"].as_f64(), Some(0.5));
    assert!(find("ramp-laps", Some("cw"), "flexnav_ir")["paper"]["y_e_mm"] == 56.0);
}
