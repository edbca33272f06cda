//! What each fuzz target does with its input, kept apart from the
//! `fuzz_targets/` entry points so the stable test suite can replay every
//! saved crash through exactly the same code (`tests/fuzz_regressions.rs`
//! includes this file). Every function here returns normally on any input
//! the library rejects with an error; a panic is a finding.

#![deny(missing_docs)]

mod fis;
mod nav;
mod rules;

pub use fis::fis;
pub use nav::{log_reader, log_rows, robot, trajectory_row};
pub use rules::{fcl, fll, formula, fuzz_source, round_trip};

/// A target's work on one input.
pub type Target = fn(&[u8]);

/// The targets by name, as `fuzz/run.sh` and the regression folders name them.
pub const TARGETS: &[(&str, Target)] = &[
    ("fuzz_source", fuzz_source),
    ("fll", fll),
    ("fcl", fcl),
    ("fis", fis),
    ("formula", formula),
    ("log_reader", log_reader),
    ("log_rows", log_rows),
    ("robot", robot),
    ("round_trip", round_trip),
    ("trajectory_row", trajectory_row),
];
