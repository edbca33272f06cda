//! Command-line definitions and dispatch. Each subcommand lives in its own module.

/// `print!` to stdout that ends the process quietly when the reader has gone
/// away (`flexnav ... | head`), as a Unix tool should, instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::write_stdout(&format!($($arg)*))
    };
}

/// `println!` counterpart of [`out!`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::write_stdout(&format!("{}\n", format!($($arg)*)))
    };
}

mod bench;
mod builtin;
mod calibrate_ir;
mod check;
mod conformance;
mod csv_lines;
mod diff;
mod eval;
mod experiments;
mod fis;
mod fld;
mod fmt;
mod inputs;
mod inspect;
mod interchange;
mod lint;
mod plot;
mod ros;
mod run;
mod scores;
mod simulate;
mod snapshot;
mod surface;
mod tune;

use clap::{Parser, Subcommand};
use flexnav_engine::load::LoadError;
use std::fmt as stdfmt;
use std::path::{Path, PathBuf};

/// FLEXnav: fuzzy expert-rule dead reckoning.
#[derive(Debug, Parser)]
#[command(
    name = "flexnav",
    version,
    about,
    after_help = "Exit status: 0 success; 1 an invalid rule, log, robot or data file, or findings (lint, diff, snapshot --check); 2 usage errors and files that cannot be read or written.\nA bare name (`flexnav`, `segway-rmp`) where a rule file or robot is expected is a built-in: `flexnav list`."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Check rule files; warnings go to stderr, exit 1 on any error.
    Check {
        /// Rule files (.fuzz, .fll, .fcl, .fis).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// How .fis files are read: as MATLAB's evalfis or fuzzylite's FIS importer does.
        #[arg(long, value_name = "READING", default_value = "matlab", value_parser = fis::READINGS)]
        fis_reading: String,
    },
    /// Print rule files in canonical form (rewrites them in place; `-` is stdin to stdout).
    Fmt {
        /// Rule files (.fuzz), or `-`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Only report files that are not formatted; exit 1 if any.
        #[arg(long)]
        check: bool,
    },
    /// Evaluate a rule file for one input vector (--set) or a CSV of them (--csv).
    Eval {
        /// Rule file.
        file: PathBuf,
        /// An input value, NAME=VALUE; every input must be set.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// CSV whose header names the inputs (`-` for stdin); writes inputs and outputs as CSV.
        #[arg(long, value_name = "PATH", conflicts_with = "set")]
        csv: Option<PathBuf>,
        /// Also print each rule's firing strength and each output's term degrees
        /// (one input vector: with --set only).
        #[arg(long, conflicts_with = "csv")]
        trace: bool,
        /// Write fuzzylite's FLD table over a grid of about N points: floor(N^(1/inputs))
        /// values per input, range ends included, so N >= 2^inputs (N = 1024 is the
        /// shared suites' grid).
        #[arg(long, value_name = "N", conflicts_with_all = ["set", "csv", "trace"])]
        grid: Option<usize>,
        /// With --grid: where to write the FLD table (default: stdout).
        #[arg(short, long, value_name = "OUT.fld", requires = "grid")]
        output: Option<PathBuf>,
        /// How a .fis file is read: as MATLAB's evalfis or fuzzylite's FIS importer does.
        #[arg(long, value_name = "READING", default_value = "matlab", value_parser = fis::READINGS)]
        fis_reading: String,
    },
    /// Print one output over a grid of two inputs as CSV (x, y, value).
    Surface {
        /// Rule file.
        file: PathBuf,
        /// Input along x.
        #[arg(long)]
        x: String,
        /// Input along y.
        #[arg(long)]
        y: String,
        /// Output to tabulate.
        #[arg(long)]
        output: String,
        /// Grid points per axis, range ends included.
        #[arg(long, default_value_t = 21)]
        steps: usize,
        /// Value of another input, NAME=VALUE (default: its range minimum).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Also write the surface as an SVG heat map.
        #[arg(long, value_name = "PATH")]
        svg: Option<PathBuf>,
    },
    /// Convert an FLL, FCL or FIS file to .fuzz (checked, canonically formatted).
    Import {
        /// The .fll, .fcl or .fis file.
        file: PathBuf,
        /// Where to write the .fuzz (default: stdout).
        #[arg(short, long, value_name = "OUT.fuzz")]
        output: Option<PathBuf>,
        /// How a .fis file is read: as MATLAB's evalfis or fuzzylite's FIS importer does.
        #[arg(long, value_name = "READING", default_value = "matlab", value_parser = fis::READINGS)]
        fis_reading: String,
    },
    /// Write a rule file (.fuzz, .fll, .fcl or .fis) as FLL, FCL or FIS.
    Export {
        /// The rule file.
        file: PathBuf,
        /// Target language.
        #[arg(long, value_parser = ["fll", "fcl", "fis"])]
        to: String,
        /// Where to write (default: stdout).
        #[arg(short, long, value_name = "OUT")]
        output: Option<PathBuf>,
        /// Write exact or endpoint integration as midpoint sampling at N (FLL knows only that).
        #[arg(long, value_name = "N")]
        resolution: Option<usize>,
        /// How a .fis source is read, and with --to fis which reading the .fis is written for.
        #[arg(long, value_name = "READING", default_value = "matlab", value_parser = fis::READINGS)]
        fis_reading: String,
    },
    /// Write a simulated sensor log with ground truth (CSV).
    Simulate {
        /// carpet, asphalt, grass, ramp-3, ramp-6, ramp-9, ramp-laps, pitch-in-place, long-drive.
        #[arg(long)]
        scenario: String,
        /// Loop direction.
        #[arg(long, default_value = "ccw", value_parser = ["cw", "ccw"])]
        direction: String,
        /// Platform.
        #[arg(long, default_value = "segway", value_parser = ["segway", "rigid"])]
        platform: String,
        /// Gyros: the paper's fiber-optic ones, or a drifting MEMS IMU
        /// (which also logs the wheels' yaw rate).
        #[arg(long, default_value = "fog", value_parser = ["fog", "mems"])]
        gyro: String,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Perfect sensors (truth in every column), for consistency checks.
        #[arg(long)]
        ideal: bool,
        /// Output file (default: stdout).
        #[arg(short, long, value_name = "LOG.csv")]
        output: Option<PathBuf>,
    },
    /// Replay a sensor log (file or `-` for stdin) through the navigator.
    Run(run::Args),
    /// Rerun the paper's Section 4 on simulated replicas, beside its figures.
    Experiments {
        /// Runs per experiment and direction.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Seed of the first run (run i uses seed + i).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// One JSON array of rows instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Solve the IR sensor geometry (H_CR, H_S, R_D, F_D) from a pitch-in-place
    /// log on flat ground (Section 3.2, least squares).
    CalibrateIr(calibrate_ir::Args),
    /// What changed between two versions of a ruleset: edits by name, and
    /// how far each output moved over the input space (exit 1 past --tolerance).
    Diff(diff::Args),
    /// Holes in a rule base as diagnostics: uncovered input stretches,
    /// contradicting rules, regions where no rule fires, rules that never
    /// fire over the grid or the logs (exit 1 with findings).
    Lint {
        /// Rule files (.fuzz, .fll, .fcl).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Grid points per input (default: the densest grid under a million points).
        #[arg(long)]
        steps: Option<usize>,
        /// Replay these sensor logs and report rules that never fire on them.
        #[arg(long = "log", value_name = "LOG.csv")]
        logs: Vec<PathBuf>,
        /// The robot the logs were recorded on (needed with --log).
        #[arg(long, value_name = "ROBOT.toml")]
        robot: Option<PathBuf>,
    },
    /// Move the breakpoints of chosen terms to minimise a score over
    /// recorded logs (CMA-ES), and write the ruleset with only those numbers
    /// changed; prints each log's score before and after.
    Tune(tune::Args),
    /// Record what a ruleset does (output slices, lint findings, log scores)
    /// in a .snap file for version control; --check FILE.snap re-evaluates it
    /// (exit 1 with a diff when anything moved), --accept rewrites it.
    Snapshot(snapshot::Args),
    /// Compare against fuzzylite: evaluate every X.fll (X.fcl, X.fis) under DIR on
    /// the inputs of X.fld and check every output to 1e-6 relative to max(1, |expected|).
    Conformance {
        /// Directory searched recursively for X.fll / X.fcl / X.fis beside X.fld.
        dir: PathBuf,
        /// How .fis models are read (fuzzylite's, since FLD tables are fuzzylite's).
        #[arg(long, value_name = "READING", default_value = "fuzzylite", value_parser = fis::READINGS)]
        fis_reading: String,
    },
    /// Pictures as SVG: membership functions, the rule viewer, a run's trajectory.
    #[command(subcommand)]
    Plot(plot::Command),
    /// The built-in rulesets and robot files (usable by name, from any directory).
    List {
        /// Write this built-in's text to stdout (to read it, or to start an edit from it).
        #[arg(long, value_name = "NAME")]
        print: Option<String>,
    },
    /// Measure in-process evaluation speed: ns per evaluation, median of repeats.
    Bench {
        /// Rule file.
        file: PathBuf,
        /// Evaluations per repeat.
        #[arg(long, default_value_t = 200_000)]
        evals: usize,
        /// Also time `eval_batch` over N rows at a time (last line: its ns per evaluation).
        #[arg(long, value_name = "N")]
        batch: Option<usize>,
    },
    /// List a ROS 2 bag's topics: message type, encoding, count, rate and time span.
    Inspect {
        /// The bag (.mcap).
        bag: PathBuf,
    },
}

/// Refuses an output path that is one of the inputs: `run LOG -o LOG`
/// truncated the log before reading it, navigated the little that was left
/// and said nothing. The same file is the same device and inode (a hard
/// link or another spelling of the path included); `-` is never a file.
pub(crate) fn refuse_overwriting(output: Option<&Path>, inputs: &[&Path]) -> Result<(), CliError> {
    let Some(out) = output.filter(|p| p.as_os_str() != "-") else {
        return Ok(());
    };
    match inputs
        .iter()
        .find(|input| input.as_os_str() != "-" && same_file(out, input))
    {
        Some(input) => Err(CliError::Usage(format!(
            "{}: error: the output would overwrite the input `{}` (the same file); write it elsewhere",
            out.display(),
            input.display()
        ))),
        None => Ok(()),
    }
}

/// Whether two paths name one existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        x.dev() == y.dev() && x.ino() == y.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (x, y);
        std::fs::canonicalize(a).ok() == std::fs::canonicalize(b).ok()
    }
}

/// A text file the command reads: one that cannot be read is a usage
/// error (2), one that is not UTF-8 a wrong file (1), named at its first
/// byte that is not.
pub(crate) fn read_text(path: &Path) -> Result<String, CliError> {
    let shown = path.display();
    flexnav_grammar::text::read(path).map_err(|e| match e {
        flexnav_grammar::text::ReadError::Io(e) => {
            CliError::Usage(format!("{shown}: error: cannot read: {e}"))
        }
        flexnav_grammar::text::ReadError::NotText(e) => CliError::Invalid(format!("{shown}:{e}")),
    })
}

/// Runs `one` on every file whatever became of the ones before it: an
/// error is printed and the rest go on, and the status is the worst of
/// them. `fmt`, `check` and `lint` take several files, and one that cannot
/// be read stopped `fmt` and `lint` there, the files after it unmentioned.
pub(crate) fn each_file(
    files: &[PathBuf],
    mut one: impl FnMut(&Path) -> Result<u8, CliError>,
) -> u8 {
    files
        .iter()
        .map(|path| {
            one(path).unwrap_or_else(|e| {
                eprintln!("{e}");
                e.exit_code()
            })
        })
        .max()
        .unwrap_or(0)
}

/// A file the command reads (a log, a bag, a trajectory): one that cannot
/// be opened, or a directory (which opens, and then fails at its first
/// read, as if its line 1 were bad), is a usage error (2).
pub(crate) fn open_file(path: &Path) -> Result<std::fs::File, CliError> {
    let cannot = |e: &dyn stdfmt::Display| {
        CliError::Usage(format!("{}: error: cannot read: {e}", path.display()))
    };
    let file = std::fs::File::open(path).map_err(|e| cannot(&e))?;
    match file.metadata() {
        Ok(m) if m.is_dir() => Err(cannot(&"it is a directory, not a file")),
        Ok(_) => Ok(file),
        Err(e) => Err(cannot(&e)),
    }
}

/// A failure that ends the command.
#[derive(Debug)]
pub enum CliError {
    /// Bad arguments or unreadable files (exit 2).
    Usage(String),
    /// Invalid rule or data file (exit 1).
    Invalid(String),
}

impl CliError {
    /// The same error with a `note:` line after it (where a path came from).
    pub fn with_note(self, note: &str) -> CliError {
        match self {
            CliError::Usage(m) => CliError::Usage(format!("{}\nnote: {note}", m.trim_end())),
            CliError::Invalid(m) => CliError::Invalid(format!("{}\nnote: {note}", m.trim_end())),
        }
    }

    /// The process exit status.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Invalid(_) => 1,
        }
    }
}

impl stdfmt::Display for CliError {
    fn fmt(&self, f: &mut stdfmt::Formatter<'_>) -> stdfmt::Result {
        match self {
            CliError::Usage(m) | CliError::Invalid(m) => write!(f, "{}", m.trim_end()),
        }
    }
}

/// A robot file that cannot be read is an I/O error (2); one that says
/// something wrong is a data error (1), like any other bad input file.
impl From<flexnav_nav::error::RobotError> for CliError {
    fn from(e: flexnav_nav::error::RobotError) -> Self {
        match e {
            flexnav_nav::error::RobotError::Io { .. } => CliError::Usage(e.to_string()),
            _ => CliError::Invalid(e.to_string()),
        }
    }
}

impl From<LoadError> for CliError {
    fn from(e: LoadError) -> Self {
        match e.exit_code() {
            1 => CliError::Invalid(e.to_string()),
            _ => CliError::Usage(e.to_string()),
        }
    }
}

/// Runs a parsed command line; returns the exit status.
pub fn run(cli: Cli) -> Result<u8, CliError> {
    match cli.command {
        Command::Check { files, fis_reading } => check::run(&files, fis::reading(&fis_reading)),
        Command::Fmt { files, check } => fmt::run(&files, check),
        Command::Eval {
            file,
            set,
            csv,
            trace,
            grid,
            output,
            fis_reading,
        } => match grid {
            Some(n) => fld::run(&file, n, output.as_deref(), fis::reading(&fis_reading)),
            None => eval::run(
                &file,
                &set,
                csv.as_deref(),
                trace,
                fis::reading(&fis_reading),
            ),
        },
        Command::Surface {
            file,
            x,
            y,
            output,
            steps,
            set,
            svg,
        } => surface::run(&surface::Args {
            file,
            x,
            y,
            output,
            steps,
            set,
            svg,
        }),
        Command::Bench { file, evals, batch } => bench::run(&file, evals, batch),
        Command::Conformance { dir, fis_reading } => {
            conformance::run(&dir, fis::reading(&fis_reading))
        }
        Command::Simulate {
            scenario,
            direction,
            platform,
            gyro,
            seed,
            ideal,
            output,
        } => simulate::run(
            &scenario,
            &direction,
            &platform,
            &gyro,
            seed,
            ideal,
            output.as_deref(),
        ),
        Command::Run(args) => run::run(&args),
        Command::Experiments { runs, seed, json } => experiments::run(runs, seed, json),
        Command::CalibrateIr(args) => calibrate_ir::run(&args),
        Command::Diff(args) => diff::run(&args),
        Command::Tune(args) => tune::run(&args),
        Command::List { print } => builtin::list(print.as_deref()),
        Command::Plot(command) => plot::run(&command),
        Command::Lint {
            files,
            steps,
            logs,
            robot,
        } => lint::run(&files, steps, &logs, robot.as_deref()),
        Command::Snapshot(args) => snapshot::run(&args),
        Command::Import {
            file,
            output,
            fis_reading,
        } => interchange::import(&file, output.as_deref(), fis::reading(&fis_reading)),
        Command::Export {
            file,
            to,
            output,
            resolution,
            fis_reading,
        } => interchange::export(
            &file,
            &to,
            output.as_deref(),
            resolution,
            fis::reading(&fis_reading),
        ),
        Command::Inspect { bag } => inspect::run(&bag),
    }
}

/// How a message names an input path: `-` is `<stdin>`.
pub(crate) fn shown_input(path: &Path) -> String {
    if path.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// A failed write to the output `shown` names: a reader that has gone away
/// (a closed pipe) ends the process with status 0, as a Unix tool does;
/// anything else is an I/O error (2).
pub(crate) fn write_error(shown: &str, e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    CliError::Usage(format!("{shown}: error: {e}"))
}

/// Writes to stdout; a closed pipe ends the process with status 0.
pub(crate) fn write_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("<stdout>: error: {e}");
        std::process::exit(2);
    }
}

/// A rule file or built-in ruleset (see `builtin.rs`), its warnings on stderr.
fn load(path: &std::path::Path) -> Result<flexnav_engine::Table, CliError> {
    Ok(builtin::load_rules(path)?.table)
}
