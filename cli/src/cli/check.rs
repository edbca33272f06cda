//! `flexnav check`: every diagnostic of every file, exit 1 if any has errors.

use super::CliError;
use flexnav_engine::load::FisReading;
use std::path::PathBuf;

/// `reading` is how `.fis` files are read.
pub fn run(files: &[PathBuf], reading: FisReading) -> Result<u8, CliError> {
    let mut status = 0;
    for path in files {
        // A file's warnings are printed as it loads; its errors here.
        if let Err(e) = super::builtin::load_rules_as(path, reading) {
            eprintln!("{e}");
            status = status.max(e.exit_code());
        }
    }
    Ok(status)
}
