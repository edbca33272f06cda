//! `flexnav check`: every diagnostic of every file, exit 1 if any has errors.

use super::CliError;
use flexnav_engine::load::FisReading;
use std::path::PathBuf;

/// `reading` is how `.fis` files are read. A file's warnings are printed
/// as it loads, its errors by [`super::each_file`], which goes on to the
/// next.
pub fn run(files: &[PathBuf], reading: FisReading) -> Result<u8, CliError> {
    Ok(super::each_file(files, |path| {
        super::builtin::load_rules_as(path, reading).map(|_| 0)
    }))
}
