//! `flexnav check`: every diagnostic of every file, exit 1 if any has errors.

use super::CliError;
use flexnav_engine::load::{load_as, FisReading, Format, LoadError};
use std::path::PathBuf;

/// `reading` is how `.fis` files are read.
pub fn run(files: &[PathBuf], reading: FisReading) -> Result<u8, CliError> {
    let mut status = 0;
    for path in files {
        match load_as(path, Format::of(path).with_fis_reading(reading)) {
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
