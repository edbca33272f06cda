//! Loading a rule file of any format (`.fuzz`, `.fll`, `.fcl`, by
//! extension) into a compiled table, with its diagnostics rendered against
//! the file's own text. Besides the watcher in `live.rs`, this is the only
//! place the engine touches the file system.

use crate::Table;
use flexnav_grammar::Diagnostic;
use std::fmt;
use std::path::{Path, PathBuf};

/// A rule file that compiled.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The table.
    pub table: Table,
    /// Rendered warnings (empty if none).
    pub warnings: String,
    /// The source text.
    pub source: String,
}

/// Why a rule file could not be used.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read.
    Io {
        /// Which file.
        path: PathBuf,
        /// What the OS said.
        error: std::io::Error,
    },
    /// The file has errors; `rendered` holds every diagnostic, rustc style.
    Invalid {
        /// Which file.
        path: PathBuf,
        /// The diagnostics.
        diagnostics: Vec<Diagnostic>,
        /// The diagnostics rendered against the source.
        rendered: String,
    },
}

impl LoadError {
    /// Exit status for the command line: 1 for a bad file, 2 for I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            LoadError::Io { .. } => 2,
            LoadError::Invalid { .. } => 1,
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::Io { path, error } => {
                write!(f, "{}: error: cannot read: {error}", path.display())
            }
            LoadError::Invalid { rendered, .. } => write!(f, "{}", rendered.trim_end()),
        }
    }
}

impl std::error::Error for LoadError {}

/// Reads and compiles a rule file.
pub fn load(path: &Path) -> Result<Loaded, LoadError> {
    let source = std::fs::read_to_string(path).map_err(|error| LoadError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    compile_text(path, source)
}

/// The rule-file formats, chosen by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.fuzz`, this project's language.
    Fuzz,
    /// `.fll`, fuzzylite's language.
    Fll,
    /// `.fcl`, IEC 61131-7 Fuzzy Control Language.
    Fcl,
}

impl Format {
    /// The format of a path, by extension (anything else is `.fuzz`).
    pub fn of(path: &Path) -> Format {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("fll") => Format::Fll,
            Some("fcl") => Format::Fcl,
            _ => Format::Fuzz,
        }
    }
}

/// Parses rule text in the given format into the `.fuzz` syntax tree.
pub fn parse(format: Format, source: &str) -> Result<flexnav_grammar::ast::File, Vec<Diagnostic>> {
    match format {
        Format::Fuzz => flexnav_grammar::parse(source),
        Format::Fll => flexnav_grammar::import_fll(source),
        Format::Fcl => flexnav_grammar::import_fcl(source),
    }
}

/// Compiles rule text that came from `path` (its extension picks the format).
pub fn compile_text(path: &Path, source: String) -> Result<Loaded, LoadError> {
    let name = path.display().to_string();
    let compiled = parse(Format::of(path), &source).and_then(|file| crate::compile_file(&file));
    match compiled {
        Ok(compiled) => Ok(Loaded {
            warnings: flexnav_grammar::render(&compiled.warnings, &name, &source),
            table: compiled.table,
            source,
        }),
        Err(diagnostics) => Err(LoadError::Invalid {
            rendered: flexnav_grammar::render(&diagnostics, &name, &source),
            path: path.to_path_buf(),
            diagnostics,
        }),
    }
}
