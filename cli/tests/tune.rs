//! `flexnav tune`: a deliberately mistuned breakpoint is recovered on a log
//! the search never saw, only the tuned numbers change in the file, the
//! same seed gives the same file, and bad requests are refused before any
//! replay.

mod support;

use std::path::{Path, PathBuf};
use support::{flexnav, text};

const ROBOT: &str = "robots/rigid-mems.toml";
const WRITTEN: &str = "NEAR = bell(0, 1.5, 1)";
/// A tilt gap of 8 deg counted as "near": the accelerometers pull the tilt
/// through every acceleration, which doubles the tilt error on these logs.
const MISTUNED: &str = "NEAR = bell(0, 8, 1)";

struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Fixture {
        let f = Fixture {
            dir: tempfile::tempdir().expect("tempdir"),
        };
        for seed in ["1", "2"] {
            let log = f.path(&format!("grass{seed}.csv"));
            let out = flexnav(&[
                "simulate",
                "--platform",
                "rigid",
                "--gyro",
                "mems",
                "--scenario",
                "grass",
                "--seed",
                seed,
                "-o",
                &log,
            ]);
            assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        }
        let imu = std::fs::read_to_string(support::root().join("rulesets/flexnav-imu.fuzz"))
            .expect("shipped ruleset");
        assert!(imu.contains(WRITTEN), "the fixture edits this line");
        std::fs::write(f.path("mistuned.fuzz"), imu.replace(WRITTEN, MISTUNED)).expect("write");
        f
    }

    fn path(&self, name: &str) -> String {
        self.dir.path().join(name).display().to_string()
    }

    fn tilt(&self, rules: &str, log: &str) -> f64 {
        let out = flexnav(&[
            "run",
            &self.path(log),
            "--robot",
            ROBOT,
            "--rules",
            rules,
            "--summary",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let summary: serde_json::Value = serde_json::from_slice(&out.stdout).expect("summary JSON");
        summary["tilt_rmse_deg"].as_f64().expect("tilt score")
    }

    fn tune(&self, out: &str, budget: &str) -> std::process::Output {
        flexnav(&[
            "tune",
            &self.path("mistuned.fuzz"),
            "--robot",
            ROBOT,
            "--log",
            &self.path("grass1.csv"),
            "--validate",
            &self.path("grass2.csv"),
            "--terms",
            "tilt_gap.NEAR",
            "--budget",
            budget,
            "--seed",
            "7",
            "-o",
            &self.path(out),
        ])
    }
}

fn shipped() -> String {
    support::root()
        .join("rulesets/flexnav-imu.fuzz")
        .display()
        .to_string()
}

#[test]
fn a_mistuned_breakpoint_is_recovered_on_a_log_the_search_did_not_see() {
    let f = Fixture::new();
    let out = f.tune("tuned.fuzz", "60");
    let report = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{report}{}", text(&out.stderr));
    assert!(report.contains("training tilt (deg)"), "{report}");
    assert!(report.contains("validation tilt (deg)"), "{report}");

    let good = f.tilt(&shipped(), "grass2.csv");
    let bad = f.tilt(&f.path("mistuned.fuzz"), "grass2.csv");
    let tuned = f.tilt(&f.path("tuned.fuzz"), "grass2.csv");
    assert!(bad > good * 1.3, "the mistuning must hurt: {good} vs {bad}");
    let recovered = (bad - tuned) / (bad - good);
    assert!(
        recovered > 0.5,
        "validation tilt {good} (as shipped), {bad} (mistuned), {tuned} (tuned)"
    );

    // Only the tuned line changed; every comment and blank line kept.
    let before = std::fs::read_to_string(f.path("mistuned.fuzz")).expect("read");
    let after = std::fs::read_to_string(f.path("tuned.fuzz")).expect("read");
    let changed: Vec<(&str, &str)> = before
        .lines()
        .zip(after.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(before.lines().count(), after.lines().count());
    assert_eq!(changed.len(), 1, "{changed:?}");
    assert!(changed[0].0.contains(MISTUNED) && changed[0].1.contains("NEAR = bell(0, "));
}

#[test]
fn the_same_seed_writes_the_same_file() {
    let f = Fixture::new();
    for out in ["a.fuzz", "b.fuzz"] {
        let run = f.tune(out, "12");
        assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    }
    let read = |n: &str| std::fs::read_to_string(f.path(n)).expect("read");
    assert_eq!(read("a.fuzz"), read("b.fuzz"));
}

#[test]
fn bad_requests_are_refused_and_nothing_is_written() {
    let f = Fixture::new();
    let mistuned = f.path("mistuned.fuzz");
    let log = f.path("grass1.csv");
    let tune = |extra: &[&str], out: &str| {
        let mut args = vec![
            "tune", &mistuned, "--robot", ROBOT, "--log", &log, "-o", out,
        ];
        args.extend_from_slice(extra);
        flexnav(&args)
    };
    let out_file = f.path("out.fuzz");
    let unknown = tune(&["--terms", "tilt_gap.FAR"], &out_file);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        text(&unknown.stderr).contains("no term `tilt_gap.FAR`"),
        "{}",
        text(&unknown.stderr)
    );

    let malformed = tune(&["--terms", "NEAR"], &out_file);
    assert_eq!(malformed.status.code(), Some(2));
    assert!(text(&malformed.stderr).contains("`NEAR` is not VAR.TERM"));

    let nowhere = Path::new(&f.path("no-such-dir")).join("out.fuzz");
    let unwritable = tune(&[], &nowhere.display().to_string());
    assert_eq!(unwritable.status.code(), Some(2));
    assert!(text(&unwritable.stderr).contains("cannot write there"));

    let none = tune(&["--budget", "0"], &out_file);
    assert_eq!(none.status.code(), Some(2));

    // A track objective on a log without truth positions cannot be scored.
    let no_truth = PathBuf::from(f.path("no-truth.csv"));
    let csv = std::fs::read_to_string(&log).expect("read");
    let stripped = support::drop_columns(&csv, |h| h.starts_with("true_"));
    std::fs::write(&no_truth, stripped).expect("write");
    let out = flexnav(&[
        "tune",
        &mistuned,
        "--robot",
        ROBOT,
        "--log",
        &no_truth.display().to_string(),
        "--objective",
        "track",
        "-o",
        &out_file,
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("no track score"),
        "{}",
        text(&out.stderr)
    );
    assert!(
        !Path::new(&out_file).exists(),
        "nothing written after a refusal"
    );
}
