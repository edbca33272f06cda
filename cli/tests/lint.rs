//! `flexnav lint`: holes in a rule base, found on Table II and on copies
//! with a hole cut into them.

mod support;

use support::{flexnav, text};

fn table_ii() -> String {
    std::fs::read_to_string(support::root().join("rulesets/flexnav.fuzz")).expect("Table II")
}

#[test]
fn table_ii_s_documented_gap_is_found_at_its_output() {
    let out = flexnav(&["lint", "rulesets/flexnav.fuzz"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    // The file's own comment: "With omega_t SLOW, dax MED and ae MED no roll
    // rule fires: trust the gyro."
    let line = stdout
        .lines()
        .find(|l| l.contains("no rule concluding `phi_tau` fires"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.starts_with("rulesets/flexnav.fuzz:"), "{line}");
    assert!(
        stdout.contains("it takes its `no rule fired` value 0"),
        "{stdout}"
    );
}

#[test]
fn a_hole_cut_into_table_ii_is_found_with_its_bounds() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cut = table_ii().replace("MED  = triangle(2, 8, 20)", "MED  = triangle(8, 14, 20)");
    assert_ne!(cut, table_ii());
    let path = dir.path().join("cut.fuzz");
    std::fs::write(&path, cut).expect("write");
    let out = flexnav(&["lint", path.to_str().expect("utf-8")]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    // SLOW ends at 5, MED now starts at 8; the scan samples every 0.06 deg/s
    // (1001 points over [0, 60]), so the first and last bare points are 5.04
    // and 7.98.
    assert!(
        stdout.contains("no term of `omega_t` covers [5.04, 7.98]"),
        "{stdout}"
    );
}

#[test]
fn a_rule_base_without_holes_has_no_findings() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("ok.fuzz");
    std::fs::write(
        &path,
        "system ok\ninput x [0, 10]\n  LOW = ramp(6, 2)\n  HIGH = ramp(2, 6)\noutput y [0, 1]\n  \
         A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  defuzzify centroid\n  no rule fired => 0.5\n\
         rules (aggregation: max)\n  R1: if x is LOW then y is A\n  R2: if x is HIGH then y is B\n",
    )
    .expect("write");
    let out = flexnav(&["lint", path.to_str().expect("utf-8")]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("0 findings in 1 file"), "{stdout}");
}

#[test]
fn with_a_log_a_rule_the_log_never_reaches_is_found_and_the_rules_that_fire_are_not() {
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
    // A term at the very top of the encoder acceleration's range, which a
    // carpet loop at walking speed never reaches, and a rule reading it.
    let edited = table_ii()
        .replace(
            "  HIGH = ramp(0.2, 0.5)",
            "  HIGH = ramp(0.2, 0.5)\n  HUGE = ramp(1.8, 2)",
        )
        .replace(
            "R15: if omega_t is MED and ae is not LOW then phi_tau is GYRO and theta_tau is GYRO\n",
            "R15: if omega_t is MED and ae is not LOW then phi_tau is GYRO and theta_tau is GYRO\n  \
             R16: if ae is HUGE then phi_tau is GYRO\n",
        );
    assert_eq!(edited.matches("R16:").count(), 1, "{edited}");
    let path = dir.path().join("huge.fuzz").display().to_string();
    std::fs::write(&path, &edited).expect("write");
    let args = [
        "lint",
        &path,
        "--log",
        &log,
        "--robot",
        "robots/segway-rmp.toml",
    ];
    let out = flexnav(&args);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    let found = format!("warning: rule R16 never fires over log {log}");
    let line = stdout
        .lines()
        .find(|l| l.contains(&found))
        .unwrap_or_else(|| panic!("{stdout}"));
    // At the rule's own line, with the log named in the hint.
    let row = edited
        .lines()
        .position(|l| l.contains("R16:"))
        .expect("R16")
        + 1;
    assert!(line.starts_with(&format!("{path}:{row}:3: ")), "{line}");
    assert!(
        stdout.contains(&format!(
            "samples the navigator fed the rules from log {log}"
        )),
        "{stdout}"
    );
    // The rules a carpet loop does reach are not reported: R1 (turning),
    // R5 and R6 (driving straight and still, at low acceleration).
    for fires in ["R1", "R5", "R6"] {
        assert!(
            !stdout.contains(&format!("rule {fires} never fires over log")),
            "{fires}: {stdout}"
        );
    }
    // Without the log, the grid alone cannot tell: R16 fires near ae = 2.
    let grid = flexnav(&["lint", &path]);
    assert!(
        !text(&grid.stdout).contains("rule R16 never fires"),
        "{}",
        text(&grid.stdout)
    );
}
