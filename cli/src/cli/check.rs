//! `flexnav check`: every diagnostic of every file, exit 1 if any has errors.

use super::CliError;
use flexnav_engine::load::{load, LoadError};
use std::path::PathBuf;

pub fn run(files: &[PathBuf]) -> Result<u8, CliError> {
    let mut status = 0;
    for path in files {
        match load(path) {
            Ok(loaded) => eprint!("{}", loaded.warnings),
            Err(e @ LoadError::Invalid { .. }) => {
                eprintln!("{e}");
                status = status.max(1);
            }
            Err(e) => {
                eprintln!("{e}");
                status = 2;
            }
        }
    }
    Ok(status)
}
