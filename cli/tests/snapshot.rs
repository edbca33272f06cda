//! `flexnav snapshot`: a shipped ruleset's snapshot checks clean, an edit
//! is reported where it moved an output, `--accept` takes it, a log whose
//! scores move is named, and a malformed file names its line.

mod support;

use std::path::Path;
use support::{flexnav, text};

fn table_ii() -> String {
    std::fs::read_to_string(support::root().join("rulesets/flexnav.fuzz")).expect("Table II")
}

fn path(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Writes `body` to `dir/name`, returns the path.
fn write(dir: &Path, name: &str, body: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, body).expect("write");
    path(&p).to_string()
}

fn check(snap: &str) -> (Option<i32>, String) {
    let out = flexnav(&["snapshot", "--check", snap]);
    (
        out.status.code(),
        format!("{}{}", text(&out.stdout), text(&out.stderr)),
    )
}

fn simulate(log: &str, seed: &str) {
    let sim = flexnav(&[
        "simulate",
        "--scenario",
        "carpet",
        "--seed",
        seed,
        "-o",
        log,
    ]);
    assert_eq!(sim.status.code(), Some(0), "{}", text(&sim.stderr));
}

#[test]
fn a_shipped_ruleset_s_snapshot_checks_clean() {
    let dir = tempfile::tempdir().expect("tempdir");
    let snap = dir.path().join("imu.snap");
    let out = flexnav(&["snapshot", "rulesets/flexnav-imu.fuzz", "-o", path(&snap)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let body = std::fs::read_to_string(&snap).expect("written");
    assert!(body.starts_with("flexnav-snapshot 1\n"), "{body}");
    // The ruleset is named relative to the snapshot's folder.
    let line = body
        .lines()
        .find(|l| l.starts_with("ruleset fnv1a64:"))
        .unwrap_or_else(|| panic!("{body}"));
    let named = line.splitn(3, ' ').nth(2).expect("a path");
    assert!(named.ends_with("rulesets/flexnav-imu.fuzz"), "{line}");
    assert!(dir.path().join(named).is_file(), "{line}");
    assert!(body.contains("\nslice phi_tau omega_t af\n"), "{body}");
    let (code, said) = check(path(&snap));
    assert_eq!(code, Some(0), "{said}");
    assert!(
        said.contains("nothing moved beyond the tolerance"),
        "{said}"
    );
    // Without -o the same snapshot goes to stdout, paths from here.
    let out = flexnav(&["snapshot", "rulesets/flexnav-imu.fuzz"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains(" rulesets/flexnav-imu.fuzz\n"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn a_moved_breakpoint_is_named_with_its_output_and_point_until_accepted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = write(dir.path(), "t2.fuzz", &table_ii());
    let snap = path(&dir.path().join("t2.snap")).to_string();
    let out = flexnav(&["snapshot", &rules, "-o", &snap]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // A comment above the rules changes the text, not what it computes
    // (the findings below it move down a line: still no change).
    write(
        dir.path(),
        "t2.fuzz",
        &table_ii().replace("rules table_ii", "# an expert's note\nrules table_ii"),
    );
    let (code, said) = check(&snap);
    assert_eq!(code, Some(0), "{said}");
    assert!(said.contains("the text of t2.fuzz changed"), "{said}");
    let edited = table_ii().replace(
        "SLOW = trapezoid(0, 0, 2, 5)",
        "SLOW = trapezoid(0, 0, 2, 6)",
    );
    assert_ne!(edited, table_ii());
    write(dir.path(), "t2.fuzz", &edited);
    let (code, said) = check(&snap);
    assert_eq!(code, Some(1), "{said}");
    let line = said
        .lines()
        .find(|l| l.contains("phi_tau over (omega_t, dax): "))
        .unwrap_or_else(|| panic!("{said}"));
    // SLOW changed only on 2 < omega_t < 6, so that is where it moved.
    let omega: f64 = line
        .split("most at omega_t=")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(omega > 2.0 && omega < 6.0, "{line}");
    assert!(line.contains(": old ") && line.contains(", new "), "{line}");
    let out = flexnav(&["snapshot", "--check", &snap, "--accept"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let (code, said) = check(&snap);
    assert_eq!(code, Some(0), "{said}");
}

#[test]
fn a_log_whose_score_moves_is_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = path(&dir.path().join("carpet.csv")).to_string();
    simulate(&log, "2");
    let snap = path(&dir.path().join("t2.snap")).to_string();
    let args = [
        "snapshot",
        "rulesets/flexnav.fuzz",
        "--log",
        &log,
        "--robot",
        "robots/segway-rmp.toml",
        "-o",
        &snap,
    ];
    let out = flexnav(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let body = std::fs::read_to_string(&snap).expect("written");
    assert!(
        body.contains("\nlog carpet.csv\nscore tilt_rmse_deg "),
        "{body}"
    );
    assert_eq!(check(&snap).0, Some(0));
    // Another drive under the same name: the rules are the same, the scores not.
    simulate(&log, "3");
    let (code, said) = check(&snap);
    assert_eq!(code, Some(1), "{said}");
    assert!(
        said.contains("log carpet.csv: tilt_rmse_deg moved: old "),
        "{said}"
    );
    assert!(!said.contains(" points moved"), "{said}");
}

#[test]
fn a_malformed_line_is_named_with_what_was_expected() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rules = write(dir.path(), "t2.fuzz", &table_ii());
    let snap = path(&dir.path().join("t2.snap")).to_string();
    let out = flexnav(&["snapshot", &rules, "-o", &snap, "--steps", "5"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let body = std::fs::read_to_string(&snap).expect("written");
    let row = body
        .lines()
        .position(|l| l.starts_with("y "))
        .expect("a row");
    let mut lines: Vec<String> = body.lines().map(String::from).collect();
    let (at, values) = lines[row].split_once(": ").expect("y Y: values");
    let rest = values.split_once(' ').expect("several values").1;
    lines[row] = format!("{at}: oops {rest}");
    std::fs::write(&snap, lines.join("\n") + "\n").expect("write");
    let (code, said) = check(&snap);
    assert_eq!(code, Some(1), "{said}");
    assert!(
        said.contains(&format!(
            "{snap}:{}: error: expected a number (an output value), found `oops`",
            row + 1
        )),
        "{said}"
    );
    // A file cut short says what it still expected.
    let cut: String = body.lines().take(row).map(|l| format!("{l}\n")).collect();
    std::fs::write(&snap, cut).expect("write");
    let (code, said) = check(&snap);
    assert_eq!(code, Some(1), "{said}");
    assert!(said.contains("found the end of the file"), "{said}");
    // An unreadable one is an I/O error.
    let missing = path(&dir.path().join("none.snap")).to_string();
    assert_eq!(check(&missing).0, Some(2));
}
