//! `flexnav conformance DIR`: every X.fll (X.fcl, X.fis) evaluated on its
//! X.fld inputs, rows in order with one state (as fuzzylite ran them), every
//! output compared, and the scalar evaluator held to the batch one's bits
//! on every row.

use super::CliError;
use flexnav_engine::load::FisReading;
use flexnav_nav::conformance::check_model_as;
use std::path::{Path, PathBuf};

/// `reading` is how `.fis` models are read (fuzzylite's, for fuzzylite's tables).
pub fn run(dir: &Path, reading: FisReading) -> Result<u8, CliError> {
    let mut models = Vec::new();
    collect(dir, &mut models)
        .map_err(|e| CliError::Usage(format!("{}: error: {e}", dir.display())))?;
    models.sort();
    if models.is_empty() {
        return Err(CliError::Usage(format!(
            "{}: error: no .fll, .fcl or .fis files with a .fld beside them",
            dir.display()
        )));
    }
    let mut passed = 0;
    for fll in &models {
        let name = fll.strip_prefix(dir).unwrap_or(fll).with_extension("");
        match check_model_as(fll, reading) {
            Ok(r) => {
                let ok = r.passed();
                passed += usize::from(ok);
                outln!(
                    "{} {}: {}/{} rows match, largest error {:.3e}{}{}",
                    if ok { "ok  " } else { "FAIL" },
                    name.display(),
                    r.matched,
                    r.rows,
                    r.largest_error,
                    r.first_mismatch
                        .map(|m| format!("; first mismatch: {m}"))
                        .unwrap_or_default(),
                    r.paths_differ
                        .map(|m| format!("; scalar and batch differ: {m}"))
                        .unwrap_or_default()
                );
            }
            Err(e) => outln!(
                "FAIL {}: {}",
                name.display(),
                e.to_string().lines().next().unwrap_or("")
            ),
        }
    }
    outln!("{passed}/{} engines match", models.len());
    Ok(if passed == models.len() { 0 } else { 1 })
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect(&path, out)?;
        } else if is_model(&path) && path.with_extension("fld").exists() {
            out.push(path);
        }
    }
    Ok(())
}

/// An `.fll`, `.fcl` or `.fis` model (a `*.twin.fll` only serves to compute a table).
fn is_model(path: &Path) -> bool {
    let twin = path.to_string_lossy().ends_with(".twin.fll");
    !twin
        && path
            .extension()
            .is_some_and(|e| e == "fll" || e == "fcl" || e == "fis")
}
