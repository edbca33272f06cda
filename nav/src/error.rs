//! The navigator library's error types: callers match on kinds, the CLI
//! renders them (each `Display` is the one-line message the CLI prints).

use crate::log::LogError;
use std::path::PathBuf;

/// A ruleset that does not fit the navigator, or a session asked to run one
/// in a mode that evaluates none.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    /// `flexnav` mode was asked for without a ruleset.
    #[error("flexnav mode needs a ruleset")]
    NoRuleset,
    /// The ruleset's inputs or outputs are not the navigator's: every
    /// problem, each a sentence.
    #[error("the ruleset does not fit the navigator: {}", joined(.problems))]
    Misfit {
        /// What is wrong, one entry per input or output.
        problems: Vec<Misfit>,
    },
    /// A table offered to a session in a mode that evaluates no ruleset.
    #[error("mode `{mode}` evaluates no ruleset; only `flexnav` does")]
    NoRules {
        /// The session's mode.
        mode: &'static str,
    },
}

/// One way a ruleset does not fit the navigator, with the variable it is
/// about, so that a caller holding the rule file can point at its
/// declaration (or its unit) instead of naming the file alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Misfit {
    /// The input or output the problem is about, when one is.
    pub variable: Option<String>,
    /// Whether the problem is that variable's unit (missing or another).
    pub unit: bool,
    /// What is wrong, a sentence.
    pub message: String,
}

impl std::fmt::Display for Misfit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn joined(problems: &[Misfit]) -> String {
    let messages: Vec<&str> = problems.iter().map(|p| p.message.as_str()).collect();
    messages.join("; ")
}

/// A robot file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The file could not be read.
    #[error("{}: error: cannot read: {error}", .path.display())]
    Io {
        /// Which file.
        path: PathBuf,
        /// What the OS said.
        #[source]
        error: std::io::Error,
    },
    /// Not UTF-8 text (so not TOML), named at its first byte that is not.
    #[error("{}:{error}", .path.display())]
    NotText {
        /// Which file.
        path: PathBuf,
        /// Where it stops being text.
        error: flexnav_grammar::text::NotText,
    },
    /// Not TOML, an unknown key, or a value of the wrong type.
    #[error("{}:{line}:{column}: error: {message}{}", .path.display(), if .snippet.is_empty() { String::new() } else { format!("\n{}", .snippet) })]
    Syntax {
        /// Which file.
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: usize,
        /// 1-based column (0 when unknown).
        column: usize,
        /// The TOML reader's message.
        message: String,
        /// The offending line with a caret under the place (empty when
        /// the reader gave no position).
        snippet: String,
    },
    /// Keys outside their ranges: every one, in file order, each already
    /// `FILE:LINE: error: [section] key = value: must be ...`.
    #[error("{}", .violations.join("\n"))]
    OutOfRange {
        /// One message per key.
        violations: Vec<String>,
    },
}

/// Why a simulated log could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// No such scenario.
    #[error("unknown scenario `{name}`; scenarios are {}", crate::sim::SCENARIOS.join(", "))]
    UnknownScenario {
        /// The name asked for.
        name: String,
    },
    /// Writing the log failed (a closed pipe is `ErrorKind::BrokenPipe`).
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The simulator wrote a row its own reader refuses (a bug).
    #[error("simulated log: {0}")]
    Log(#[from] LogError),
}

/// Why the paper's experiments could not be rerun.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The ruleset does not fit the navigator.
    #[error(transparent)]
    Bind(#[from] BindError),
    /// A simulated run could not be made.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The IR geometry could not be solved from the pitch-in-place run.
    #[error("calibrate-ir: {0}")]
    Calibration(#[from] CalibrationError),
    /// A simulated log without truth (a bug: the simulator always writes it).
    #[error("simulated logs have truth")]
    NoTruth,
}

/// Why a pitch-in-place run does not determine the IR geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// Too few IR readings in range.
    #[error("only {count} IR readings in range: the log needs a pitch-in-place run with `ir_rear`/`ir_front`")]
    TooFewReadings {
        /// How many there were.
        count: usize,
    },
    /// The platform did not pitch far enough to separate H_CR from H_S.
    #[error("not enough pitch excitation: the platform pitched over {span_deg:.1} deg, the calibration needs at least {min_deg} deg (rock the robot back and forth in place)")]
    TooLittlePitch {
        /// The pitch span seen, deg.
        span_deg: f64,
        /// The least that separates the unknowns, deg.
        min_deg: f64,
    },
    /// The least-squares solve failed.
    #[error("least squares failed: {0}")]
    LeastSquares(String),
    /// The normal equations are singular.
    #[error("the calibration equations are singular (no pitch variation?)")]
    Singular,
    /// A solution, but one the data hardly constrain.
    #[error("the run does not determine the geometry: a standard error of {std_error_mm:.1} mm (condition {condition:.0}); rock the robot further or longer")]
    Undetermined {
        /// The largest standard error, mm.
        std_error_mm: f64,
        /// The design matrix's condition number.
        condition: f64,
    },
}

/// Why a model could not be compared with its fuzzylite table.
#[derive(Debug, thiserror::Error)]
pub enum ConformanceError {
    /// The model does not load.
    #[error(transparent)]
    Load(#[from] flexnav_engine::load::LoadError),
    /// The `.fld` cannot be read.
    #[error("{}: error: cannot read: {error}", .path.display())]
    Io {
        /// The `.fld` path.
        path: PathBuf,
        /// What the OS said.
        #[source]
        error: std::io::Error,
    },
    /// The `.fld` has no header line.
    #[error("empty .fld")]
    Empty,
    /// A header column names neither an input nor an output.
    #[error("the .fld column `{name}` is neither an input nor an output")]
    UnknownColumn {
        /// The column's name.
        name: String,
    },
    /// The header leaves an input out.
    #[error("the .fld does not give every input")]
    MissingInputs,
    /// A cell that is not a number (fuzzylite writes `nan`, `inf`, `-inf`).
    #[error("{}:{line}: error: column `{column}`: `{cell}` is not a number", .path.display())]
    BadCell {
        /// The `.fld` path.
        path: PathBuf,
        /// 1-based line of the `.fld`.
        line: usize,
        /// The column's name.
        column: String,
        /// The text.
        cell: String,
    },
    /// A row with more or fewer cells than the header: a missing cell
    /// would be read as NaN, and match a NaN output.
    #[error("{}:{line}: error: {cells} cells, the header has {header}", .path.display())]
    RowWidth {
        /// The `.fld` path.
        path: PathBuf,
        /// 1-based line of the `.fld`.
        line: usize,
        /// The row's cells.
        cells: usize,
        /// The header's columns.
        header: usize,
    },
    /// The table could not be evaluated.
    #[error(transparent)]
    Eval(#[from] flexnav_engine::EvalError),
}
