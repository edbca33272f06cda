//! Loading a rule file of any format (`.fuzz`, `.fll`, `.fcl`, `.fis`, by
//! extension) into a compiled table, with its diagnostics rendered against
//! the file's own text. Besides the watcher in `live.rs`, this is the only
//! place the engine touches the file system.

use crate::Table;
use flexnav_grammar::Diagnostic;
pub use flexnav_grammar::FisReading;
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
    /// The file is not UTF-8 text.
    NotText {
        /// Which file.
        path: PathBuf,
        /// Where it stops being text.
        error: flexnav_grammar::text::NotText,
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
            LoadError::NotText { .. } => 1,
            LoadError::Invalid { .. } => 1,
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::NotText { path, error } => write!(f, "{}:{error}", path.display()),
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
    compile_text(path, read(path)?)
}

/// [`load`] in a chosen format (a `.fis` file read as fuzzylite does, say).
pub fn load_as(path: &Path, format: Format) -> Result<Loaded, LoadError> {
    compile_text_as(path, read(path)?, format)
}

/// A rule file's text; one that is not UTF-8 is a wrong file, named at
/// its first byte that is not, not one that cannot be read.
fn read(path: &Path) -> Result<String, LoadError> {
    flexnav_grammar::text::read(path).map_err(|e| match e {
        flexnav_grammar::text::ReadError::Io(error) => LoadError::Io {
            path: path.to_path_buf(),
            error,
        },
        flexnav_grammar::text::ReadError::NotText(error) => LoadError::NotText {
            path: path.to_path_buf(),
            error,
        },
    })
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
    /// `.fis`, MATLAB's Fuzzy Inference System, in one of its two readings.
    Fis(FisReading),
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
            Some("fis") => Format::Fis(FisReading::Matlab),
            _ => Format::Fuzz,
        }
    }

    /// The same format, a `.fis` one read in `reading` (others unchanged).
    pub fn with_fis_reading(self, reading: FisReading) -> Format {
        match self {
            Format::Fis(_) => Format::Fis(reading),
            other => other,
        }
    }
}

/// Parses rule text in the given format into the `.fuzz` syntax tree. An
/// importer's warnings (only the FIS one has any) are left out; see
/// [`parse_warned`].
pub fn parse(format: Format, source: &str) -> Result<flexnav_grammar::ast::File, Vec<Diagnostic>> {
    parse_warned(format, source).map(|(file, _)| file)
}

/// [`parse`], with the importer's warnings.
pub fn parse_warned(
    format: Format,
    source: &str,
) -> Result<(flexnav_grammar::ast::File, Vec<Diagnostic>), Vec<Diagnostic>> {
    match format {
        Format::Fuzz => flexnav_grammar::parse(source).map(|f| (f, Vec::new())),
        Format::Fll => flexnav_grammar::import_fll(source).map(|f| (f, Vec::new())),
        Format::Fcl => flexnav_grammar::import_fcl(source).map(|f| (f, Vec::new())),
        Format::Fis(reading) => {
            flexnav_grammar::import_fis(source, reading).map(|i| (i.file, i.warnings))
        }
    }
}

/// Compiles rule text that came from `path` (its extension picks the format).
pub fn compile_text(path: &Path, source: String) -> Result<Loaded, LoadError> {
    compile_text_as(path, source, Format::of(path))
}

/// [`compile_text`] in a chosen format.
pub fn compile_text_as(path: &Path, source: String, format: Format) -> Result<Loaded, LoadError> {
    let name = path.display().to_string();
    let compiled = parse_warned(format, &source).and_then(|(file, mut warnings)| {
        let mut compiled = crate::compile_file(&file).map_err(|mut errors| {
            errors.extend(warnings.iter().cloned());
            errors.sort_by_key(|d| d.span.start);
            errors
        })?;
        warnings.append(&mut compiled.warnings);
        warnings.sort_by_key(|d| d.span.start);
        compiled.warnings = warnings;
        Ok(compiled)
    });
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
