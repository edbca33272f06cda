//! `flexnav check`: every diagnostic of every file, exit 1 if any has errors.

use super::builtin::load_rules;
use super::CliError;
use std::path::PathBuf;

pub fn run(files: &[PathBuf]) -> Result<u8, CliError> {
    let mut status = 0;
    for path in files {
        // A file's warnings are printed as it loads; its errors here.
        if let Err(e) = load_rules(path) {
            eprintln!("{e}");
            status = status.max(e.exit_code());
        }
    }
    Ok(status)
}
