//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod lanes;
pub mod random_engine;

use flexnav_engine::{compile_source, Table};
use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Compiles a file, failing the test with rendered diagnostics if it does not.
pub fn compile_path(path: &Path) -> Table {
    let source = std::fs::read_to_string(path).expect("read rule file");
    compile_text(&source, &path.display().to_string())
}

/// Compiles text, failing the test with rendered diagnostics if it does not.
pub fn compile_text(source: &str, name: &str) -> Table {
    match compile_source(source) {
        Ok(c) => c.table,
        Err(d) => panic!("{}", flexnav_grammar::render(&d, name, source)),
    }
}

/// The shipped Table II ruleset.
pub fn flexnav_source() -> String {
    std::fs::read_to_string(root().join("rulesets/flexnav.fuzz")).expect("read flexnav.fuzz")
}

/// Every shipped ruleset, sorted.
pub fn shipped_rulesets() -> Vec<PathBuf> {
    files_under(&["rulesets"], &["fuzz"])
}

/// Every file below the folders `dirs` (relative to the workspace root,
/// subfolders included) whose extension is one of `extensions`, sorted.
pub fn files_under(dirs: &[&str], extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = dirs.iter().map(|d| root().join(d)).collect();
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("read test folder") {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path
                .extension()
                .is_some_and(|e| extensions.iter().any(|x| e == *x))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}
