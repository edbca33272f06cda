//! Every input a fuzz target ever crashed on, replayed on stable through the
//! target's own code (`fuzz/src/`, included here), so a fixed crash stays
//! fixed without a nightly toolchain. Cases live in
//! `tests/fixtures/fuzz-regressions/<target>/`; a `known/` subfolder holds
//! cases not fixed yet, which are skipped. The repository's own rule files,
//! robots and a generated log go through the same targets, so the harness
//! itself is exercised even while no case is kept.

mod common;
#[path = "../fuzz/src/lib.rs"]
mod harness;

use common::root;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// Files directly in `dir` (not in subfolders such as `known/`).
fn files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// Runs `target` on each file, collecting the ones that panic.
fn replay(target: &str, run: fn(&[u8]), files: &[PathBuf], failed: &mut Vec<String>) {
    for f in files {
        let data = std::fs::read(f).expect("read case");
        if catch_unwind(AssertUnwindSafe(|| run(&data))).is_err() {
            failed.push(format!("{target}: {}", f.display()));
        }
    }
}

fn target(name: &str) -> fn(&[u8]) {
    harness::TARGETS
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no target {name}"))
        .1
}

#[test]
fn every_kept_crash_replays_without_a_panic() {
    let dir = root().join("tests/fixtures/fuzz-regressions");
    let mut failed = Vec::new();
    for (name, run) in harness::TARGETS {
        replay(name, *run, &files_in(&dir.join(name)), &mut failed);
    }
    assert!(failed.is_empty(), "panicked:\n{}", failed.join("\n"));
}

#[test]
fn regression_folders_name_targets() {
    let dir = root().join("tests/fixtures/fuzz-regressions");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    for e in entries {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        if name.ends_with(".md") {
            continue;
        }
        assert!(
            harness::TARGETS.iter().any(|(n, _)| *n == name),
            "{name} in {} is not a fuzz target",
            dir.display()
        );
    }
}

fn seeds(ext: &str) -> Vec<PathBuf> {
    let out = common::files_under(&["tests/fixtures", "rulesets", "robots"], &[ext]);
    assert!(!out.is_empty(), "no .{ext} seeds");
    out
}

#[test]
fn the_repositorys_own_files_pass_every_target() {
    let mut failed = Vec::new();
    for (name, ext) in [
        ("fuzz_source", "fuzz"),
        ("round_trip", "fuzz"),
        ("fll", "fll"),
        ("fcl", "fcl"),
        ("fis", "fis"),
        ("robot", "toml"),
    ] {
        replay(name, target(name), &seeds(ext), &mut failed);
    }
    assert!(failed.is_empty(), "panicked:\n{}", failed.join("\n"));
}

#[test]
fn formulas_and_a_log_pass_their_targets() {
    for f in ["x", "1 - abs(x - 5) / 5", "sin(x) * b", "1 / (x - 5)"] {
        harness::formula(f.as_bytes());
    }
    let mut log = String::from("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist\n");
    for i in 0..300 {
        let t = f64::from(i) * 0.01;
        log.push_str(&format!("{t},0.001,0,0.1,0.01,0,9.81,{}\n", t * 0.3));
    }
    harness::log_reader(log.as_bytes());
    harness::log_rows(log.as_bytes());
    harness::log_rows(b"t,\"x\"\r\n1,\"2\n3\"\r\n\n4,5");
}

#[test]
fn trajectory_rows_pass_their_target() {
    // Plain numbers, with and without truth; one that needs its exponent
    // written out; a NaN, which refuses the row.
    let row = |numbers: &[f64]| -> Vec<u8> {
        numbers
            .iter()
            .flat_map(|n| n.to_bits().to_le_bytes())
            .collect()
    };
    let plain: Vec<f64> = (0..17)
        .map(|k| (f64::from(k) - 8.0) * 0.123_456_789)
        .collect();
    harness::trajectory_row(&row(&plain[..11]));
    harness::trajectory_row(&row(&plain));
    let mut wide = plain.clone();
    (wide[3], wide[14]) = (1.5e-7, 1e20);
    harness::trajectory_row(&row(&wide));
    wide[5] = f64::NAN;
    harness::trajectory_row(&row(&wide));
    harness::trajectory_row(&[]);
}
