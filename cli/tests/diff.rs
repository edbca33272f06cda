//! `flexnav diff`: edits by name, output movement over the grid, scores on
//! logs, and the exit status a CI job relies on.

mod support;

use support::{flexnav, text};

fn table_ii() -> String {
    std::fs::read_to_string(support::root().join("rulesets/flexnav.fuzz")).expect("Table II")
}

fn write(dir: &tempfile::TempDir, name: &str, body: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, body).expect("write");
    p.display().to_string()
}

#[test]
fn a_file_and_its_formatted_self_differ_in_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let formatted = support::flexnav_stdin(&["fmt", "-"], &table_ii());
    assert_eq!(
        formatted.status.code(),
        Some(0),
        "{}",
        text(&formatted.stderr)
    );
    let new = write(&dir, "formatted.fuzz", &text(&formatted.stdout));
    let out = flexnav(&["diff", "rulesets/flexnav.fuzz", &new]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("changes: none"), "{stdout}");
    assert!(!stdout.contains("MOVED"), "{stdout}");
    // Nor does a copy laid out differently, with a comment of its own.
    let relaid = table_ii()
        .replace("\n\n", "\n\n\n# an expert's note\n")
        .replace("\n  ", "\n      ");
    assert_ne!(relaid, table_ii());
    let other = write(&dir, "relaid.fuzz", &relaid);
    let out = flexnav(&["diff", "rulesets/flexnav.fuzz", &other]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("changes: none"), "{stdout}");
}

#[test]
fn a_moved_breakpoint_is_named_located_and_fails_the_guard() {
    let dir = tempfile::tempdir().expect("tempdir");
    let edited = table_ii().replace(
        "SLOW = trapezoid(0, 0, 2, 5)",
        "SLOW = trapezoid(0, 0, 2, 6)",
    );
    let new = write(&dir, "edited.fuzz", &edited);
    let out = flexnav(&["diff", "rulesets/flexnav.fuzz", &new]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.contains("changed  input omega_t term SLOW"),
        "{stdout}"
    );
    assert!(
        stdout.contains("+ SLOW = trapezoid(0, 0, 2, 6)"),
        "{stdout}"
    );
    // The largest change sits where SLOW's falling edge moved: 5 < omega_t < 6.
    let line = stdout
        .lines()
        .find(|l| l.contains("MOVED phi_tau"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let omega: f64 = line
        .split("omega_t=")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(omega > 5.0 && omega < 6.0, "{line}");
    // A tolerance above the largest change lets it through.
    let loose = flexnav(&["diff", "rulesets/flexnav.fuzz", &new, "--tolerance", "0.01"]);
    assert_eq!(loose.status.code(), Some(0), "{}", text(&loose.stdout));
}

#[test]
fn with_a_log_both_rulesets_are_scored() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = dir.path().join("carpet.csv").display().to_string();
    let sim = flexnav(&[
        "simulate",
        "--scenario",
        "carpet",
        "--seed",
        "2",
        "-o",
        &log,
    ]);
    assert_eq!(sim.status.code(), Some(0), "{}", text(&sim.stderr));
    let edited = table_ii().replace(
        "SLOW = trapezoid(0, 0, 2, 5)",
        "SLOW = trapezoid(0, 0, 2, 6)",
    );
    let new = write(&dir, "edited.fuzz", &edited);
    let args = [
        "diff",
        "rulesets/flexnav.fuzz",
        &new,
        "--log",
        &log,
        "--robot",
        "robots/segway-rmp.toml",
    ];
    let out = flexnav(&args);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("tilt_rmse_deg: old "), "{stdout}");
    assert!(stdout.contains("error_pct_of_distance: old "), "{stdout}");
    // A log needs the robot it was recorded on.
    let no_robot = flexnav(&["diff", "rulesets/flexnav.fuzz", &new, "--log", &log]);
    assert_eq!(no_robot.status.code(), Some(2));
    assert!(text(&no_robot.stderr).contains("--log needs --robot"));
}
