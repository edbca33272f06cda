//! `flexnav`: check, format, evaluate and benchmark fuzzy rule files.
//!
//! Exit status: 0 on success, 1 when a rule file or data file has errors
//! (diagnostics on stderr), 2 on usage or I/O errors.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(e.exit_code())
        }
    }
}
